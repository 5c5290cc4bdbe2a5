// bench_bgl: the hand-written graph algorithms of automata/ beside Boost.Graph's, run through
// the views of tlmp/automata/bgl.hpp on one product: the 100 × 100 grid (20,000 triangles,
// bench_plan's grid world) × the coverage automaton of F a & F b & F c & F d (hops model).
//
//   scc       Tarjan (strongly_connected_components)  vs  boost::strong_components
//   reach     reachable_from from the initial states  vs  boost::breadth_first_search
//   hops      halting_policy, unit costs (the level-by-level backward pass from the goals)
//             vs  boost::breadth_first_search from the goals on the reversed product
//   dijkstra  halting_policy, real edge costs (centroid distances; the heap backward pass)
//             vs  boost::dijkstra_shortest_paths from the goals on the reversed product
//
// BGL gets the reversed product and its weights prebuilt (outside the timing); the
// hand-written passes need none (the hops pass walks A backwards through D's and B's
// predecessors, the Dijkstra pass reverses A itself, inside the timing). Before timing, each pair
// is checked to give the same answer. Run (Release):
//   build/release/experiments/bench/bench_bgl [--out docs/results/bgl.md] [benchmark flags]
#include <benchmark/benchmark.h>

#include <boost/graph/breadth_first_search.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <boost/graph/strong_components.hpp>
#include <boost/graph/two_bit_color_map.hpp>
#include <boost/graph/visitors.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "grid_world.hpp"
#include "tlmp/automata/bgl.hpp"
#include "tlmp/automata/graph.hpp"
#include "tlmp/automata/product.hpp"
#include "tlmp/automata/product_search.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/planning/plan.hpp"

