// bench_plan: planning on the product A = D' × B (paper Sec. V) on grids and
// random worlds from 10^2 to 10^6 triangles, for four tasks and the two cost models. Prints one
// Markdown table per task and a summary line for the two targets:
//   - the 100 × 100-grid coverage task, product + search, under 20 ms;
//   - 10^6 triangles × the 16-state coverage automaton under 10 s and 2 GB.
//
//   bench_plan [--quick] [--max-triangles N] [--tasks LIST] [--worlds LIST] [--no-length]
//              [--timeout S] [--csv FILE] [--allocator thp|default] [--threads N]
//              [--max-cycle-work N]
//
// With --csv, also one CSV row per case for experiments/run-all and plot.
//
// Every (world, size, task, cost model) runs in its own child process (the driver re-executes
// itself with the hidden option --child), so that each peak memory figure — ru_maxrss of the
// child from wait4 — is that case's alone: world construction, translation, the product, its
// SCCs, the policy and the lasso, then the Planner doing the same. Phases are timed with
// steady_clock; a case whose first run takes under 1 s is run again 5 … 31 times (about 0.3 s)
// and the medians of those runs are reported; the first run is also reported alone (a planner
// called once). The children run with glibc's transparent-huge-page tunable unless
// --allocator default (see kThpTunable). Build in Release; docs/bench_plan.md describes the
// worlds and the columns.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <tuple>
#include <vector>

#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/automata/buchi.hpp"
#include "tlmp/automata/graph.hpp"
#include "tlmp/automata/product.hpp"
#include "tlmp/automata/product_search.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/planning/plan.hpp"

#include "csv.hpp"
#include "grid_world.hpp"

namespace {

namespace ab = tlmp::abstraction;
namespace au = tlmp::automata;
namespace pl = tlmp::planning;
using tlmp::bench::csv_number;
using tlmp::bench::CsvFile;

constexpr std::string_view kUsage = R"(usage: bench_plan [options]
  --quick            sizes up to 10^4 triangles only (CI smoke)
  --max-triangles N  sizes up to N triangles (nominal; default 1000000)
  --tasks LIST       comma-separated subset of coverage,recurrence,sequencing,avoidance,patrol
  --worlds LIST      comma-separated subset of grid,random
  --no-length        the hops cost model only
  --length-up-to N   the length cost model on sizes up to N triangles (nominal; default 100000)
  --timeout S        seconds allowed per case (default 600)
  --csv FILE         also write one CSV row per case: world,size,triangles,task,cost,
                     buchi_states,product_states,product_edges,seconds_product,
                     seconds_search,seconds_total,peak_mb,status,seconds_first,
                     cycle_work
  --threads N        threads for the cycle searches of recurrence tasks (SearchOptions::threads;
                     default 0: the machine's cores when there is enough work)
  --max-cycle-work N limit on their edge relaxations (SearchOptions::max_cycle_work;
                     default 2000000000)
  --optimal          every accepting cycle searched exactly (SearchOptions::optimal)
  --compare-optimal  also run every case with accepting cycles with --optimal and print the
                     ratio of the plan costs (default / optimal) and of the cycle work
  --allocator A      thp (default): the cases run with GLIBC_TUNABLES=glibc.malloc.hugetlb=1,
                     so that malloc backs large arrays with transparent huge pages;
                     default: glibc's default allocator (every run first-touches 4 KiB pages)
  --help             this text
)";

/// What --allocator thp adds to the children's GLIBC_TUNABLES: malloc asks for transparent huge
/// pages (madvise) on the memory it maps. On the project machine, a virtual machine, the first
/// touch of a 4 KiB page costs about 15 µs, so a 20 MiB product would spend some 75 ms in page
/// faults on every run with the default allocator; with huge pages it is 512 times fewer faults.
/// The library's own hint (automata/src/memory_hints.hpp) covers only arrays of 8 MiB and more.
constexpr std::string_view kThpTunable = "glibc.malloc.hugetlb=1";

/// The cost model `length` is measured up to this many (nominal) triangles.
constexpr double kLengthUpTo = 1e5;
/// P_MAS_TG (Python, networkx) on the 100 × 100 grid, coverage task, 160,000 product states,
/// as measured by the P_MAS_TG authors' setup on an earlier project machine (not rerun here).
constexpr double kPmasTgSeconds = 19;

struct Task {
  std::string_view name;
  std::string_view formula;
};

// Regions a, b, c, d never contain the start point in these worlds, so the avoided region c is
// never violated at x0 and every task is satisfiable.
constexpr std::array kTasks = {
    Task{"coverage", "F a & F b & F c & F d"},
    Task{"recurrence", "G F a & G F b & G F c"},
    Task{"sequencing", "F(a & F(b & F(c & F d)))"},
    Task{"avoidance", "F a & F b & G !c"},
    Task{"patrol", "G F a & G F b & G !c"},
};

enum class WorldKind { Grid, Random };

/// One world size: the grid side n (2n² triangles), or the random world's target triangle count.
struct WorldSize {
  WorldKind world;
  std::size_t parameter;
  double nominal;  ///< the triangle count the size stands for (for --max-triangles)
};

// n = 71 gives 10,082 triangles, the size of P_MAS_TG's 100 × 100 grid of 10,000 cells (and
// 160,000 product states with the 16-state automaton); n = 100 is our literal 100 × 100 grid
// (20,000 triangles); n = 708 gives 1,002,528 triangles.
constexpr std::array kGridSizes = {
    WorldSize{WorldKind::Grid, 7, 1e2},     WorldSize{WorldKind::Grid, 22, 1e3},
    WorldSize{WorldKind::Grid, 71, 1e4},    WorldSize{WorldKind::Grid, 100, 2e4},
    WorldSize{WorldKind::Grid, 224, 1e5},   WorldSize{WorldKind::Grid, 708, 1e6},
};
constexpr std::array kRandomSizes = {
    WorldSize{WorldKind::Random, 100, 1e2},     WorldSize{WorldKind::Random, 1000, 1e3},
    WorldSize{WorldKind::Random, 10000, 1e4},   WorldSize{WorldKind::Random, 100000, 1e5},
    WorldSize{WorldKind::Random, 1000000, 1e6},
};

const char* world_name(WorldKind w) { return w == WorldKind::Grid ? "grid" : "random"; }
const char* cost_name(pl::CostModel c) { return c == pl::CostModel::Hops ? "hops" : "length"; }

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// ---------------------------------------------------------------------------------------------
// Worlds.

/// Uniform in [0, 1) from the top 53 bits (the same numbers on every platform, as make_world).
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

