// `tlmp plan`: Algorithms 1–2 of the paper on a world file (planning::Task: triangulate,
// translate, build the product, search it) and the plan as a summary or JSON, optionally
// drawn as SVG; the diagnosis when no plan exists.
#include "plan_command.hpp"

#include <algorithm>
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
#include "tlmp/automata/product.hpp"
#include "tlmp/automata/product_search.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/planning/plan.hpp"
#include "tlmp/planning/task.hpp"

namespace tlmp::cli {

namespace {

using nlohmann::json;
namespace ab = tlmp::abstraction;
namespace au = tlmp::automata;
namespace pl = tlmp::planning;

struct PlanArgs {
  std::string world;
  std::string formula;
  std::string from;
  std::string cost = "hops";
  double beta = 1;
  std::size_t max_product_states = au::ProductOptions{}.max_states;
  std::size_t max_cycle_work = au::SearchOptions{}.max_cycle_work;
  unsigned threads = 0;
  bool optimal = false;
  pl::MeshOverrides mesh;
  std::string svg;
  bool json = false;
  AutomatonSource source;
};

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

int run_plan(const PlanArgs& args) {
  const logic::Formula phi = specification_or_automaton(args.formula, args.source);
  if (!std::isfinite(args.beta) || args.beta < 0) {
    std::ostringstream message;
    message << "--beta " << args.beta << ": the cycle weight must be a finite number >= 0";
    throw UsageError(message.str());
  }
  pl::TaskOptions options;
  options.plan.cost = cost_model(args.cost);
  options.plan.beta = args.beta;
  options.plan.product.max_states = args.max_product_states;
  options.plan.max_cycle_work = args.max_cycle_work;
  options.plan.threads = args.threads;
  options.plan.optimal = args.optimal;
  options.start = start_option(args.from);
  apply_automaton_source(args.source, options);
  const pl::Task task = make_task(load_scene(args.world, args.mesh), phi, options);
  const pl::Plan& plan = task.plan();
  const Timings seconds{task.seconds().translate, task.seconds().triangulate};

  if (!args.svg.empty()) write_svg(args.svg, task.scene().world, task.triangulation(), plan, task.start());
  const std::string formula = args.formula.empty() ? "automaton " + args.source.automaton : logic::to_string(phi);
  if (args.json) {
    print_json(plan_json(plan, args, formula, task.start(), seconds));
  } else {
    print_summary(plan, args, formula, task.start(), seconds);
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
  CLI::App* command = app.add_subcommand("plan", "the optimal discrete plan for a task on a world");
  command->footer(wrapped(
      "Algorithms 1-2: triangulates the world, translates FORMULA, builds the product of the "
      "FTS with the Büchi automaton and finds the optimal accepting lasso. Exit 0 with the plan, "
      "1 with a diagnosis when there is none."));
  command->add_option("WORLD", args->world, "world file (JSON)")->required();
  command->add_option("FORMULA", args->formula,
                      "LTL formula over the world's region names (may be omitted with --automaton)");
  add_automaton_options(*command, args->source);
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
  add_cycle_search_options(*command, args->max_cycle_work, args->threads, args->optimal);
  add_mesh_options(*command, args->mesh);
  command->add_option("--svg", args->svg, "draw the world, its triangles and the planned path to FILE");
  command->add_flag("--json", args->json,
                    "print one JSON object: sizes (triangles, fts_edges, buchi_states, "
                    "product_states, product_edges, sccs, ...), satisfiable, prefix and cycle "
                    "({triangle, buchi, point}), costs, diagnosis, seconds");
  command->callback([args, &status] { status = run_plan(*args); });
}

}  // namespace tlmp::cli
