// `tlmp crosscheck` and `tlmp translate --translator` against the real binary: agreement
// (exit 0), a wrong tool named with a witness (exit 1), tool failures reported per tool
// (exit 1), bad usage (exit 2); the table, --csv and --json; SPIN as an external tool, and
// Spot's ltl2tgba and LTL2BA when they are on the PATH (skipped, with a message, when not).
#include <catch2/catch.hpp>
#include "support/run_tlmp.hpp"
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

namespace {

using nlohmann::json;
using cli_test::Run;
using cli_test::slurp;
using cli_test::tlmp;
using cli_test::write_file;

const std::string kTools = TLMP_CROSSCHECK_TOOLS_DIR;

bool on_path(const std::string& program) {
  return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
}

std::string wrong_tool(const std::string& script) {
  return "{" + script + "}sh " + kTools + "/" + script + ".sh " + TLMP_BINARY + " %f";
}

}  // namespace

TEST_CASE("crosscheck: the built-in against itself agrees, in a table and in CSV") {
  const std::string csv = (cli_test::scratch_dir() / "cc.csv").string();
  const Run r = tlmp({"crosscheck", "--random", "30", "--seed", "3", "--tool", "tlmp", "--tool",
                      "{ns}tlmp --no-simulation", "--jobs", "2", "--csv", csv});
  INFO(r.out << r.err);
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("30 formulas, 2 tools, 0 problems"));
  CHECK_THAT(r.out, Catch::Contains("tool") && Catch::Contains("states") && Catch::Contains("ns"));
  const std::string rows = slurp(csv);
  CHECK_THAT(rows, Catch::StartsWith("\"formula\",\"tool\",\"exit_status\",\"exit_code\",\"time\",\"states\""));
  CHECK(std::count(rows.begin(), rows.end(), '\n') == 1 + 30 * 2 * 2);
}

TEST_CASE("crosscheck: wrong tools are named with a witness word (exit 1)") {
  const Run r = tlmp({"crosscheck", "F a", "a U b", "--tool", "tlmp", "--tool", wrong_tool("drop_edge"),
                      "--tool", wrong_tool("flip_acceptance"), "--json"});
  INFO(r.out << r.err);
  CHECK(r.status == 1);
  const json j = json::parse(r.out);
  std::set<std::string> named;
  for (const auto& f : j["formulas"]) {
    for (const auto& p : f["problems"]) {
      CHECK(p.contains("witness"));
      for (const auto& w : p["wrong"]) named.insert(w["tool"].get<std::string>());
    }
  }
  CHECK(named == std::set<std::string>{"drop_edge", "flip_acceptance"});
}

TEST_CASE("crosscheck: failures, time-outs and garbage are reported per tool (exit 1)") {
  const Run r = tlmp({"crosscheck", "F a", "--tool", "tlmp", "--tool", "{garbage}sh " + kTools + "/garbage.sh",
                      "--tool", "{sleepy}sh " + kTools + "/sleepy.sh", "--tool",
                      "{fail}sh " + kTools + "/failing.sh %f", "--timeout", "0.3"});
  INFO(r.out << r.err);
  CHECK(r.status == 1);
  CHECK_THAT(r.out, Catch::Contains("garbage on φ: stdout:2:9: expected the number of states"));
  CHECK_THAT(r.out, Catch::Contains("sleepy on ¬φ: timed out after 300 ms"));
  CHECK_THAT(r.out, Catch::Contains("fail on φ: exit code 3; stderr: failing.sh: cannot translate Fa"));
  CHECK_THAT(r.out, Catch::Contains("1 formulas, 4 tools, 6 problems"));
}