 private:
  std::mt19937_64 engine_;
};

struct Box {
  double x0, y0, x1, y1;
  bool clear_of(const Box& o, double gap) const {
    return x1 + gap <= o.x0 || o.x1 + gap <= x0 || y1 + gap <= o.y0 || o.y1 + gap <= y0;
  }
  ab::Polygon polygon() const { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }
};

/// The random world (seed 1, the same at every size): a 100 × 80 rectangle, four 8 × 8 square
/// regions a, b, c, d, the start point and six rectangular obstacles of sides 5 … 15, all at
/// least 3 apart and 2 from the boundary, so that the free space is connected and every region
/// lies wholly in it.
ab::Workspace random_workspace() {
  constexpr double kWidth = 100, kHeight = 80, kGap = 3, kEdge = 2;
  Random random(1);
  std::vector<Box> taken;
  const auto place = [&](double w, double h, const char* what) {
    for (int attempt = 0; attempt < 10000; ++attempt) {
      const double x = random.uniform(kEdge, kWidth - kEdge - w);
      const double y = random.uniform(kEdge, kHeight - kEdge - h);
      const Box box{x, y, x + w, y + h};
      if (std::all_of(taken.begin(), taken.end(), [&](const Box& o) { return box.clear_of(o, kGap); })) {
        taken.push_back(box);
        return box;
      }
    }
    throw std::runtime_error(std::string("bench_plan: no room for ") + what);
  };
  ab::Workspace w;
  w.name = "bench_plan random";
  w.boundary = Box{0, 0, kWidth, kHeight}.polygon();
  for (const char* name : {"a", "b", "c", "d"}) {
    ab::Region r;
    r.name = name;
    r.polygon = place(8, 8, "a region").polygon();
    w.regions.push_back(r);
  }
  const Box start = place(0, 0, "the start point");
  w.initial = ab::Point(start.x0, start.y0);
  for (int k = 0; k < 6; ++k) w.holes.push_back(place(random.uniform(5, 15), random.uniform(5, 15), "an obstacle").polygon());
  return ab::make_workspace(w, "bench_plan random world");
}

/// The random world triangulated to about `target` triangles. Rule of thumb (make_world):
/// triangles ≈ k · free area / max_area with k ≈ 1.25; k is calibrated on a 2 · 10^4-triangle
/// probe for large targets, then one correction is made if the count is more than 5% off.
ab::Triangulation random_world(double target, ab::Point& start) {
  const ab::Workspace w = random_workspace();
  start = *w.initial;
  const double free_area = ab::free_space_area(w);
  const auto mesh = [&](double max_area) {
    ab::MeshOptions options;
    options.max_area = max_area;
    return ab::triangulate(w, options);
  };
  double k = 1.25;
  if (target > 2e4) {
    const double max_area = k * free_area / 2e4;
    k = static_cast<double>(mesh(max_area).num_triangles()) * max_area / free_area;
  }
  double max_area = k * free_area / target;
  ab::Triangulation t = mesh(max_area);
  const double ratio = static_cast<double>(t.num_triangles()) / target;
  if (std::abs(ratio - 1) > 0.05) {
    ab::Triangulation again = mesh(max_area * ratio);
    if (std::abs(static_cast<double>(again.num_triangles()) / target - 1) < std::abs(ratio - 1)) t = std::move(again);
  }
  return t;
}

// ---------------------------------------------------------------------------------------------
// One case, measured in the child process.

struct Measured {
  std::size_t triangles = 0, buchi_states = 0, product_states = 0, product_edges = 0, product_bytes = 0;
  double system_s = 0, product_s = 0, search_s = 0, planner_s = 0;
  double first_s = 0;  ///< product + search of the first run alone (no cache or allocator warmed)
  bool satisfiable = false;
  bool lasso_ok = false;  ///< is_accepting_product_lasso holds and the Planner's cost agrees
  double cost = 0;
  std::size_t runs = 0;
  std::size_t cycle_work = 0;  ///< automata::Policy::cycle_work (the same in every run)
  bool proven = true;  ///< automata::Policy::optimal_from_initial
  /// Set when the search stopped at a limit (automata::SearchLimit): the product figures and
  /// its time are measured, the search's are not.
  std::string search_limit;
  double product_plus_search() const { return product_s + search_s; }
  double total() const { return system_s + product_s + search_s; }
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : (v[m - 1] + v[m]) / 2;
}

