// `tlmp plan` against the real binary: exit status 0 with a plan, 1 with a diagnosis, 2 on bad
// input; the JSON fields and their consistency (the plan's steps are crossings of adjacent
// triangles, checked through `tlmp triangulate`'s counts and the step layout); the example
// world's coverage task; the SVG overlay; the summary.
#include <catch2/catch.hpp>
#include "support/run_tlmp.hpp"
#include <nlohmann/json.hpp>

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

const std::string kRoom = R"({
  "name": "room",
  "boundary": [[0,0],[10,0],[10,8],[0,8]],
  "holes": [[[2,2],[4,2],[4,4],[2,4]]],
  "regions": [{"name": "area1", "polygon": [[0.5,0.5],[1.5,0.5],[1.5,1.5],[0.5,1.5]]},
              {"name": "area2", "halfplanes": [[1,0,-9],[-1,0,8],[0,1,-7],[0,-1,6]]}],
  "initial": [5.0, 1.0],
  "mesh": {"max_area": 2, "min_angle": 20}
})";

const std::string kSplit = R"({
  "name": "split",
  "boundary": [[0,0],[10,0],[10,4],[0,4]],
  "holes": [[[4,-1],[6,-1],[6,5],[4,5]]],
  "regions": [{"name": "left", "polygon": [[1,1],[2,1],[2,2],[1,2]]},
              {"name": "right", "polygon": [[7,1],[9,1],[9,3],[7,3]]}],
  "initial": [0.5, 0.5]
})";

const std::string kNoInitial = R"({"boundary": [[0,0],[4,0],[4,4],[0,4]],
  "regions": [{"name": "a", "polygon": [[1,1],[2,1],[2,2],[1,2]]}]})";

std::string room() { return write_file("room.json", kRoom).string(); }

/// A region whose name the LTL parser misreads unquoted ("Goal" is G oal), in a closed ring
/// (the first vertex repeated at the end, as GeoJSON writes it).
const std::string kGoal = R"({
  "boundary": [[0,0],[6,0],[6,4],[0,4],[0,0]],
  "regions": [{"name": "Goal", "polygon": [[4,1],[5,1],[5,2],[4,2],[4,1]]}],
  "initial": [1, 1]
})";

json plan_json(const std::vector<std::string>& args, int expected_status = 0) {
  std::vector<std::string> all = {"plan", "--json"};
  all.insert(all.end(), args.begin(), args.end());
  const Run r = tlmp(all);
  INFO(r.err);
  REQUIRE(r.status == expected_status);
  return json::parse(r.out);
}

void check_steps(const json& steps) {
  REQUIRE(steps.is_array());
  for (const json& s : steps) {
    CHECK(s["triangle"].is_number_integer());
    CHECK(s["buchi"].is_number_integer());
    REQUIRE(s["point"].is_array());
    CHECK(s["point"].size() == 2);
  }
}

}  // namespace

TEST_CASE("JSON output: sizes, the plan and its costs") {
  const json j = plan_json({room(), "F area1 & F area2"});
  for (const char* field : {"triangles", "fts_edges", "buchi_states", "product_states", "product_edges",
                            "halting_states", "full_product_states", "memory_bytes", "sccs", "cycle_work",
                            "satisfiable",
                            "halts", "prefix", "cycle", "cost", "prefix_cost", "cycle_cost", "cost_model",
                            "beta", "diagnosis", "seconds"}) {
    INFO(field);
    CHECK(j.contains(field));
  }
  CHECK(j["satisfiable"] == true);
  CHECK(j["diagnosis"].is_null());
  CHECK(j["cycle_work"] == 0);  // a co-safe task: its goals halt, no cycle is searched
  CHECK(j["cost_model"] == "hops");
  CHECK(j["beta"] == 1.0);
  CHECK(j["product_states"].get<std::size_t>() > 0);
  CHECK(j["product_states"].get<std::size_t>() <= j["full_product_states"].get<std::size_t>());
  CHECK(j["full_product_states"] == j["triangles"].get<std::size_t>() * j["buchi_states"].get<std::size_t>() + 1);
  // Every accepting state of F area1 & F area2 halts: the search needs no SCCs.
  CHECK(j["sccs"].is_null());
  CHECK(j["memory_bytes"].get<std::size_t>() > 0);
  // The FTS edge count is the one `tlmp triangulate` reports for the same world.
  const Run tri = tlmp({"triangulate", "--json", room()});
  REQUIRE(tri.status == 0);
  CHECK(j["fts_edges"] == json::parse(tri.out)["fts_edges"]);
  CHECK(j["triangles"] == json::parse(tri.out)["triangles"]);
  check_steps(j["prefix"]);
  check_steps(j["cycle"]);
  REQUIRE(!j["prefix"].empty());
  // The robot starts at the world's initial point; a co-safe task halts at a centroid.
  CHECK(j["prefix"][0]["point"] == json::array({5.0, 1.0}));
  CHECK(j["prefix"][0]["triangle"] == json::parse(tri.out)["initial_triangle"]);
  CHECK(j["halts"] == true);
  CHECK(j["cycle"].size() == 1);
  CHECK(j["cycle"][0]["triangle"] == j["prefix"].back()["triangle"]);
  // Hops: one unit per crossing, the goal listed at the end of the prefix.
  CHECK(j["cost"] == j["prefix"].size() - 1);
  CHECK(j["cost"] == j["prefix_cost"]);
  CHECK(j["cycle_cost"] == 0);
  for (const char* part : {"translate", "triangulate", "product", "search"}) {
    INFO(part);
    CHECK(j["seconds"][part].get<double>() >= 0);
  }
}

