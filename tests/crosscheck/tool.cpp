// Tool templates and process runs: ltlcross's placeholders, quoting (no shell injection from a
// formula), time-outs that kill the whole process group, failures reported with stderr, SPIN
// as a real external tool.
#include <catch2/catch.hpp>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "tlmp/automata/emptiness.hpp"
#include "tlmp/crosscheck/process.hpp"
#include "tlmp/crosscheck/tool.hpp"
#include "tlmp/logic/parse.hpp"

namespace {

using namespace std::chrono_literals;
using tlmp::crosscheck::OutputKind;
using tlmp::crosscheck::parse_tool;
using tlmp::crosscheck::run_shell;
using tlmp::crosscheck::run_tool;
using tlmp::crosscheck::RunStatus;
using tlmp::logic::parse_formula_or_throw;

const std::string kTools = TLMP_CROSSCHECK_TOOLS_DIR;

bool on_path(const std::string& program) {
  auto r = run_shell("command -v " + tlmp::crosscheck::shell_quote(program), 5s);
  return r.exit_code == 0;
}

/// The process is gone or a zombie (killed, not yet reaped by its new parent).
bool is_gone(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!std::getline(stat, text)) return true;
  const std::size_t close = text.rfind(')');
  return close != std::string::npos && close + 2 < text.size() &&
         (text[close + 2] == 'Z' || text[close + 2] == 'X');
}

