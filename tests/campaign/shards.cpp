// The campaign's shards (experiments/campaign/shards.hpp): disjoint seed ranges that together
// cover the campaign, of sizes within one of each other.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>

#include "shards.hpp"
#include "support/property.hpp"

namespace ca = tlmp::campaign;

TEST_CASE("shards are disjoint and cover the seed range") {
  tlmp::test::check_property("shard ranges partition [seed0, seed0 + count)", 200, [] {
    const auto seed0 = *rc::gen::inRange<std::uint64_t>(0, 1'000'000);
    const auto count = *rc::gen::inRange<std::uint64_t>(0, 5'000);
    const auto n = *rc::gen::inRange<std::size_t>(1, 64);
    std::uint64_t next = seed0;
    std::uint64_t smallest = UINT64_MAX, largest = 0;
    for (std::size_t k = 1; k <= n; ++k) {
      const auto [first, last] = ca::shard_range(seed0, count, k, n);
      RC_ASSERT(first == next);  // contiguous, in order, no overlap
      RC_ASSERT(first <= last);
      smallest = std::min(smallest, last - first);
      largest = std::max(largest, last - first);
      next = last;
    }
    RC_ASSERT(next == seed0 + count);
    RC_ASSERT(largest - smallest <= 1);
  });
  CHECK_THROWS_WITH(ca::shard_range(1, 10, 0, 3), Catch::Contains("1 <= K <= N"));
  CHECK_THROWS_WITH(ca::shard_range(1, 10, 4, 3), Catch::Contains("1 <= K <= N"));
  // Huge ranges do not overflow.
  const auto [first, last] = ca::shard_range(0, UINT64_MAX, 2, 2);
  CHECK(first == UINT64_MAX / 2);
  CHECK(last == UINT64_MAX);
}
