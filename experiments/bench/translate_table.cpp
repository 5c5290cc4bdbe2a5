// Translator benchmark: for every formula family of experiments/benchmarks/ltl/, tlmp's and
// `spin -f`'s automaton sizes and times from the same run, side by side with the reference
// sizes of LTL2BA 1.3 and Spot 2.12.1 (reference-sizes.tsv), with totals per family and the
// rows where tlmp has more states than a peer listed explicitly; with --csv, the same figures as
// a tidy CSV (one row per formula and tool) for experiments/run-all and plot.
//
//   bench_translate [--families and-f,and-gf,…] [--spin-timeout S] [--no-spin] [--max-n N]
//                   [--quick] [--csv FILE] [--write-sizes FILE]
//
// tlmp-sizes.tsv beside the formulas holds tlmp's state count per formula as last recorded:
// a formula now larger is listed as a regression and the exit status is 1.
//
// Edges are counted as LTL2BA and SPIN count them: guards to one target are one edge. Times are
// wall-clock of the whole translation (tlmp in-process, best of 3; SPIN the whole process).
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <sys/wait.h>
#include <variant>
#include <vector>

#include "tlmp/automata/io.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/print.hpp"

#include "csv.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using tlmp::bench::csv_count;
using tlmp::bench::csv_number;
using tlmp::bench::csv_text;
using tlmp::bench::CsvFile;

/// One tool's answer on one formula: sizes and milliseconds, or why there is none.
struct Measure {
  std::optional<std::size_t> states, edges;
  double ms = 0;
  std::string note;  // timeout, skipped, no-X, error, limit
};

struct Reference {
  Measure ltl2ba, spot;
};

constexpr std::string_view kUsage = R"(usage: bench_translate [options]
  --families LIST    comma-separated subset of the families (default: every *.ltl file of
                     experiments/benchmarks/ltl)
  --max-n N          the first N formulas of each family only (default: all)
  --spin-timeout S   seconds allowed to each `spin -f` (default 10)
  --no-spin          tlmp and the reference sizes only
  --quick            CI smoke run (under a minute): --max-n 4 and --spin-timeout 1 unless given
  --csv FILE         also write one CSV row per formula and tool:
                     family,n,formula,tool,states,edges,ms,timeout
  --write-sizes FILE write tlmp's state counts as a table like tlmp-sizes.tsv (the bound that
                     later runs check: a formula with more states is a regression, exit 1)
  --help             this text
)";

/// --quick: the first formulas of each family, and a SPIN that gives up early.
constexpr int kQuickMaxN = 4;
constexpr double kQuickSpinTimeout = 1;

struct Options {
  std::vector<std::string> families;
  double spin_timeout = 10;
  bool spin = true;
  int max_n = 1000;
  std::optional<std::string> csv;
  std::optional<std::string> write_sizes;
};

/// tlmp's recorded state counts: family, n, states (tlmp-sizes.tsv).
using Recorded = std::map<std::pair<std::string, int>, std::size_t>;

Recorded read_recorded(const fs::path& tsv) {
  Recorded sizes;
  std::ifstream in(tsv);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("family\t", 0) == 0) continue;
    std::stringstream ss(line);
    std::string family, n, states;
    std::getline(ss, family, '\t');
    std::getline(ss, n, '\t');
    std::getline(ss, states, '\t');
    sizes[{family, std::stoi(n)}] = std::stoul(states);
  }
  return sizes;
}

/// What a run checks and records beside its tables.
struct Record {
  const Recorded* bound;
  std::vector<std::string> regressions;
  std::vector<std::tuple<std::string, int, std::size_t>> sizes;
};

std::optional<std::size_t> parse_count(const std::string& cell) {
  if (cell.empty() || !std::all_of(cell.begin(), cell.end(), ::isdigit)) return std::nullopt;
  return std::stoul(cell);
}

