// campaign: runs verify::run_case over a range of seeds — random world, random satisfiable
// formula, random adversary; plan, closed loop, and the independent checks — with a progress
// bar on standard error, one CSV row per case (csv.hpp), and the summary table (summary.hpp)
// (docs/verify.md).
//
//   campaign --cases 1000 [--seed0 1] [--shard K/N] [--csv FILE] [--sample-dt DT[,DT...]]
//            [--sampled-every K] [--safe-sampled] [--narrow P] [--world FILE]...
//            [--formulas FILE] [--max-teleports K] [--no-numerical] [--quiet]
//   campaign --merge A.csv B.csv …
//
// Exit status: 0 when every case passed its properties, 1 when some failed (their seeds are
// listed), 2 for bad options or unreadable files.
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "csv.hpp"
#include "shards.hpp"
#include "summary.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/verify/campaign.hpp"

namespace {

namespace ca = tlmp::campaign;
namespace ve = tlmp::verify;

constexpr std::string_view kUsage = R"(usage: campaign [options]
  --cases N          number of seeds in the campaign (default 1000)
  --seed0 S          the first seed (default 1); the campaign is seeds S .. S+N-1
  --shard K/N        run only the K-th of N disjoint parts of the seed range (1 <= K <= N)
  --csv FILE         write one CSV row per case there (default: none)
  --sample-dt DT[,DT...]  supervision interval of the sampled cases (default 0.5); with a
                     list, the sampled cases cycle through the periods
  --sampled-every K  every K-th seed is a sampled case, 0 for none (default 4)
  --safe-sampled     the seeds after them (seed % K == 1) are safe sampled cases, without teleports
  --narrow P         a random world is a corridor world with probability P (default 0)
  --world FILE       run on this world instead of random ones (repeatable: seed s uses
                     world s mod the number given)
  --formulas FILE    draw the formulas from FILE (one per line; blank lines and lines
                     starting with # skipped) instead of at random
  --max-teleports K  the adversary jumps 0..K times (default 3)
  --no-numerical     skip the SUNDIALS confirmation of the controllers
  --modes-csv FILE   write the per-mode-and-period rates there (CSV, for a chart)
  --quiet            no progress bar
  --merge FILES...   read the CSV files of shards and print their combined summary
  --dump-world SEED  print the world of that seed's case as a world file (to replay it)
  --help             this text
)";

struct Options {
  std::uint64_t cases = 1000;
  std::uint64_t seed0 = 1;
  std::size_t shard = 1, shards = 1;
  std::string csv;
  bool quiet = false;
  std::vector<std::string> merge;
  std::optional<std::uint64_t> dump_world;
  std::vector<std::string> world_files;
  std::string formula_file;
  std::string modes_csv;
  ve::CampaignOptions campaign;
};

[[noreturn]] void usage_error(const std::string& message) {
  std::cerr << "campaign: error: " << message << "\n" << kUsage;
  std::exit(2);
}

template <typename T>
T parse_whole(std::string_view option, std::string_view text) {
  T value{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size()) {
    usage_error(std::string(option) + " '" + std::string(text) + "': expected a whole number >= 0");
  }
  return value;
}

double parse_positive(std::string_view option, const std::string& text) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(value > 0)) {
    usage_error(std::string(option) + " '" + text + "': expected a positive number");
  }
  return value;
}

