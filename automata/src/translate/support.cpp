#include "support.hpp"

#include <algorithm>
#include <limits>
#include <string>

namespace tlmp::automata::translate_detail {

void check_limit(std::string_view stage, std::string_view what, std::size_t count,
                 std::size_t limit, const TranslateOptions& options) {
  if (count <= limit) return;
  const std::string source =
      limit == options.max_states
          ? "TranslateOptions::max_states = " + std::to_string(options.max_states)
          : std::to_string(kEdgesPerState) + " per state of TranslateOptions::max_states = " +
                std::to_string(options.max_states);
  throw TranslationLimit("LTL translation stopped: the " + std::string(stage) + " has more than " +
                         std::to_string(limit) + " " + std::string(what) + " (" + source + ")");
}

std::size_t edge_limit(const TranslateOptions& options) {
  const std::size_t cap = std::numeric_limits<std::size_t>::max() / kEdgesPerState;
  return options.max_states > cap ? std::numeric_limits<std::size_t>::max()
                                  : options.max_states * kEdgesPerState;
}

Guards::Guards(const std::vector<std::uint64_t>& groups) {
  for (std::uint64_t g : groups) {
    grouped_ |= g;
    for (std::uint64_t p = g; p != 0; p &= p - 1) {
      const auto i = static_cast<std::size_t>(std::countr_zero(p));
      others_[i] |= g & ~(std::uint64_t{1} << i);
    }
  }
}

Cube Guards::normalise(Cube c) const {
  // Two positive literals of one group: no letter respecting the groups satisfies the cube.
  for (std::uint64_t p = c.pos & grouped_; p != 0; p &= p - 1) {
    const auto i = static_cast<std::size_t>(std::countr_zero(p));
    if ((c.pos & others_[i]) != 0) return Cube{c.pos, c.pos};
  }
  c.neg &= ~implied_negatives(c.pos);
  return c;
}

std::size_t Signatures::classify(std::vector<std::uint32_t>& ids) const {
  const std::size_t n = starts_.size();
  ids.assign(n, 0);
  auto span_of = [&](std::size_t s) {
    const std::size_t end = s + 1 < n ? starts_[s + 1] : words_.size();
    return std::pair{words_.data() + starts_[s], words_.data() + end};
  };
  auto hash_of = [&](std::size_t s) {
    auto [b, e] = span_of(s);
    std::uint64_t h = 0x9E3779B97F4A7C15ULL ^ static_cast<std::uint64_t>(e - b);
    for (const std::uint64_t* p = b; p != e; ++p) {
      h ^= *p + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
      h *= 0xBF58476D1CE4E5B9ULL;
    }
    return h ^ (h >> 31);
  };
  std::size_t capacity = 16;
  while (capacity < 2 * n) capacity *= 2;
  constexpr std::uint32_t kEmpty = ~std::uint32_t{0};
  std::vector<std::uint32_t> slot(capacity, kEmpty);  // a representative state per class
  std::size_t classes = 0;
  for (std::size_t s = 0; s < n; ++s) {
    auto [b, e] = span_of(s);
    std::size_t i = hash_of(s) & (capacity - 1);
    for (;; i = (i + 1) & (capacity - 1)) {
      if (slot[i] == kEmpty) {
        slot[i] = static_cast<std::uint32_t>(s);
        ids[s] = static_cast<std::uint32_t>(classes++);
        break;
      }
      auto [rb, re] = span_of(slot[i]);
      if (std::equal(b, e, rb, re)) {
        ids[s] = ids[slot[i]];
        break;
      }
    }
  }
  return classes;
}

}  // namespace tlmp::automata::translate_detail
