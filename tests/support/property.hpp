#pragma once
// Shared by the property tests: RapidCheck with a guaranteed number of cases.
#include <catch2/catch.hpp>
#include <rapidcheck.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <utility>

namespace tlmp::test {

/// Runs a RapidCheck property at least `min_cases` times (rc::prop's default is 100); RC_PARAMS
/// can still raise the count or fix the seed.
template <typename Testable>
void check_property(const std::string& description, int min_cases, Testable&& testable) {
  SECTION(description) {
    rc::detail::TestParams params = rc::detail::configuration().testParams;
    params.maxSuccess = std::max(params.maxSuccess, min_cases);
    rc::detail::TestMetadata metadata;
    metadata.id = description;
    metadata.description = description;
    const auto result =
        rc::detail::checkTestable(std::forward<Testable>(testable), metadata, params);
    std::ostringstream message;
    rc::detail::printResultMessage(result, message);
    INFO(message.str());
    REQUIRE(result.template is<rc::detail::SuccessResult>());
    CHECK(result.template get<rc::detail::SuccessResult>().numSuccess >= min_cases);
  }
}

/// A double in [lo, hi] on a lattice of 2^20 steps, drawn by RapidCheck at a fixed size, so
/// that it shrinks towards lo.
inline double uniform(double lo, double hi) {
  const auto k = *rc::gen::resize(100, rc::gen::inRange(0, 1 << 20));
  return lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(1 << 20);
}

}  // namespace tlmp::test