/// Whether to run the pipeline again, after `done` repeats that took `spent` seconds, given the
/// first run: never from 1 s on (the first is then the measurement: at that size the work
/// dwarfs the first touch of the memory); else at least five repeats (the machine is shared:
/// one run can be caught by a neighbour's burst) and then until about 0.3 s are spent, at most
/// 31. The first run is reported on its own.
bool repeat_again(double first_seconds, std::size_t done, double spent) {
  if (first_seconds >= 1) return false;
  return done < 5 || (done < 31 && spent < 0.3);
}

struct PipelineRun {
  double system_s, product_s, search_s;
};

/// The planning pipeline by its parts: D' (planning_system), the product, then the search —
/// Tarjan's SCCs, the feedback policy and the optimal lasso.
PipelineRun run_pipeline(const ab::Triangulation& t, const au::Buchi& b, const ab::Point& x0, pl::CostModel cost,
                         const au::SearchOptions& options, Measured* first) {
  const auto start = std::chrono::steady_clock::now();
  const au::LetteredSystem d = pl::planning_system(t, b, x0, cost);
  const double system_s = seconds_since(start);
  const auto product_start = std::chrono::steady_clock::now();
  const au::Product a = au::build_product(d, b);
  const double product_s = seconds_since(product_start);
  if (first != nullptr) {
    first->product_states = a.num_states();
    first->product_edges = a.num_edges();
    first->product_bytes = a.memory_bytes();
  }
  const auto search_start = std::chrono::steady_clock::now();
  std::optional<au::Policy> policy;
  try {
    // As the Planner does: Tarjan only when some accepting state does not halt.
    if (au::needs_sccs(a)) {
      policy = au::feedback_policy(a, d, au::strongly_connected_components(a.graph), options);
    } else {
      policy = au::halting_policy(a, d, options);
    }
  } catch (const au::SearchLimit& e) {
    if (first != nullptr) first->search_limit = e.what();
    return {system_s, product_s, seconds_since(search_start)};
  }
  const std::optional<au::ProductLasso> lasso = au::best_lasso(a, d, *policy, options);
  const double search_s = seconds_since(search_start);
  if (first != nullptr) {
    first->cycle_work = policy->cycle_work;
    first->proven = policy->optimal_from_initial;
    first->satisfiable = lasso.has_value();
    first->cost = lasso ? lasso->cost : std::numeric_limits<double>::infinity();
    first->lasso_ok = !lasso || au::is_accepting_product_lasso(a, *lasso);
  }
  return {system_s, product_s, search_s};
}

Measured measure(WorldKind world, std::size_t parameter, const Task& task, pl::CostModel cost,
                 const au::SearchOptions& search) {
  ab::Point x0 = ab::Point::Zero();
  const ab::Triangulation t = world == WorldKind::Grid ? tlmp::bench::grid_world(parameter, x0) : random_world(static_cast<double>(parameter), x0);
  // The tasks assume x0 lies in no region (G !c would be violated at once, F a met at once).
  const ab::Location x0_location = t.locate(x0);
  if (!x0_location.triangle || !t.label_names(*x0_location.triangle).empty())
    throw std::logic_error("the start point of the world is outside the free space or in a region");
  const tlmp::logic::Formula phi = tlmp::logic::parse_formula_or_throw(task.formula);
  const au::Buchi b = au::translate(phi, pl::translate_options_for(t, phi));

  Measured m;
  m.triangles = t.num_triangles();
  m.buchi_states = b.num_states();
  const PipelineRun first = run_pipeline(t, b, x0, cost, search, &m);
  if (!m.search_limit.empty()) {
    m.system_s = first.system_s;
    m.product_s = first.product_s;
    m.search_s = first.search_s;  // until the limit stopped it
    m.runs = 1;
    return m;
  }
  m.first_s = first.product_s + first.search_s;
  // The medians are over the repeated runs; the first one, which also first-touches the
  // allocator's memory and the caches, stands for itself in `first ms`.
  std::vector<PipelineRun> runs;
  const double first_total = first.system_s + first.product_s + first.search_s;
  for (double spent = 0; repeat_again(first_total, runs.size(), spent);) {
    runs.push_back(run_pipeline(t, b, x0, cost, search, nullptr));
    spent += runs.back().system_s + runs.back().product_s + runs.back().search_s;
  }
  if (runs.empty()) runs.push_back(first);
  m.runs = runs.size();
  const auto column = [&](double PipelineRun::*field) {
    std::vector<double> v;
    for (const PipelineRun& r : runs) v.push_back(r.*field);
    return median(v);
  };
  m.system_s = column(&PipelineRun::system_s);
  m.product_s = column(&PipelineRun::product_s);
  m.search_s = column(&PipelineRun::search_s);

  // The same work through the public entry point, end to end, as a user of the API sees it.
  pl::PlanOptions options;
  options.cost = cost;
  options.threads = search.threads;
  options.max_cycle_work = search.max_cycle_work;
  options.optimal = search.optimal;
  std::vector<double> planner_runs;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto start = std::chrono::steady_clock::now();
    const pl::Planner planner(t, b, x0, options);
    planner_runs.push_back(seconds_since(start));
    const pl::Plan& plan = planner.plan();
    if (k == 0 && (plan.satisfiable != m.satisfiable ||
                   (m.satisfiable && std::abs(plan.cost - m.cost) > 1e-9 * std::max(1.0, std::abs(m.cost)))))
      m.lasso_ok = false;
  }
  m.planner_s = median(planner_runs);
  return m;
}

