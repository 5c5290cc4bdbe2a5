// `tlmp crosscheck`: the formulas (arguments, --file or --random), the tools, the checks of
// tlmp::crosscheck run on --jobs threads, then the table, --csv and --json.
#include "crosscheck_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>
#include <variant>

#include "common.hpp"
#include "tlmp/crosscheck/check.hpp"
#include "tlmp/crosscheck/tool.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/logic/random.hpp"

namespace tlmp::cli {

namespace {

using crosscheck::FormulaCheck;
using nlohmann::json;

struct CrosscheckArgs {
  std::vector<std::string> formulas;
  std::string file;
  std::size_t random = 0;
  std::string seed = "0";
  std::string size = "5..15";
  std::size_t aps = 3;
  bool no_next = false;
  std::vector<std::string> tools;
  double timeout = 10;
  std::size_t words = 64;
  unsigned jobs = 1;
  std::string csv;
  bool json = false;
};

/// `A..B` (or one number A) for --size.
std::pair<std::size_t, std::size_t> size_range(const std::string& text) {
  const std::size_t dots = text.find("..");
  const std::string lo = dots == std::string::npos ? text : text.substr(0, dots);
  const std::string hi = dots == std::string::npos ? text : text.substr(dots + 2);
  const auto max = static_cast<long long>(logic::kMaxRandomFormulaSize);
  const std::size_t a = whole_number("--size", lo, 1, max);
  const std::size_t b = whole_number("--size", hi, 1, max);
  if (a > b) throw UsageError("--size " + text + ": the lower bound is above the upper one");
  return {a, b};
}

std::vector<logic::Formula> read_all_formulas(const CrosscheckArgs& args) {
  std::vector<logic::Formula> formulas;
  for (const std::string& text : args.formulas) formulas.push_back(read_formulas(text, "").front().formula);
  if (!args.file.empty()) {
    for (const FormulaInput& in : read_formulas("", args.file)) formulas.push_back(in.formula);
  }
  if (args.random > 0) {
    const auto [lo, hi] = size_range(args.size);
    std::mt19937_64 rng(seed_number("--seed", args.seed));
    std::vector<std::string> aps;
    for (std::size_t i = 0; i < args.aps; ++i) aps.push_back("p" + std::to_string(i));
    const auto weights = args.no_next ? logic::OperatorWeights::ltl_without_next()
                                      : logic::OperatorWeights::ltl();
    std::uniform_int_distribution<std::size_t> size(lo, hi);
    for (std::size_t i = 0; i < args.random; ++i) {
      formulas.push_back(logic::random_formula(rng, aps, size(rng), weights));
    }
  }
  if (formulas.empty()) throw UsageError("no formula: give FORMULA arguments, --file FILE or --random N");
  return formulas;
}

std::vector<crosscheck::Tool> parse_tools(const std::vector<std::string>& specs) {
  std::vector<crosscheck::Tool> tools;
  for (const std::string& spec : specs) {
    try {
      tools.push_back(crosscheck::parse_tool(spec));
    } catch (const std::invalid_argument& e) {
      throw UsageError("--tool '" + spec + "': " + e.what());
    }
  }
  return tools;
}

/// Runs the checks on `jobs` threads, formula by formula; a progress line on a terminal.
std::vector<FormulaCheck> run_checks(const std::vector<logic::Formula>& formulas,
                                     const std::vector<crosscheck::Tool>& tools,
                                     const crosscheck::CheckOptions& options, unsigned jobs) {
  std::vector<FormulaCheck> checks(formulas.size());
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::atomic<std::size_t> problems{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  auto work = [&] {
    for (std::size_t i = next++; i < formulas.size(); i = next++) {
      try {
        checks[i] = crosscheck::check_formula(formulas[i], tools, options, i);
      } catch (...) {
        std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
        next = formulas.size();
        return;
      }
      problems += checks[i].problems.size();
      ++done;
    }
  };
  const bool progress = ::isatty(2) != 0 && formulas.size() > 1;
  std::vector<std::thread> threads;
  for (unsigned t = 1; t < std::max(1u, jobs); ++t) threads.emplace_back(work);
  std::thread reporter;
  std::atomic<bool> finished{false};
  if (progress) {
    reporter = std::thread([&] {
      while (!finished) {
        std::fprintf(stderr, "\r%zu/%zu formulas, %zu problems", done.load(), formulas.size(),
                     problems.load());
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
      std::fprintf(stderr, "\r%60s\r", "");
    });
  }
  work();
  for (auto& t : threads) t.join();
  finished = true;
  if (reporter.joinable()) reporter.join();
  if (error) std::rethrow_exception(error);
  return checks;
}

struct ToolSummary {
  std::size_t ok = 0;
  std::map<std::string, std::size_t> failures;  // by status
  std::size_t states = 0;
  std::size_t edges = 0;
  std::uint64_t transitions = 0;
  std::size_t acc = 0;
  std::size_t deterministic = 0;
  double seconds = 0;
  std::size_t wrong = 0;  // problems naming the tool (failures excluded)
};

std::vector<ToolSummary> summarise(const std::vector<FormulaCheck>& checks, std::size_t num_tools) {
  std::vector<ToolSummary> s(num_tools);
  for (const FormulaCheck& c : checks) {
    for (const auto& t : c.translations) {
      ToolSummary& ts = s[t.tool];
      ts.seconds += t.run.seconds;
      if (!t.stats) {
        ++ts.failures[std::string(crosscheck::to_string(t.run.status))];
        continue;
      }
      ++ts.ok;
      ts.states += t.stats->states;
      ts.edges += t.stats->edges;
      ts.transitions += t.stats->transitions;
      ts.acc += t.stats->acceptance_sets;
      ts.deterministic += t.stats->deterministic ? 1 : 0;
    }
    for (const auto& p : c.problems) {
      if (p.kind == crosscheck::ProblemKind::ToolFailure) continue;
      for (std::size_t w : p.wrong) ++s[c.translations[w].tool].wrong;
    }
  }
  return s;
}

std::string average(double total, std::size_t n) {
  if (n == 0) return "-";
  std::ostringstream out;
  out.precision(1);
  out << std::fixed << total / static_cast<double>(n);
  return out.str();
}

void print_table(const std::vector<FormulaCheck>& checks, const std::vector<crosscheck::Tool>& tools) {
  const auto summary = summarise(checks, tools.size());
  std::size_t width = 4;
  for (const auto& t : tools) width = std::max(width, t.name.size());
  std::printf("%-*s %7s %7s %8s %8s %10s %5s %6s %9s %6s\n", static_cast<int>(width), "tool",
              "ok", "failed", "states", "edges", "trans", "acc", "det", "time(s)", "wrong");
  for (std::size_t t = 0; t < tools.size(); ++t) {
    const ToolSummary& s = summary[t];
    std::size_t failed = 0;
    for (const auto& [status, n] : s.failures) failed += n;
    std::printf("%-*s %7zu %7zu %8s %8s %10s %5s %6zu %9.3f %6zu\n", static_cast<int>(width),
                tools[t].name.c_str(), s.ok, failed, average(double(s.states), s.ok).c_str(),
                average(double(s.edges), s.ok).c_str(), average(double(s.transitions), s.ok).c_str(),
                average(double(s.acc), s.ok).c_str(), s.deterministic, s.seconds, s.wrong);
  }
  std::printf("(states, edges, trans and acc are means over the automata a tool gave; det counts "
              "deterministic ones)\n");
  std::size_t num_problems = 0;
  for (std::size_t i = 0; i < checks.size(); ++i) {
    for (const auto& p : checks[i].problems) {
      if (num_problems++ == 0) std::printf("\nproblems:\n");
      // One line per problem: a parse error's source line and caret are in --json.
      const std::string line = p.message.substr(0, p.message.find('\n'));
      std::printf("  #%zu %s: [%s] %s\n", i + 1, logic::to_string(checks[i].formula).c_str(),
                  std::string(crosscheck::to_string(p.kind)).c_str(), line.c_str());
    }
  }
  std::printf("\n%zu formulas, %zu tools, %zu problems\n", checks.size(), tools.size(), num_problems);
}

std::string csv_field(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

/// One row per translated formula (φ and ¬φ) and tool, ltlcross's column names.
void write_csv(const std::string& file, const std::vector<FormulaCheck>& checks,
               const std::vector<crosscheck::Tool>& tools) {
  std::ofstream out(file);
  if (!out) throw UsageError(file + ": cannot write the CSV file");
  out << "\"formula\",\"tool\",\"exit_status\",\"exit_code\",\"time\",\"states\",\"edges\","
         "\"transitions\",\"acc\",\"nondet_aut\",\"problems\"\n";
  for (const FormulaCheck& c : checks) {
    for (std::size_t k = 0; k < c.translations.size(); ++k) {
      const auto& t = c.translations[k];
      std::size_t problems = 0;
      for (const auto& p : c.problems) problems += std::ranges::count(p.wrong, k);
      out << csv_field(logic::to_string(t.formula)) << ',' << csv_field(tools[t.tool].name) << ','
          << csv_field(std::string(crosscheck::to_string(t.run.status))) << ','
          << (t.run.exit_code ? std::to_string(*t.run.exit_code) : "") << ',' << t.run.seconds << ',';
      if (t.stats) {
        out << t.stats->states << ',' << t.stats->edges << ',' << t.stats->transitions << ','
            << t.stats->acceptance_sets << ',' << (t.stats->deterministic ? 0 : 1);
      } else {
        out << ",,,,";
      }
      out << ',' << problems << '\n';
    }
  }
  if (!out) throw UsageError(file + ": cannot write the CSV file");
}

json to_json(const std::vector<FormulaCheck>& checks, const std::vector<crosscheck::Tool>& tools) {
  json formulas = json::array();
  std::size_t num_problems = 0;
  for (const FormulaCheck& c : checks) {
    json translations = json::array();
    for (const auto& t : c.translations) {
      json j = {{"tool", tools[t.tool].name},
                {"negated", t.negated},
                {"formula", logic::to_string(t.formula)},
                {"exit_status", crosscheck::to_string(t.run.status)},
                {"time", t.run.seconds}};
      if (t.run.exit_code) j["exit_code"] = *t.run.exit_code;
      if (!t.run.message.empty()) j["message"] = t.run.message;
      if (t.stats) {
        j["states"] = t.stats->states;
        j["edges"] = t.stats->edges;
        j["transitions"] = t.stats->transitions;
        j["acc"] = t.stats->acceptance_sets;
        j["deterministic"] = t.stats->deterministic;
      }
      translations.push_back(j);
    }
    json problems = json::array();
    for (const auto& p : c.problems) {
      json wrong = json::array();
      for (std::size_t w : p.wrong) {
        wrong.push_back({{"tool", tools[c.translations[w].tool].name},
                         {"negated", c.translations[w].negated}});
      }
      json j = {{"kind", crosscheck::to_string(p.kind)}, {"wrong", wrong}, {"message", p.message}};
      if (p.witness) j["witness"] = logic::to_string(*p.witness);
      problems.push_back(j);
      ++num_problems;
    }
    formulas.push_back({{"formula", logic::to_string(c.formula)},
                        {"translations", translations},
                        {"problems", problems}});
  }
  json names = json::array();
  for (const auto& t : tools) names.push_back(t.name);
  return {{"tools", names}, {"formulas", formulas}, {"problems", num_problems}};
}

int run_crosscheck(const CrosscheckArgs& args) {
  if (args.tools.empty()) throw UsageError("give at least one --tool (e.g. --tool tlmp --tool 'spin -f %s >%N')");
  if (!(args.timeout > 0) || args.timeout > 86400) throw UsageError("--timeout must be in (0, 86400] seconds");
  const std::vector<crosscheck::Tool> tools = parse_tools(args.tools);
  const std::vector<logic::Formula> formulas = read_all_formulas(args);
  crosscheck::CheckOptions options;
  options.timeout = std::chrono::milliseconds(static_cast<long long>(args.timeout * 1000));
  options.random_words = args.words;
  options.seed = seed_number("--seed", args.seed);
  const auto checks = run_checks(formulas, tools, options, args.jobs);
  if (!args.csv.empty()) write_csv(args.csv, checks, tools);
  if (args.json) {
    print_json(to_json(checks, tools));
  } else {
    print_table(checks, tools);
  }
  const bool agree = std::ranges::all_of(checks, [](const FormulaCheck& c) { return c.problems.empty(); });
  return agree ? kSuccess : kNegative;
}

}  // namespace

void register_crosscheck_command(CLI::App& app, int& status) {
  auto a = std::make_shared<CrosscheckArgs>();
  CLI::App* c = app.add_subcommand("crosscheck", "compare LTL translators, naming the wrong one");
  c->footer(wrapped(
      "Each tool translates every formula φ and its negation. Checked: every A_i(φ) ⊗ A_j(¬φ) is "
      "empty, every A_i(φ) is empty iff the others are, and every automaton agrees with the "
      "semantics oracle on random lasso words; a disagreement names the wrong tool with a "
      "shortened witness word. A tool is `tlmp` (the built-in translator) or a command with "
      "ltlcross's placeholders: %f %s %l %L (formula in Spot, SPIN, LBT, LTL2BA syntax), %F %S "
      "(in a file), %O %H %N (output file: any, HOA, never claim; standard output without one); "
      "`{name}` prefixes a display name. Exit 0 when all agree, 1 on any disagreement or tool "
      "failure. Example: tlmp crosscheck --random 100 --no-next --tool tlmp --tool 'spin -f %s >%N'"));
  c->add_option("FORMULA", a->formulas, "formulas to check");
  c->add_option("--file", a->file, "formulas, one per line (# comments)");
  c->add_option("--random", a->random, "also check N random formulas");
  c->add_option("--seed", a->seed, "seed of the random formulas and words")->capture_default_str();
  c->add_option("--size", a->size, "tree size of random formulas, A..B")->capture_default_str();
  c->add_option("--aps", a->aps, "propositions p0, p1, … of random formulas")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  c->add_flag("--no-next", a->no_next, "random formulas without X (LTL_-X, for SPIN)");
  c->add_option("--tool,-t", a->tools, "a translator (repeatable)");
  c->add_option("--timeout", a->timeout, "seconds per tool run")->capture_default_str();
  c->add_option("--words", a->words, "random oracle words per automaton")->capture_default_str();
  c->add_option("--jobs,-j", a->jobs, "formulas checked in parallel")
      ->check(CLI::Range(1u, kMaxThreads))
      ->capture_default_str();
  c->add_option("--csv", a->csv, "write one row per formula and tool to FILE");
  c->add_flag("--json", a->json, "print one JSON object instead of the table");
  c->callback([a, &status] { status = run_crosscheck(*a); });
}

}  // namespace tlmp::cli