Measure reference_cell(const std::vector<std::string>& cols, std::size_t first) {
  Measure m;
  m.states = parse_count(cols.at(first));
  m.edges = parse_count(cols.at(first + 1));
  if (!m.states) m.note = cols.at(first);
  if (auto ms = parse_count(cols.at(first + 2))) m.ms = static_cast<double>(*ms);
  return m;
}

/// reference-sizes.tsv: family, n, formula, then states/edges/ms for ltl2ba, spot, spin.
std::map<std::pair<std::string, int>, Reference> read_references(const fs::path& tsv) {
  std::map<std::pair<std::string, int>, Reference> refs;
  std::ifstream in(tsv);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("family\t", 0) == 0) continue;
    std::vector<std::string> cols;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, '\t');) cols.push_back(c);
    while (cols.size() < 12) cols.emplace_back();
    refs[{cols[0], std::stoi(cols[1])}] = Reference{reference_cell(cols, 3), reference_cell(cols, 6)};
  }
  return refs;
}

Measure measure_tlmp(tlmp::logic::Formula f) {
  Measure m;
  m.ms = 1e300;
  for (int round = 0; round < 3; ++round) {
    auto start = Clock::now();
    try {
      tlmp::automata::Buchi a = tlmp::automata::translate(f);
      m.states = a.num_states();
      m.edges = a.num_merged_edges();
    } catch (const tlmp::automata::TranslationLimit& e) {
      m.note = "limit";
      return m;
    }
    double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    m.ms = std::min(m.ms, ms);
    if (m.ms > 1000) break;  // one round is precise enough for slow cases
  }
  return m;
}

Measure measure_spin(tlmp::logic::Formula f, double timeout) {
  Measure m;
  if (f.uses_next()) {
    m.note = "no-X";
    return m;
  }
  std::string text = tlmp::logic::to_string(f, tlmp::logic::Syntax::Spin);
  std::ostringstream command;
  command << "timeout " << timeout << " spin -f '" << text << "' 2>&1";
  auto start = Clock::now();
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(command.str().c_str(), "r"), ::pclose);
  std::string output;
  std::array<char, 4096> buffer{};
  while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe.get())) output.append(buffer.data(), n);
  int status = ::pclose(pipe.release());
  m.ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == 124) {
    m.note = "timeout";
    return m;
  }
  auto read = tlmp::automata::read_never_claim(output);
  if (code != 0 || std::holds_alternative<tlmp::logic::ParseError>(read)) {
    m.note = "error";
    return m;
  }
  const auto& a = std::get<tlmp::automata::Buchi>(read);
  m.states = a.num_states();
  m.edges = a.num_merged_edges();
  return m;
}

std::string cell(const std::optional<std::size_t>& v, const std::string& note) {
  return v ? std::to_string(*v) : (note.empty() ? "-" : note);
}

std::string ms_cell(const Measure& m) {
  if (!m.states) return "";
  std::ostringstream s;
  s << std::fixed << std::setprecision(m.ms < 10 ? 2 : 0) << m.ms;
  return s.str();
}

/// One CSV row: a tool's measurement on one formula. Sizes and time only where the tool gave an
/// automaton; `timeout` is 1 where it ran out of time (the reference cells say so too).
void csv_row(CsvFile* csv, const std::string& family, int n, const std::string& formula, std::string_view tool,
             const Measure& m, bool with_time) {
  if (csv == nullptr) return;
  csv->row({csv_text(family), std::to_string(n), csv_text(formula), csv_text(tool), csv_count(m.states),
            csv_count(m.edges), with_time && m.states ? csv_number(m.ms) : "", m.note == "timeout" ? "1" : "0"});
}

/// A peer cell that stands for a run: an automaton, a time-out or an error. "skipped" (after a
/// smaller n timed out), "off" (--no-spin), "no-X" and a missing reference are no measurement.
bool was_run(const Measure& m) { return m.states || m.note == "timeout" || m.note == "error"; }