/// The child's side of the protocol: one line of numbers on the pipe.
std::string serialise(const Measured& m) {
  std::ostringstream out;
  out.precision(17);
  out << m.triangles << ' ' << m.buchi_states << ' ' << m.product_states << ' ' << m.product_edges << ' '
      << m.product_bytes << ' ' << m.system_s << ' ' << m.product_s << ' ' << m.search_s << ' ' << m.planner_s << ' '
      << m.satisfiable << ' ' << m.lasso_ok << ' ' << (m.satisfiable ? m.cost : -1.0) << ' ' << m.runs << ' '
      << m.first_s << ' ' << m.cycle_work << ' ' << m.proven << ' ' << m.search_limit << '\n';
  return out.str();
}

std::optional<Measured> deserialise(const std::string& text) {
  std::istringstream in(text);
  Measured m;
  in >> m.triangles >> m.buchi_states >> m.product_states >> m.product_edges >> m.product_bytes >> m.system_s >>
      m.product_s >> m.search_s >> m.planner_s >> m.satisfiable >> m.lasso_ok >> m.cost >> m.runs >> m.first_s >> m.cycle_work >> m.proven;
  if (!in) return std::nullopt;
  std::getline(in >> std::ws, m.search_limit);
  return m;
}

int child_main(const std::vector<std::string>& args) {
  // --child FD WORLD PARAMETER TASK COST TIMEOUT THREADS MAX_CYCLE_WORK OPTIMAL
  if (args.size() != 10) {
    std::fprintf(stderr, "bench_plan: bad --child arguments\n");
    return 2;
  }
  const int fd = std::atoi(args[1].c_str());
  alarm(static_cast<unsigned>(std::atoi(args[6].c_str())));  // SIGALRM ends a case that hangs
  try {
    const WorldKind world = args[2] == "grid" ? WorldKind::Grid : WorldKind::Random;
    const std::size_t parameter = std::strtoull(args[3].c_str(), nullptr, 10);
    const auto task = std::find_if(kTasks.begin(), kTasks.end(), [&](const Task& t) { return t.name == args[4]; });
    if (task == kTasks.end()) throw std::invalid_argument("unknown task " + args[4]);
    const pl::CostModel cost = args[5] == "hops" ? pl::CostModel::Hops : pl::CostModel::Length;
    au::SearchOptions search;
    search.threads = static_cast<unsigned>(std::strtoul(args[7].c_str(), nullptr, 10));
    search.max_cycle_work = std::strtoull(args[8].c_str(), nullptr, 10);
    search.optimal = args[9] == "1";
    const std::string line = serialise(measure(world, parameter, *task, cost, search));
    if (write(fd, line.data(), line.size()) != static_cast<ssize_t>(line.size())) return 1;
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_plan: %s %s %s %s: %s\n", args[2].c_str(), args[3].c_str(), args[4].c_str(),
                 args[5].c_str(), e.what());
    return 1;
  }
}

// ---------------------------------------------------------------------------------------------
// The driver.

struct Outcome {
  std::optional<Measured> measured;
  double peak_mib = 0;
  std::string failure;  ///< why there is no measurement
};