namespace {

namespace ab = tlmp::abstraction;
namespace au = tlmp::automata;
namespace bg = tlmp::automata::bgl;
namespace pl = tlmp::planning;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kGridSide = 100;
constexpr const char* kFormula = "F a & F b & F c & F d";

/// The product, its hops and real-cost systems, and what BGL gets prebuilt.
struct Setup {
  ab::Triangulation t;
  au::LetteredSystem hops;    ///< D' of the hops model (unit costs)
  au::LetteredSystem metric;  ///< the same D' with centroid distances as edge costs
  au::Product a;
  std::vector<std::uint32_t> initial;  ///< A's initial states, raw
  std::vector<std::uint32_t> goals;    ///< A's halting states (the goals of coverage)
  au::CsrGraph reversed;               ///< A reversed, for BGL
  std::vector<double> reversed_cost;   ///< the metric costs of `reversed`'s edges
};

/// A reversed into `reversed`, with `cost` (one per edge of A) carried along into
/// `reversed_cost`: what BGL's backward searches from the goals run on.
void reverse(const au::Product& a, const std::vector<double>& cost, au::CsrGraph& reversed,
             std::vector<double>& reversed_cost) {
  std::vector<std::uint32_t> count(a.num_states() + 1, 0);
  for (const std::uint32_t v : a.graph.targets) ++count[v + 1];
  for (std::size_t v = 1; v < count.size(); ++v) count[v] += count[v - 1];
  reversed.offsets = count;
  reversed.targets.resize(a.num_edges());
  reversed_cost.resize(a.num_edges());
  for (std::uint32_t u = 0; u < a.num_states(); ++u) {
    for (std::uint32_t e = a.graph.first_edge(u); e < a.graph.end_edge(u); ++e) {
      const std::uint32_t slot = count[a.graph.targets[e]]++;
      reversed.targets[slot] = u;
      reversed_cost[slot] = cost[e];
    }
  }
}

Setup make_setup() {
  ab::Point x0 = ab::Point::Zero();
  Setup s{tlmp::bench::grid_world(kGridSide, x0), {}, {}, {}, {}, {}, {}, {}};
  const auto phi = tlmp::logic::parse_formula_or_throw(kFormula);
  const au::Buchi b = au::translate(phi, pl::translate_options_for(s.t, phi));
  s.hops = pl::planning_system(s.t, b, x0, pl::CostModel::Hops);
  s.metric = s.hops;
  for (std::uint32_t q = 0; q < s.hops.graph.num_vertices(); ++q) {
    const ab::Point c = s.t.triangle(ab::TriangleId(q)).centroid;
    for (const std::uint32_t q2 : s.hops.graph.successors(q)) {
      s.metric.edge_cost.push_back((s.t.triangle(ab::TriangleId(q2)).centroid - c).norm());
    }
  }
  s.a = au::build_product(s.hops, b);
  for (const au::ProductStateId p : s.a.initial) s.initial.push_back(p.value());
  for (std::uint32_t p = 0; p < s.a.num_states(); ++p) {
    if (s.a.halting[p] && s.a.system[p] != au::Product::kStart) s.goals.push_back(p);
  }
  // A reversed with the metric cost of each edge carried along.
  reverse(s.a, bg::product_edge_costs(s.a, s.metric), s.reversed, s.reversed_cost);
  return s;
}

const Setup& setup() {
  static const Setup s = make_setup();
  return s;
}

// ---- the BGL side ----

std::vector<std::uint32_t> bgl_sccs(const au::Product& a) {
  const bg::ProductView g(a);
  std::vector<std::uint32_t> component(num_vertices(g));
  boost::strong_components(
      g, boost::make_iterator_property_map(component.begin(), get(boost::vertex_index, g)));
  return component;
}

/// Breadth-first hops from `sources` (+infinity where unreached).
std::vector<double> bgl_hops(const au::CsrGraph& graph, const std::vector<std::uint32_t>& sources) {
  const bg::CsrView<std::uint32_t> g(graph);
  std::vector<double> hops(num_vertices(g), kInf);
  for (const std::uint32_t s : sources) hops[s] = 0;
  std::vector<boost::default_color_type> color(num_vertices(g));
  boost::queue<std::uint32_t> buffer;
  boost::breadth_first_search(
      g, sources.begin(), sources.end(), buffer,
      boost::make_bfs_visitor(boost::record_distances(
          boost::make_iterator_property_map(hops.begin(), get(boost::vertex_index, g)),
          boost::on_tree_edge())),
      boost::make_iterator_property_map(color.begin(), get(boost::vertex_index, g)));
  return hops;
}

/// Dijkstra from all of `sources` at distance 0.
std::vector<double> bgl_dijkstra(const au::CsrGraph& graph, const std::vector<double>& cost,
                                 const std::vector<std::uint32_t>& sources) {
  const bg::CsrView<std::uint32_t> g(graph, cost);
  const auto index = get(boost::vertex_index, g);
  std::vector<double> distance(num_vertices(g), kInf);
  boost::two_bit_color_map<bg::VertexIndexMap<std::uint32_t>> color(num_vertices(g), index);
  boost::dijkstra_shortest_paths(g, sources.begin(), sources.end(), boost::dummy_property_map(),
                                 boost::make_iterator_property_map(distance.begin(), index),
                                 get(boost::edge_weight, g), index, std::less<double>(),
                                 boost::closed_plus<double>(), kInf, 0.0,
                                 boost::default_dijkstra_visitor(), color);
  return distance;
}

// ---- the checks: each pair gives the same answer ----

void require(bool ok, const char* what) {
  if (!ok) throw std::logic_error(std::string("bench_bgl: the two sides differ: ") + what);
}

bool same_partition(const std::vector<std::uint32_t>& x, const std::vector<std::uint32_t>& y) {
  std::map<std::uint32_t, std::uint32_t> xy, yx;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (xy.emplace(x[i], y[i]).first->second != y[i] || yx.emplace(y[i], x[i]).first->second != x[i]) {
      return false;
    }
  }
  return x.size() == y.size();
}

/// The policy's costs on non-Start states against BGL's distances.
bool same_costs(const Setup& s, const au::Policy& policy, const std::vector<double>& distance) {
  for (std::uint32_t p = 0; p < s.a.num_states(); ++p) {
    if (s.a.system[p] == au::Product::kStart) continue;
    const double x = policy.cost[p];
    const double y = distance[p];
    if (x != y && !(std::abs(x - y) <= 1e-9 * std::max(1.0, std::abs(y)))) return false;
  }
  return true;
}

