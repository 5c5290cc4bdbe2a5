// tlmp.simulate, tlmp.Run and tlmp.Trajectory: the closed-loop hybrid controller (Algorithm 3
// with Remark 1) against the adversary of Definition 1, on the task of Algorithm 1.
#include <cmath>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "tlmp/automata/product_search.hpp"
#include "tlmp/hybrid/supervisor.hpp"
#include "tlmp/hybrid/trajectory_file.hpp"
#include "tlmp/logic/print.hpp"

namespace tlmp::python {

namespace {

namespace hy = tlmp::hybrid;
namespace pl = tlmp::planning;

py::array_t<double> times_array(const std::vector<hy::Sample>& samples) {
  py::array_t<double> out(static_cast<py::ssize_t>(samples.size()));
  auto view = out.mutable_unchecked<1>();
  for (std::size_t i = 0; i < samples.size(); ++i) view(static_cast<py::ssize_t>(i)) = samples[i].t;
  return out;
}

py::array_t<double> positions_array(const std::vector<hy::Sample>& samples) {
  py::array_t<double> out({static_cast<py::ssize_t>(samples.size()), py::ssize_t{2}});
  auto view = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    view(static_cast<py::ssize_t>(i), 0) = samples[i].x.x();
    view(static_cast<py::ssize_t>(i), 1) = samples[i].x.y();
  }
  return out;
}

const hy::ExecutionResult& result_of(const Run& r) {
  if (!r.result) throw UsageError("the task has no plan, so the robot did not run: see Run.diagnosis");
  return *r.result;
}

std::string world_label(const Run& r) { return r.task->scene().label; }

struct SimulateArgs {
  std::size_t teleports;
  std::uint64_t seed;
  std::optional<double> sample_dt;
  std::size_t laps;
  bool slow_down;
  std::string cost;
  std::optional<std::pair<double, double>> start;
  std::size_t max_replans;
  double max_time;
  std::vector<std::pair<double, std::pair<double, double>>> script;
  std::optional<double> max_area, max_edge, min_angle;
  std::size_t max_cycle_work;
  unsigned threads;
  std::optional<std::string> sampling;
  std::size_t progress_repeats;
};

Run simulate(py::handle world, py::handle formula, const SimulateArgs& a) {
  hy::ExecutionOptions execution;
  hy::AdversaryOptions adversary;
  pl::TaskOptions options;
  options.plan.cost = cost_arg(a.cost);
  options.plan.max_cycle_work = a.max_cycle_work;
  options.plan.threads = a.threads;
  if (a.start) options.start = abstraction::Point(a.start->first, a.start->second);
  adversary.teleports = a.teleports;
  adversary.seed = a.seed;
  for (const auto& [t, to] : a.script) adversary.script.push_back({t, abstraction::Point(to.first, to.second)});
  if (a.laps == 0) throw UsageError("laps 0: expected a whole number >= 1");
  execution.laps = a.laps;
  execution.max_replans = a.max_replans;
  execution.max_time = a.max_time;
  if (a.sample_dt) {
    if (!(*a.sample_dt > 0) || !std::isfinite(*a.sample_dt)) {
      throw UsageError("sample_dt " + std::to_string(*a.sample_dt) + ": the sampling interval must be a finite number > 0");
    }
    execution.mode = hy::SupervisionMode::Sampled;
    execution.sample_dt = *a.sample_dt;
  }
  if (a.slow_down && !a.sample_dt) throw UsageError("slow_down applies to sampled supervision only: give sample_dt too");
  execution.slow_down = a.slow_down;
  // As `tlmp simulate`: sampled supervision is safe unless the paper's plain mode is asked for.
  if (a.sampling) {
    if (!a.sample_dt) throw UsageError("sampling applies to sampled supervision only: give sample_dt too");
    if (*a.sampling != "safe" && *a.sampling != "plain") {
      throw UsageError("sampling " + *a.sampling + ": expected safe or plain");
    }
  }
  execution.sampling = a.sampling == "plain" ? hy::Sampling::Plain : hy::Sampling::Safe;
  execution.progress_repeats = a.progress_repeats;
  const logic::Formula phi = formula_arg(formula);
  std::shared_ptr<const pl::Scene> scene = scene_arg(world, mesh_arg(a.max_area, a.max_edge, a.min_angle));
  if (!options.start && !scene->world.initial) {
    throw UsageError(scene->label + ": the world has no initial point: give start=(x, y)");
  }
  py::gil_scoped_release release;
  auto task = std::make_shared<const pl::Task>(std::move(scene), phi, options);
  if (!task->plan().satisfiable) return Run{task, nullptr};
  auto result = std::make_shared<const hy::ExecutionResult>(
      hy::run_closed_loop(task->triangulation(), task->automaton(), task->planner(), task->start(), execution, adversary));
  return Run{task, result};
}

py::list transitions_python(const hy::Trajectory& t) {
  py::list out;
  for (const hy::Transition& x : t.transitions) {
    py::dict d;
    d["t"] = x.t;
    d["from"] = x.from.value();
    d["to"] = x.to.value();
    d["teleport"] = x.teleport;
    out.append(d);
  }
  return out;
}

py::list teleports_python(const hy::Trajectory& t) {
  py::list out;
  for (const hy::Teleport& x : t.teleports) {
    py::dict d;
    d["t"] = x.t;
    d["from"] = py::make_tuple(x.from.x(), x.from.y());
    d["to"] = py::make_tuple(x.to.x(), x.to.y());
    out.append(d);
  }
  return out;
}

py::list replans_python(const hy::Trajectory& t) {
  py::list out;
  for (const hy::Replan& x : t.replans) {
    py::dict d;
    d["t"] = x.t;
    d["triangle"] = x.triangle.value();
    d["buchi"] = x.buchi.value();
    d["reason"] = x.reason;
    out.append(d);
  }
  return out;
}

}  // namespace

