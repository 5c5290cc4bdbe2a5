// Trajectory files (verify/trajectory.hpp): a hand-written file and one in the TRAJ.json format of
// `tlmp simulate --out`, and every kind of bad input with its exact message — SOURCE:LINE:COLUMN
// for JSON syntax, SOURCE: FIELD: … for a wrong structure.
#include "tlmp/verify/trajectory.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

using namespace tlmp::verify;

namespace {

std::string error_of(const std::string& json) {
  try {
    parse_trajectory(json, "run.json");
  } catch (const TrajectoryError& e) {
    return e.what();
  }
  return "(accepted)";
}

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("tlmp-verify-trajectory-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

}  // namespace

TEST_CASE("a hand-written trajectory: samples in order, a jump as two samples at one time") {
  const TimedPath p = parse_trajectory(R"({"samples": [[0, 1, 2], [0.5, 1.5, 2], [0.5, 7, -3.25], [2, 7, -3]]})",
                                       "run.json");
  REQUIRE(p.points.size() == 4);
  CHECK(p.points[0].t == 0);
  CHECK(p.points[0].x == tlmp::abstraction::Point(1, 2));
  CHECK(p.points[1].t == 0.5);
  CHECK(p.points[2].t == 0.5);
  CHECK(p.points[2].x == tlmp::abstraction::Point(7, -3.25));
  CHECK(p.points[3].x == tlmp::abstraction::Point(7, -3));
}

TEST_CASE("a trajectory in the format of simulate --out: the other members are ignored") {
  const std::string text = R"({
  "world": "w.json", "formula": "F a", "accepted": true, "violated": false,
  "plan": {"halts": true, "prefix": [{"triangle": 0, "buchi": 1, "point": [1, 2]}], "cycle": []},
  "samples": [
    [0, 1, 3],
    [0.1, 1.0000000000000002, 3.5]
  ],
  "transitions": [], "teleports": [], "replans": []
}
)";
  const TimedPath p = parse_trajectory(text, "run.json");
  REQUIRE(p.points.size() == 2);
  CHECK(p.points[1].t == 0.1);
  CHECK(p.points[1].x.x() == 1.0000000000000002);  // read back to the same double
  CHECK(p.points[1].x.y() == 3.5);
}

TEST_CASE("a single sample is a trajectory (the robot stays there)") {
  CHECK(parse_trajectory(R"({"samples": [[3, 1, 1]]})", "run.json").points.size() == 1);
}

TEST_CASE("JSON syntax errors are reported at SOURCE:LINE:COLUMN") {
  CHECK(error_of("") == "run.json:1:1: syntax error while parsing value - unexpected end of input; expected "
                        "'[', '{', or a literal");
  CHECK(error_of("{\n  \"samples\": [\n    [0, 1, 2]\n    [1, 2, 3]\n  ]\n}") ==
        "run.json:4:5: syntax error while parsing array - unexpected '['; expected ']'");
  CHECK(error_of(R"({"samples": [[0, 1, 2],, [1, 2, 3]]})") ==
        "run.json:1:24: syntax error while parsing value - unexpected ','; expected '[', '{', or a literal");
  CHECK(error_of("{\"samples\": [[0, 1e999, 2]]}") == "run.json:1:18: number 1e999 is out of range");
  CHECK(error_of("{\"samples\": [[0, 1, 2]]} x") ==
        "run.json:1:26: syntax error while parsing value - invalid literal; expected end of input");
}

TEST_CASE("a field given twice is an error, not silently overwritten") {
  CHECK(error_of(R"({"samples": [[0, 1, 2]], "samples": [[1, 2, 3]]})") == "run.json: samples: field given twice");
  CHECK(error_of(R"({"plan": {"halts": true, "halts": false}, "samples": [[0, 1, 2]]})") ==
        "run.json: plan.halts: field given twice");
}