/// Runs one case in a fresh process (fork, then exec of this program with --child) and reads
/// its line back through a pipe; the child's peak resident set comes from wait4.
Outcome run_isolated(const WorldSize& size, const Task& task, pl::CostModel cost, unsigned timeout,
                     bool huge_pages, const au::SearchOptions& search) {
  Outcome outcome;
  int fd[2];
  if (pipe(fd) != 0) {
    outcome.failure = "pipe failed";
    return outcome;
  }
  std::fflush(stdout);
  const pid_t child = fork();
  if (child == 0) {
    close(fd[0]);
    const std::string fd_text = std::to_string(fd[1]), parameter = std::to_string(size.parameter),
                      timeout_text = std::to_string(timeout), threads_text = std::to_string(search.threads),
                      work_text = std::to_string(search.max_cycle_work);
    const char* argv[] = {"bench_plan", "--child", fd_text.c_str(), world_name(size.world), parameter.c_str(),
                          task.name.data(), cost_name(cost), timeout_text.c_str(), threads_text.c_str(),
                          work_text.c_str(), search.optimal ? "1" : "0", nullptr};
    if (huge_pages) {
      const char* tunables = std::getenv("GLIBC_TUNABLES");
      std::string value(kThpTunable);
      if (tunables != nullptr && *tunables != '\0') value = std::string(tunables) + ":" + value;
      setenv("GLIBC_TUNABLES", value.c_str(), 1);
    }
    execv("/proc/self/exe", const_cast<char* const*>(argv));
    _exit(127);
  }
  close(fd[1]);
  if (child < 0) {
    close(fd[0]);
    outcome.failure = "fork failed";
    return outcome;
  }
  std::string text;
  char buffer[512];
  for (ssize_t got; (got = read(fd[0], buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<std::size_t>(got));
  close(fd[0]);
  int status = 0;
  rusage usage{};
  wait4(child, &status, 0, &usage);
  outcome.peak_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;  // KiB on Linux
  if (WIFSIGNALED(status)) {
    outcome.failure = WTERMSIG(status) == SIGALRM ? "timeout (" + std::to_string(timeout) + " s)"
                                                  : "killed by signal " + std::to_string(WTERMSIG(status));
  } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    outcome.failure = "failed (see stderr)";
  } else if (!(outcome.measured = deserialise(text))) {
    outcome.failure = "no result";
  }
  return outcome;
}

struct Settings {
  double max_triangles = 1e6;
  std::vector<const Task*> tasks;
  std::vector<WorldKind> worlds{WorldKind::Grid, WorldKind::Random};
  bool length = true;
  double length_up_to = kLengthUpTo;  ///< --length-up-to
  unsigned timeout = 600;
  std::optional<std::string> csv;
  bool huge_pages = true;  ///< --allocator thp
  au::SearchOptions search;  ///< --threads, --max-cycle-work, --optimal (the default β)
  bool compare_optimal = false;
};

std::vector<std::string> split(std::string_view list) {
  std::vector<std::string> out;
  for (std::size_t start = 0; start <= list.size();) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    out.emplace_back(list.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

[[noreturn]] void usage_error(const std::string& message) {
  std::fprintf(stderr, "bench_plan: error: %s (see --help)\n", message.c_str());
  std::exit(2);
}

/// A whole number in [low, high] given to `flag`.
std::size_t parse_count(std::string_view flag, std::string_view text, std::size_t low, std::size_t high) {
  std::size_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value < low || value > high)
    usage_error(std::string(flag) + ": expected a whole number from " + std::to_string(low) + " to " +
                std::to_string(high) + ", not '" + std::string(text) + "'");
  return value;
}

double parse_positive(std::string_view flag, std::string_view text) {
  double value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !(value > 0))
    usage_error(std::string(flag) + ": not a positive number: " + std::string(text));
  return value;
}

Settings parse_settings(const std::vector<std::string>& args) {
  Settings s;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& flag = args[i];
    const auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) usage_error(flag + " needs a value");
      return args[++i];
    };
    if (flag == "--help") {
      std::fputs(kUsage.data(), stdout);
      std::exit(0);
    } else if (flag == "--quick") {
      s.max_triangles = 1e4;
    } else if (flag == "--max-triangles") {
      s.max_triangles = parse_positive(flag, value());
    } else if (flag == "--length-up-to") {
      s.length_up_to = parse_positive(flag, value());
    } else if (flag == "--no-length") {
      s.length = false;
    } else if (flag == "--csv") {
      s.csv = value();
    } else if (flag == "--timeout") {
      s.timeout = static_cast<unsigned>(parse_positive(flag, value()));
    } else if (flag == "--threads") {
      s.search.threads = static_cast<unsigned>(parse_count(flag, value(), 0, 1024));
    } else if (flag == "--max-cycle-work") {
      s.search.max_cycle_work = parse_count(flag, value(), 1, std::numeric_limits<std::size_t>::max());
    } else if (flag == "--optimal") {
      s.search.optimal = true;
    } else if (flag == "--compare-optimal") {
      s.compare_optimal = true;
    } else if (flag == "--allocator") {
      const std::string& name = value();
      if (name == "thp") s.huge_pages = true;
      else if (name == "default") s.huge_pages = false;
      else usage_error("--allocator: expected thp or default, not '" + name + "'");
    } else if (flag == "--tasks") {
      for (const std::string& name : split(value())) {
        const auto task = std::find_if(kTasks.begin(), kTasks.end(), [&](const Task& t) { return t.name == name; });
        if (task == kTasks.end()) usage_error("--tasks: unknown task '" + name + "'");
        s.tasks.push_back(&*task);
      }
    } else if (flag == "--worlds") {
      s.worlds.clear();
      for (const std::string& name : split(value())) {
        if (name == "grid") s.worlds.push_back(WorldKind::Grid);
        else if (name == "random") s.worlds.push_back(WorldKind::Random);
        else usage_error("--worlds: unknown world '" + name + "'");
      }
    } else {
      usage_error("unknown option " + flag);
    }
  }
  if (s.tasks.empty())
    for (const Task& t : kTasks) s.tasks.push_back(&t);
  return s;
}

/// The header's words for --threads and --max-cycle-work.
std::string search_label(const au::SearchOptions& search) {
  std::string label = search.threads == 0
                          ? "SearchOptions::threads = 0 (automatic; this machine has " +
                                std::to_string(std::thread::hardware_concurrency()) + " hardware threads)"
                          : std::to_string(search.threads) + (search.threads == 1 ? " thread" : " threads");
  return label + ", max_cycle_work " + std::to_string(search.max_cycle_work) +
         (search.optimal ? ", every accepting cycle searched (--optimal)" : "");
}

std::string world_label(const WorldSize& size) {
  if (size.world == WorldKind::Grid) return "grid " + std::to_string(size.parameter) + "×" + std::to_string(size.parameter);
  const int exponent = static_cast<int>(std::lround(std::log10(size.nominal)));
  return "random 10^" + std::to_string(exponent);
}

