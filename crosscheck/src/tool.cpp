// Tool templates (ltlcross's placeholders) and running a tool on a formula: the built-in
// translator in-process, anything else through process.hpp, the output read by automaton I/O.
#include "tlmp/crosscheck/tool.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <variant>

#include <unistd.h>

#include "tlmp/automata/io.hpp"
#include "tlmp/crosscheck/process.hpp"
#include "tlmp/logic/print.hpp"

namespace tlmp::crosscheck {

namespace {

namespace fs = std::filesystem;

/// The output placeholder of a template, checking that every % is a known placeholder.
OutputKind output_of(std::string_view command) {
  std::optional<OutputKind> output;
  for (std::size_t i = 0; i < command.size(); ++i) {
    if (command[i] != '%') continue;
    if (i + 1 >= command.size()) throw std::invalid_argument("a lone '%' at the end of the tool command");
    const char c = command[++i];
    std::optional<OutputKind> here;
    switch (c) {
      case 'f': case 's': case 'l': case 'L': case 'F': case 'S': case '%':
        break;
      case 'O': here = OutputKind::Any; break;
      case 'H': here = OutputKind::Hoa; break;
      case 'N': here = OutputKind::Never; break;
      default:
        throw std::invalid_argument(std::string("unknown placeholder '%") + c +
                                    "' in the tool command (known: %f %s %l %L %F %S %O %H %N %%)");
    }
    if (here) {
      if (output && *output != *here) {
        throw std::invalid_argument("the tool command has two different output placeholders");
      }
      output = here;
    }
  }
  return output.value_or(OutputKind::Stdout);
}

automata::TranslateOptions builtin_options(std::string_view rest) {
  automata::TranslateOptions options;
  std::istringstream in{std::string(rest)};
  for (std::string word; in >> word;) {
    if (word == "--no-simplify") {
      options.simplify_formula = false;
    } else if (word == "--no-simulation") {
      options.simulation = false;
    } else if (word == "--max-states") {
      std::string n;
      if (!(in >> n) || n.find_first_not_of("0123456789") != std::string::npos || n.size() > 9 ||
          std::stoul(n) == 0) {
        throw std::invalid_argument("tlmp --max-states needs a whole number from 1");
      }
      options.max_states = std::stoul(n);
    } else {
      throw std::invalid_argument("unknown option '" + word +
                                  "' of the built-in tlmp tool (known: --no-simplify, "
                                  "--no-simulation, --max-states N)");
    }
  }
  return options;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text << '\n';
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

/// The last lines of a tool's standard error, for messages.
std::string tail_of(const std::string& err) {
  constexpr std::size_t kMaxLines = 8;
  std::size_t end = err.find_last_not_of("\n \t");
  if (end == std::string::npos) return {};
  std::size_t begin = end + 1;
  for (std::size_t lines = 0; begin > 0 && lines < kMaxLines; ++lines) {
    const std::size_t nl = err.rfind('\n', begin - 1);
    begin = nl == std::string::npos ? 0 : nl;
    if (nl == std::string::npos) break;
  }
  std::string tail = err.substr(begin, end + 1 - begin);
  if (!tail.empty() && tail.front() == '\n') tail.erase(0, 1);
  return tail;
}

std::string with_stderr(std::string message, const std::string& err) {
  const std::string tail = tail_of(err);
  return tail.empty() ? message : message + "; stderr: " + tail;
}

/// A failed tool's explanation: its standard error, or its standard output when it wrote its
/// complaint there (SPIN does).
std::string with_complaint(std::string message, const std::string& err, const std::string& out) {
  if (!tail_of(err).empty()) return with_stderr(std::move(message), err);
  const std::string tail = tail_of(out);
  return tail.empty() ? message : message + "; stdout: " + tail;
}

/// A fresh private directory for one run's files.
class TempDir {
 public:
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string pattern = std::string(base && *base ? base : "/tmp") + "/tlmp-crosscheck-XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw std::system_error(errno, std::generic_category(), "mkdtemp " + pattern);
    }
    path_ = pattern;
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// The acceptance sets a HOA text declares (its first `Acceptance: N`), 1 otherwise.
unsigned acceptance_sets_of(const std::string& text) {
  const std::size_t at = text.find("Acceptance:");
  if (at == std::string::npos || text.find("HOA:") == std::string::npos) return 1;
  return static_cast<unsigned>(std::strtoul(text.c_str() + at + 11, nullptr, 10));
}

void read_output(ToolRun& run, const std::string& text, OutputKind kind, const std::string& where) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    run.status = RunStatus::NoOutput;
    run.message = "the tool printed no automaton";
    return;
  }
  automata::ReadStreamResult read;
  if (kind == OutputKind::Hoa) {
    read = automata::read_hoa_stream(text);
  } else if (kind == OutputKind::Never) {
    auto one = automata::read_never_claim(text);
    if (auto* e = std::get_if<logic::ParseError>(&one)) {
      read = *e;
    } else {
      read = std::vector<automata::Buchi>{std::get<automata::Buchi>(std::move(one))};
    }
  } else {
    read = automata::read_automata(text);
  }
  if (auto* e = std::get_if<logic::ParseError>(&read)) {
    run.status = RunStatus::ParseError;
    run.message = e->to_string(where);
    return;
  }
  auto& all = std::get<std::vector<automata::Buchi>>(read);
  if (all.size() != 1) {
    run.status = RunStatus::ParseError;
    run.message = where + ": expected one automaton, read " + std::to_string(all.size());
    return;
  }
  run.automaton = std::move(all.front());
  run.acceptance_sets = acceptance_sets_of(text);
}

ToolRun run_builtin(const Tool& tool, logic::Formula f) {
  ToolRun run;
  run.acceptance_sets = 1;
  const auto start = std::chrono::steady_clock::now();
  try {
    run.automaton = automata::translate(f, tool.builtin_options);
  } catch (const automata::TranslationLimit& e) {
    run.status = RunStatus::TooLarge;
    run.message = e.what();
  } catch (const std::exception& e) {
    run.status = RunStatus::ExitCode;
    run.message = std::string("the built-in translator failed: ") + e.what();
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

}  // namespace

Tool parse_tool(std::string_view spec) {
  Tool tool;
  std::string_view rest = spec;
  if (rest.starts_with("{")) {
    const std::size_t close = rest.find('}');
    if (close == std::string_view::npos) throw std::invalid_argument("tool '" + std::string(spec) + "': '{' without '}'");
    tool.name = std::string(rest.substr(1, close - 1));
    rest.remove_prefix(close + 1);
  }
  while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
  if (rest.empty()) throw std::invalid_argument("tool '" + std::string(spec) + "': empty command");
  if (tool.name.empty()) tool.name = std::string(rest);
  tool.command = std::string(rest);
  if (rest == "tlmp" || rest.starts_with("tlmp ")) {
    tool.builtin = true;
    tool.builtin_options = builtin_options(rest.substr(4));
    return tool;
  }
  tool.output = output_of(rest);
  return tool;
}

std::string_view to_string(RunStatus status) {
  switch (status) {
    case RunStatus::Ok: return "ok";
    case RunStatus::Timeout: return "timeout";
    case RunStatus::ExitCode: return "exit code";
    case RunStatus::Signal: return "signal";
    case RunStatus::NoOutput: return "no output";
    case RunStatus::ParseError: return "parse error";
    case RunStatus::TooLarge: return "too large";
  }
  return "?";
}

std::string expand_template(const Tool& tool, logic::Formula f, const std::string& directory) {
  const fs::path dir(directory);
  std::string out;
  const std::string& t = tool.command;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] != '%' || i + 1 >= t.size()) {
      out += t[i];
      continue;
    }
    switch (t[++i]) {
      case 'f': out += shell_quote(logic::to_string(f, logic::Syntax::Spot)); break;
      case 's': out += shell_quote(logic::to_string(f, logic::Syntax::Spin)); break;
      case 'L': out += shell_quote(logic::to_string(f, logic::Syntax::Spin)); break;
      case 'l': out += shell_quote(logic::to_string(f, logic::Syntax::Lbt)); break;
      case 'F': out += shell_quote((dir / "formula.ltl").string()); break;
      case 'S': out += shell_quote((dir / "formula.spin").string()); break;
      case 'O': case 'H': case 'N': out += shell_quote((dir / "output").string()); break;
      case '%': out += '%'; break;
      default: out += '%'; out += t[i]; break;
    }
  }
  return out;
}