void check_pairs() {
  const Setup& s = setup();
  require(same_partition(au::strongly_connected_components(s.a.graph).component, bgl_sccs(s.a)),
          "scc");
  const std::vector<bool> reached = au::reachable_from(s.a.graph, s.initial);
  const std::vector<double> hops = bgl_hops(s.a.graph, s.initial);
  for (std::size_t p = 0; p < reached.size(); ++p) require(reached[p] == (hops[p] != kInf), "reach");
  require(same_costs(s, au::halting_policy(s.a, s.hops), bgl_hops(s.reversed, s.goals)), "hops");
  require(same_costs(s, au::halting_policy(s.a, s.metric),
                     bgl_dijkstra(s.reversed, s.reversed_cost, s.goals)),
          "dijkstra");
}

// ---- the benchmarks ----

void scc_handwritten(benchmark::State& state) {
  const Setup& s = setup();
  for (auto _ : state) benchmark::DoNotOptimize(au::strongly_connected_components(s.a.graph));
}
void scc_bgl(benchmark::State& state) {
  const Setup& s = setup();
  for (auto _ : state) benchmark::DoNotOptimize(bgl_sccs(s.a));
}
void reach_handwritten(benchmark::State& state) {
  const Setup& s = setup();
  for (auto _ : state) benchmark::DoNotOptimize(au::reachable_from(s.a.graph, s.initial));
}
void reach_bgl(benchmark::State& state) {
  const Setup& s = setup();
  for (auto _ : state) benchmark::DoNotOptimize(bgl_hops(s.a.graph, s.initial));
}
void hops_handwritten(benchmark::State& state) {
  const Setup& s = setup();
  for (auto _ : state) benchmark::DoNotOptimize(au::halting_policy(s.a, s.hops));
}
void hops_bgl(benchmark::State& state) {
  const Setup& s = setup();
  for (auto _ : state) benchmark::DoNotOptimize(bgl_hops(s.reversed, s.goals));
}
/// The BGL side with A's reversal inside the timing, as the hand-written Dijkstra pass does it
/// (the hops pass needs no reversed copy).
void hops_reversing_bgl(benchmark::State& state) {
  const Setup& s = setup();
  const std::vector<double> cost = bg::product_edge_costs(s.a, s.hops);
  for (auto _ : state) {
    au::CsrGraph reversed;
    std::vector<double> reversed_cost;
    reverse(s.a, cost, reversed, reversed_cost);
    benchmark::DoNotOptimize(bgl_hops(reversed, s.goals));
  }
}
void dijkstra_reversing_bgl(benchmark::State& state) {
  const Setup& s = setup();
  const std::vector<double> cost = bg::product_edge_costs(s.a, s.metric);
  for (auto _ : state) {
    au::CsrGraph reversed;
    std::vector<double> reversed_cost;
    reverse(s.a, cost, reversed, reversed_cost);
    benchmark::DoNotOptimize(bgl_dijkstra(reversed, reversed_cost, s.goals));
  }
}
void dijkstra_handwritten(benchmark::State& state) {
  const Setup& s = setup();
  for (auto _ : state) benchmark::DoNotOptimize(au::halting_policy(s.a, s.metric));
}
void dijkstra_bgl(benchmark::State& state) {
  const Setup& s = setup();
  for (auto _ : state) benchmark::DoNotOptimize(bgl_dijkstra(s.reversed, s.reversed_cost, s.goals));
}

/// One row of the table: the hand-written algorithm and BGL's on the same task.
struct Pair {
  const char* task;
  const char* handwritten;
  const char* bgl;
};
constexpr Pair kPairs[] = {
    {"scc", "Tarjan, iterative (strongly_connected_components)", "boost::strong_components"},
    {"reach", "reachable_from (breadth-first)", "boost::breadth_first_search"},
    {"hops", "halting_policy, unit costs (backward levels from the goals)",
     "boost::breadth_first_search from the goals, reversed A given"},
    {"dijkstra", "halting_policy, real costs (backward Dijkstra from the goals)",
     "boost::dijkstra_shortest_paths from the goals, reversed A given"},
    {"hops_reversing", "halting_policy, unit costs",
     "A reversed, then boost::breadth_first_search from the goals"},
    {"dijkstra_reversing", "halting_policy, real costs",
     "A reversed, then boost::dijkstra_shortest_paths from the goals"},
};