TEST_CASE("the length model and beta") {
  const json hops = plan_json({room(), "G F area1 & G F area2"});
  const json length = plan_json({room(), "G F area1 & G F area2", "--cost", "length", "--beta", "2"});
  CHECK(length["cost_model"] == "length");
  CHECK(length["beta"] == 2.0);
  // A recurrence has accepting states without the stutter loop: Tarjan's SCCs are reported.
  CHECK(hops["sccs"].get<std::size_t>() > 0);
  CHECK(length["sccs"].get<std::size_t>() > 0);
  CHECK(length["halts"] == false);
  CHECK(length["cost"].get<double>() ==
        Approx(length["prefix_cost"].get<double>() + 2 * length["cycle_cost"].get<double>()));
  // Costs are lengths of the path through the points: recompute the prefix's.
  const json& prefix = length["prefix"];
  std::vector<std::pair<double, double>> points;
  for (const json& s : prefix) points.push_back({s["point"][0].get<double>(), s["point"][1].get<double>()});
  points.push_back({length["cycle"][0]["point"][0].get<double>(), length["cycle"][0]["point"][1].get<double>()});
  double total = 0;
  for (std::size_t i = 1; i < points.size(); ++i) {
    total += std::hypot(points[i].first - points[i - 1].first, points[i].second - points[i - 1].second);
  }
  CHECK(length["prefix_cost"].get<double>() == Approx(total));
  CHECK(hops["cost"] == hops["prefix"].size() + hops["cycle"].size());
  CHECK(length["product_states"].get<std::size_t>() > hops["product_states"].get<std::size_t>());
}

TEST_CASE("a start point given with --from") {
  const json j = plan_json({room(), "F area2", "--from", "1,7"});
  CHECK(j["prefix"][0]["point"] == json::array({1.0, 7.0}));
  CHECK(j["from"] == json::array({1.0, 7.0}));
}

TEST_CASE("the paper's Example 1: coverage of four areas") {
  const fs::path world = fs::path(TLMP_WORLDS_DIR) / "example1.json";
  REQUIRE(fs::exists(world));
  const json j = plan_json({world.string(), "F area1 & F area2 & F area3 & F area4"});
  CHECK(j["buchi_states"] == 16);
  CHECK(j["satisfiable"] == true);
  CHECK(j["halts"] == true);
  CHECK(j["product_states"].get<std::size_t>() > 0);
  CHECK(j["full_product_states"] == 16 * j["triangles"].get<std::size_t>() + 1);
  // The halting triangle lies in the last area visited; the prefix visits all four.
  CHECK(j["prefix"].size() > 4);
  const json length = plan_json({world.string(), "F area1 & F area2 & F area3 & F area4", "--cost", "length"});
  CHECK(length["satisfiable"] == true);
}

TEST_CASE("no plan: exit 1 with the diagnosis") {
  struct Case {
    std::string world, formula, kind, mention;
  };
  const std::string split = write_file("split.json", kSplit).string();
  const std::vector<Case> cases = {
      {room(), "F area1 & G !area1", "formula_unsatisfiable", "unsatisfiable"},
      {split, "F left & F right", "unreachable_propositions", "another connected component"},
      {room(), "F (area1 & area2)", "no_label_sequence", "disjoint"},
  };
  for (const Case& c : cases) {
    INFO(c.formula);
    const Run r = tlmp({"plan", "--json", c.world, c.formula});
    CHECK(r.status == 1);
    CHECK_THAT(r.err, Catch::Contains("no plan"));
    const json j = json::parse(r.out);
    CHECK(j["satisfiable"] == false);
    CHECK(j["prefix"].empty());
    REQUIRE(j["diagnosis"].is_object());
    CHECK(j["diagnosis"]["kind"] == c.kind);
    CHECK_THAT(j["diagnosis"]["message"].get<std::string>(), Catch::Contains(c.mention));
    CHECK(j["diagnosis"]["unreachable_propositions"].is_array());
  }
  const json j = json::parse(tlmp({"plan", "--json", split, "F left & F right"}).out);
  CHECK(j["diagnosis"]["unreachable_propositions"] == json::array({"right"}));
  // Without --json the summary says why.
  const Run text = tlmp({"plan", split, "F right"});
  CHECK(text.status == 1);
  CHECK_THAT(text.out, Catch::Contains("plan:         none") && Catch::Contains("right"));
}

