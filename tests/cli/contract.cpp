// The command-line contract (docs/cli.md): outputs, --json, exit statuses 0/1/2
// and `tlmp: error: …` messages, run against the real binary.
#include <catch2/catch.hpp>
#include "support/run_tlmp.hpp"
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using cli_test::Run;
using cli_test::tlmp;
using cli_test::write_file;

}  // namespace

TEST_CASE("version and help exit 0") {
  Run v = tlmp({"--version"});
  CHECK(v.status == 0);
  CHECK_THAT(v.out, Catch::StartsWith("tlmp "));
  for (auto args : std::vector<std::vector<std::string>>{
           {"--help"}, {"ltl", "--help"}, {"ltl", "print", "--help"}, {"ltl", "nnf", "--help"},
           {"ltl", "simplify", "--help"}, {"ltl", "classify", "--help"}, {"ltl", "eval", "--help"}}) {
    Run h = tlmp(args);
    INFO(args.back() << " " << h.err);
    CHECK(h.status == 0);
    CHECK_THAT(h.out, Catch::Contains("Usage"));
  }
}

/// Columns of a line of UTF-8 text (one per code point: the help texts use no wide characters).
std::size_t columns(const std::string& line) {
  std::size_t n = 0;
  for (unsigned char c : line) n += (c & 0xC0) != 0x80 ? 1 : 0;
  return n;
}

TEST_CASE("tlmp --help lists every command in one line of at most 80 columns") {
  const Run h = tlmp({"--help"});
  REQUIRE(h.status == 0);
  std::istringstream lines(h.out);
  std::size_t commands = 0;
  bool in_commands = false;
  for (std::string line; std::getline(lines, line);) {
    INFO(line);
    CHECK(columns(line) <= 80);
    if (line.rfind("Subcommands:", 0) == 0) in_commands = true;
    else if (in_commands && line.rfind("  ", 0) == 0) ++commands;
  }
  CHECK(commands == 10);
  // The details are in each command's own help, wrapped as well.
  for (const char* command : {"plan", "simulate", "verify", "check-controllers", "emptiness", "crosscheck"}) {
    const Run c = tlmp({command, "--help"});
    std::string text = c.out;
    std::replace(text.begin(), text.end(), '\n', ' ');
    INFO(command);
    CHECK(c.status == 0);
    CHECK_THAT(text, Catch::Contains("Exit 0"));
  }
}

TEST_CASE("bad usage exits 2 with tlmp: error") {
  for (auto args : std::vector<std::vector<std::string>>{
           {},
           {"frobnicate"},
           {"ltl"},
           {"ltl", "print"},
           {"ltl", "print", "a", "--syntax", "klingon"},
           {"ltl", "print", "a", "--no-such-option"},
           {"ltl", "eval", "F a"},
           {"ltl", "print", "a", "--file", "also-a-file"},
           {"ltl", "classify", "--file", "/nonexistent/formulas.ltl"}}) {
    Run r = tlmp(args);
    INFO("args: " << (args.empty() ? "(none)" : args[0]) << " … stderr: " << r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::StartsWith("tlmp: error: "));
  }
}

TEST_CASE("a mistyped command is named, with the commands there are") {
  const Run r = tlmp({"frobnicate", "x"});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::StartsWith("tlmp: error: unknown command 'frobnicate'") &&
                        Catch::Contains("plan") && Catch::Contains("simulate"));
  CHECK(tlmp({"--version"}).status == 0);
}

TEST_CASE("state limits must be whole numbers >= 1, said in words") {
  for (const std::string bad : {"0", "-4", "12x", "1e3"}) {
    Run r = tlmp({"translate", "F a", "--max-states", bad});
    INFO("--max-states " << bad << " stderr: " << r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::Contains("--max-states: expected a whole number >= 1, got '" + bad + "'"));
  }
  CHECK(tlmp({"translate", "F a", "--max-states", "3"}).status == 0);
}

TEST_CASE("a malformed formula is reported with column and caret, exit 2") {
  Run r = tlmp({"ltl", "print", "a U"});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::StartsWith("tlmp: error: a U:1:"));
  CHECK_THAT(r.err, Catch::Contains("\na U\n"));
  CHECK_THAT(r.err, Catch::Contains("^"));
  CHECK(r.out.empty());
}

