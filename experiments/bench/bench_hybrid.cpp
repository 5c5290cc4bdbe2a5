// Hybrid-module benchmark: simulated crossings per second of the closed loop, and replanning
// latency through the feedback policy against a fresh search, on a world (the paper's Example 1
// by default) and on the same world refined to about 10^5 triangles. Prints Markdown tables;
// --csv also writes one CSV row per world for experiments/run-all and plot.
//   bench_hybrid [--world PATH] [--formula F] [--triangles N] [--replans K] [--quick] [--csv FILE]
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <iostream>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/hybrid/supervisor.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/planning/plan.hpp"
#include "tlmp/planning/task.hpp"

#include "csv.hpp"
#include "support/driver_options.hpp"

namespace {

namespace ab = tlmp::abstraction;
namespace hy = tlmp::hybrid;
namespace pl = tlmp::planning;
using Clock = std::chrono::steady_clock;
using tlmp::bench::csv_number;
using tlmp::bench::csv_text;
using tlmp::bench::CsvFile;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

constexpr std::string_view kUsage = R"(usage: bench_hybrid [options]
  --world PATH     the world (default: experiments/worlds/example1.json)
  --formula F      the specification (default: F area1 & F area2 & F area3 & F area4)
  --triangles N    triangles of the refined world (default 100000)
  --replans K      random points probed for replanning (default 200)
  --quick          CI smoke run (a few seconds): --triangles 10000 --replans 50 unless given
  --csv FILE       also write one CSV row per world: world,triangles,crossings_per_second,
                   next_step_ns,replan_policy_ms,replan_fresh_ms
  --help           this text
)";

constexpr std::size_t kQuickTriangles = 10'000;
constexpr std::size_t kQuickReplans = 50;

struct Options {
  std::string world = TLMP_WORLDS_DIR "/example1.json";
  std::string formula = "F area1 & F area2 & F area3 & F area4";
  std::size_t triangles = 100'000;
  std::size_t replans = 200;
  std::optional<std::string> csv;
};

constexpr tlmp::experiments::Usage kDriver{"bench_hybrid", kUsage};

std::size_t parse_count(const std::string& flag, const std::string& text) {
  return tlmp::experiments::count_option(kDriver, flag, text, 1, 100'000'000);
}

Options parse_options(int argc, char** argv) {
  Options o;
  bool quick = false;
  std::optional<std::size_t> triangles, replans;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) tlmp::experiments::usage_error(kDriver, arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--world") o.world = value();
    else if (arg == "--formula") o.formula = value();
    else if (arg == "--triangles") triangles = parse_count(arg, value());
    else if (arg == "--replans") replans = parse_count(arg, value());
    else if (arg == "--quick") quick = true;
    else if (arg == "--csv") o.csv = value();
    else if (arg == "--help") {
      std::cout << kUsage;
      std::exit(0);
    } else tlmp::experiments::usage_error(kDriver, "unknown option " + arg);
  }
  o.triangles = triangles.value_or(quick ? kQuickTriangles : o.triangles);
  o.replans = replans.value_or(quick ? kQuickReplans : o.replans);
  return o;
}

// ---------------------------------------------------------------------------------------------
// The --csv file: tidy data for experiments/run-all and plot.

/// The median as a CSV cell: empty (a missing value) when there are no samples.
std::string csv_median(const std::vector<double>& v) { return v.empty() ? "" : csv_number(median(v)); }

