// `tlmp simulate` against the real binary: exit status 0 when the task is completed, 1 when it
// is unsatisfiable, violated or not completed, 2 on bad input; the summary and JSON fields; the
// trajectory file TRAJ.json (samples in time order, every transition's instant sampled, the
// teleports and replans consistent with the summary) and the SVG.
#include <catch2/catch.hpp>
#include "support/run_tlmp.hpp"
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using cli_test::Run;
using cli_test::scratch_dir;
using cli_test::slurp;
using cli_test::tlmp;
using cli_test::write_file;

const std::string kRoom = R"({
  "name": "room",
  "boundary": [[0,0],[8,0],[8,4],[0,4]],
  "holes": [[[3,1],[5,1],[5,3],[3,3]]],
  "regions": [{"name": "a", "polygon": [[0.5,0.5],[1.5,0.5],[1.5,1.5],[0.5,1.5]]},
              {"name": "b", "polygon": [[6.5,2.5],[7.5,2.5],[7.5,3.5],[6.5,3.5]]}],
  "initial": [1.0, 3.0],
  "mesh": {"max_area": 1.0, "min_angle": 20}
})";

std::string room() { return write_file("room.json", kRoom).string(); }
std::string example1() { return (fs::path(TLMP_WORLDS_DIR) / "example1.json").string(); }
/// 20 × 12 with corridors 0.5–0.9 wide between 24 blocks: many small triangles.
std::string corridors() { return (fs::path(TLMP_WORLDS_DIR) / "corridors.json").string(); }

json simulate_json(std::vector<std::string> args, int expected_status = 0) {
  args.insert(args.begin(), {"simulate", "--json"});
  const Run r = tlmp(args);
  INFO(r.err);
  REQUIRE(r.status == expected_status);
  return json::parse(r.out);
}

/// The checks every TRAJ.json must pass, against the summary printed with it.
void check_trajectory(const json& traj, const json& summary) {
  const auto& samples = traj["samples"];
  REQUIRE(samples.is_array());
  REQUIRE(!samples.empty());
  std::vector<double> times;
  for (const auto& s : samples) {
    REQUIRE(s.size() == 3);
    times.push_back(s[0].get<double>());
  }
  CHECK(std::is_sorted(times.begin(), times.end()));
  CHECK(times.front() == 0);
  for (const auto& c : traj["transitions"]) {
    INFO("transition at t = " << c["t"]);
    CHECK(std::binary_search(times.begin(), times.end(), c["t"].get<double>()));
    CHECK(c["from"] != c["to"]);
  }
  std::size_t teleport_transitions = 0;
  for (const auto& c : traj["transitions"]) teleport_transitions += c["teleport"].get<bool>() ? 1 : 0;
  CHECK(traj["transitions"].size() - teleport_transitions == summary["crossings"].get<std::size_t>());
  CHECK(traj["teleports"].size() == summary["teleports"].get<std::size_t>());
  CHECK(traj["replans"].size() == summary["replans"].get<std::size_t>());
  for (const auto& jump : traj["teleports"]) {
    CHECK(jump["from"].size() == 2);
    CHECK(jump["to"].size() == 2);
    // The jump's target is a sample at its instant.
    const double t = jump["t"].get<double>();
    CHECK(std::any_of(samples.begin(), samples.end(), [&](const json& s) {
      return s[0] == t && s[1] == jump["to"][0] && s[2] == jump["to"][1];
    }));
  }
  for (const auto& r : traj["replans"]) {
    CHECK(r["triangle"].is_number_integer());
    CHECK(r["buchi"].is_number_integer());
    CHECK(r["reason"].is_string());
  }
  CHECK(traj["plan"]["prefix"].is_array());
  CHECK(!traj["plan"]["cycle"].empty());
  CHECK(traj["formula"] == summary["formula"]);
  CHECK(traj["world"] == summary["world"]);
}

}  // namespace

TEST_CASE("simulate completes the room task and reports the run") {
  const std::string traj_file = (scratch_dir() / "room-traj.json").string();
  const json j = simulate_json({room(), "F a & F b", "--out", traj_file});
  CHECK(j["accepted"] == true);
  CHECK(j["violated"] == false);
  CHECK(j["mode"] == "event-driven");
  CHECK(j["replans"] == 0);
  CHECK(j["teleports"] == 0);
  CHECK(j["divergences"] == 0);
  CHECK(j["missed_transitions"] == 0);
  CHECK(j["crossings"].get<std::size_t>() > 0);
  CHECK(j["triangles"].get<std::size_t>() > 10);
  CHECK(j["buchi_states"].get<std::size_t>() >= 3);
  CHECK(j["product_states"].get<std::size_t>() > 0);
  CHECK(j["seconds"].get<double>() >= 0);
  CHECK(j["observed_word_satisfies"] == true);
  const json traj = json::parse(slurp(traj_file));
  check_trajectory(traj, j);
  // The word prints the labels entered; the plan's halting step is its last prefix step.
  CHECK(traj["plan"]["halts"] == true);
  CHECK(traj["plan"]["cycle"][0]["triangle"] == traj["plan"]["prefix"].back()["triangle"]);
  CHECK(traj["transitions"].back()["to"] == traj["plan"]["cycle"][0]["triangle"]);
}

