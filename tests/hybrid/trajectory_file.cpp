// The trajectory file TRAJ.json (hybrid/trajectory_file.hpp): the exact bytes of the writer on
// a small run, the round trip writer → reader (the same samples, bit for bit, and the same
// cycle_from) on random trajectories and on closed-loop runs of Example 1, and the reader's
// file errors. The reader's messages for malformed text are tested in tests/verify/trajectory.cpp.
#include "tlmp/hybrid/trajectory_file.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <unistd.h>
#include <vector>

#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/planning/plan.hpp"

namespace {

namespace ab = tlmp::abstraction;
namespace au = tlmp::automata;
namespace hy = tlmp::hybrid;
namespace lo = tlmp::logic;
namespace pl = tlmp::planning;

const char* const kExample1 = TLMP_BENCHMARKS_DIR "/../worlds/example1.json";

/// The same double: bit for bit, except that -0 reads back as 0 (JSON's "-0" is an integer to
/// the reader), the same value.
bool same_bits(double a, double b) {
  if (a == 0 && b == 0) return true;
  std::uint64_t x = 0, y = 0;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}

/// The round trip keeps every sample bit for bit and cycle_from; the reader leaves the rest empty.
void check_round_trip(const hy::ExecutionResult& r, const pl::Plan& plan, const std::string& world,
                      const std::string& formula) {
  const hy::Trajectory read = hy::read_trajectory_json(hy::trajectory_json(r, plan, world, formula), "run.json");
  const hy::Trajectory& written = r.trajectory;
  REQUIRE(read.samples.size() == written.samples.size());
  for (std::size_t i = 0; i < read.samples.size(); ++i) {
    INFO("sample " << i);
    CHECK(same_bits(read.samples[i].t, written.samples[i].t));
    CHECK(same_bits(read.samples[i].x.x(), written.samples[i].x.x()));
    CHECK(same_bits(read.samples[i].x.y(), written.samples[i].x.y()));
  }
  REQUIRE(read.cycle_from.has_value() == written.cycle_from.has_value());
  if (read.cycle_from) CHECK(same_bits(*read.cycle_from, *written.cycle_from));
  CHECK(read.transitions.empty());
  CHECK(read.teleports.empty());
  CHECK(read.replans.empty());
}

/// Any finite double, of every magnitude and sign, subnormals and the extremes included.
rc::Gen<double> finite_double() {
  return rc::gen::oneOf(
      rc::gen::map(rc::gen::arbitrary<std::uint64_t>(),
                   [](std::uint64_t bits) {
                     double v = 0;
                     std::memcpy(&v, &bits, sizeof v);
                     return std::isfinite(v) ? v : 0.5;
                   }),
      rc::gen::element(0.0, -0.0, 0.1, 1.0 / 3, std::numeric_limits<double>::max(),
                       std::numeric_limits<double>::lowest(), std::numeric_limits<double>::denorm_min(),
                       std::numeric_limits<double>::min()),
      rc::gen::map(rc::gen::inRange(-1'000'000, 1'000'000), [](int k) { return k / 1000.0; }));
}

/// Any well-formed UTF-8 text: ASCII with its control characters, quotes and backslashes, and
/// multi-byte characters. (The writer copies the bytes of a string, so ill-formed UTF-8 in a
/// world path or a formula would make a file the strict reader rejects.)
rc::Gen<std::string> any_text() {
  return rc::gen::oneOf(rc::gen::container<std::string>(rc::gen::inRange<char>(0, 127)),
                        rc::gen::element<std::string>("F a & G !\"b\"", "a\\b\n\t\r\x01\x1f", "Büchi → ω", ""));
}

}  // namespace

TEST_CASE("the writer's exact bytes on a small run with a teleport and a replan") {
  hy::ExecutionResult r;
  r.accepted = true;
  r.stop_reason = "halted in the goal triangle";
  r.crossings = 1;
  r.divergences = 1;
  r.trajectory.samples = {{0, {1, 7}}, {0.5, {1.25, 6.5}}, {0.5, {3, 2}}, {1.75, {0.1, 1.0000000000000002}}};
  r.trajectory.transitions = {{0.5, ab::TriangleId(4), ab::TriangleId(9), true},
                              {1.5, ab::TriangleId(9), ab::TriangleId(2), false}};
  r.trajectory.teleports = {{0.5, {1.25, 6.5}, {3, 2}}};
  r.trajectory.replans = {{0.5, ab::TriangleId(9), au::StateId(3), "teleport"}};
  pl::Plan plan;
  plan.halts = true;
  plan.prefix = {{ab::TriangleId(4), au::StateId(0), {1, 7}}};
  const std::string expected = R"({
  "world": "w \"1\".json",
  "formula": "F a",
  "accepted": true,
  "violated": false,
  "stop_reason": "halted in the goal triangle",
  "crossings": 1,
  "divergences": 1,
  "missed_transitions": 0,
  "laps": 0,
  "plan": {"halts": true, "prefix": [{"triangle": 4, "buchi": 0, "point": [1, 7]}], "cycle": []},
  "samples": [
    [0, 1, 7],
    [0.5, 1.25, 6.5],
    [0.5, 3, 2],
    [1.75, 0.1, 1.0000000000000002]
  ],
  "transitions": [
    {"t": 0.5, "from": 4, "to": 9, "teleport": true},
    {"t": 1.5, "from": 9, "to": 2, "teleport": false}
  ],
  "teleports": [
    {"t": 0.5, "from": [1.25, 6.5], "to": [3, 2]}
  ],
  "replans": [
    {"t": 0.5, "triangle": 9, "buchi": 3, "reason": "teleport"}
  ]
}
)";
  CHECK(hy::trajectory_json(r, plan, "w \"1\".json", "F a") == expected);
  r.trajectory.cycle_from = 0.5;
  r.trajectory.transitions.clear();
  r.trajectory.teleports.clear();
  r.trajectory.replans.clear();
  const std::string periodic = hy::trajectory_json(r, plan, "w", "F a");
  CHECK(periodic.find("\"transitions\": [],\n  \"teleports\": [],\n  \"replans\": [],\n  \"cycle_from\": 0.5\n}\n") !=
        std::string::npos);
}

