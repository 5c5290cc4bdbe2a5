// tlmp.verify and tlmp.check_controllers: the continuous semantics of a trajectory (Sec. IV-B)
// with its earliest failure and robustness, and the bisimulation certificate of the triangle
// controllers (Sec. I and III).
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "tlmp/hybrid/supervisor.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/verify/certificate.hpp"
#include "tlmp/verify/continuous.hpp"
#include "tlmp/verify/trajectory.hpp"

namespace tlmp::python {

namespace {

namespace ve = tlmp::verify;
namespace pl = tlmp::planning;

/// The path of a verify() argument: a tlmp.Run or tlmp.Trajectory, a TRAJ.json file name, a
/// dict in that format, or a pair (t, xy) of arrays (t: N, xy: N x 2).
ve::TimedPath path_arg(py::handle trajectory) {
  if (py::isinstance<Run>(trajectory)) {
    const Run& r = py::cast<const Run&>(trajectory);
    if (!r.result) throw UsageError("the run has no trajectory: its task has no plan");
    return ve::timed_path(r.result->trajectory);
  }
  if (py::isinstance<Trajectory>(trajectory)) return ve::timed_path(py::cast<const Trajectory&>(trajectory).result->trajectory);
  if (py::isinstance<py::str>(trajectory) || py::hasattr(trajectory, "__fspath__")) {
    return ve::load_trajectory(py::cast<std::string>(py::module_::import("os").attr("fspath")(trajectory)));
  }
  if (py::isinstance<py::dict>(trajectory)) {
    const std::string text = py::cast<std::string>(py::module_::import("json").attr("dumps")(trajectory));
    return ve::parse_trajectory(text, "trajectory");
  }
  const py::sequence pair = py::reinterpret_borrow<py::sequence>(trajectory);
  if (!py::isinstance<py::sequence>(trajectory) || py::len(pair) != 2) {
    throw UsageError("trajectory: expected a tlmp.Run, a tlmp.Trajectory, a TRAJ.json path, a dict "
                     "{samples: [[t, x, y], ...]} or a pair (t, xy) of arrays");
  }
  auto t = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(pair[0]);
  auto xy = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(pair[1]);
  if (!t || !xy || t.ndim() != 1 || xy.ndim() != 2 || xy.shape(1) != 2 || xy.shape(0) != t.shape(0)) {
    throw UsageError("trajectory (t, xy): expected t of shape (N,) and xy of shape (N, 2)");
  }
  py::list samples;
  auto tv = t.unchecked<1>();
  auto xv = xy.unchecked<2>();
  for (py::ssize_t i = 0; i < t.shape(0); ++i) samples.append(py::make_tuple(tv(i), xv(i, 0), xv(i, 1)));
  py::dict d;
  d["samples"] = samples;
  const std::string text = py::cast<std::string>(py::module_::import("json").attr("dumps")(d));
  return ve::parse_trajectory(text, "trajectory");
}

ve::BoundaryConvention boundaries_arg(const std::string& name) {
  if (name == "closed") return ve::BoundaryConvention::Closed;
  if (name == "entered") return ve::BoundaryConvention::Entered;
  throw UsageError("boundaries '" + name +
                   "': expected closed (regions are closed sets) or entered (each instant reads the region entered)");
}

/// As `tlmp verify`: every proposition of the formula must name a region.
void check_propositions(logic::Formula f, const abstraction::Workspace& w, const std::string& world) {
  std::string names;
  for (const abstraction::Region& r : w.regions) names += (names.empty() ? "" : ", ") + r.name;
  for (const logic::Formula& ap : f.aps()) {
    bool known = false;
    for (const abstraction::Region& r : w.regions) known = known || r.name == ap.ap_name();
    if (!known) {
      throw UsageError("proposition '" + ap.ap_name() + "' names no region of " + world +
                       (names.empty() ? " (it has no regions)" : " (its regions: " + names + ")"));
    }
  }
}

std::string world_source(py::handle world) {
  if (py::isinstance<World>(world)) return py::cast<const World&>(world).source;
  return py::cast<const Triangulation&>(world).scene->label;
}

struct Verdict {
  ve::Verdict verdict;
};

}  // namespace

void bind_verify(py::module_& m) {
  py::class_<Verdict>(m, "Verdict", R"doc(
The continuous verdict of a trajectory (Sec. IV-B): whether it satisfies the formula and
stays in the free space, the earliest failure with its explanation, and the robustness.)doc")
      .def_property_readonly("satisfied", [](const Verdict& v) { return v.verdict.satisfied; })
      .def_property_readonly("formula_holds", [](const Verdict& v) { return v.verdict.formula_holds; })
      .def_property_readonly("leaves_free_space_at", [](const Verdict& v) { return v.verdict.leaves_free_space_at; })
      .def_property_readonly(
          "failure",
          [](const Verdict& v) -> py::object {
            if (!v.verdict.failure) return py::none();
            const ve::Failure& f = *v.verdict.failure;
            py::dict d;
            d["subformula"] = logic::to_string(f.subformula);
            d["time"] = f.time;
            d["until"] = std::isfinite(f.until) ? py::object(py::float_(f.until)) : py::object(py::none());
            d["instant"] = f.instant;
            d["piece"] = f.piece;
            d["explanation"] = f.explanation;
            return d;
          },
          "{subformula, time, until, instant, piece, explanation} of the earliest failure, or None.")
      .def_property_readonly("robustness", [](const Verdict& v) { return v.verdict.robustness; },
                             "Spatial robustness degree (> 0: satisfied with that much room), or None.")
      .def_property_readonly("robustness_resolution", [](const Verdict& v) { return v.verdict.robustness_resolution; })
      .def_property_readonly("pieces", [](const Verdict& v) { return v.verdict.pieces; })
      .def_property_readonly("duration", [](const Verdict& v) { return v.verdict.duration; })
      .def("__bool__", [](const Verdict& v) { return v.verdict.satisfied; })
      .def("__repr__", [](const Verdict& v) {
        return std::string("<tlmp.Verdict ") + (v.verdict.satisfied ? "satisfied" : "violated") + ">";
      });

  m.def(
      "verify",
      [](py::handle world, py::handle formula, py::handle trajectory, const std::string& boundaries, bool robustness,
         std::optional<double> resolution) {
        ve::VerifyOptions options;
        options.boundaries = boundaries_arg(boundaries);
        options.robustness = robustness;
        if (resolution) {
          if (!std::isfinite(*resolution) || !(*resolution > 0)) {
            throw UsageError("resolution: expected a finite number > 0 (a distance in world units)");
          }
          options.robustness_resolution = *resolution;
        }
        const logic::Formula phi = formula_arg(formula);
        if (phi.uses_next()) {
          throw UsageError(logic::to_string(phi) + ": the continuous semantics (Sec. IV-B) has no next: X is not allowed");
        }
        const abstraction::Workspace& w = workspace_arg(world);
        check_propositions(phi, w, world_source(world));
        const ve::TimedPath path = path_arg(trajectory);
        py::gil_scoped_release release;
        return Verdict{ve::verify_trajectory(w, phi, path, options)};
      },
      py::arg("world"), py::arg("formula"), py::arg("trajectory"), py::kw_only(), py::arg("boundaries") = "closed",
      py::arg("robustness") = true, py::arg("resolution") = py::none(),
      "`tlmp verify`: the trajectory (a tlmp.Run or tlmp.Trajectory, a TRAJ.json path, a dict "
      "{samples: [[t, x, y], ...]} or a pair (t, xy)) against the formula by the continuous "
      "semantics, on its exact observation signal.");

  m.def(
      "check_controllers",
      [](py::handle world, py::handle formula, std::optional<std::pair<double, double>> start, const std::string& cost,
         bool numerical, std::size_t interior_points, std::uint64_t seed, bool certificates,
         std::optional<double> max_area, std::optional<double> max_edge, std::optional<double> min_angle) {
        ve::CertificateOptions options;
        options.numerical = numerical;
        options.seed = seed;
        if (interior_points == 0) throw UsageError("interior_points: expected a whole number >= 1");
        options.interior_points = interior_points;
        if (formula.is_none() && start) throw UsageError("start is only meaningful with a formula (the plan's controllers)");
        const pl::CostModel cost_model = cost_arg(cost);
        std::optional<logic::Formula> phi;
        if (!formula.is_none()) phi = formula_arg(formula);
        std::shared_ptr<const pl::Scene> scene = scene_arg(world, mesh_arg(max_area, max_edge, min_angle));
        py::dict out;
        std::string report;
        {
          py::gil_scoped_release release;
          std::vector<ve::ControllerUse> uses;
          if (phi) {
            pl::TaskOptions task_options;
            task_options.plan.cost = cost_model;
            if (start) task_options.start = abstraction::Point(start->first, start->second);
            const pl::Task task(scene, *phi, task_options);
            if (!task.plan().satisfiable) {
              py::gil_scoped_acquire acquire;
              out["formula"] = logic::to_string(*phi);
              out["triangles"] = scene->triangulation.num_triangles();
              out["satisfiable"] = false;
              out["diagnosis"] = task.plan().diagnosis ? task.plan().diagnosis->message : "unsatisfiable";
              return out;
            }
            uses = ve::plan_controllers(scene->triangulation, task.plan());
          } else {
            uses = ve::all_controllers(scene->triangulation);
          }
          report = ve::report_json(ve::check_controllers(scene->triangulation, scene->world, uses, options), certificates);
        }
        out = py::module_::import("json").attr("loads")(report);
        out["formula"] = phi ? py::object(py::str(logic::to_string(*phi))) : py::object(py::none());
        out["triangles"] = scene->triangulation.num_triangles();
        out["numerical"] = numerical;
        out["seed"] = seed;
        out["interior_points"] = interior_points;
        if (phi) out["satisfiable"] = true;
        return out;
      },
      py::arg("world"), py::arg("formula") = py::none(), py::kw_only(), py::arg("start") = py::none(),
      py::arg("cost") = "hops", py::arg("numerical") = true, py::arg("interior_points") = 5, py::arg("seed") = 0,
      py::arg("certificates") = false, py::arg("max_area") = py::none(), py::arg("max_edge") = py::none(),
      py::arg("min_angle") = py::none(),
      "`tlmp check-controllers`: the bisimulation certificate of every controller of the "
      "triangulation, or of those the plan for `formula` uses, as the dict of its --json "
      "output (certified, controllers, the weakest margins, violations, ...).");
}

}  // namespace tlmp::python