TEST_CASE("simulate Example 1 with sampled supervision and teleports") {
  const std::string traj_file = (scratch_dir() / "example1-traj.json").string();
  const std::string svg = (scratch_dir() / "example1.svg").string();
  const json j = simulate_json({example1(), "F area1 & F area2 & F area3 & F area4", "--sample-dt", "1",
                                "--sampling", "plain", "--teleports", "2", "--seed", "3", "--out", traj_file, "--svg", svg});
  CHECK(j["accepted"] == true);
  CHECK(j["mode"] == "sampled");
  CHECK(j["sampling"] == "plain");
  CHECK(j["sample_dt"] == 1.0);
  CHECK(j["teleports"].get<std::size_t>() + j["notes"].size() == 2);
  CHECK(j["missed_transitions"].get<std::size_t>() > 0);
  CHECK(j["replans"].get<std::size_t>() > 0);
  CHECK(j["buchi_states"] == 16);
  CHECK(j["full_product_states"] == j["triangles"].get<std::size_t>() * 16 + 1);
  const json traj = json::parse(slurp(traj_file));
  check_trajectory(traj, j);
  const std::string text = slurp(svg);
  CHECK_THAT(text, Catch::StartsWith("<?xml") && Catch::Contains("<polyline") &&
                       Catch::Contains("class=\"marker\"") && Catch::EndsWith("</svg>\n"));
}

TEST_CASE("simulate --slow-down completes Example 1 sampled every 3 s, which loops without it") {
  const std::string task = "F area1 & F area2 & F area3 & F area4";
  const json plain = simulate_json({example1(), task, "--sample-dt", "3", "--sampling", "plain", "--max-replans", "100"}, 1);
  CHECK(plain["accepted"] == false);
  CHECK(plain["slow_down"] == false);
  CHECK(plain["min_speed_factor"] == 1.0);
  const json slowed = simulate_json({example1(), task, "--sample-dt", "3", "--sampling", "plain", "--slow-down"});
  CHECK(slowed["accepted"] == true);
  CHECK(slowed["observed_word_satisfies"] == true);
  CHECK(slowed["slow_down"] == true);
  CHECK(slowed["min_speed_factor"].get<double>() < 1);
  CHECK(slowed["min_speed_factor"].get<double>() >= 1.0 / 64);
  CHECK(slowed["missed_transitions"].get<std::size_t>() > 0);
}

TEST_CASE("safe sampling is the default and misses nothing where plain sampling loops") {
  const std::string task = "F area1 & F area2 & F area3 & F area4";
  for (const char* dt : {"0.5", "3", "6"}) {
    INFO("dt " << dt);
    const json safe = simulate_json({example1(), task, "--sample-dt", dt});
    CHECK(safe["sampling"] == "safe");
    CHECK(safe["accepted"] == true);
    CHECK(safe["missed_transitions"] == 0);
    CHECK(safe["replans"] == 0);
    CHECK(safe["divergences"] == 0);
    CHECK(safe["observed_word_satisfies"] == true);
  }
  const json event = simulate_json({example1(), task});
  CHECK(event["sampling"] == nullptr);
}

TEST_CASE("a run that makes no progress stops early, exit 1, and says why") {
  // Plain sampling every 3 s circles on Example 1 (replan after replan from the same states).
  const json j = simulate_json({example1(), "F area1 & F area2 & F area3 & F area4", "--sample-dt", "3",
                                "--sampling", "plain"},
                               1);
  CHECK(j["accepted"] == false);
  CHECK(j["no_progress"] == true);
  CHECK_THAT(j["stop_reason"].get<std::string>(), Catch::StartsWith("no progress:"));
  CHECK(j["replans"].get<std::size_t>() < 10'000);
  // With --slow-down in the corridors the speed falls to its floor and no lap is closed: the
  // run stops long before max_time.
  const json slowed = simulate_json({corridors(), "G F a & G F b & G !c", "--sample-dt", "1",
                                     "--sampling", "plain", "--slow-down"},
                                    1);
  CHECK(slowed["no_progress"] == true);
  CHECK(slowed["min_speed_factor"] == 1.0 / 64);
  CHECK_THAT(slowed["stop_reason"].get<std::string>(), Catch::StartsWith("no progress:"));
  CHECK(slowed["simulated_time"].get<double>() < 1e5);
}

TEST_CASE("safe sampling closes laps in narrow corridors at every period") {
  const std::string traj_file = (scratch_dir() / "corridors-traj.json").string();
  for (const char* dt : {"0.25", "0.5", "1", "2"}) {
    INFO("dt " << dt);
    const json j = simulate_json({corridors(), "G F a & G F b & G !c", "--sample-dt", dt, "--laps", "2",
                                  "--out", traj_file});
    CHECK(j["accepted"] == true);
    CHECK(j["laps"] == 2);
    CHECK(j["missed_transitions"] == 0);
    CHECK(j["replans"] == 0);
    const Run v = tlmp({"verify", corridors(), "G F a & G F b & G !c", traj_file});
    INFO(v.out << v.err);
    CHECK(v.status == 0);
  }
}

TEST_CASE("simulate runs the laps of a recurrence plan") {
  const json j = simulate_json({room(), "G F a & G F b", "--laps", "3"});
  CHECK(j["accepted"] == true);
  CHECK(j["halts"] == false);
  CHECK(j["laps"] == 3);
  CHECK(j["laps_requested"] == 3);
}

TEST_CASE("the summary names the counts") {
  const Run r = tlmp({"simulate", room(), "F a & F b", "--teleports", "1", "--seed", "2"});
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("result:       accepted") && Catch::Contains("crossings:") &&
                        Catch::Contains("replans:") && Catch::Contains("teleports:") &&
                        Catch::Contains("divergences:") && Catch::Contains("missed:"));
}

