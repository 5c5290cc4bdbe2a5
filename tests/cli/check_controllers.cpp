// `tlmp check-controllers` against the real binary: every controller of example1 certified
// (exit 0) with the JSON fields, counts against the world's own triangulation (`tlmp
// triangulate --json`); the paper's formula checks only its plan's controllers; an
// unsatisfiable formula exits 1 with the diagnosis; bad input exits 2 with a clear message.
// (A world that fails observation preservation cannot be written in the world-file format —
// triangulate refuses it — so that case is tested in tests/verify/certificate.cpp.)
#include <catch2/catch.hpp>
#include "support/run_tlmp.hpp"
#include <nlohmann/json.hpp>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using cli_test::Run;
using cli_test::tlmp;
using cli_test::write_file;

const std::string kPaperFormula = "F area1 & F area2 & F area3 & F area4";

std::string example1() { return (fs::path(TLMP_WORLDS_DIR) / "example1.json").string(); }

json check_json(std::vector<std::string> args, int expected_status = 0) {
  args.insert(args.begin(), {"check-controllers", "--json"});
  const Run r = tlmp(args);
  INFO(r.err);
  REQUIRE(r.status == expected_status);
  return json::parse(r.out);
}

/// The oracle of the controller count: one exit controller per FTS transition (each shared edge
/// from both sides) and one terminal controller per triangle, as `tlmp triangulate --json`
/// counts them.
std::pair<std::size_t, std::size_t> expected_counts(const std::string& world) {
  const Run r = tlmp({"triangulate", world, "--json"});
  REQUIRE(r.status == 0);
  const json j = json::parse(r.out);
  return {j["fts_edges"].get<std::size_t>(), j["triangles"].get<std::size_t>()};
}

void check_clean_report(const json& j) {
  CHECK(j["certified"] == true);
  CHECK(j["observation_preserving"] == true);
  CHECK(j["violations"].is_array());
  CHECK(j["violations"].empty());
  CHECK(j["certified_controllers"] == j["controllers"]);
  CHECK(j["controllers"].get<std::size_t>() ==
        j["exit_controllers"].get<std::size_t>() + j["terminal_controllers"].get<std::size_t>());
  CHECK(j["min_invariance_margin"].get<double>() > 0);
  CHECK(j["min_input_margin"].get<double>() >= 0);
  CHECK(j["min_exit_speed"].get<double>() > 0);
  CHECK(j["min_flow_margin"].get<double>() >= j["min_exit_speed"].get<double>() * (1 - 1e-12));
  CHECK(j["max_exit_time_bound"].get<double>() > 0);
  CHECK(j["seconds"].get<double>() >= 0);
}

TEST_CASE("example1: every controller certified, exit 0, with the JSON fields") {
  const json j = check_json({example1()});
  check_clean_report(j);
  const auto [sides, triangles] = expected_counts(example1());
  CHECK(j["exit_controllers"] == sides);
  CHECK(j["terminal_controllers"] == triangles);
  CHECK(j["triangles"] == triangles);
  CHECK(j["formula"].is_null());
  CHECK(j["numerical"] == true);
  // 3 vertices + 3 points on each checked edge (2 for exit, 3 for terminal) + 5 interior.
  CHECK(j["numerical_runs"] == sides * (3 + 2 * 3 + 5) + triangles * (3 + 3 * 3 + 5));
  CHECK_FALSE(j.contains("certificates"));
}