struct Totals {
  std::size_t tlmp = 0, ltl2ba = 0, spot = 0, spin = 0;
  int rows_all = 0;  // rows where every tool answered: the totals are over those
};

void run_family(const std::string& family, const fs::path& file,
                const std::map<std::pair<std::string, int>, Reference>& refs, const Options& options,
                std::vector<std::string>& larger_rows, Record& record, CsvFile* csv) {
  std::cout << "\n### " << family << "\n\n"
            << "| n | tlmp states | tlmp edges | tlmp ms | spin states | spin edges | spin ms | ltl2ba states | ltl2ba edges | spot states | spot edges |\n"
            << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::ifstream in(file);
  Totals totals;
  bool spin_gave_up = !options.spin;
  int n = 0;
  for (std::string line; std::getline(in, line) && n < options.max_n;) {
    if (line.empty()) continue;
    ++n;
    tlmp::logic::Formula f = tlmp::logic::parse_formula_or_throw(line);
    Measure ours = measure_tlmp(f);
    Measure spin;
    if (spin_gave_up) {
      spin.note = options.spin ? "skipped" : "off";
    } else {
      spin = measure_spin(f, options.spin_timeout);
      // As in the reference table: after a time-out, larger n of a scaling family are skipped.
      if (spin.note == "timeout" && family.find("patterns") == std::string::npos) spin_gave_up = true;
    }
    Reference ref;
    if (auto it = refs.find({family, n}); it != refs.end()) ref = it->second;
    std::cout << "| " << n << " | " << cell(ours.states, ours.note) << " | " << cell(ours.edges, "") << " | "
              << ms_cell(ours) << " | " << cell(spin.states, spin.note) << " | " << cell(spin.edges, "") << " | "
              << ms_cell(spin) << " | " << cell(ref.ltl2ba.states, ref.ltl2ba.note) << " | "
              << cell(ref.ltl2ba.edges, "") << " | " << cell(ref.spot.states, ref.spot.note) << " | "
              << cell(ref.spot.edges, "") << " |\n";
    csv_row(csv, family, n, line, "tlmp", ours, true);
    if (was_run(spin)) csv_row(csv, family, n, line, "spin", spin, true);
    // The reference times are another machine's (reference-sizes.tsv): sizes only.
    if (was_run(ref.ltl2ba)) csv_row(csv, family, n, line, "ltl2ba-ref", ref.ltl2ba, false);
    if (was_run(ref.spot)) csv_row(csv, family, n, line, "spot-ref", ref.spot, false);
    if (ours.states && ref.ltl2ba.states && *ours.states > *ref.ltl2ba.states) {
      larger_rows.push_back(family + " " + std::to_string(n) + ": tlmp " + std::to_string(*ours.states) +
                            " > LTL2BA " + std::to_string(*ref.ltl2ba.states) + "   " + line);
    }
    if (ours.states && ref.spot.states && *ours.states > *ref.spot.states) {
      larger_rows.push_back(family + " " + std::to_string(n) + ": tlmp " + std::to_string(*ours.states) +
                            " > Spot " + std::to_string(*ref.spot.states) + "   " + line);
    }
    if (ours.states) {
      record.sizes.emplace_back(family, n, *ours.states);
      if (auto it = record.bound->find({family, n}); it != record.bound->end() && *ours.states > it->second) {
        record.regressions.push_back(family + " " + std::to_string(n) + ": " + std::to_string(*ours.states) +
                                     " states, recorded " + std::to_string(it->second) + "   " + line);
      }
    }
    if (ours.states && ref.ltl2ba.states && ref.spot.states) {
      ++totals.rows_all;
      totals.tlmp += *ours.states;
      totals.ltl2ba += *ref.ltl2ba.states;
      totals.spot += *ref.spot.states;
    }
  }
  std::cout << "\nTotal states over the " << totals.rows_all
            << " formulas all of tlmp, LTL2BA and Spot translate: tlmp " << totals.tlmp << ", LTL2BA "
            << totals.ltl2ba << ", Spot " << totals.spot << "\n";
}