TEST_CASE("an unsatisfiable task exits 1 without simulating") {
  const json j = simulate_json({room(), "F a & G !a"}, 1);
  CHECK(j["satisfiable"] == false);
  CHECK(j["accepted"] == false);
}

TEST_CASE("a run that cannot finish in time exits 1") {
  // Sampled every 2 s, the supervisor of Example 1 diverges dozens of times: a budget of one
  // replan stops the run, not accepted.
  const Run r = tlmp({"simulate", "--json", example1(), "F area1 & F area2 & F area3 & F area4",
                      "--sample-dt", "2", "--sampling", "plain", "--max-replans", "1"});
  INFO(r.err);
  CHECK(r.status == 1);
  const json j = json::parse(r.out);
  CHECK(j["accepted"] == false);
  CHECK_THAT(j["stop_reason"].get<std::string>(), Catch::Contains("max_replans"));
}

TEST_CASE("bad input exits 2 with tlmp: error") {
  const std::string w = room();
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"simulate", w}, "FORMULA"},
      {{"simulate", (scratch_dir() / "missing.json").string(), "F a"}, "missing.json"},
      {{"simulate", w, "F (a"}, "F (a"},
      {{"simulate", w, "G F X a"}, "has no next: X is not allowed"},
      {{"simulate", w, "F a", "--sample-dt", "0"}, "--sample-dt"},
      {{"simulate", w, "F a", "--sample-dt", "-1"}, "--sample-dt"},
      {{"simulate", w, "F a", "--sampling", "safe"}, "--sampling"},
      {{"simulate", w, "F a", "--sample-dt", "1", "--sampling", "fast"}, "--sampling"},
      {{"simulate", w, "F a", "--slow-down"}, "--slow-down applies to sampled supervision only"},
      {{"simulate", w, "F a", "--from", "4,2"}, "not in the free space"},  // inside the pillar
      {{"simulate", w, "F a", "--from", "4;2"}, "--from"},
      {{"simulate", w, "F a", "--teleports", "-1"}, "--teleports"},
      {{"simulate", w, "F a", "--teleports", "many"}, "--teleports"},
      {{"simulate", w, "F a", "--laps", "0"}, "--laps"},
      {{"simulate", w, "F a", "--cost", "fuel"}, "--cost"},
      {{"simulate", w, "F a", "--out", "/nonexistent-dir/x/traj.json"}, "traj.json"},
      {{"simulate", w, "F a", "--svg", "/nonexistent-dir/x/run.svg"}, "run.svg"},
      {{"simulate", w, "F a", "--max-cycle-work", "0"}, "--max-cycle-work"},
      {{"simulate", w, "G F a & G F b", "--max-cycle-work", "5"}, "max_cycle_work = 5 edge"},
      {{"simulate", w, "F a", "--threads", "x"}, "--threads"},
  };
  for (const Case& c : cases) {
    const Run r = tlmp(c.args);
    INFO(c.args.back() << ": " << r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::StartsWith("tlmp: error: ") && Catch::Contains(c.message));
    CHECK(r.out.empty());
  }
}

TEST_CASE("simulate runs on the mesh plan makes with the same options") {
  // One Algorithm 1 for both commands: the refined mesh's task is the same task.
  const json planned = [] {
    const Run r = tlmp({"plan", example1(), "F area1 & F area3", "--max-area", "0.1", "--json"});
    REQUIRE(r.status == 0);
    return json::parse(r.out);
  }();
  const json simulated = simulate_json({example1(), "F area1 & F area3", "--max-area", "0.1"});
  CHECK(simulated["triangles"] == planned["triangles"]);
  CHECK(simulated["product_states"] == planned["product_states"]);
  CHECK(simulated["triangles"].get<int>() > 100);
  CHECK(simulated["accepted"] == true);
  CHECK(tlmp({"simulate", example1(), "F area1", "--min-angle", "45"}).status == 2);
}

TEST_CASE("help lists the options") {
  const Run r = tlmp({"simulate", "--help"});
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("--teleports") && Catch::Contains("--sample-dt") &&
                        Catch::Contains("--laps") && Catch::Contains("--out") && Catch::Contains("--svg") &&
                        Catch::Contains("--slow-down") && Catch::Contains("--max-cycle-work") &&
                        Catch::Contains("--threads"));
}