/// The console reporter, keeping each benchmark's median CPU time per iteration (ms): the
/// algorithms are single-threaded, and on a shared machine CPU time is the steadier figure.
class Recorder : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type == Run::RT_Aggregate && run.aggregate_name != "median") continue;
      ms[run.run_name.function_name] = run.GetAdjustedCPUTime();
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> ms;
};

std::string format_ms(double ms) {
  char text[32];
  std::snprintf(text, sizeof text, ms < 10 ? "%.3f" : "%.2f", ms);
  return text;
}

void write_table(const std::string& path, const std::map<std::string, double>& ms) {
  const Setup& s = setup();
  std::ofstream out(path);
  if (!out) throw std::runtime_error("bench_bgl: cannot write " + path);
  out << "<!-- Generated by experiments/bench/bench_bgl (Release): do not edit. -->\n"
      << "# Hand-written graph algorithms beside Boost.Graph\n\n"
      << "The 100 × 100 grid (" << s.t.num_triangles() << " triangles) × the coverage automaton of `"
      << kFormula << "`: " << s.a.num_states() << " product states, " << s.a.num_edges()
      << " edges (hops model; `dijkstra` with centroid distances as edge costs). CPU time per run, "
      << "median of 5 repetitions; the two sides of each row give the same answer (checked "
         "before timing). The hand-written `hops` and `dijkstra` rows are the whole "
         "`halting_policy` (input checks, goals, values and successors with their ties; the "
         "Dijkstra pass reverses A itself). BGL's `hops` and `dijkstra` rows are the distances only, "
         "on a reversed A built beforehand; its `_reversing` rows reverse A inside the timing, "
         "which a policy on BGL would have to do (it would still lack the successors).\n\n"
      << "| task | hand-written | ms | Boost.Graph | ms | BGL / hand-written |\n"
      << "|---|---|--:|---|--:|--:|\n";
  for (const Pair& p : kPairs) {
    const auto h = ms.find(std::string(p.task) + "_handwritten");
    const auto g = ms.find(std::string(p.task) + "_bgl");
    if (h == ms.end() || g == ms.end()) continue;
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, "%.2f", g->second / h->second);
    out << "| " << p.task << " | " << p.handwritten << " | " << format_ms(h->second) << " | "
        << p.bgl << " | " << format_ms(g->second) << " | " << ratio << " |\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string out;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (arg.rfind("--out=", 0) == 0) {
      out = arg.substr(6);
    } else {
      args.push_back(argv[i]);
    }
  }
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 2;
  check_pairs();
  for (const auto& [name, function] : std::vector<std::pair<const char*, void (*)(benchmark::State&)>>{
           {"scc_handwritten", scc_handwritten}, {"scc_bgl", scc_bgl},
           {"reach_handwritten", reach_handwritten}, {"reach_bgl", reach_bgl},
           {"hops_handwritten", hops_handwritten}, {"hops_bgl", hops_bgl},
           {"dijkstra_handwritten", dijkstra_handwritten}, {"dijkstra_bgl", dijkstra_bgl},
           {"hops_reversing_handwritten", hops_handwritten}, {"hops_reversing_bgl", hops_reversing_bgl},
           {"dijkstra_reversing_handwritten", dijkstra_handwritten},
           {"dijkstra_reversing_bgl", dijkstra_reversing_bgl}}) {
    benchmark::RegisterBenchmark(name, function)
        ->Unit(benchmark::kMillisecond)
        ->Repetitions(5)
        ->ReportAggregatesOnly(true);
  }
  Recorder recorder;
  benchmark::RunSpecifiedBenchmarks(&recorder);
  benchmark::Shutdown();
  if (!out.empty()) write_table(out, recorder.ms);
  return 0;
}
