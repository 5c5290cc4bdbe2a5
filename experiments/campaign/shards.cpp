// Shards of a campaign (shards.hpp).
#include "shards.hpp"

#include <stdexcept>
#include <string>

namespace tlmp::campaign {

std::pair<std::uint64_t, std::uint64_t> shard_range(std::uint64_t seed0, std::uint64_t count,
                                                    std::size_t k, std::size_t n) {
  if (n == 0 || k == 0 || k > n) {
    throw std::invalid_argument("shard " + std::to_string(k) + "/" + std::to_string(n) +
                                ": expected 1 <= K <= N");
  }
  if (n > (std::size_t{1} << 31)) throw std::invalid_argument("shard count N above 2^31");
  // Shard k gets the seeds ⌊(k−1)·count/n⌋ … ⌊k·count/n⌋ − 1 (offset by seed0): disjoint, and
  // their sizes differ by at most one. ⌊i·count/n⌋ = i·⌊count/n⌋ + ⌊i·(count mod n)/n⌋, whose
  // products stay below 2^64 for N ≤ 2^31.
  const std::uint64_t quotient = count / n, remainder = count % n;
  const auto cut = [&](std::uint64_t i) { return i * quotient + i * remainder / n; };
  return {seed0 + cut(k - 1), seed0 + cut(k)};
}

}  // namespace tlmp::campaign
