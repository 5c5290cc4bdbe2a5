// `tlmp verify` against the real binary: exit status 0 when the trajectory satisfies the formula
// by the continuous semantics, 1 when it is violated, 2 on bad input; on the output of
// `tlmp simulate --out` for Example 1 and on hand-written trajectories whose verdicts are known
// (a touch of a region for one instant, a corner of an obstacle cut between two samples,
// teleports, a path through a hole); the summary and the JSON fields.
#include <catch2/catch.hpp>
#include "support/run_tlmp.hpp"
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <filesystem>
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

// a = [2, 4]², b = [6, 8] × [2, 4], a hole [6, 8] × [6, 8].
const std::string kRoom = R"({
  "name": "room",
  "boundary": [[0,0],[10,0],[10,10],[0,10]],
  "holes": [[[6,6],[8,6],[8,8],[6,8]]],
  "regions": [{"name": "a", "polygon": [[2,2],[4,2],[4,4],[2,4]]},
              {"name": "b", "polygon": [[6,2],[8,2],[8,4],[6,4]]}],
  "initial": [1.0, 1.0]
})";

std::string room() { return write_file("room.json", kRoom).string(); }
std::string example1() { return (fs::path(TLMP_WORLDS_DIR) / "example1.json").string(); }

/// A trajectory file with the given [t, x, y] samples.
std::string trajectory(const std::string& name, const std::string& samples) {
  return write_file(name, R"({"samples": )" + samples + "}").string();
}

json verify_json(std::vector<std::string> args, int expected_status) {
  args.insert(args.begin(), {"verify", "--json"});
  const Run r = tlmp(args);
  INFO(r.err);
  REQUIRE(r.status == expected_status);
  CHECK(r.err.empty());
  return json::parse(r.out);
}

/// The simulated trajectory of Example 1 visiting the four areas (written once per process).
const std::string& example1_trajectory() {
  static const std::string file = [] {
    const std::string out = (scratch_dir() / "example1-traj.json").string();
    const Run r = tlmp({"simulate", example1(), "F area1 & F area2 & F area3 & F area4", "--out", out});
    INFO(r.err);
    REQUIRE(r.status == 0);
    return out;
  }();
  return file;
}

/// x(t) of a TRAJ.json by linear interpolation (the last sample of a time at a jump).
std::array<double, 2> position(const json& samples, double t) {
  std::size_t i = 0;
  while (i + 1 < samples.size() && samples[i + 1][0].get<double>() <= t) ++i;
  if (i + 1 == samples.size()) return {samples[i][1].get<double>(), samples[i][2].get<double>()};
  const double t0 = samples[i][0].get<double>();
  const double t1 = samples[i + 1][0].get<double>();
  const double l = (t - t0) / (t1 - t0);
  return {samples[i][1].get<double>() + l * (samples[i + 1][1].get<double>() - samples[i][1].get<double>()),
          samples[i][2].get<double>() + l * (samples[i + 1][2].get<double>() - samples[i][2].get<double>())};
}

}  // namespace

TEST_CASE("the simulated run of Example 1 satisfies its formula, with non-negative robustness") {
  const std::string traj = example1_trajectory();
  const json j = verify_json({example1(), "F area1 & F area2 & F area3 & F area4", traj}, 0);
  CHECK(j["satisfied"] == true);
  CHECK(j["formula_holds"] == true);
  CHECK(j["leaves_free_space_at"].is_null());
  CHECK(j["failure"].is_null());
  CHECK(j["robustness"].get<double>() >= 0);
  CHECK(j["robustness_resolution"].get<double>() > 0);
  CHECK(j["boundaries"] == "closed");
  // Entering and leaving four areas: at least an entry instant per area and the start.
  CHECK(j["pieces"].get<std::size_t>() >= 10);
  const json samples = json::parse(slurp(traj))["samples"];
  CHECK(j["duration"].get<double>() == samples.back()[0].get<double>() - samples.front()[0].get<double>());
  CHECK(j["samples"] == samples.size());

  const Run r = tlmp({"verify", example1(), "F area1 & F area2 & F area3 & F area4", traj});
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("verdict:      satisfied") && Catch::Contains("robustness:") &&
                        Catch::Contains("pieces") && Catch::Contains("resolution"));
}