TEST_CASE("example1: the human report and --no-numerical") {
  const Run r = tlmp({"check-controllers", example1(), "--no-numerical"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::Matchers::Contains("certified"));
  CHECK_THAT(r.out, Catch::Matchers::Contains("controllers:"));
  CHECK_THAT(r.out, Catch::Matchers::Contains("exit speed"));
  CHECK_THAT(r.out, Catch::Matchers::Contains("observation:    preserving"));
  const json j = check_json({example1(), "--no-numerical"});
  CHECK(j["numerical_runs"] == 0);
  CHECK(j["numerical"] == false);
  check_clean_report(j);
}

TEST_CASE("the paper's formula: only the plan's controllers, each with a certificate") {
  const json all = check_json({example1(), "--no-numerical"});
  const json j = check_json({example1(), kPaperFormula, "--certificates", "--interior-points", "2",
                             "--seed", "7"});
  check_clean_report(j);
  CHECK(j["satisfiable"] == true);
  CHECK(j["interior_points"] == 2);
  CHECK(j["seed"] == 7);
  CHECK(j["controllers"].get<std::size_t>() < all["controllers"].get<std::size_t>());
  CHECK(j["terminal_controllers"].get<std::size_t>() >= 1);  // the goal's
  REQUIRE(j["certificates"].size() == j["controllers"].get<std::size_t>());
  // The plan's exit controllers lead from triangle to neighbour along the plan `tlmp plan` prints.
  const Run plan_run = tlmp({"plan", example1(), kPaperFormula, "--json"});
  REQUIRE(plan_run.status == 0);
  const json plan = json::parse(plan_run.out);
  std::set<std::pair<int, int>> steps;
  const json& prefix = plan["prefix"];
  for (std::size_t k = 0; k + 1 < prefix.size(); ++k) {
    steps.insert({prefix[k]["triangle"].get<int>(), prefix[k + 1]["triangle"].get<int>()});
  }
  std::set<std::pair<int, int>> listed;
  for (const json& c : j["certificates"]) {
    CHECK(c["certified"] == true);
    if (c["terminal"] == true) {
      CHECK(c["equilibrium"].size() == 2);
      CHECK(c["max_eigenvalue_real"].get<double>() < 0);
      continue;
    }
    CHECK(c["exit_speed"].get<double>() > 0);
    CHECK(c["numerical_runs"] == 3 + 2 * 3 + 2);
    listed.insert({c["triangle"].get<int>(), c["successor"].get<int>()});
  }
  CHECK(listed == steps);
  // The human report says which controllers were checked.
  const Run text = tlmp({"check-controllers", example1(), kPaperFormula, "--no-numerical"});
  REQUIRE(text.status == 0);
  CHECK_THAT(text.out, Catch::Matchers::Contains("the plan (" + j["controllers"].dump() + " controllers)"));
}

TEST_CASE("the mesh options certify the controllers of the refined mesh plan uses") {
  const json coarse = check_json({example1(), "--no-numerical"});
  const json fine = check_json({example1(), "--no-numerical", "--max-area", "0.2"});
  CHECK(fine["triangles"].get<int>() > coarse["triangles"].get<int>());
  const Run plan = tlmp({"plan", example1(), "F area2", "--max-area", "0.2", "--json"});
  REQUIRE(plan.status == 0);
  CHECK(fine["triangles"] == json::parse(plan.out)["triangles"]);
  CHECK(fine["certified"] == true);
}

TEST_CASE("an unsatisfiable formula exits 1 with the diagnosis") {
  const Run r = tlmp({"check-controllers", example1(), "F area1 & G !area1"});
  CHECK(r.status == 1);
  CHECK_THAT(r.err, Catch::Matchers::Contains("no plan"));
  CHECK_THAT(r.out, Catch::Matchers::Contains("diagnosis"));
  const json j = check_json({example1(), "F area1 & G !area1"}, 1);
  CHECK(j["satisfiable"] == false);
  CHECK(j["diagnosis"].is_string());
}

TEST_CASE("bad input exits 2 with a clear message") {
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::string bad_world = write_file("bad_world.json", R"({"boundary": [[0,0],[1,0]]})").string();
  const std::vector<Case> cases = {
      {{"check-controllers", "no-such-world.json"}, "no-such-world.json"},
      {{"check-controllers", bad_world}, "bad_world.json"},
      {{"check-controllers", example1(), "F (area1"}, "F (area1"},
      {{"check-controllers", example1(), "X area1"}, "has no next: X is not allowed"},
      {{"check-controllers", example1(), "F area1", "--from", "1,x"}, "--from"},
      {{"check-controllers", example1(), "F area1", "--from", "2.5,2.5"}, "not in the free space"},
      {{"check-controllers", example1(), "F area1", "--cost", "fast"}, "--cost"},
      {{"check-controllers", example1(), "--from", "1,1"}, "only meaningful with FORMULA"},
      {{"check-controllers", example1(), "--interior-points", "0"}, "--interior-points"},
      {{"check-controllers", example1(), "--interior-points=-2"}, "--interior-points"},
      {{"check-controllers", example1(), "--interior-points", "many"}, "--interior-points"},
      {{"check-controllers", example1(), "--seed=-1"}, "--seed"},
      {{"check-controllers", example1(), "--no-such-option"}, "--no-such-option"},
      {{"check-controllers"}, "WORLD"},
  };
  for (const Case& c : cases) {
    std::string joined;
    for (const auto& a : c.args) joined += a + " ";
    INFO(joined);
    const Run r = tlmp(c.args);
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Matchers::StartsWith("tlmp: error: ") && Catch::Matchers::Contains(c.message));
    CHECK(r.out.empty());
  }
}

}  // namespace