/// Points uniform by area over the triangulation (for replanning probes).
std::vector<ab::Point> random_points(const ab::Triangulation& t, std::size_t n, std::mt19937_64& rng) {
  std::vector<double> areas;
  for (const ab::Triangle& tri : t.triangles()) areas.push_back(tri.area);
  std::discrete_distribution<std::size_t> pick(areas.begin(), areas.end());
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<ab::Point> points;
  for (std::size_t i = 0; i < n; ++i) {
    const ab::Triangle& tri = t.triangles()[pick(rng)];
    double a = unit(rng), b = unit(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const ab::Point& v0 = t.vertices()[tri.vertex[0]];
    points.push_back(v0 + a * (t.vertices()[tri.vertex[1]] - v0) + b * (t.vertices()[tri.vertex[2]] - v0));
  }
  return points;
}

/// Product + search of a task (the Planner's part of Algorithm 1), in seconds.
double planner_seconds(const pl::Task& task) {
  return task.plan().stats.seconds_product + task.plan().stats.seconds_search;
}

void run_world(const std::string& name, const std::shared_ptr<const pl::Scene>& scene,
               tlmp::logic::Formula phi, std::size_t replans, CsvFile* csv) {
  const pl::Task task(scene, phi);
  const ab::Triangulation& t = task.triangulation();
  const tlmp::automata::Buchi& b = task.automaton();
  const pl::Planner& planner = task.planner();
  const ab::Point x0 = task.start();
  const double seconds_planner = planner_seconds(task);
  Clock::time_point start;

  // Crossings per second: event-driven closed loop with 3 teleports over 5 seeds.
  std::size_t crossings = 0;
  double seconds = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    hy::AdversaryOptions adversary;
    adversary.teleports = 3;
    adversary.seed = seed;
    const hy::ExecutionResult r = hy::run_closed_loop(t, b, planner, x0, {}, adversary);
    crossings += r.crossings;
    seconds += r.seconds;
  }
  // Replanning latency from random points with the automaton in an initial state's successor
  // on T(x)'s label: the policy (Planner::replan from a product state) against a fresh
  // Planner built from that point.
  std::mt19937_64 rng(42);
  std::vector<double> policy_ms, fresh_ms, lookup_ns;
  for (const ab::Point& x : random_points(t, replans, rng)) {
    const auto q = t.locate(x).triangle;
    if (!q) continue;
    const auto& a = planner.product();
    std::optional<tlmp::automata::StateId> s;
    for (std::uint32_t b_state = 0; b_state < a.buchi_states && !s; ++b_state) {
      const auto p = a.find(q->value(), tlmp::automata::StateId(b_state));
      if (p && planner.policy().can_accept(*p)) s = tlmp::automata::StateId(b_state);
    }
    if (!s) continue;
    start = Clock::now();
    const auto step = planner.next_step(*q, *s);
    lookup_ns.push_back(1e9 * seconds_since(start));
    if (!step) continue;
    start = Clock::now();
    const pl::Plan replanned = planner.replan(x, *s);
    policy_ms.push_back(1e3 * seconds_since(start));
    if (fresh_ms.size() < 20) {  // a fresh search costs a whole product: sample fewer
      pl::TaskOptions from_x;
      from_x.start = x;
      fresh_ms.push_back(1e3 * planner_seconds(pl::Task(scene, phi, from_x)));
    }
    if (!replanned.satisfiable) std::cerr << "bench_hybrid: a replan from a live state failed\n";
  }
  std::cout << "| " << name << " | " << t.num_triangles() << " | " << b.num_states() << " | "
            << planner.product().num_states() << " | " << 1e3 * seconds_planner << " | "
            << crossings << " | " << (seconds > 0 ? crossings / seconds : 0) << " | "
            << median(lookup_ns) << " | " << median(policy_ms) << " | " << median(fresh_ms)
            << " |\n";
  if (csv != nullptr) {
    const std::string per_second = seconds > 0 ? csv_number(static_cast<double>(crossings) / seconds) : "";
    csv->row({csv_text(name), std::to_string(t.num_triangles()), per_second, csv_median(lookup_ns),
              csv_median(policy_ms), csv_median(fresh_ms)});
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse_options(argc, argv);
    std::optional<CsvFile> csv = tlmp::bench::open_csv(
        o.csv, {"world", "triangles", "crossings_per_second", "next_step_ns", "replan_policy_ms", "replan_fresh_ms"});
    const tlmp::logic::Formula phi = tlmp::logic::parse_formula_or_throw(o.formula);
    const auto coarse = std::make_shared<const pl::Scene>(pl::load_scene(o.world));
    const std::string name = std::filesystem::path(o.world).stem().string();
    std::cout << "## Closed loop and replanning: " << tlmp::logic::to_string(phi) << " on " << o.world
              << "\n\n"
              << "Crossings per second: event-driven closed loop, K = 3 teleports, seeds 1..5. "
                 "Replanning: medians over random points of the free space (policy lookup "
                 "next_step, Planner::replan through the policy, a fresh product and search from "
                 "the point).\n\n"
              << "| world | triangles | Büchi states | product states | planner ms | crossings | "
                 "crossings/s | next_step ns | replan (policy) ms | fresh search ms |\n"
              << "|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n";
    run_world(name, coarse, phi, o.replans, csv ? &*csv : nullptr);
    // The same world refined: triangles ≈ 1.25 × free area / max_area (make_world's rule).
    double free_area = 0;
    for (const ab::Triangle& tri : coarse->triangulation.triangles()) free_area += tri.area;
    pl::MeshOverrides fine;
    fine.max_area = 1.25 * free_area / static_cast<double>(o.triangles);
    const auto refined = std::make_shared<const pl::Scene>(pl::make_scene(coarse->world, fine, o.world));
    run_world(name + " refined", refined, phi, o.replans, csv ? &*csv : nullptr);
  } catch (const std::exception& e) {
    std::cerr << "bench_hybrid: error: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
