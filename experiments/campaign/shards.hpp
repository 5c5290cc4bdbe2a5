#pragma once
// Shards of a campaign: a case is a pure function of its seed, so the seed range is split into
// disjoint parts run apart (--shard K/N, for GNU parallel or a Slurm job array) and merged by
// their CSV files.

#include <cstddef>
#include <cstdint>
#include <utility>

namespace tlmp::campaign {

/// The seeds [first, last) of shard k (1-based) of n over [seed0, seed0 + count): disjoint, and
/// together the whole range. Throws std::invalid_argument unless 1 ≤ k ≤ n.
std::pair<std::uint64_t, std::uint64_t> shard_range(std::uint64_t seed0, std::uint64_t count,
                                                    std::size_t k, std::size_t n);

}  // namespace tlmp::campaign