TEST_CASE("G !area1 on the same run is violated when the robot enters area1") {
  const std::string traj = example1_trajectory();
  const json j = verify_json({example1(), "G !area1", traj}, 1);
  CHECK(j["satisfied"] == false);
  CHECK(j["formula_holds"] == false);
  CHECK(j["robustness"].get<double>() < 0);
  const json& f = j["failure"];
  CHECK(f["subformula"] == "!area1");
  CHECK(f["instant"] == true);
  CHECK_THAT(f["explanation"].get<std::string>(), Catch::Contains("area1"));
  // Independently: the robot is on area1's boundary at that time, and strictly outside the
  // square [0.4, 1.4]² at every earlier sample.
  const double t = f["time"].get<double>();
  const json samples = json::parse(slurp(traj))["samples"];
  const auto x = position(samples, t);
  CHECK(x[0] >= 0.4 - 1e-9);
  CHECK(x[0] <= 1.4 + 1e-9);
  CHECK(x[1] >= 0.4 - 1e-9);
  CHECK(x[1] <= 1.4 + 1e-9);
  const bool on_boundary = std::abs(x[0] - 0.4) < 1e-9 || std::abs(x[0] - 1.4) < 1e-9 ||
                           std::abs(x[1] - 0.4) < 1e-9 || std::abs(x[1] - 1.4) < 1e-9;
  CHECK(on_boundary);
  for (const json& s : samples) {
    if (s[0].get<double>() >= t) break;
    const double sx = s[1].get<double>(), sy = s[2].get<double>();
    CHECK_FALSE((sx >= 0.4 && sx <= 1.4 && sy >= 0.4 && sy <= 1.4));
  }

  const Run r = tlmp({"verify", example1(), "G !area1", traj});
  CHECK(r.status == 1);
  CHECK_THAT(r.out, Catch::Contains("verdict:      violated") && Catch::Contains("failure:      !area1 fails at t = ") &&
                        Catch::Contains("area1 holds at t = "));
}

TEST_CASE("touching a region for one instant satisfies F region (closed), not under --boundaries entered") {
  // Along x + y = 8, which meets a = [2, 4]² only at its corner (4, 4), at t = 2.
  const std::string traj = trajectory("touch.json", "[[0, 2, 6], [3, 5, 3]]");
  const json closed = verify_json({room(), "F a", traj}, 0);
  CHECK(closed["satisfied"] == true);
  CHECK(closed["pieces"] == 4);  // {0}, (0, 2), {2} with a, (2, ∞)
  CHECK(closed["duration"] == 3.0);
  const json entered = verify_json({room(), "F a", traj, "--boundaries", "entered"}, 1);
  CHECK(entered["boundaries"] == "entered");
  CHECK(entered["formula_holds"] == false);
  CHECK(entered["pieces"] == 2);
  // G !a fails at exactly that instant.
  const json g = verify_json({room(), "G !a", traj}, 1);
  CHECK(g["failure"]["time"] == 2.0);
  CHECK(g["failure"]["instant"] == true);
}

TEST_CASE("cutting a corner of an obstacle region between two samples violates G !obstacle") {
  // Both samples are outside a; the segment y = 3 + 0.75 (x − 1) enters it at x = 2 (t = 1)
  // and leaves at y = 4: a check of the samples alone would see nothing.
  const std::string cut = trajectory("cut.json", "[[0, 1, 3], [2, 3, 4.5]]");
  const json j = verify_json({room(), "G !a", cut}, 1);
  CHECK(j["failure"]["subformula"] == "!a");
  CHECK(j["failure"]["time"] == 1.0);
  CHECK(j["robustness"].get<double>() < 0);
  // Exactly through the corner (2, 4): a closed region is hit too.
  const json corner = verify_json({room(), "G !a", trajectory("corner.json", "[[0, 1, 3], [2, 3, 5]]")}, 1);
  CHECK(corner["failure"]["time"] == 1.0);
  // Passing just beside it is fine.
  verify_json({room(), "G !a", trajectory("beside.json", "[[0, 1, 3.1], [2, 3, 5.1]]")}, 0);
}

TEST_CASE("teleports: into a region, and a jump away at the moment of contact") {
  // Jump from (1, 1) into a at t = 1, stay until t = 2, jump out to (9, 1).
  const std::string into = trajectory("into.json", "[[0, 1, 1], [1, 1, 1], [1, 3, 3], [2, 3, 3], [2, 9, 1]]");
  verify_json({room(), "F a", into}, 0);
  const json g = verify_json({room(), "G !a", into}, 1);
  CHECK(g["failure"]["time"] == 1.0);
  verify_json({room(), "F a & F G !a", into}, 0);
  // Driven to a's boundary and teleported away at that instant: the contact is a left limit,
  // never attained.
  const std::string away = trajectory("away.json", "[[0, 0, 3], [2, 2, 3], [2, 9, 1]]");
  verify_json({room(), "G !a", away}, 0);
  const json f = verify_json({room(), "F a", away}, 1);
  CHECK(f["failure"]["subformula"] == "Fa");
}