TEST_CASE("round trip: write then read gives the same samples and cycle_from") {
  rc::prop("random trajectories", [] {
    hy::ExecutionResult r;
    const std::size_t n = *rc::gen::inRange<std::size_t>(1, 40);
    std::vector<double> times = *rc::gen::container<std::vector<double>>(n, finite_double());
    std::sort(times.begin(), times.end());
    for (double t : times) r.trajectory.samples.push_back({t, {*finite_double(), *finite_double()}});
    const double first = times.front(), last = times.back();
    if (first < last && *rc::gen::arbitrary<bool>()) {
      const double c = first + (last - first) * *rc::gen::inRange(0, 1000) / 1000.0;
      if (std::isfinite(c) && c >= first && c < last) r.trajectory.cycle_from = c;
    }
    const std::size_t k = *rc::gen::inRange<std::size_t>(0, 4);
    for (std::size_t i = 0; i < k; ++i) {
      r.trajectory.transitions.push_back({*finite_double(), ab::TriangleId(*rc::gen::arbitrary<std::uint32_t>()),
                                          ab::TriangleId(*rc::gen::arbitrary<std::uint32_t>()),
                                          *rc::gen::arbitrary<bool>()});
      r.trajectory.teleports.push_back({*finite_double(), {*finite_double(), *finite_double()},
                                        {*finite_double(), *finite_double()}});
      r.trajectory.replans.push_back({*finite_double(), ab::TriangleId(*rc::gen::arbitrary<std::uint32_t>()),
                                      au::StateId(*rc::gen::arbitrary<std::uint32_t>()), *any_text()});
    }
    r.stop_reason = *any_text();
    r.accepted = *rc::gen::arbitrary<bool>();
    pl::Plan plan;
    plan.halts = *rc::gen::arbitrary<bool>();
    plan.prefix = {{ab::TriangleId(1), au::StateId(2), {*finite_double(), *finite_double()}}};
    const hy::Trajectory read =
        hy::read_trajectory_json(hy::trajectory_json(r, plan, *any_text(), *any_text()), "run.json");
    RC_ASSERT(read.samples.size() == r.trajectory.samples.size());
    for (std::size_t i = 0; i < read.samples.size(); ++i) {
      RC_ASSERT(same_bits(read.samples[i].t, r.trajectory.samples[i].t));
      RC_ASSERT(same_bits(read.samples[i].x.x(), r.trajectory.samples[i].x.x()));
      RC_ASSERT(same_bits(read.samples[i].x.y(), r.trajectory.samples[i].x.y()));
    }
    RC_ASSERT(read.cycle_from.has_value() == r.trajectory.cycle_from.has_value());
    if (read.cycle_from) RC_ASSERT(same_bits(*read.cycle_from, *r.trajectory.cycle_from));
  });
}

TEST_CASE("round trip of closed-loop runs on Example 1: teleports, sampled supervision, laps") {
  const ab::Workspace w = ab::load_world(kExample1);
  const ab::Triangulation t = ab::triangulate(w, w.mesh);
  for (const std::string formula : {"F area1 & F area2 & F area3 & F area4", "G F area1 & G F area3"}) {
    const lo::Formula phi = lo::parse_formula_or_throw(formula);
    const au::Buchi b = au::translate(phi, pl::translate_options_for(t, phi));
    const pl::Planner planner(t, b, *w.initial);
    for (const bool sampled : {false, true}) {
      hy::ExecutionOptions options;
      options.laps = 2;
      if (sampled) {
        options.mode = hy::SupervisionMode::Sampled;
        options.sample_dt = 0.7;
      }
      hy::AdversaryOptions adversary;
      adversary.teleports = 3;
      adversary.seed = 5;
      const hy::ExecutionResult r = hy::run_closed_loop(t, b, planner, *w.initial, options, adversary);
      INFO(formula << (sampled ? ", sampled" : ", event-driven"));
      REQUIRE(r.trajectory.samples.size() > 10);
      check_round_trip(r, planner.plan(), kExample1, formula);
    }
  }
}

TEST_CASE("load_trajectory_file: a file, a missing file, a directory") {
  const auto dir = std::filesystem::temp_directory_path() / ("tlmp-hybrid-trajectory-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "traj.json";
  std::ofstream(file) << R"({"samples": [[0, 1, 2], [1, 3, 4]], "cycle_from": 0})";
  const hy::Trajectory read = hy::load_trajectory_file(file);
  CHECK(read.samples.size() == 2);
  CHECK(read.cycle_from == 0.0);
  const auto message = [](const std::filesystem::path& p) {
    try {
      hy::load_trajectory_file(p);
    } catch (const hy::TrajectoryFileError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  CHECK(message(dir / "missing.json") == (dir / "missing.json").string() + ": no such file");
  CHECK(message(dir) == dir.string() + ": is a directory, not a trajectory file");
  std::filesystem::remove_all(dir);
}
