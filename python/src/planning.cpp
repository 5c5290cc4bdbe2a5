// tlmp.plan and tlmp.Plan: Algorithm 1 through its one entry point, planning::Task (the scene,
// B = LTLtoBuechi(φ), the product D' × B and the optimal lasso or the diagnosis).
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "tlmp/automata/product.hpp"
#include "tlmp/automata/product_search.hpp"
#include "tlmp/logic/print.hpp"

namespace tlmp::python {

namespace {

namespace pl = tlmp::planning;

const char* kind_name(pl::Diagnosis::Kind kind) {
  switch (kind) {
    case pl::Diagnosis::Kind::FormulaUnsatisfiable: return "formula_unsatisfiable";
    case pl::Diagnosis::Kind::UnreachablePropositions: return "unreachable_propositions";
    case pl::Diagnosis::Kind::NoLabelSequence: return "no_label_sequence";
    case pl::Diagnosis::Kind::Adjacency: return "adjacency";
  }
  return "unknown";
}

py::list steps_python(const std::vector<pl::PlanStep>& steps) {
  py::list out;
  for (const pl::PlanStep& s : steps) {
    out.append(py::make_tuple(s.triangle.value(), s.buchi.value(), py::make_tuple(s.point.x(), s.point.y())));
  }
  return out;
}

py::dict stats_python(const pl::Task& task) {
  const pl::PlanStats& s = task.plan().stats;
  py::dict d;
  d["triangles"] = s.triangles;
  d["fts_edges"] = s.fts_edges;
  d["buchi_states"] = s.buchi_states;
  d["product_states"] = s.product_states;
  d["product_edges"] = s.product_edges;
  d["halting_states"] = s.halting_states;
  d["sccs"] = s.sccs ? py::object(py::int_(*s.sccs)) : py::object(py::none());
  d["full_product_states"] = s.full_product_states;
  d["memory_bytes"] = s.memory_bytes;
  d["cycle_work"] = s.cycle_work;
  py::dict seconds;
  seconds["translate"] = task.seconds().translate;
  seconds["triangulate"] = task.seconds().triangulate;
  seconds["product"] = s.seconds_product;
  seconds["search"] = s.seconds_search;
  d["seconds"] = seconds;
  return d;
}

py::object diagnosis_python(const pl::Plan& plan) {
  if (!plan.diagnosis) return py::none();
  py::dict d;
  d["kind"] = kind_name(plan.diagnosis->kind);
  d["message"] = plan.diagnosis->message;
  d["unreachable_propositions"] = plan.diagnosis->unreachable_propositions;
  return d;
}

pl::ExclusiveRegions exclusive_arg(const std::string& name) {
  if (name == "auto") return pl::ExclusiveRegions::Auto;
  if (name == "none") return pl::ExclusiveRegions::None;
  throw UsageError("exclusive '" + name + "': expected auto (disjoint regions exclude each other) or none");
}

}  // namespace

pl::CostModel cost_arg(const std::string& name) {
  if (name == "hops") return pl::CostModel::Hops;
  if (name == "length") return pl::CostModel::Length;
  throw UsageError("cost '" + name + "': unknown cost model (use hops or length)");
}

namespace {

struct PlanArgs {
  std::string cost;
  std::optional<std::pair<double, double>> start;
  double beta;
  std::optional<double> max_area, max_edge, min_angle;
  std::size_t max_product_states, max_cycle_work, max_buchi_states;
  unsigned threads;
  std::string exclusive;
  std::optional<std::string> translator;
  double timeout;
  std::optional<automata::Buchi> automaton;
};

Plan make_plan(py::handle world, py::handle formula, const PlanArgs& a) {
  const logic::Formula phi = formula_arg(formula);
  if (!std::isfinite(a.beta) || a.beta < 0) {
    throw UsageError("beta " + std::to_string(a.beta) + ": the cycle weight must be a finite number >= 0");
  }
  pl::TaskOptions options;
  options.plan.cost = cost_arg(a.cost);
  options.plan.beta = a.beta;
  options.plan.product.max_states = a.max_product_states;
  options.plan.max_cycle_work = a.max_cycle_work;
  options.plan.threads = a.threads;
  options.exclusive = exclusive_arg(a.exclusive);
  options.max_buchi_states = a.max_buchi_states;
  if (a.start) options.start = abstraction::Point(a.start->first, a.start->second);
  if (a.translator && a.automaton) throw UsageError("give translator or automaton, not both");
  options.automaton = a.automaton;
  if (a.translator) {
    options.translator = [command = *a.translator, timeout = a.timeout](logic::Formula f) {
      return run_translator(command, f, timeout);
    };
  }
  std::shared_ptr<const pl::Scene> scene = scene_arg(world, mesh_arg(a.max_area, a.max_edge, a.min_angle));
  if (!options.start && !scene->world.initial) {
    throw UsageError(scene->label + ": the world has no initial point: give start=(x, y)");
  }
  py::gil_scoped_release release;
  return Plan{std::make_shared<const pl::Task>(std::move(scene), phi, options)};
}

}  // namespace

void bind_planning(py::module_& m) {
  py::class_<Plan>(m, "Plan", R"doc(
The optimal plan of Algorithms 1-2 (or, when there is none, its diagnosis): a lasso of steps
(triangle, Büchi state, (x, y)) — the prefix, then the cycle repeated forever (one halting
step when `halts`).)doc")
      .def_property_readonly("satisfiable", [](const Plan& p) { return p.task->plan().satisfiable; })
      .def_property_readonly("cost", [](const Plan& p) { return p.task->plan().cost; },
                             "prefix_cost + beta * cycle_cost.")
      .def_property_readonly("prefix_cost", [](const Plan& p) { return p.task->plan().prefix_cost; })
      .def_property_readonly("cycle_cost", [](const Plan& p) { return p.task->plan().cycle_cost; })
      .def_property_readonly("prefix", [](const Plan& p) { return steps_python(p.task->plan().prefix); },
                             "Steps (triangle, buchi, (x, y)) from T(x0).")
      .def_property_readonly("cycle", [](const Plan& p) { return steps_python(p.task->plan().cycle); },
                             "Steps repeated forever; the halting step when `halts`.")
      .def_property_readonly("halts", [](const Plan& p) { return p.task->plan().halts; })
      .def_property_readonly("stats", [](const Plan& p) { return stats_python(*p.task); },
                             "Sizes (triangles, buchi_states, product_states, ...) and seconds per stage.")
      .def_property_readonly("diagnosis", [](const Plan& p) { return diagnosis_python(p.task->plan()); },
                             "{kind, message, unreachable_propositions} when unsatisfiable, else None.")
      .def_property_readonly("warnings", [](const Plan& p) { return p.task->warnings(); },
                             "One sentence per proposition of the formula that names no region.")
      .def_property_readonly("formula", [](const Plan& p) { return p.task->formula(); })
      .def_property_readonly("start", [](const Plan& p) { return py::make_tuple(p.task->start().x(), p.task->start().y()); })
      .def_property_readonly("automaton", [](const Plan& p) { return p.task->automaton(); }, "B (a copy).")
      .def_property_readonly("triangulation", [](const Plan& p) { return Triangulation{p.task->shared_scene()}; })
      .def("__bool__", [](const Plan& p) { return p.task->plan().satisfiable; })
      .def("__repr__", [](const Plan& p) {
        const pl::Plan& plan = p.task->plan();
        if (!plan.satisfiable) return std::string("<tlmp.Plan unsatisfiable>");
        std::ostringstream out;
        out << "<tlmp.Plan cost " << plan.cost << ": " << plan.prefix.size() << " prefix steps, "
            << (plan.halts ? std::string("halts") : std::to_string(plan.cycle.size()) + " cycle steps") << ">";
        return out.str();
      });

  m.def(
      "plan",
      [](py::handle world, py::handle formula, const std::string& cost, std::optional<std::pair<double, double>> start,
         double beta, std::optional<double> max_area, std::optional<double> max_edge, std::optional<double> min_angle,
         std::size_t max_product_states, std::size_t max_cycle_work, unsigned threads, const std::string& exclusive,
         std::size_t max_buchi_states, std::optional<std::string> translator, double timeout,
         std::optional<automata::Buchi> automaton) {
        return make_plan(world, formula,
                         PlanArgs{cost, start, beta, max_area, max_edge, min_angle, max_product_states,
                                  max_cycle_work, max_buchi_states, threads, exclusive, std::move(translator),
                                  timeout, std::move(automaton)});
      },
      py::arg("world"), py::arg("formula"), py::kw_only(), py::arg("cost") = "hops", py::arg("start") = py::none(),
      py::arg("beta") = 1.0, py::arg("max_area") = py::none(), py::arg("max_edge") = py::none(),
      py::arg("min_angle") = py::none(), py::arg("max_product_states") = automata::ProductOptions{}.max_states,
      py::arg("max_cycle_work") = automata::SearchOptions{}.max_cycle_work, py::arg("threads") = 0u,
      py::arg("exclusive") = "auto", py::arg("max_buchi_states") = pl::TaskOptions{}.max_buchi_states,
      py::arg("translator") = py::none(), py::arg("timeout") = 10.0, py::arg("automaton") = py::none(),
      "Algorithm 1 (`tlmp plan`): the world (a tlmp.World, triangulated under its mesh and the "
      "mesh keywords, or a tlmp.Triangulation), the formula (tlmp.Formula or text), the start "
      "(default: the world's initial point). An unsatisfiable task gives a Plan with "
      "satisfiable False and its diagnosis; bad input raises tlmp.Error, limits tlmp.LimitError. "
      "B comes from tlmp's translator, or from `translator` (an external tool's template, as "
      "translate's) or `automaton` (a tlmp.Buchi, e.g. from read_automaton), as `tlmp plan "
      "--translator/--automaton`.");

  m.def(
      "_plan_seconds_cpp",
      [](const std::string& world_file, const std::string& formula, std::size_t repeats) {
        const logic::Formula phi = formula_arg(py::str(formula));
        py::gil_scoped_release release;
        std::vector<double> seconds;
        for (std::size_t i = 0; i < repeats; ++i) {
          const auto begin = std::chrono::steady_clock::now();
          const pl::Task task = pl::load_task(world_file, phi);
          if (!task.plan().satisfiable) throw UsageError("no plan");
          seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count());
        }
        return seconds;
      },
      py::arg("world_file"), py::arg("formula"), py::arg("repeats"),
      "For the benchmark: seconds of each of `repeats` planning::load_task calls timed in C++.");
}

}  // namespace tlmp::python