TEST_CASE("print, nnf and simplify transform the formula") {
  Run p = tlmp({"ltl", "print", "[]<>a && !(b V c)"});
  CHECK(p.status == 0);
  CHECK(p.out == "!(b R c) & GFa\n");
  Run spin = tlmp({"ltl", "print", "--syntax", "spin", "G F a"});
  CHECK(spin.status == 0);
  CHECK_THAT(spin.out, Catch::Contains("[]") && Catch::Contains("<>"));
  Run n = tlmp({"ltl", "nnf", "!(a U b)"});
  CHECK(n.status == 0);
  CHECK(n.out == "!a R !b\n");
  Run s = tlmp({"ltl", "simplify", "--json", "G F G a"});
  CHECK(s.status == 0);
  auto j = nlohmann::json::parse(s.out);
  CHECK(j["output"] == "FGa");
  CHECK(j["input_size"] == 4);
  CHECK(j["output_size"] == 3);
}

TEST_CASE("classify reports the hierarchy class, as text and JSON") {
  Run t = tlmp({"ltl", "classify", "G F a"});
  CHECK(t.status == 0);
  CHECK_THAT(t.out, Catch::Contains("recurrence"));
  Run j = tlmp({"ltl", "classify", "--json", "F area1 & F area2 & G !obs"});
  REQUIRE(j.status == 0);
  auto c = nlohmann::json::parse(j.out);
  CHECK(c["class"] == "obligation");
  CHECK(c["stutter_invariant"] == true);
  CHECK(c["propositions"] == nlohmann::json::array({"area1", "area2", "obs"}));
}

TEST_CASE("eval answers with exit status 0 for true and 1 for false") {
  Run yes = tlmp({"ltl", "eval", "a U b", "--word", "a; a; (b)"});
  CHECK(yes.status == 0);
  CHECK(yes.out == "true\n");
  Run no = tlmp({"ltl", "eval", "a U b", "--word", "(a)"});
  CHECK(no.status == 1);
  CHECK(no.out == "false\n");
  Run json = tlmp({"ltl", "eval", "--json", "G F b", "--word", "a; (a; b)"});
  CHECK(json.status == 0);
  CHECK(nlohmann::json::parse(json.out)["value"] == true);
  Run bad = tlmp({"ltl", "eval", "F a", "--word", "a; b"});
  CHECK(bad.status == 2);
  CHECK_THAT(bad.err, Catch::StartsWith("tlmp: error: a; b:1:"));
}

TEST_CASE("formulas from a file, one per line, with FILE:LINE:COLUMN on errors") {
  fs::path good = write_file("good.ltl", "# robot specs\nF a & F b\n\nG !obs\n");
  Run r = tlmp({"ltl", "print", "--file", good.string()});
  CHECK(r.status == 0);
  CHECK(r.out == "Fa & Fb\nG!obs\n");
  Run j = tlmp({"ltl", "classify", "--json", "--file", good.string()});
  CHECK(j.status == 0);
  CHECK(nlohmann::json::parse(j.out)["results"].size() == 2);
  fs::path bad = write_file("bad.ltl", "F a\nG b\nF (c &\n");
  Run e = tlmp({"ltl", "print", "--file", bad.string()});
  CHECK(e.status == 2);
  CHECK_THAT(e.err, Catch::StartsWith("tlmp: error: " + bad.string() + ":3:"));
}

TEST_CASE("huge inputs neither crash nor hang") {
  std::string big;
  for (int i = 0; big.size() < (1u << 20); ++i) big += (i ? " & p" : "p") + std::to_string(i % 5000);
  Run ok = tlmp({"ltl", "classify", "--json", "--file", write_file("big.ltl", big + "\n").string()});
  CHECK(ok.status == 0);
  std::string deep = std::string(100000, '(') + "a" + std::string(100000, ')');
  Run nested = tlmp({"ltl", "print", "--file", write_file("deep.ltl", deep + "\n").string()});
  CHECK(nested.status == 2);
  CHECK_THAT(nested.err, Catch::Contains("deeper than"));
  Run negations = tlmp({"ltl", "print", "--file", write_file("neg.ltl", std::string(100000, '!') + "a\n").string()});
  CHECK(negations.status == 0);
  CHECK(negations.out == "a\n");
}
