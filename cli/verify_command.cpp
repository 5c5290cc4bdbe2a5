// `tlmp verify`: the continuous semantics (paper Sec. IV-B) of a trajectory — TRAJ.json of
// `tlmp simulate --out` or a hand-written {"samples": [[t, x, y], …]} — against a formula, on
// the exact observation signal of the path in the world; the earliest failure of a violation and
// the spatial robustness degree (Fainekos & Pappas 2009), as a summary or JSON.
#include "verify_command.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/logic/formula.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/verify/continuous.hpp"
#include "tlmp/verify/trajectory.hpp"

namespace tlmp::cli {

namespace {

using nlohmann::json;
namespace ab = tlmp::abstraction;
namespace ve = tlmp::verify;

struct VerifyArgs {
  std::string world;
  std::string formula;
  std::string trajectory;
  std::string boundaries = "closed";
  std::string resolution;
  bool no_robustness = false;
  bool json = false;
};

ve::BoundaryConvention boundary_convention(const std::string& name) {
  if (name == "closed") return ve::BoundaryConvention::Closed;
  if (name == "entered") return ve::BoundaryConvention::Entered;
  throw UsageError("--boundaries '" + name + "': expected closed (regions are closed sets) or entered (each "
                   "instant reads the region entered)");
}

/// --resolution: a finite number > 0; absent, the default of VerifyOptions.
double resolution_of(const std::string& text) {
  if (text.empty()) return 0;
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end != begin + text.size() || !std::isfinite(v) || !(v > 0))
    throw UsageError("--resolution '" + text + "': expected a finite number > 0 (a distance in world units)");
  return v;
}

/// The check of the continuous semantics on the formula that needs the world (read_specification
/// has rejected next): every proposition a region.
void check_formula(logic::Formula f, const ab::Workspace& w, const std::string& world) {
  std::string names;
  for (const ab::Region& r : w.regions) names += (names.empty() ? "" : ", ") + r.name;
  for (const logic::Formula& ap : f.aps()) {
    const bool known = std::any_of(w.regions.begin(), w.regions.end(),
                                   [&](const ab::Region& r) { return r.name == ap.ap_name(); });
    if (!known) {
      throw UsageError("proposition '" + ap.ap_name() + "' names no region of " + world +
                       (names.empty() ? " (it has no regions)" : " (its regions: " + names + ")"));
    }
  }
}

struct Task {
  ab::Workspace world;
  logic::Formula phi = logic::Formula::tt();
  ve::TimedPath path;
  ve::VerifyOptions options;
};

Task load_task(const VerifyArgs& args) {
  Task task;
  task.options.boundaries = boundary_convention(args.boundaries);
  task.options.robustness = !args.no_robustness;
  task.options.robustness_resolution = resolution_of(args.resolution);
  // The formula's syntax first: it needs no file.
  task.phi = read_specification(args.formula);
  try {
    task.world = ab::load_world(args.world);
  } catch (const ab::WorldError& e) {
    throw UsageError(e.what());
  }
  check_formula(task.phi, task.world, args.world);
  try {
    task.path = ve::load_trajectory(args.trajectory);
  } catch (const ve::TrajectoryError& e) {
    throw UsageError(e.what());
  }
  return task;
}

/// "at t = 3.25", "on (3.25, 4)" or "on (3.25, ∞)".
std::string when(bool instant, double time, double until) {
  if (instant) return "at t = " + number_text(time);
  return "on (" + number_text(time) + ", " + number_text(until) + ")";
}

json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json verdict_json(const VerifyArgs& args, const Task& task, const ve::Verdict& v, double seconds) {
  json failure = nullptr;
  if (v.failure) {
    const ve::Failure& f = *v.failure;
    failure = {{"subformula", logic::to_string(f.subformula)},
               {"time", f.time},
               {"until", std::isfinite(f.until) ? json(f.until) : json(nullptr)},
               {"instant", f.instant},
               {"piece", f.piece},
               {"explanation", f.explanation}};
  }
  return {{"world", args.world},
          {"formula", logic::to_string(task.phi)},
          {"trajectory", args.trajectory},
          {"samples", task.path.points.size()},
          {"cycle_from", optional_number(task.path.cycle_from)},
          {"boundaries", args.boundaries},
          {"satisfied", v.satisfied},
          {"formula_holds", v.formula_holds},
          {"leaves_free_space_at", optional_number(v.leaves_free_space_at)},
          {"failure", failure},
          {"robustness", optional_number(v.robustness)},
          {"robustness_resolution", v.robustness ? json(v.robustness_resolution) : json(nullptr)},
          {"pieces", v.pieces},
          {"duration", v.duration},
          {"seconds", seconds}};
}

void print_verdict(const VerifyArgs& args, const Task& task, const ve::Verdict& v, double seconds) {
  const double t0 = task.path.points.front().t;
  std::cout << "world:        " << args.world << '\n'
            << "formula:      " << logic::to_string(task.phi) << '\n'
            << "trajectory:   " << args.trajectory << " (" << task.path.points.size() << " samples, t = "
            << number_text(t0) << " to " << number_text(t0 + v.duration) << ")\n"
            << "boundaries:   " << args.boundaries
            << (task.options.boundaries == ve::BoundaryConvention::Closed ? " (regions are closed sets)"
                                                                          : " (each instant reads the region entered)")
            << '\n'
            << "signal:       " << v.pieces << " pieces"
            << (task.path.cycle_from ? ", periodic from t = " + number_text(*task.path.cycle_from) : std::string())
            << '\n'
            << "verdict:      " << (v.satisfied ? "satisfied" : "violated") << '\n';
  if (v.failure) {
    const ve::Failure& f = *v.failure;
    std::cout << "failure:      " << logic::to_string(f.subformula) << " fails " << when(f.instant, f.time, f.until)
              << '\n'
              << "              " << f.explanation << '\n';
  }
  if (v.leaves_free_space_at)
    std::cout << "free space:   the path leaves the free space at t = " << number_text(*v.leaves_free_space_at) << '\n';
  if (v.robustness)
    std::cout << "robustness:   " << number_text(*v.robustness) << " (resolution " << number_text(v.robustness_resolution)
              << ")\n";
  std::cout << "time:         " << number_text(seconds) << " s\n";
}

int run_verify(const VerifyArgs& args) {
  const Task task = load_task(args);
  const auto start = std::chrono::steady_clock::now();
  const ve::Verdict v = ve::verify_trajectory(task.world, task.phi, task.path, task.options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (args.json)
    print_json(verdict_json(args, task, v, seconds));
  else
    print_verdict(args, task, v, seconds);
  return v.satisfied ? kSuccess : kNegative;
}

}  // namespace

void register_verify_command(CLI::App& app, int& status) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* command = app.add_subcommand(
      "verify", "check a trajectory by the continuous semantics");
  command->footer(wrapped(
      "Checks a trajectory (TRAJ.json of simulate --out, or {\"samples\": [[t, x, y], ...]}) "
      "against FORMULA by the continuous semantics (Sec. IV-B) on its exact observation signal, "
      "with the earliest failure and the spatial robustness. Exit 0 when satisfied, 1 when "
      "violated."));
  command->add_option("WORLD", args->world, "world file (JSON)")->required();
  command->add_option("FORMULA", args->formula, "LTL formula without X over the world's region names")->required();
  command->add_option("TRAJ", args->trajectory, "trajectory file (JSON)")->required();
  command->add_option("--boundaries", args->boundaries,
                      "closed: regions are closed sets, a touch of a boundary holds for its instant; entered: "
                      "each instant reads the region entered just after it, as the supervisor sees it")
      ->capture_default_str();
  command->add_option("--resolution", args->resolution,
                      "R > 0: sampling distance of the robustness (default: 1/200 of the free space's "
                      "bounding-box diagonal)");
  command->add_flag("--no-robustness", args->no_robustness, "skip the robustness degree");
  command->add_flag("--json", args->json,
                    "print one JSON object: satisfied, formula_holds, leaves_free_space_at, failure {subformula, "
                    "time, until, instant, explanation}, robustness, robustness_resolution, pieces, duration, "
                    "boundaries, ...");
  command->callback([args, &status] { status = run_verify(*args); });
}

}  // namespace tlmp::cli