TEST_CASE("a wrong structure names the field") {
  CHECK(error_of("[[0, 1, 2]]") == "run.json: expected an object at the top level, got an array");
  CHECK(error_of(R"({"samplez": []})") == "run.json: missing field \"samples\" (an array of [t, x, y])");
  CHECK(error_of(R"({"samples": {"t": 0}})") ==
        "run.json: samples: expected an array of samples [t, x, y], got an object");
  CHECK(error_of(R"({"samples": []})") == "run.json: samples: no samples (a trajectory needs at least one [t, x, y])");
  CHECK(error_of(R"({"samples": [[0, 1, 2], [1, 2]]})") ==
        "run.json: samples[1]: expected a sample [t, x, y] (an array of 3 numbers), got an array of 2 elements");
  CHECK(error_of(R"({"samples": [[0, 1, 2], [1, 2, 3, 4]]})") ==
        "run.json: samples[1]: expected a sample [t, x, y] (an array of 3 numbers), got an array of 4 elements");
  CHECK(error_of(R"({"samples": [[0, 1, 2], 5]})") ==
        "run.json: samples[1]: expected a sample [t, x, y] (an array of 3 numbers), got a number");
  CHECK(error_of(R"({"samples": [[0, 1, 2], [1, 2, 3], [2, "3", 4]]})") ==
        "run.json: samples[2]: x is a string, not a number");
  CHECK(error_of(R"({"samples": [[true, 1, 2]]})") == "run.json: samples[0]: the time t is a boolean, not a number");
}

TEST_CASE("non-finite numbers (written as null by simulate) are rejected") {
  CHECK(error_of(R"({"samples": [[0, 1, 2], [1, 2, null]]})") ==
        "run.json: samples[1]: y is null, not a finite number");
  CHECK(error_of(R"({"samples": [[null, 1, 2]]})") == "run.json: samples[0]: the time t is null, not a finite number");
}

TEST_CASE("times must not decrease") {
  CHECK(error_of(R"({"samples": [[0, 1, 2], [2, 1, 2], [1.5, 1, 2]]})") ==
        "run.json: samples[2]: time 1.5 is before the previous sample's 2 (times must not decrease)");
  CHECK(error_of(R"({"samples": [[0, 1, 2], [0, 5, 5], [-0.25, 1, 2]]})") ==
        "run.json: samples[2]: time -0.25 is before the previous sample's 0 (times must not decrease)");
}

TEST_CASE("load_trajectory: a file, a missing file, a directory") {
  const auto file = scratch("traj.json");
  std::ofstream(file) << R"({"samples": [[0, 1, 2], [1, 3, 4]]})";
  CHECK(load_trajectory(file).points.size() == 2);

  const auto bad = scratch("bad.json");
  std::ofstream(bad) << "{\"samples\": [[0, 1, 2]\n";
  try {
    load_trajectory(bad);
    FAIL("accepted");
  } catch (const TrajectoryError& e) {
    CHECK(std::string(e.what()) == bad.string() + ":2:1: syntax error while parsing array - unexpected end of input; "
                                                  "expected ']'");
  }

  const auto missing = scratch("missing.json");
  try {
    load_trajectory(missing);
    FAIL("accepted");
  } catch (const TrajectoryError& e) {
    CHECK(std::string(e.what()) == missing.string() + ": no such file");
  }
  try {
    load_trajectory(scratch("traj.json").parent_path());
    FAIL("accepted");
  } catch (const TrajectoryError& e) {
    CHECK(std::string(e.what()) == scratch("traj.json").parent_path().string() +
                                       ": is a directory, not a trajectory file");
  }
  std::filesystem::remove_all(file.parent_path());
}

TEST_CASE("timed_path keeps every sample of a simulated trajectory, jumps included") {
  tlmp::hybrid::Trajectory t;
  t.samples = {{0, {1, 1}}, {0.5, {1.5, 1}}, {0.5, {4, 4}}, {1, {4.5, 4}}};
  const TimedPath p = timed_path(t);
  REQUIRE(p.points.size() == 4);
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(p.points[i].t == t.samples[i].t);
    CHECK(p.points[i].x == t.samples[i].x);
  }
}

TEST_CASE("cycle_from: a periodic run from that time, within [first, last)") {
  const TimedPath p = parse_trajectory(R"({"samples": [[0, 1, 2], [1, 2, 2], [3, 2, 5]], "cycle_from": 1})", "run.json");
  REQUIRE(p.cycle_from);
  CHECK(*p.cycle_from == 1);
  CHECK_FALSE(parse_trajectory(R"({"samples": [[0, 1, 2]]})", "run.json").cycle_from);
  CHECK(error_of(R"({"samples": [[0, 1, 2], [1, 2, 2]], "cycle_from": 1})") ==
        "run.json: cycle_from: 1 is not in [0, 1), the first and the last sample's times");
  CHECK(error_of(R"({"samples": [[0, 1, 2], [1, 2, 2]], "cycle_from": "x"})") ==
        "run.json: cycle_from: expected a number (a time), got a string");
}