/// SIGKILL is delivered asynchronously: wait (a bounded number of polls, not a time limit on
/// the code under test) until the process is gone.
bool is_dead(pid_t pid) {
  for (int i = 0; i < 500; ++i) {
    if (is_gone(pid)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

}  // namespace

TEST_CASE("parse_tool: names, the built-in, output placeholders", "[crosscheck][tool]") {
  auto spin = parse_tool("spin -f %s >%N");
  CHECK(spin.name == "spin -f %s >%N");
  CHECK_FALSE(spin.builtin);
  CHECK(spin.output == OutputKind::Never);
  auto named = parse_tool("{spot}ltl2tgba -H %f >%O");
  CHECK(named.name == "spot");
  CHECK(named.command == "ltl2tgba -H %f >%O");
  CHECK(named.output == OutputKind::Any);
  CHECK(parse_tool("ltl2tgba -B %F").output == OutputKind::Stdout);
  CHECK(parse_tool("x %H").output == OutputKind::Hoa);
  auto builtin = parse_tool("{tlmp-ns}tlmp --no-simulation --max-states 100");
  CHECK(builtin.builtin);
  CHECK(builtin.name == "tlmp-ns");
  CHECK_FALSE(builtin.builtin_options.simulation);
  CHECK(builtin.builtin_options.max_states == 100);
  CHECK(parse_tool("tlmp").builtin);
  CHECK_FALSE(parse_tool("tlmpx %f").builtin);

  CHECK_THROWS_WITH(parse_tool("tool %q"), Catch::Contains("unknown placeholder '%q'"));
  CHECK_THROWS_WITH(parse_tool("tool %H %N"), Catch::Contains("two different output placeholders"));
  CHECK_THROWS_WITH(parse_tool("tool %"), Catch::Contains("lone '%'"));
  CHECK_THROWS_WITH(parse_tool("{x}"), Catch::Contains("empty command"));
  CHECK_THROWS_WITH(parse_tool("{x"), Catch::Contains("without '}'"));
  CHECK_THROWS_WITH(parse_tool("tlmp --fast"), Catch::Contains("unknown option '--fast'"));
  CHECK_THROWS_WITH(parse_tool("tlmp --max-states 0"), Catch::Contains("--max-states"));
}

TEST_CASE("expand_template: every placeholder, quoted as one shell word", "[crosscheck][tool]") {
  auto f = parse_formula_or_throw("G (a -> F b)");
  auto tool = parse_tool("t %f %s %l %L %F %S %O 100%%");
  CHECK(tlmp::crosscheck::expand_template(tool, f, "/d") ==
        "t 'G(a -> Fb)' '[](a -> <> b)' 'G i a F b' '[](a -> <> b)' '/d/formula.ltl' "
        "'/d/formula.spin' '/d/output' 100%");
  // A proposition name with a quote cannot break out of the word.
  auto evil = parse_formula_or_throw("F \"x'; touch /tmp/pwned; '\"");
  auto r = run_tool(parse_tool("echo %f >&2; exit 7"), evil, 10s);
  CHECK(r.status == RunStatus::ExitCode);
  CHECK(r.exit_code == 7);
  CHECK_THAT(r.message, Catch::Contains("F\"x'; touch /tmp/pwned; '\""));
}

TEST_CASE("run_shell: output, exit codes, signals, time-outs of the whole group", "[crosscheck][process]") {
  auto ok = run_shell("echo out; echo err >&2", 10s);
  CHECK(ok.exit_code == 0);
  CHECK(ok.out == "out\n");
  CHECK(ok.err == "err\n");
  CHECK(run_shell("exit 5", 10s).exit_code == 5);
  auto killed = run_shell("kill -TERM $$", 10s);
  CHECK_FALSE(killed.exit_code);
  CHECK(killed.signal == SIGTERM);
  // The shell's background child holds the pipes open; the time-out kills both.
  const std::string pid_file = std::filesystem::temp_directory_path() /
                               ("tlmp-crosscheck-test-" + std::to_string(::getpid()));
  auto slow = run_shell("sleep 300 & echo $! >" + tlmp::crosscheck::shell_quote(pid_file) + "; sleep 300", 300ms);
  CHECK(slow.timed_out);
  CHECK_FALSE(slow.exit_code);
  std::ifstream in(pid_file);
  pid_t child = 0;
  REQUIRE(in >> child);
  CHECK(is_dead(child));  // killed with its group
  std::filesystem::remove(pid_file);
}

TEST_CASE("run_tool: each failure is a status with a message", "[crosscheck][tool]") {
  auto f = parse_formula_or_throw("F a");
  auto garbage = run_tool(parse_tool("sh " + kTools + "/garbage.sh"), f, 10s);
  CHECK(garbage.status == RunStatus::ParseError);
  CHECK_THAT(garbage.message, Catch::Contains("stdout:2:9"));
  auto sleepy = run_tool(parse_tool("sh " + kTools + "/sleepy.sh"), f, 300ms);
  CHECK(sleepy.status == RunStatus::Timeout);
  CHECK_THAT(sleepy.message, Catch::Contains("timed out after 300 ms"));
  auto failing = run_tool(parse_tool("sh " + kTools + "/failing.sh %f"), f, 10s);
  CHECK(failing.status == RunStatus::ExitCode);
  CHECK(failing.exit_code == 3);
  CHECK_THAT(failing.message, Catch::Contains("failing.sh: cannot translate Fa"));
  auto silent = run_tool(parse_tool("true"), f, 10s);
  CHECK(silent.status == RunStatus::NoOutput);
  auto missing_file = run_tool(parse_tool("true %H"), f, 10s);
  CHECK(missing_file.status == RunStatus::NoOutput);
  auto two = run_tool(parse_tool("cat " + kTools + "/../two.hoa"), f, 10s);
  CHECK(two.status == RunStatus::ParseError);
  CHECK_THAT(two.message, Catch::Contains("expected one automaton, read 2"));
  auto limit = run_tool(parse_tool("tlmp --max-states 1"), parse_formula_or_throw("GF a & GF b & F c"), 10s);
  CHECK(limit.status == RunStatus::TooLarge);
}

TEST_CASE("run_tool: generalised Büchi output with implicit labels and aliases", "[crosscheck][tool]") {
  auto f = parse_formula_or_throw("GF p0 & GF p1");
  auto r = run_tool(parse_tool("sh " + kTools + "/generalized.sh %f"), f, 10s);
  REQUIRE(r.status == RunStatus::Ok);
  CHECK(r.acceptance_sets == 2);
  CHECK(tlmp::automata::find_accepting_lasso(*r.automaton));
}

TEST_CASE("run_tool: SPIN's never claims through %s and %N", "[crosscheck][tool][spin]") {
  if (!on_path("spin")) {
    WARN("spin is not on the PATH: skipped (scripts/install-deps installs it)");
    return;
  }
  auto f = parse_formula_or_throw("a U b");
  auto r = run_tool(parse_tool("spin -f %s >%N"), f, 30s);
  INFO(r.message);
  REQUIRE(r.status == RunStatus::Ok);
  CHECK(r.automaton->num_states() >= 2);
  auto stdout_form = run_tool(parse_tool("spin -f %s"), f, 30s);
  CHECK(stdout_form.status == RunStatus::Ok);
}