/// Milliseconds with three significant figures (at least one decimal below 100 ms).
std::string ms(double seconds) {
  const double v = seconds * 1e3;
  char buffer[32];
  if (v < 10) std::snprintf(buffer, sizeof buffer, "%.3f", v);
  else if (v < 100) std::snprintf(buffer, sizeof buffer, "%.2f", v);
  else if (v < 1000) std::snprintf(buffer, sizeof buffer, "%.1f", v);
  else std::snprintf(buffer, sizeof buffer, "%.0f", v);
  return buffer;
}

std::string fixed(double v, int decimals) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

/// The limit's message without its advice: "the cycle searches exceeded … edge relaxations".
std::string short_limit(const std::string& message) {
  std::string text = message.substr(0, message.find(" (at "));
  const std::string prefix = "product search: ";
  if (text.rfind(prefix, 0) == 0) text = text.substr(prefix.size());
  return text;
}

void print_table_header(const Task& task) {
  std::printf("\n### %.*s: `%.*s`\n\n", static_cast<int>(task.name.size()), task.name.data(),
              static_cast<int>(task.formula.size()), task.formula.data());
  std::printf("| world | cost | triangles | Büchi | product states | product edges | product MiB | D' ms | product ms "
              "| search ms | total ms | first ms | Planner ms | Mstates/s | peak MiB | runs | plan cost |\n");
  std::printf("|---|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n");
}

void print_row(const WorldSize& size, pl::CostModel cost, const Outcome& o) {
  if (!o.measured) {
    std::printf("| %s | %s | — | — | — | — | — | — | — | — | — | — | — | — | %s | — | %s |\n",
                world_label(size).c_str(), cost_name(cost), fixed(o.peak_mib, 1).c_str(), o.failure.c_str());
    std::fflush(stdout);
    return;
  }
  const Measured& m = *o.measured;
  if (!m.search_limit.empty()) {
    // What was measured before the search gave up; the message names the limit.
    std::printf("| %s | %s | %zu | %zu | %zu | %zu | %s | %s | %s | > %s | — | — | — | — | %s | 1 | search limit: %s |\n",
                world_label(size).c_str(), cost_name(cost), m.triangles, m.buchi_states, m.product_states,
                m.product_edges, fixed(static_cast<double>(m.product_bytes) / (1 << 20), 1).c_str(),
                ms(m.system_s).c_str(), ms(m.product_s).c_str(), ms(m.search_s).c_str(), fixed(o.peak_mib, 1).c_str(),
                short_limit(m.search_limit).c_str());
    std::fflush(stdout);
    return;
  }
  std::string plan_cost = !m.satisfiable ? "unsatisfiable"
                          : cost == pl::CostModel::Hops ? fixed(m.cost, 0)
                                                        : fixed(m.cost, 2);
  if (!m.lasso_ok) plan_cost += " (!)";
  std::printf("| %s | %s | %zu | %zu | %zu | %zu | %s | %s | %s | %s | %s | %s | %s | %s | %s | %zu | %s |\n",
              world_label(size).c_str(), cost_name(cost), m.triangles, m.buchi_states, m.product_states,
              m.product_edges, fixed(static_cast<double>(m.product_bytes) / (1 << 20), 1).c_str(),
              ms(m.system_s).c_str(), ms(m.product_s).c_str(), ms(m.search_s).c_str(), ms(m.total()).c_str(),
              ms(m.first_s).c_str(), ms(m.planner_s).c_str(), fixed(static_cast<double>(m.product_states) / m.total() / 1e6, 1).c_str(),
              fixed(o.peak_mib, 1).c_str(), m.runs, plan_cost.c_str());
  std::fflush(stdout);
}

// ---------------------------------------------------------------------------------------------
// The --csv file: tidy data for experiments/run-all and plot.

/// The case's outcome in one word: ok, unsatisfiable, check_failed (a lasso
/// is_accepting_product_lasso rejects, or a Planner cost that differs), search_limit, timeout
/// or failed (the child died or gave no result).
std::string csv_status(const Outcome& o) {
  if (!o.measured) return o.failure.rfind("timeout", 0) == 0 ? "timeout" : "failed";
  const Measured& m = *o.measured;
  if (!m.search_limit.empty()) return "search_limit";
  if (!m.lasso_ok) return "check_failed";
  return m.satisfiable ? "ok" : "unsatisfiable";
}

/// One CSV row per case. A search stopped at its limit has its product figures and no search
/// or total time (the time until the limit is a lower bound, in the Markdown table only).
void write_csv_row(CsvFile& csv, const WorldSize& size, const Task& task, pl::CostModel cost, const Outcome& o) {
  std::vector<std::string> row{world_name(size.world), csv_number(size.nominal)};
  const Measured* m = o.measured ? &*o.measured : nullptr;
  const auto count = [&](std::size_t Measured::*field) { return m != nullptr ? std::to_string(m->*field) : ""; };
  const bool searched = m != nullptr && m->search_limit.empty();
  row.insert(row.end(), {count(&Measured::triangles), std::string(task.name), cost_name(cost),
                         count(&Measured::buchi_states), count(&Measured::product_states),
                         count(&Measured::product_edges), m != nullptr ? csv_number(m->product_s) : "",
                         searched ? csv_number(m->search_s) : "", searched ? csv_number(m->total()) : "",
                         csv_number(o.peak_mib), csv_status(o), searched ? csv_number(m->first_s) : "",
                         searched ? count(&Measured::cycle_work) : ""});
  csv.row(row);
}

using Key = std::tuple<WorldKind, std::size_t, std::string_view, pl::CostModel>;