ToolRun run_tool(const Tool& tool, logic::Formula f, std::chrono::milliseconds timeout) {
  if (tool.builtin) return run_builtin(tool, f);
  ToolRun run;
  try {
    TempDir dir;
    if (tool.command.find("%F") != std::string::npos) {
      write_file(dir.path() / "formula.ltl", logic::to_string(f, logic::Syntax::Spot));
    }
    if (tool.command.find("%S") != std::string::npos) {
      write_file(dir.path() / "formula.spin", logic::to_string(f, logic::Syntax::Spin));
    }
    run.command = expand_template(tool, f, dir.path().string());
    const ProcessResult p = run_shell(run.command, timeout);
    run.seconds = p.seconds;
    run.exit_code = p.exit_code;
    if (p.timed_out) {
      run.status = RunStatus::Timeout;
      run.message = with_stderr("timed out after " + std::to_string(timeout.count()) + " ms", p.err);
      return run;
    }
    if (p.output_truncated) {
      run.status = RunStatus::TooLarge;
      run.message = "printed more than " + std::to_string(kMaxProcessOutput >> 20) + " MiB";
      return run;
    }
    if (!p.exit_code) {
      run.status = RunStatus::Signal;
      run.message = with_stderr("killed by signal " + std::to_string(p.signal.value_or(0)), p.err);
      return run;
    }
    if (*p.exit_code != 0) {
      run.status = RunStatus::ExitCode;
      run.message = with_complaint("exit code " + std::to_string(*p.exit_code), p.err, p.out);
      return run;
    }
    const bool to_file = tool.output != OutputKind::Stdout;
    const std::string text = to_file ? read_file(dir.path() / "output") : p.out;
    read_output(run, text, tool.output, to_file ? "output" : "stdout");
    if (run.status != RunStatus::Ok) run.message = with_stderr(run.message, p.err);
  } catch (const std::exception& e) {
    run.status = RunStatus::ExitCode;
    run.message = std::string("cannot run the tool: ") + e.what();
  }
  return run;
}

}  // namespace tlmp::crosscheck