Options parse_options(int argc, char** argv) {
  Options o;
  bool quick = false, max_n_given = false, timeout_given = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--families") {
      std::stringstream ss(value());
      for (std::string f; std::getline(ss, f, ',');) o.families.push_back(f);
    } else if (a == "--spin-timeout") {
      o.spin_timeout = std::stod(value());
      timeout_given = true;
    } else if (a == "--no-spin") {
      o.spin = false;
    } else if (a == "--max-n") {
      o.max_n = std::stoi(value());
      max_n_given = true;
    } else if (a == "--quick") {
      quick = true;
    } else if (a == "--csv") {
      o.csv = value();
    } else if (a == "--write-sizes") {
      o.write_sizes = value();
    } else if (a == "--help") {
      std::cout << kUsage;
      std::exit(0);
    } else {
      throw std::invalid_argument("unknown option " + a + " (see --help)");
    }
  }
  if (quick && !max_n_given) o.max_n = kQuickMaxN;
  if (quick && !timeout_given) o.spin_timeout = kQuickSpinTimeout;
  return o;
}

}  // namespace

int main(int argc, char** argv) try {
  Options options = parse_options(argc, argv);
  const fs::path dir = fs::path(TLMP_BENCHMARKS_DIR) / "ltl";
  auto refs = read_references(dir / "reference-sizes.tsv");
  if (options.families.empty()) {
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.path().extension() == ".ltl") options.families.push_back(entry.path().stem().string());
    }
    std::sort(options.families.begin(), options.families.end());
  }
  for (const auto& family : options.families) {
    if (!fs::is_regular_file(dir / (family + ".ltl")))
      throw std::invalid_argument("unknown family " + family + " (no " + (dir / (family + ".ltl")).string() + ")");
  }
  if (options.spin && std::system("command -v spin >/dev/null 2>&1") != 0) {
    std::cerr << "bench_translate: spin is not installed (scripts/install-deps); run with --no-spin\n";
    return 2;
  }
  std::optional<CsvFile> csv = tlmp::bench::open_csv(
      options.csv, {"family", "n", "formula", "tool", "states", "edges", "ms", "timeout"});
  std::cout << "## Translator sizes: tlmp and SPIN measured in this run; LTL2BA 1.3 and Spot 2.12.1 "
               "from reference-sizes.tsv\n";
  std::vector<std::string> larger_rows;
  const Recorded bound = read_recorded(dir / "tlmp-sizes.tsv");
  Record record{&bound, {}, {}};
  for (const auto& family : options.families)
    run_family(family, dir / (family + ".ltl"), refs, options, larger_rows, record, csv ? &*csv : nullptr);
  std::cout << "\n### Rows where tlmp has more states than LTL2BA or Spot\n\n";
  if (larger_rows.empty()) std::cout << "none\n";
  for (const auto& row : larger_rows) std::cout << "- " << row << '\n';
  std::cout << "\n### Rows where tlmp has more states than recorded in tlmp-sizes.tsv\n\n";
  if (record.regressions.empty()) std::cout << "none (" << bound.size() << " formulas recorded)\n";
  for (const auto& row : record.regressions) std::cout << "- " << row << '\n';
  if (options.write_sizes) {
    std::ofstream out(*options.write_sizes);
    out << "# tlmp's states per benchmark formula, written by bench_translate --write-sizes: the\n"
           "# bound that bench_translate checks (a formula with more states is a regression).\n"
           "family\tn\tstates\n";
    for (const auto& [family, n, states] : record.sizes) out << family << '\t' << n << '\t' << states << '\n';
  }
  return record.regressions.empty() ? 0 : 1;
} catch (const std::exception& e) {
  std::cerr << "bench_translate: error: " << e.what() << '\n';
  return 2;
}