/// The growth of the pipeline's time with the product: per task, world and cost model, the
/// least-squares slope k of log(total time) against log(product states) over the cases of at
/// least 10^3 nominal triangles that planned (below that, fixed costs dominate): time ∝ states^k.
void print_growth(const std::map<Key, Outcome>& results) {
  struct Series {
    std::vector<double> x, y;
  };
  std::map<std::tuple<std::string_view, WorldKind, pl::CostModel>, Series> series;
  for (const auto& [key, outcome] : results) {
    const auto& [world, parameter, task, cost] = key;
    const bool large = world == WorldKind::Grid ? parameter >= 22 : parameter >= 1000;
    if (!large || !outcome.measured || !outcome.measured->search_limit.empty() || !outcome.measured->satisfiable) continue;
    Series& s = series[{task, world, cost}];
    s.x.push_back(std::log(static_cast<double>(outcome.measured->product_states)));
    s.y.push_back(std::log(outcome.measured->total()));
  }
  if (series.empty()) return;
  std::printf("\n### Growth: total time ∝ (product states)^k, sizes from 10^3 triangles\n\n");
  std::printf("| task | world | cost | sizes | product states | k |\n|---|---|---|--:|---|--:|\n");
  for (const auto& [key, s] : series) {
    const auto& [task, world, cost] = key;
    if (s.x.size() < 3) continue;
    const double n = static_cast<double>(s.x.size());
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      mx += s.x[i] / n;
      my += s.y[i] / n;
    }
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      sxy += (s.x[i] - mx) * (s.y[i] - my);
      sxx += (s.x[i] - mx) * (s.x[i] - mx);
    }
    const auto [lo, hi] = std::minmax_element(s.x.begin(), s.x.end());
    std::printf("| %.*s | %s | %s | %zu | %.0f … %.0f | %.2f |\n", static_cast<int>(task.size()), task.data(),
                world_name(world), cost_name(cost), s.x.size(), std::exp(*lo), std::exp(*hi), sxy / sxx);
  }
  std::fflush(stdout);
}

/// One case run in the default mode and with SearchOptions::optimal (--compare-optimal).
struct Comparison {
  const Task* task;
  WorldSize size;
  pl::CostModel cost;
  Measured fast;
  Outcome exact;
};

/// The default mode's plan cost against the optimum: per case the costs, their ratio, whether
/// the default proved its plan optimal, and both cycle works and search times; then per task
/// the median and the largest ratio over the cases where the exact search finished.
void print_comparisons(const std::vector<Comparison>& comparisons) {
  if (comparisons.empty()) return;
  std::printf("\n### The default search against --optimal (every accepting cycle searched)\n\n");
  std::printf("| task | world | cost | product states | default cost | optimal cost | ratio | proven | "
              "default cycle work | optimal cycle work | default search ms | optimal search ms |\n");
  std::printf("|---|---|---|--:|--:|--:|--:|---|--:|--:|--:|--:|\n");
  std::map<std::string_view, std::vector<double>> ratios;
  for (const Comparison& c : comparisons) {
    const Measured& f = c.fast;
    const int decimals = c.cost == pl::CostModel::Hops ? 0 : 2;
    std::string optimal = "—", ratio = "—", work = "—", search = "—";
    if (!c.exact.measured) {
      optimal = c.exact.failure;
    } else if (!c.exact.measured->search_limit.empty()) {
      optimal = "search limit";
      search = "> " + ms(c.exact.measured->search_s);
    } else if (c.exact.measured->satisfiable && f.satisfiable) {
      const Measured& e = *c.exact.measured;
      optimal = fixed(e.cost, decimals);
      const double r = e.cost > 0 ? f.cost / e.cost : 1.0;
      ratio = fixed(r, 4);
      work = std::to_string(e.cycle_work);
      search = ms(e.search_s);
      ratios[c.task->name].push_back(r);
    }
    std::printf("| %.*s | %s | %s | %zu | %s | %s | %s | %s | %zu | %s | %s | %s |\n",
                static_cast<int>(c.task->name.size()), c.task->name.data(), world_label(c.size).c_str(),
                cost_name(c.cost), f.product_states, fixed(f.cost, decimals).c_str(), optimal.c_str(),
                ratio.c_str(), f.proven ? "yes" : "no", f.cycle_work, work.c_str(), ms(f.search_s).c_str(),
                search.c_str());
  }
  std::printf("\n");
  for (const auto& [task, r] : ratios) {
    std::printf("- %.*s: default / optimal cost over %zu cases: median %.4f, largest %.4f.\n",
                static_cast<int>(task.size()), task.data(), r.size(), median(r),
                *std::max_element(r.begin(), r.end()));
  }
  std::fflush(stdout);
}