TEST_CASE("a path through a hole leaves the free space: violated although the formula holds") {
  const std::string traj = trajectory("hole.json", "[[0, 5, 7], [4, 9, 7]]");
  const json j = verify_json({room(), "G !a", traj}, 1);
  CHECK(j["satisfied"] == false);
  CHECK(j["formula_holds"] == true);
  CHECK(j["leaves_free_space_at"] == 1.0);
  CHECK(j["failure"].is_null());
  const Run r = tlmp({"verify", room(), "G !a", traj});
  CHECK(r.status == 1);
  CHECK_THAT(r.out, Catch::Contains("leaves the free space at t = 1"));
}

TEST_CASE("the robustness options --no-robustness and --resolution") {
  const std::string traj = trajectory("line.json", "[[0, 0.5, 3], [10, 9.5, 3]]");
  const json none = verify_json({room(), "F a & F b", traj, "--no-robustness"}, 0);
  CHECK(none["robustness"].is_null());
  const json fine = verify_json({room(), "F a & F b", traj, "--resolution", "0.5"}, 0);
  CHECK(fine["robustness_resolution"] == 0.5);
  // The path runs along the middle of both unit-radius squares: robustness 1 up to resolution/2.
  CHECK(fine["robustness"].get<double>() == Approx(1).margin(0.25));
}

TEST_CASE("bad input exits 2 with tlmp: error") {
  const std::string w = room();
  const std::string good = trajectory("good.json", "[[0, 1, 1], [1, 2, 1]]");
  const std::string malformed = write_file("malformed.json", "{\n  \"samples\": [[0, 1, 1]\n    [1, 2, 1]]\n}").string();
  const std::string decreasing = trajectory("decreasing.json", "[[0, 1, 1], [2, 2, 1], [1, 3, 1]]");
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"verify", w, "F a"}, "TRAJ"},
      {{"verify", (scratch_dir() / "missing-world.json").string(), "F a", good}, "missing-world.json"},
      {{"verify", w, "F a", (scratch_dir() / "missing-traj.json").string()}, "missing-traj.json: no such file"},
      {{"verify", w, "F a", malformed}, "malformed.json:3:5: "},
      {{"verify", w, "F a", decreasing}, "decreasing.json: samples[2]: time 1 is before"},
      {{"verify", w, "F X a", good}, "the continuous semantics (Sec. IV-B) has no next"},
      {{"verify", w, "F a & G !zz", good}, "proposition 'zz' names no region"},
      {{"verify", w, "F (a", good}, "F (a"},
      {{"verify", w, "F a", good, "--boundaries", "open"}, "--boundaries 'open'"},
      {{"verify", w, "F a", good, "--resolution", "0"}, "--resolution '0'"},
      {{"verify", w, "F a", good, "--resolution", "-1"}, "--resolution '-1'"},
      {{"verify", w, "F a", good, "--resolution", "fine"}, "--resolution 'fine'"},
  };
  for (const Case& c : cases) {
    const Run r = tlmp(c.args);
    INFO(c.args.back() << ": " << r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::StartsWith("tlmp: error: ") && Catch::Contains(c.message));
    CHECK(r.out.empty());
  }
}

TEST_CASE("a recurrence run is read as periodic from its last lap (cycle_from)") {
  const std::string out = (scratch_dir() / "example1-laps.json").string();
  const Run sim = tlmp({"simulate", example1(), "G F area1 & G F area2", "--laps", "2", "--out", out});
  INFO(sim.err);
  REQUIRE(sim.status == 0);
  const json traj = json::parse(slurp(out));
  REQUIRE(traj.contains("cycle_from"));
  const json holds = verify_json({example1(), "G F area1 & G F area2", out}, 0);
  CHECK(holds["cycle_from"] == traj["cycle_from"]);
  CHECK(holds["satisfied"] == true);
  // Held at its final point instead, the same path visits area1 and area2 only finitely often.
  json held = traj;
  held.erase("cycle_from");
  const std::string held_file = write_file("example1-held.json", held.dump()).string();
  const json fails = verify_json({example1(), "G F area1 & G F area2", held_file}, 1);
  CHECK(fails["cycle_from"].is_null());
  // The lap leaves area1, so F G area1 fails on the periodic reading.
  verify_json({example1(), "F G area1", out}, 1);
  // A cycle_from outside [first, last) is bad input.
  json bad = traj;
  bad["cycle_from"] = 1e9;
  const Run r = tlmp({"verify", example1(), "G F area1", write_file("bad-cycle.json", bad.dump()).string()});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("cycle_from"));
}