TEST_CASE("an SVG of the world with the planned path") {
  const std::string svg = (scratch_dir() / "plan.svg").string();
  const Run r = tlmp({"plan", room(), "G F area1 & G F area2", "--svg", svg});
  REQUIRE(r.status == 0);
  const std::string text = slurp(svg);
  CHECK_THAT(text, Catch::StartsWith("<?xml") && Catch::Contains("<polyline") && Catch::EndsWith("</svg>\n"));
  // Prefix and the (dashed) cycle.
  CHECK(text.find("<polyline") != text.rfind("<polyline"));
  CHECK_THAT(r.out, Catch::Contains("svg:") && Catch::Contains("plan.svg"));
}

TEST_CASE("the summary") {
  const Run r = tlmp({"plan", room(), "F area1 & F area2"});
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("product:") && Catch::Contains("Büchi states") && Catch::Contains("prefix:") &&
                        Catch::Contains("halts in triangle") && Catch::Contains("time:"));
}

TEST_CASE("bad input exits 2 with tlmp: error naming the problem") {
  const std::string world = room();
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"plan", world}, "FORMULA"},
      {{"plan", world, "F area1", "--from", "1;2"}, "--from '1;2'"},
      {{"plan", world, "F area1", "--from", "1,2,3"}, "--from '1,2,3'"},
      {{"plan", world, "F area1", "--from", "x,2"}, "X,Y"},
      {{"plan", world, "F area1", "--from", "3,3"}, "not in the free space"},
      {{"plan", world, "F area1", "--from", "20,1"}, "(20, 1)"},
      {{"plan", world, "F area1", "--beta", "-1"}, "--beta -1"},
      {{"plan", world, "F area1", "--beta", "inf"}, "--beta"},
      {{"plan", world, "F area1", "--cost", "time"}, "unknown cost model"},
      {{"plan", world, "F area1 &"}, "^"},
      {{"plan", world, "F (area1"}, "F (area1"},
      {{"plan", world, "F area1 & X area2"}, "F area1 & X area2: the continuous semantics (Sec. IV-B) has no next"},
      {{"plan", (scratch_dir() / "missing.json").string(), "F a"}, "missing.json"},
      {{"plan", write_file("noinit.json", kNoInitial).string(), "F a"}, "--from"},
      {{"plan", world, "F area1 & F area2", "--max-product-states", "5"}, "more than 5 reachable"},
      {{"plan", world, "F area1", "--max-area", "-1"}, "max_area"},
      {{"plan", world, "G F area1 & G F area2", "--max-cycle-work", "5"},
       "max_cycle_work = 5 edge relaxations"},
      {{"plan", world, "F area1", "--max-cycle-work", "0"}, "--max-cycle-work"},
      {{"plan", world, "F area1", "--threads", "-1"}, "--threads"},
      {{"plan", world, "F area1", "--threads", "2000"}, "from 0 to 1024"},
  };
  for (const Case& c : cases) {
    const Run r = tlmp(c.args);
    INFO(c.args.back() << ": " << r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::StartsWith("tlmp: error: ") && Catch::Contains(c.message));
    CHECK(r.out.empty());
  }
  // The parse error points at the column, with the caret under it.
  const Run caret = tlmp({"plan", world, "F area1 &"});
  CHECK_THAT(caret.err, Catch::Contains(":1:10:") && Catch::Contains("\n         ^"));
}

TEST_CASE("a proposition that is no region is a warning") {
  const Run r = tlmp({"plan", "--json", room(), "F area1 | F nowhere"});
  CHECK(r.status == 0);
  CHECK_THAT(r.err, Catch::StartsWith("tlmp: warning: ") && Catch::Contains("nowhere"));
}

TEST_CASE("the accepting-cycle searches give the same plan on any number of threads") {
  const std::string world = room();
  std::string one;
  for (const std::string threads : {"1", "2", "0"}) {
    const Run r = tlmp({"plan", "--json", world, "G F area1 & G F area2", "--threads", threads});
    INFO(threads << ": " << r.err);
    REQUIRE(r.status == 0);
    auto plan = json::parse(r.out);
    CHECK(plan["cycle_work"].get<std::size_t>() > 0);
    plan.erase("seconds");
    if (one.empty()) one = plan.dump();
    CHECK(plan.dump() == one);
  }
  const Run help = tlmp({"plan", "--help"});
  CHECK_THAT(help.out, Catch::Contains("--max-cycle-work") && Catch::Contains("--threads"));
}