void print_summary(const std::map<Key, Outcome>& results) {
  const auto find = [&](WorldKind w, std::size_t parameter) -> const Measured* {
    const auto it = results.find({w, parameter, "coverage", pl::CostModel::Hops});
    return it == results.end() || !it->second.measured || !it->second.measured->search_limit.empty()
               ? nullptr
               : &*it->second.measured;
  };
  const auto peak = [&](WorldKind w, std::size_t parameter) {
    return results.at({w, parameter, "coverage", pl::CostModel::Hops}).peak_mib;
  };
  std::printf("\n### Targets (coverage `F a & F b & F c & F d`, cost hops)\n\n");
  if (const Measured* m = find(WorldKind::Grid, 100)) {
    std::printf("- 100 × 100 grid (%zu triangles, %zu Büchi states, %zu product states): product + search %s ms "
                "(median of %zu runs; target < 20 ms: %s); with D' %s ms, Planner end to end %s ms; the first run "
                "alone %s ms.\n",
                m->triangles, m->buchi_states, m->product_states, ms(m->product_plus_search()).c_str(), m->runs,
                m->product_plus_search() < 0.020 ? "met" : "MISSED", ms(m->total()).c_str(), ms(m->planner_s).c_str(),
                ms(m->first_s).c_str());
  } else {
    std::printf("- 100 × 100 grid: not measured (raise --max-triangles to 20000).\n");
  }
  if (const Measured* m = find(WorldKind::Grid, 71)) {
    std::printf("- P_MAS_TG's 100 × 100 grid has 10,000 cells, 160,000 product states: the same size here is the "
                "71 × 71 grid (%zu triangles, %zu product states), product + search %s ms, Planner %s ms — "
                "%.0f× faster than P_MAS_TG's %.0f s (measured earlier, not rerun: P_MAS_TG is no Debian package).\n",
                m->triangles, m->product_states, ms(m->product_plus_search()).c_str(), ms(m->planner_s).c_str(),
                kPmasTgSeconds / m->planner_s, kPmasTgSeconds);
  }
  bool any_million = false;
  for (const auto& [world, parameter] : {std::pair{WorldKind::Grid, std::size_t{708}}, std::pair{WorldKind::Random, std::size_t{1000000}}}) {
    const Measured* m = find(world, parameter);
    if (m == nullptr) continue;
    any_million = true;
    const double seconds = std::max(m->total(), m->planner_s);
    const double mib = peak(world, parameter);
    std::printf("- 10^6 triangles (%s, %zu triangles) × %zu-state automaton, %zu product states: product + search "
                "%.2f s, Planner %.2f s, peak %.0f MiB of the whole process (target < 10 s and < 2 GB: %s).\n",
                world == WorldKind::Grid ? "grid 708 × 708" : "random world", m->triangles, m->buchi_states,
                m->product_states, m->product_plus_search(), m->planner_s, mib,
                seconds < 10 && mib < 2048 ? "met" : "MISSED");
  }
  if (!any_million) std::printf("- 10^6 triangles: not measured (raise --max-triangles to 1000000).\n");
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && args[0] == "--child") return child_main(args);
  const Settings settings = parse_settings(args);
  std::optional<CsvFile> csv;
  try {
    csv = tlmp::bench::open_csv(settings.csv, {"world", "size", "triangles", "task", "cost", "buchi_states",
                                               "product_states", "product_edges", "seconds_product",
                                               "seconds_search", "seconds_total", "peak_mb", "status",
                                               "seconds_first", "cycle_work"});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_plan: error: %s\n", e.what());
    return 2;
  }

  std::printf("bench_plan: times are medians over `runs` runs after the first (5-31 runs, about 0.3 s, when "
              "the first takes under 1 s; else the first run only); first = product + search of the first run "
              "alone; Mstates/s = product states / total; peak = ru_maxrss of the case's own process; "
              "allocator: %s; cycle searches: %s.\n",
              settings.huge_pages ? "glibc with transparent huge pages (GLIBC_TUNABLES=glibc.malloc.hugetlb=1)"
                                  : "glibc's default",
              search_label(settings.search).c_str());
  std::map<Key, Outcome> results;
  std::vector<Comparison> comparisons;
  for (const Task* task : settings.tasks) {
    print_table_header(*task);
    for (const WorldKind world : settings.worlds) {
      const auto sizes = world == WorldKind::Grid ? std::vector<WorldSize>(kGridSizes.begin(), kGridSizes.end())
                                                  : std::vector<WorldSize>(kRandomSizes.begin(), kRandomSizes.end());
      for (const WorldSize& size : sizes) {
        if (size.nominal > settings.max_triangles) continue;
        for (const pl::CostModel cost : {pl::CostModel::Hops, pl::CostModel::Length}) {
          if (cost == pl::CostModel::Length && (!settings.length || size.nominal > settings.length_up_to)) continue;
          Outcome outcome = run_isolated(size, *task, cost, settings.timeout, settings.huge_pages, settings.search);
          print_row(size, cost, outcome);
          if (csv) {
            try {
              write_csv_row(*csv, size, *task, cost, outcome);
            } catch (const std::exception& e) {
              std::fprintf(stderr, "bench_plan: error: %s\n", e.what());
              return 2;
            }
          }
          if (settings.compare_optimal && !settings.search.optimal && outcome.measured &&
              outcome.measured->search_limit.empty() && outcome.measured->cycle_work > 0) {
            au::SearchOptions exact = settings.search;
            exact.optimal = true;
            comparisons.push_back({task, size, cost, *outcome.measured,
                                   run_isolated(size, *task, cost, settings.timeout, settings.huge_pages, exact)});
          }
          results.emplace(Key{world, size.parameter, task->name, cost}, std::move(outcome));
        }
      }
    }
  }
  if (std::find_if(settings.tasks.begin(), settings.tasks.end(), [](const Task* t) { return t->name == "coverage"; }) !=
      settings.tasks.end())
    print_summary(results);
  print_growth(results);
  print_comparisons(comparisons);
  return 0;
}