void bind_hybrid(py::module_& m) {
  py::class_<Trajectory>(m, "Trajectory", R"doc(
The robot's path: `t` (numpy N) and `xy` (numpy N x 2) at every output step, crossing and
teleport, with the discrete events; `cycle_from` is where a periodic run's repeated lap begins.)doc")
      .def_property_readonly("t", [](const Trajectory& t) { return times_array(t.result->trajectory.samples); },
                             "Sample times, numpy (N,) float64.")
      .def_property_readonly("xy", [](const Trajectory& t) { return positions_array(t.result->trajectory.samples); },
                             "Sample positions, numpy (N, 2) float64.")
      .def_property_readonly("cycle_from", [](const Trajectory& t) { return t.result->trajectory.cycle_from; })
      .def_property_readonly("transitions", [](const Trajectory& t) { return transitions_python(t.result->trajectory); },
                             "[{t, from, to, teleport}] triangle changes.")
      .def_property_readonly("teleports", [](const Trajectory& t) { return teleports_python(t.result->trajectory); },
                             "[{t, from: (x, y), to: (x, y)}] the adversary's jumps.")
      .def_property_readonly("replans", [](const Trajectory& t) { return replans_python(t.result->trajectory); },
                             "[{t, triangle, buchi, reason}] Algorithm 3's replans.")
      .def("__len__", [](const Trajectory& t) { return t.result->trajectory.samples.size(); });

  py::class_<Run>(m, "Run", R"doc(
A closed-loop run (Algorithm 3): the outcome, the counts, the observed word and the trajectory.)doc")
      .def_property_readonly("satisfiable", [](const Run& r) { return r.task->plan().satisfiable; },
                             "False when the task has no plan (then the robot did not run).")
      .def_property_readonly("diagnosis", [](const Run& r) -> py::object {
        const auto& d = r.task->plan().diagnosis;
        return d ? py::object(py::str(d->message)) : py::object(py::none());
      })
      .def_property_readonly("plan", [](const Run& r) { return Plan{r.task}; })
      .def_property_readonly("accepted", [](const Run& r) { return r.result && r.result->accepted; },
                             "The goal was reached (halted, or all laps) with no violation.")
      .def_property_readonly("violated", [](const Run& r) { return r.result && r.result->violated; },
                             "Remark 1: the observed labels already falsify the formula.")
      .def_property_readonly("stop_reason", [](const Run& r) { return result_of(r).stop_reason; })
      .def_property_readonly("crossings", [](const Run& r) { return result_of(r).crossings; })
      .def_property_readonly("replans", [](const Run& r) { return result_of(r).trajectory.replans.size(); })
      .def_property_readonly("teleports", [](const Run& r) { return result_of(r).trajectory.teleports.size(); })
      .def_property_readonly("divergences", [](const Run& r) { return result_of(r).divergences; })
      .def_property_readonly("missed_transitions", [](const Run& r) { return result_of(r).missed_transitions; })
      .def_property_readonly("no_progress", [](const Run& r) { return result_of(r).no_progress; },
                             "The run stopped early: it made no progress towards acceptance.")
      .def_property_readonly("laps", [](const Run& r) { return result_of(r).laps_completed; })
      .def_property_readonly("min_speed_factor", [](const Run& r) { return result_of(r).min_speed_factor; })
      .def_property_readonly("notes", [](const Run& r) { return result_of(r).notes; })
      .def_property_readonly("seconds", [](const Run& r) { return result_of(r).seconds; }, "Wall-clock seconds.")
      .def_property_readonly("simulated_time", [](const Run& r) {
        const auto& s = result_of(r).trajectory.samples;
        return s.empty() ? 0.0 : s.back().t;
      })
      .def_property_readonly("observed_word", [](const Run& r) { return word_to_python(result_of(r).observed_word); },
                             "The labels of the triangles entered, as (prefix, cycle).")
      .def_property_readonly("observed_word_satisfies", [](const Run& r) {
        return logic::evaluate(r.task->formula(), result_of(r).observed_word);
      })
      .def_property_readonly("trajectory", [](const Run& r) { result_of(r);
        return Trajectory{r.result};
      })
      .def(
          "to_json",
          [](const Run& r, std::optional<std::string> path) {
            std::string text = hy::trajectory_json(result_of(r), r.task->plan(), world_label(r),
                                                   logic::to_string(r.task->formula()));
            if (path) {
              std::ofstream out(*path);
              if (out) out << text;
              if (!out) throw UsageError(*path + ": cannot write the trajectory file");
            }
            return text;
          },
          py::arg("path") = py::none(),
          "TRAJ.json as `tlmp simulate --out` writes it (also to `path` when given).")
      .def("__repr__", [](const Run& r) {
        if (!r.result) return std::string("<tlmp.Run: no plan>");
        return std::string("<tlmp.Run ") + (r.result->accepted ? "accepted" : r.result->violated ? "violated" : "not accepted") +
               ", " + std::to_string(r.result->crossings) + " crossings>";
      });

  m.def(
      "simulate",
      [](py::handle world, py::handle formula, std::size_t teleports, std::uint64_t seed, std::optional<double> sample_dt,
         std::size_t laps, bool slow_down, const std::string& cost, std::optional<std::pair<double, double>> start,
         std::size_t max_replans, double max_time, std::vector<std::pair<double, std::pair<double, double>>> script,
         std::optional<double> max_area, std::optional<double> max_edge, std::optional<double> min_angle,
         std::size_t max_cycle_work, unsigned threads, std::optional<std::string> sampling,
         std::size_t progress_repeats) {
        return simulate(world, formula,
                        SimulateArgs{teleports, seed, sample_dt, laps, slow_down, cost, start, max_replans, max_time,
                                     std::move(script), max_area, max_edge, min_angle, max_cycle_work, threads,
                                     std::move(sampling), progress_repeats});
      },
      py::arg("world"), py::arg("formula"), py::kw_only(), py::arg("teleports") = 0, py::arg("seed") = 0,
      py::arg("sample_dt") = py::none(), py::arg("laps") = 1, py::arg("slow_down") = false, py::arg("cost") = "hops",
      py::arg("start") = py::none(), py::arg("max_replans") = hy::ExecutionOptions{}.max_replans,
      py::arg("max_time") = hy::ExecutionOptions{}.max_time,
      py::arg("script") = std::vector<std::pair<double, std::pair<double, double>>>{},
      py::arg("max_area") = py::none(), py::arg("max_edge") = py::none(), py::arg("min_angle") = py::none(),
      py::arg("max_cycle_work") = automata::SearchOptions{}.max_cycle_work, py::arg("threads") = 0u,
      py::arg("sampling") = py::none(), py::arg("progress_repeats") = 50,
      "Algorithm 3 (`tlmp simulate`): plans, then runs the robot under the supervisor against "
      "`teleports` random jumps (seed `seed`) or a `script` of (t, (x, y)) jumps; event-driven "
      "supervision, or sampled every `sample_dt` seconds: `sampling='safe'` (the default, no "
      "transition missed) or `'plain'` (the paper's Fig. 1). A run without progress stops after "
      "`progress_repeats` repeats (0: never), as in `tlmp simulate`.");
}

}  // namespace tlmp::python