TEST_CASE("the optimal mode searches every accepting cycle: the same cost here, more cycle work") {
  const std::string world = room();
  const Run fast = tlmp({"plan", "--json", world, "G F area1 & G F area2"});
  const Run exact = tlmp({"plan", "--json", world, "G F area1 & G F area2", "--optimal"});
  INFO(fast.err << exact.err);
  REQUIRE(fast.status == 0);
  REQUIRE(exact.status == 0);
  const auto f = json::parse(fast.out);
  const auto e = json::parse(exact.out);
  CHECK(f["cost"].get<double>() == e["cost"].get<double>());
  CHECK(f["cycle_work"].get<std::size_t>() <= e["cycle_work"].get<std::size_t>());
  CHECK_THAT(tlmp({"plan", "--help"}).out, Catch::Contains("--optimal"));
  CHECK_THAT(tlmp({"simulate", "--help"}).out, Catch::Contains("--optimal"));
}

TEST_CASE("a region that formulas must quote plans quoted, and unquoted the warning says so") {
  const std::string world = write_file("goal.json", kGoal).string();
  const Run quoted = tlmp({"plan", world, "F \"Goal\"", "--json"});
  CHECK(quoted.status == 0);
  CHECK(quoted.err.empty());
  // Unquoted, F Goal is F G oal: oal is no region, the plan is none, and the warning names the fix.
  const Run unquoted = tlmp({"plan", world, "F Goal", "--json"});
  CHECK(unquoted.status == 1);
  CHECK_THAT(unquoted.err, Catch::Contains("oal is not a region of") &&
                               Catch::Contains("the region \"Goal\" must be quoted in formulas"));
}

namespace {

/// The plan without its timings.
json plan_without_seconds(const std::vector<std::string>& args) {
  const Run r = tlmp(args);
  INFO(r.err);
  REQUIRE(r.status == 0);
  json j = json::parse(r.out);
  j.erase("seconds");
  j.erase("formula");
  return j;
}

}  // namespace

TEST_CASE("plans from --automaton equal tlmp's own plans (HOA and never claim)") {
  const std::string world = room();
  // The task translates with the world's disjoint regions as one exclusive group (Sec. II);
  // tlmp translate -e gives the same automaton, which --automaton then plans with.
  for (const std::string formula : {"F area1 & F area2", "G F area1 & G F area2", "!area2 U area1"}) {
    const json own = plan_without_seconds({"plan", "--json", world, formula});
    for (const std::string format : {"hoa", "never"}) {
      const Run translated = tlmp({"translate", formula, "-e", "area1,area2", "-f", format});
      REQUIRE(translated.status == 0);
      const std::string file = write_file("automaton." + format, translated.out).string();
      INFO(formula << " via " << format);
      CHECK(plan_without_seconds({"plan", "--json", world, "--automaton", file}) == own);
      CHECK(plan_without_seconds({"plan", "--json", world, formula, "--automaton", file}) == own);
    }
  }
  // --translator through the built-in: the same automaton without the groups, the same cost.
  const json own = plan_without_seconds({"plan", "--json", world, "F area1 & F area2"});
  const json external = plan_without_seconds({"plan", "--json", world, "F area1 & F area2", "--translator", "tlmp"});
  CHECK(external["cost"] == own["cost"]);
}

TEST_CASE("bad input to --automaton and --translator is exit status 2 with a message") {
  const std::string world = room();
  const std::string bad = write_file("bad.hoa", "HOA: v1\nStates: x\n").string();
  const Run r = tlmp({"plan", world, "--automaton", bad});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("bad.hoa:2:9:"));
  const Run translated = tlmp({"translate", "F nowhere"});
  const std::string unknown = write_file("unknown.hoa", translated.out).string();
  const Run no_region = tlmp({"plan", world, "--automaton", unknown});
  CHECK(no_region.status == 2);
  CHECK_THAT(no_region.err, Catch::Contains("the automaton's proposition \"nowhere\" names no region"));
  CHECK(tlmp({"plan", world}).status == 2);
  CHECK(tlmp({"plan", world, "--translator", "tlmp"}).status == 2);
  CHECK(tlmp({"plan", world, "F area1", "--translator", "tlmp", "--automaton", unknown}).status == 2);
  const Run failing = tlmp({"plan", world, "F area1", "--translator", "exit 4"});
  CHECK(failing.status == 2);
  CHECK_THAT(failing.err, Catch::Contains("exit code 4"));
  const Run missing = tlmp({"plan", world, "--automaton", "/no/such/file"});
  CHECK(missing.status == 2);
  CHECK_THAT(missing.err, Catch::Contains("/no/such/file: cannot open file"));
}
