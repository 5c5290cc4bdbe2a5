// `tlmp plan`: Algorithms 1–2 of the paper on a world file — triangulate, translate, build the
// product, search it — and the plan as a summary or JSON, optionally drawn as SVG; the
// diagnosis when no plan exists.
#include "plan_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "common.hpp"
#include "planning_options.hpp"
#include "tlmp/abstraction/svg.hpp"
#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/automata/emptiness.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/planning/plan.hpp"

namespace tlmp::cli {

namespace {

using nlohmann::json;
namespace ab = tlmp::abstraction;
namespace au = tlmp::automata;
namespace pl = tlmp::planning;
using Clock = std::chrono::steady_clock;

struct PlanArgs {
  std::string world;
  std::string formula;
  std::string from;
  std::string cost = "hops";
  double beta = 1;
  std::size_t max_product_states = au::ProductOptions{}.max_states;
  std::size_t max_cycle_work = au::SearchOptions{}.max_cycle_work;
  unsigned threads = 0;
  std::optional<double> max_area, max_edge, min_angle;
  std::string svg;
  bool json = false;
};

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// The world's mesh field, with the command line's values in place of its own (as `tlmp
/// triangulate` does).
ab::MeshOptions mesh_options(const ab::Workspace& w, const PlanArgs& args) {
  ab::MeshOptions mesh = w.mesh;
  if (args.max_area) mesh.max_area = args.max_area;
  if (args.max_edge) mesh.max_edge = args.max_edge;
  if (args.min_angle) mesh.min_angle = *args.min_angle;
  return mesh;
}

const char* kind_name(pl::Diagnosis::Kind kind) {
  switch (kind) {
    case pl::Diagnosis::Kind::FormulaUnsatisfiable: return "formula_unsatisfiable";
    case pl::Diagnosis::Kind::UnreachablePropositions: return "unreachable_propositions";
    case pl::Diagnosis::Kind::NoLabelSequence: return "no_label_sequence";
    case pl::Diagnosis::Kind::Adjacency: return "adjacency";
  }
  return "unknown";
}

/// The midpoint of the edge a and b share (they are neighbours on a plan).
ab::Point shared_edge_midpoint(const ab::Triangulation& t, ab::TriangleId a, ab::TriangleId b) {
  const ab::Triangle& triangle = t.triangle(a);
  for (int k = 0; k < 3; ++k) {
    if (triangle.neighbour[k] == b) {
      return (t.vertices()[triangle.vertex[(k + 1) % 3]] + t.vertices()[triangle.vertex[(k + 2) % 3]]) / 2;
    }
  }
  return triangle.centroid;
}

/// The path of the plan: the prefix through its crossings into the cycle, and the cycle closed.
std::vector<ab::SvgPolyline> plan_overlays(const ab::Triangulation& t, const pl::Plan& plan,
                                           const ab::Point& start) {
  ab::SvgPolyline prefix;
  prefix.colour = "#d62728";
  prefix.markers = {start};
  for (const pl::PlanStep& step : plan.prefix) prefix.points.push_back(step.point);
  if (plan.prefix.empty()) prefix.points.push_back(start);
  std::vector<ab::SvgPolyline> overlays;
  if (plan.halts) {
    prefix.points.push_back(plan.cycle.front().point);
    prefix.markers.push_back(plan.cycle.front().point);
    overlays.push_back(prefix);
    return overlays;
  }
  if (!plan.prefix.empty()) {
    prefix.points.push_back(
        shared_edge_midpoint(t, plan.prefix.back().triangle, plan.cycle.front().triangle));
  }
  ab::SvgPolyline cycle;
  cycle.colour = "#1f77b4";
  cycle.dashed = true;
  for (const pl::PlanStep& step : plan.cycle) cycle.points.push_back(step.point);
  cycle.points.push_back(plan.cycle.front().point);
  overlays.push_back(prefix);
  overlays.push_back(cycle);
  return overlays;
}

void write_svg(const std::string& file, const ab::Workspace& w, const ab::Triangulation& t,
               const pl::Plan& plan, const ab::Point& start) {
  std::vector<ab::SvgPolyline> overlays;
  if (plan.satisfiable) overlays = plan_overlays(t, plan, start);
  std::ofstream out(file);
  if (out) out << ab::draw_svg(w, &t, ab::SvgOptions{}, overlays);
  if (!out) throw UsageError(file + ": cannot write the SVG file");
}

json steps_json(const std::vector<pl::PlanStep>& steps) {
  json j = json::array();
  for (const pl::PlanStep& s : steps) {
    j.push_back({{"triangle", s.triangle.value()},
                 {"buchi", s.buchi.value()},
                 {"point", {s.point.x(), s.point.y()}}});
  }
  return j;
}

struct Timings {
  double translate = 0, triangulate = 0;
};

json plan_json(const pl::Plan& plan, const PlanArgs& args, const std::string& formula,
               const ab::Point& start, const Timings& seconds) {
  const pl::PlanStats& s = plan.stats;
  json j = {{"world", args.world},
            {"formula", formula},
            {"from", {start.x(), start.y()}},
            {"triangles", s.triangles},
            {"fts_edges", s.fts_edges},
            {"buchi_states", s.buchi_states},
            {"product_states", s.product_states},
            {"product_edges", s.product_edges},
            {"halting_states", s.halting_states},
            {"full_product_states", s.full_product_states},
            {"memory_bytes", s.memory_bytes},
            {"sccs", s.sccs ? json(*s.sccs) : json(nullptr)},
            {"cycle_work", s.cycle_work},
            {"satisfiable", plan.satisfiable},
            {"halts", plan.halts},
            {"prefix", steps_json(plan.prefix)},
            {"cycle", steps_json(plan.cycle)},
            {"cost", plan.cost},
            {"prefix_cost", plan.prefix_cost},
            {"cycle_cost", plan.cycle_cost},
            {"cost_model", args.cost},
            {"beta", args.beta},
            {"seconds",
             {{"translate", seconds.translate},
              {"triangulate", seconds.triangulate},
              {"product", s.seconds_product},
              {"search", s.seconds_search}}}};
  if (plan.diagnosis) {
    j["diagnosis"] = {{"kind", kind_name(plan.diagnosis->kind)},
                      {"message", plan.diagnosis->message},
                      {"unreachable_propositions", plan.diagnosis->unreachable_propositions}};
  } else {
    j["diagnosis"] = nullptr;
  }
  return j;
}

std::string count(std::size_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

void print_steps(const char* title, const std::vector<pl::PlanStep>& steps) {
  std::cout << title << count(steps.size(), "step") << " (triangle / Büchi state / point)\n";
  for (const pl::PlanStep& s : steps) {
    std::ostringstream point;
    point << std::fixed << std::setprecision(3) << '(' << s.point.x() << ", " << s.point.y() << ')';
    std::cout << "  " << std::setw(7) << s.triangle.value() << "  " << std::setw(4) << s.buchi.value()
              << "  " << point.str() << '\n';
  }
}

std::string mebibytes(std::size_t bytes) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << static_cast<double>(bytes) / (1024.0 * 1024.0);
  return out.str();
}

void print_summary(const pl::Plan& plan, const PlanArgs& args, const std::string& formula,
                   const ab::Point& start, const Timings& seconds) {
  const pl::PlanStats& s = plan.stats;
  std::cout << "world:        " << args.world << '\n'
            << "formula:      " << formula << '\n'
            << "start:        " << point_text(start) << '\n'
            << "triangles:    " << s.triangles << " (" << s.fts_edges << " FTS transitions)\n"
            << "automaton:    " << count(s.buchi_states, "Büchi state") << '\n'
            << "product:      " << count(s.product_states, "reachable state") << ", "
            << count(s.product_edges, "edge") << ", " << s.halting_states << " halting, "
            << (s.sccs ? count(*s.sccs, "SCC") : std::string("SCCs not needed")) << ", "
            << mebibytes(s.memory_bytes) << " MiB\n"
            << "              (the paper's count |Q|·|S| + |S0|: " << s.full_product_states << ")\n"
            << "cost model:   " << args.cost << " (beta " << args.beta << ")\n";
  if (plan.satisfiable) {
    std::cout << "plan:         " << (plan.halts ? "halts in triangle " : "repeats a cycle through triangle ")
              << plan.cycle.front().triangle.value() << '\n'
              << "cost:         " << plan.cost << " (prefix " << plan.prefix_cost << ", cycle "
              << plan.cycle_cost << ")\n";
    print_steps("prefix:       ", plan.prefix);
    print_steps(plan.halts ? "halt:         " : "cycle:        ", plan.cycle);
  } else {
    std::cout << "plan:         none\n"
              << "diagnosis:    " << plan.diagnosis->message << '\n';
  }
  std::ostringstream time;
  time << std::fixed << std::setprecision(4) << "translate " << seconds.translate << " s, triangulate "
       << seconds.triangulate << " s, product " << s.seconds_product << " s, search "
       << s.seconds_search << " s";
  std::cout << "time:         " << time.str() << '\n';
  if (!args.svg.empty()) std::cout << "svg:          " << args.svg << '\n';
}

/// The translator groups the world's disjoint regions as exclusive, which makes φ's automaton
/// empty when φ needs two of them at once; the world cannot offer such a letter either, so the
/// plan is right, but the reason is the world, not φ: diagnose with the plain automaton then.
void refine_diagnosis(pl::Plan& plan, const ab::Triangulation& t, logic::Formula phi,
                      const au::TranslateOptions& options, const ab::Point& start) {
  if (!plan.diagnosis || plan.diagnosis->kind != pl::Diagnosis::Kind::FormulaUnsatisfiable ||
      options.exclusive.empty()) {
    return;
  }
  au::TranslateOptions plain = options;
  plain.exclusive.clear();
  try {
    const au::Buchi b = au::translate(phi, plain);
    if (au::find_accepting_lasso(b)) plan.diagnosis = pl::diagnose(t, b, start);
  } catch (const std::runtime_error&) {
    // Past a limit the plain automaton explains nothing more: keep the first diagnosis.
  }
}

int run_plan(const PlanArgs& args) {
  const logic::Formula phi = read_specification(args.formula);
  const pl::CostModel cost = cost_model(args.cost);
  if (!std::isfinite(args.beta) || args.beta < 0) {
    std::ostringstream message;
    message << "--beta " << args.beta << ": the cycle weight must be a finite number >= 0";
    throw UsageError(message.str());
  }
  ab::Workspace w;
  try {
    w = ab::load_world(args.world);
  } catch (const ab::WorldError& e) {
    throw UsageError(e.what());
  }
  std::optional<ab::Point> start;
  if (!args.from.empty()) start = parse_point(args.from);
  else start = w.initial;
  if (!start) throw UsageError(args.world + ": the world has no initial point: give --from X,Y");

  Timings seconds;
  auto clock = Clock::now();
  std::optional<ab::Triangulation> t;
  try {
    t.emplace(ab::triangulate(w, mesh_options(w, args)));
  } catch (const ab::TriangulationError& e) {
    throw UsageError(args.world + ": " + e.what());
  }
  seconds.triangulate = seconds_since(clock);
  if (!t->locate(*start).triangle) {
    throw UsageError("--from " + point_text(*start) + ": the point is not in the free space of " + args.world);
  }

  const au::TranslateOptions translate_options = pl::translate_options_for(*t, phi);
  clock = Clock::now();
  std::optional<au::Buchi> b;
  try {
    b.emplace(au::translate(phi, translate_options));
  } catch (const au::TranslationLimit& e) {
    throw UsageError(e.what());
  }
  seconds.translate = seconds_since(clock);
  for (const logic::Formula& ap : phi.aps()) {
    const auto& regions = t->region_names();
    if (std::find(regions.begin(), regions.end(), ap.ap_name()) == regions.end()) {
      std::cerr << "tlmp: warning: " << ap.ap_name() << " is not a region of " << args.world
                << ": it is false everywhere\n";
    }
  }

  pl::PlanOptions options;
  options.cost = cost;
  options.beta = args.beta;
  options.product.max_states = args.max_product_states;
  options.max_cycle_work = args.max_cycle_work;
  options.threads = args.threads;
  pl::Plan plan;
  try {
    const pl::Planner planner(*t, *b, *start, options);
    plan = planner.plan();
  } catch (const au::ProductLimit& e) {
    throw UsageError(e.what());
  } catch (const au::SearchLimit& e) {
    throw search_limit_error(e);
  }
  refine_diagnosis(plan, *t, phi, translate_options, *start);

  if (!args.svg.empty()) write_svg(args.svg, w, *t, plan, *start);
  const std::string formula = logic::to_string(phi);
  if (args.json) {
    print_json(plan_json(plan, args, formula, *start, seconds));
  } else {
    print_summary(plan, args, formula, *start, seconds);
  }
  if (!plan.satisfiable) {
    std::cerr << "tlmp: no plan: " << kind_name(plan.diagnosis->kind) << '\n';
    return kNegative;
  }
  return kSuccess;
}

}  // namespace

void register_plan_command(CLI::App& app, int& status) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* command = app.add_subcommand(
      "plan", "the optimal discrete plan for an LTL task on a world (product of its FTS with the "
              "formula's Büchi automaton); exit 1 with a diagnosis when there is none");
  command->add_option("WORLD", args->world, "world file (JSON)")->required();
  command->add_option("FORMULA", args->formula, "LTL formula over the world's region names")->required();
  command->add_option("--from", args->from, "start point X,Y (default: the world's initial point)");
  command->add_option("--cost", args->cost,
                      "hops: fewest triangle crossings (the paper's plan); length: Euclidean length "
                      "through the crossed edges' midpoints")
      ->capture_default_str();
  command->add_option("--beta", args->beta, "weight of the cycle cost: prefix + beta * cycle")
      ->capture_default_str();
  command->add_option("--max-product-states", args->max_product_states,
                      "stop with an error beyond this many reachable product states")
      ->check(at_least_one())
      ->capture_default_str();
  add_cycle_search_options(*command, args->max_cycle_work, args->threads);
  command->add_option("--max-area", args->max_area, "refine until no triangle is larger (overrides the world's mesh.max_area)");
  command->add_option("--max-edge", args->max_edge, "refine until no edge is longer (overrides mesh.max_edge)");
  command->add_option("--min-angle", args->min_angle, "minimum angle in degrees, at most 30 (overrides mesh.min_angle)");
  command->add_option("--svg", args->svg, "draw the world, its triangles and the planned path to FILE");
  command->add_flag("--json", args->json,
                    "print one JSON object: sizes (triangles, fts_edges, buchi_states, "
                    "product_states, product_edges, sccs, ...), satisfiable, prefix and cycle "
                    "({triangle, buchi, point}), costs, diagnosis, seconds");
  command->callback([args, &status] { status = run_plan(*args); });
}

}  // namespace tlmp::cli