void parse_shard(Options& o, const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) usage_error("--shard '" + text + "': expected K/N");
  o.shard = parse_whole<std::size_t>("--shard", std::string_view(text).substr(0, slash));
  o.shards = parse_whole<std::size_t>("--shard", std::string_view(text).substr(slash + 1));
  if (o.shards == 0 || o.shard == 0 || o.shard > o.shards) {
    usage_error("--shard '" + text + "': expected 1 <= K <= N");
  }
}

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage_error(std::string(arg) + " needs a value");
      return argv[++i];
    };
    if (arg == "--help") {
      std::cout << kUsage;
      std::exit(0);
    } else if (arg == "--cases") {
      o.cases = parse_whole<std::uint64_t>(arg, value());
    } else if (arg == "--seed0") {
      o.seed0 = parse_whole<std::uint64_t>(arg, value());
    } else if (arg == "--shard") {
      parse_shard(o, value());
    } else if (arg == "--csv") {
      o.csv = value();
    } else if (arg == "--sample-dt") {
      o.campaign.sample_dts.clear();
      std::stringstream list(value());
      for (std::string item; std::getline(list, item, ',');) o.campaign.sample_dts.push_back(parse_positive(arg, item));
      if (o.campaign.sample_dts.empty()) usage_error("--sample-dt needs a period");
      o.campaign.sample_dt = o.campaign.sample_dts.front();
      if (o.campaign.sample_dts.size() == 1) o.campaign.sample_dts.clear();
    } else if (arg == "--safe-sampled") {
      o.campaign.safe_sampled = true;
    } else if (arg == "--narrow") {
      o.campaign.world.narrow = parse_positive(arg, value());
      if (o.campaign.world.narrow > 1) usage_error("--narrow: a probability, at most 1");
    } else if (arg == "--world") {
      o.world_files.push_back(value());
    } else if (arg == "--formulas") {
      o.formula_file = value();
    } else if (arg == "--sampled-every") {
      o.campaign.sampled_every = parse_whole<std::size_t>(arg, value());
    } else if (arg == "--max-teleports") {
      o.campaign.max_teleports = parse_whole<std::size_t>(arg, value());
      if (o.campaign.max_teleports > 100) usage_error("--max-teleports: at most 100");
    } else if (arg == "--no-numerical") {
      o.campaign.numerical_certificate = false;
    } else if (arg == "--modes-csv") {
      o.modes_csv = value();
    } else if (arg == "--quiet") {
      o.quiet = true;
    } else if (arg == "--dump-world") {
      o.dump_world = parse_whole<std::uint64_t>(arg, value());
    } else if (arg == "--merge") {
      while (i + 1 < argc) o.merge.emplace_back(argv[++i]);
      if (o.merge.empty()) usage_error("--merge needs at least one CSV file");
    } else {
      usage_error("unknown argument '" + std::string(arg) + "'");
    }
  }
  if (o.seed0 > UINT64_MAX - o.cases) usage_error("--seed0 + --cases overflows 64 bits");
  return o;
}

[[noreturn]] void input_error(const std::string& message) {
  std::cerr << "campaign: error: " << message << "\n";
  std::exit(2);
}

/// --world FILE... and --formulas FILE: the researcher's own material replaces the draws.
void load_material(Options& o) {
  for (const std::string& file : o.world_files) {
    try {
      o.campaign.worlds.push_back(tlmp::abstraction::load_world(file));
    } catch (const std::exception& e) {
      input_error(e.what());
    }
  }
  if (o.formula_file.empty()) return;
  std::ifstream in(o.formula_file);
  if (!in) input_error("cannot read '" + o.formula_file + "'");
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    const std::size_t start = line.find_first_not_of(" \t\r");
    if (start == std::string::npos || line[start] == '#') continue;
    const tlmp::logic::ParseResult parsed = tlmp::logic::parse_formula(line);
    if (const auto* error = std::get_if<tlmp::logic::ParseError>(&parsed)) {
      tlmp::logic::ParseError at_line = *error;
      at_line.line = number;
      input_error(at_line.to_string(o.formula_file));
    }
    o.campaign.formulas.push_back(std::get<tlmp::logic::Formula>(parsed));
  }
  if (o.campaign.formulas.empty()) input_error(o.formula_file + ": no formula in the file");
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    std::cerr << "campaign: error: cannot read '" << path << "'\n";
    std::exit(2);
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A one-line progress bar, redrawn in place: done/total, failures so far, the last seed.
void progress(std::size_t done, std::size_t total, std::size_t failed, std::uint64_t seed) {
  constexpr int kWidth = 30;
  const int filled = total ? static_cast<int>(kWidth * done / total) : kWidth;
  std::fprintf(stderr, "\r[%s%s] %zu/%zu cases, %zu failed (seed %llu) ",
               std::string(static_cast<std::size_t>(filled), '#').c_str(),
               std::string(static_cast<std::size_t>(kWidth - filled), '.').c_str(), done, total,
               failed, static_cast<unsigned long long>(seed));
  std::fflush(stderr);
}