TEST_CASE("crosscheck: bad usage is exit status 2") {
  CHECK(tlmp({"crosscheck", "F a"}).status == 2);
  CHECK(tlmp({"crosscheck", "--tool", "tlmp"}).status == 2);
  const Run placeholder = tlmp({"crosscheck", "F a", "--tool", "x %q"});
  CHECK(placeholder.status == 2);
  CHECK_THAT(placeholder.err, Catch::Contains("unknown placeholder '%q'"));
  const Run formula = tlmp({"crosscheck", "F (a", "--tool", "tlmp"});
  CHECK(formula.status == 2);
  CHECK_THAT(formula.err, Catch::Contains(":1:"));
  CHECK(tlmp({"crosscheck", "--random", "3", "--size", "9..2", "--tool", "tlmp"}).status == 2);
  CHECK(tlmp({"crosscheck", "F a", "--tool", "tlmp", "--timeout", "0"}).status == 2);
}

TEST_CASE("crosscheck: tlmp against SPIN on LTL without next") {
  if (!on_path("spin")) {
    WARN("spin is not on the PATH: skipped (scripts/install-deps installs it)");
    return;
  }
  const Run r = tlmp({"crosscheck", "--random", "20", "--no-next", "--size", "4..10", "--seed", "5",
                      "--tool", "tlmp", "--tool", "{spin}spin -f %s >%N", "--timeout", "20", "--jobs", "2"});
  INFO(r.out << r.err);
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("20 formulas, 2 tools, 0 problems"));
  // And SPIN as tlmp translate's translator, printed as tlmp prints its own automata.
  const Run t = tlmp({"translate", "a U b", "--translator", "spin -f %s", "--stats"});
  CHECK(t.status == 0);
  CHECK(json::parse(t.out)["states"].get<int>() >= 2);
}

TEST_CASE("crosscheck: Spot's ltl2tgba (generalised Büchi) and LTL2BA when installed") {
  bool any = false;
  if (on_path("ltl2tgba")) {
    any = true;
    const Run r = tlmp({"crosscheck", "--random", "20", "--seed", "8", "--tool", "tlmp",
                        "--tool", "{tgba}ltl2tgba -H %f >%O", "--tool", "{ba}ltl2tgba -B %f"});
    INFO(r.out << r.err);
    CHECK(r.status == 0);
  } else {
    WARN("ltl2tgba (Spot) is not on the PATH: its cross-check is skipped");
  }
  if (on_path("ltl2ba")) {
    any = true;
    const Run r = tlmp({"crosscheck", "--random", "20", "--seed", "9", "--tool", "tlmp",
                        "--tool", "{ltl2ba}ltl2ba -f %L"});
    INFO(r.out << r.err);
    CHECK(r.status == 0);
  } else {
    WARN("ltl2ba is not on the PATH: its cross-check is skipped");
  }
  if (!any) SUCCEED("neither Spot nor LTL2BA is installed");
}

TEST_CASE("translate --translator and --automaton print the external automaton as tlmp would") {
  const Run own = tlmp({"translate", "GF p0 & GF p1", "-f", "never"});
  const Run gen = tlmp({"translate", "GF p0 & GF p1", "--translator", "sh " + kTools + "/generalized.sh %f", "-f", "never"});
  CHECK(gen.status == 0);
  CHECK_THAT(gen.out, Catch::StartsWith("never {"));
  const std::string file = write_file("gen.hoa", tlmp({"translate", "F a"}).out).string();
  const Run read = tlmp({"translate", "--automaton", file, "--stats"});
  CHECK(read.status == 0);
  CHECK(json::parse(read.out)["formula"].is_null());
  const Run bad = tlmp({"translate", "F a", "--translator", "sh " + kTools + "/garbage.sh"});
  CHECK(bad.status == 2);
  CHECK_THAT(bad.err, Catch::Contains("parse error"));
  // A stream of automata: emptiness answers for each.
  const std::string stream = write_file("stream.hoa", tlmp({"translate", "F a"}).out + tlmp({"translate", "a & !a"}).out).string();
  const Run e = tlmp({"emptiness", stream});
  CHECK(e.status == 1);
  CHECK_THAT(e.out, Catch::Contains("automaton 1") && Catch::Contains("non-empty") && Catch::Contains("automaton 2") && Catch::Contains("empty"));
}