int report(const std::vector<ve::CaseResult>& results, const std::string& title,
           const std::string& modes_csv) {
  const ca::CampaignSummary s = ca::summarize(results);
  if (!modes_csv.empty()) {
    std::ofstream out(modes_csv);
    if (out) out << ca::mode_csv(s);
    if (!out) {
      std::cerr << "campaign: error: cannot write '" << modes_csv << "'\n";
      return 2;
    }
  }
  std::cout << title << "\n\n" << ca::summary_table(s) << "\n" << ca::mode_table(s);
  if (!s.failed_seeds.empty()) {
    std::cout << "\nfailed seeds:";
    for (std::uint64_t seed : s.failed_seeds) std::cout << ' ' << seed;
    std::cout << "\n";
    for (const ve::CaseResult& r : results) {
      if (!r.passed()) std::cout << "  seed " << r.seed << ": " << r.failure << " [" << r.formula << "]\n";
    }
  }
  return s.failed ? 1 : 0;
}

int merge(const Options& o) {
  std::vector<ve::CaseResult> all;
  for (const std::string& file : o.merge) {
    try {
      std::vector<ve::CaseResult> part = ca::parse_csv(read_file(file), file);
      all.insert(all.end(), part.begin(), part.end());
    } catch (const std::invalid_argument& e) {
      std::cerr << "campaign: error: " << e.what() << "\n";
      return 2;
    }
  }
  return report(all, "merged " + std::to_string(o.merge.size()) + " CSV files, " +
                         std::to_string(all.size()) + " cases",
                o.modes_csv);
}

}  // namespace

int main(int argc, char** argv) {
  Options o = parse_options(argc, argv);
  load_material(o);
  if (!o.merge.empty()) return merge(o);
  if (o.dump_world) {
    std::cout << tlmp::abstraction::world_to_json(ve::case_world(*o.dump_world, o.campaign));
    return 0;
  }

  const auto [first, last] = ca::shard_range(o.seed0, o.cases, o.shard, o.shards);
  std::ofstream csv;
  if (!o.csv.empty()) {
    csv.open(o.csv);
    if (!csv) {
      std::cerr << "campaign: error: cannot write '" << o.csv << "'\n";
      return 2;
    }
    csv << ca::csv_header();
  }
  // A bar redrawn in place on a terminal; in a log file (a Slurm job) a line every 5 %.
  const bool bar = !o.quiet && ::isatty(STDERR_FILENO);
  const bool log_lines = !o.quiet && !bar;
  const std::uint64_t log_every = std::max<std::uint64_t>(1, (last - first) / 20);
  std::vector<ve::CaseResult> results;
  std::size_t failed = 0;
  for (std::uint64_t seed = first; seed < last; ++seed) {
    results.push_back(ve::run_case(seed, o.campaign));
    failed += !results.back().passed();
    if (csv.is_open()) csv << ca::csv_row(results.back()) << std::flush;
    if (bar) progress(results.size(), last - first, failed, seed);
    if (log_lines && (results.size() % log_every == 0 || seed + 1 == last)) {
      std::cerr << results.size() << "/" << (last - first) << " cases, " << failed
                << " failed (seed " << seed << ")\n";
    }
  }
  if (bar) std::fputc('\n', stderr);
  return report(results, "campaign: seeds " + std::to_string(first) + ".." +
                             std::to_string(last == first ? first : last - 1) + " (shard " +
                             std::to_string(o.shard) + "/" + std::to_string(o.shards) + ")",
                o.modes_csv);
}
