// `tlmp simulate`: the closed-loop hybrid controller (Algorithm 3 with Remark 1) on a world
// file — the task of Algorithms 1–2 (planning::Task), then simulate the robot under the
// supervisor, against the adversary of Definition 1 — with a summary or JSON, the trajectory
// file TRAJ.json and a Fig.-1-like SVG.
#include "simulate_command.hpp"

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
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
#include "tlmp/hybrid/supervisor.hpp"
#include "tlmp/hybrid/trajectory_file.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/logic/semantics.hpp"
#include "tlmp/planning/plan.hpp"
#include "tlmp/planning/task.hpp"

namespace tlmp::cli {

namespace {

using nlohmann::json;
namespace ab = tlmp::abstraction;
namespace au = tlmp::automata;
namespace hy = tlmp::hybrid;
namespace pl = tlmp::planning;

/// The most teleports --teleports accepts (Definition 1 allows any finite number; beyond this
/// the run would be about the adversary, not the robot).
constexpr long long kMaxTeleports = 1'000'000;

/// The progress check of tlmp simulate (ExecutionOptions::progress_repeats): a plan's run sees
/// each product state once between accepting visits, a replanning run a few times.
constexpr std::size_t kProgressRepeats = 50;

struct SimulateArgs {
  std::string world;
  std::string formula;
  std::string from;
  std::string teleports = "0";
  std::uint64_t seed = 0;
  std::optional<double> sample_dt;
  bool slow_down = false;
  std::string sampling;
  std::string laps = "1";
  std::string cost = "hops";
  std::string max_replans;
  std::size_t max_cycle_work = au::SearchOptions{}.max_cycle_work;
  unsigned threads = 0;
  bool optimal = false;
  pl::MeshOverrides mesh;
  std::string svg;
  std::string out;
  bool json = false;
  AutomatonSource source;  // --translator / --automaton: B from another tool
};

void write_text(const std::string& file, const std::string& what, const std::string& text) {
  std::ofstream out(file);
  if (out) out << text;
  if (!out) throw UsageError(file + ": cannot write the " + what);
}

struct Settings {
  hy::ExecutionOptions execution;
  hy::AdversaryOptions adversary;
  pl::PlanOptions plan;
};

Settings settings_of(const SimulateArgs& args) {
  Settings s;
  s.plan.cost = cost_model(args.cost);
  s.plan.max_cycle_work = args.max_cycle_work;
  s.plan.threads = args.threads;
  s.plan.optimal = args.optimal;
  s.adversary.teleports = whole_number("--teleports", args.teleports, 0, kMaxTeleports);
  s.adversary.seed = args.seed;
  s.execution.laps = whole_number("--laps", args.laps, 1, 1'000'000);
  if (!args.max_replans.empty()) {
    s.execution.max_replans = whole_number("--max-replans", args.max_replans, 0, 1'000'000'000);
  }
  if (args.sample_dt) {
    if (!(*args.sample_dt > 0) || !std::isfinite(*args.sample_dt)) {
      std::ostringstream message;
      message << "--sample-dt " << *args.sample_dt << ": the sampling interval must be a finite number > 0";
      throw UsageError(message.str());
    }
    s.execution.mode = hy::SupervisionMode::Sampled;
    s.execution.sample_dt = *args.sample_dt;
  }
  if (!args.sampling.empty()) {
    if (!args.sample_dt) throw UsageError("--sampling applies to sampled supervision only: give --sample-dt too");
    if (args.sampling != "safe" && args.sampling != "plain") {
      throw UsageError("--sampling " + args.sampling + ": expected safe or plain");
    }
  }
  s.execution.sampling = args.sampling == "plain" ? hy::Sampling::Plain : hy::Sampling::Safe;
  s.execution.progress_repeats = kProgressRepeats;
  if (args.slow_down && !args.sample_dt) {
    throw UsageError("--slow-down applies to sampled supervision only: give --sample-dt too");
  }
  s.execution.slow_down = args.slow_down;
  return s;
}

std::string sampling_name(const SimulateArgs& args) { return args.sampling.empty() ? "safe" : args.sampling; }

std::string supervision_text(const SimulateArgs& args) {
  if (!args.sample_dt) return "event-driven (every crossing)";
  std::ostringstream out;
  out << "sampled every " << *args.sample_dt << " s, " << sampling_name(args);
  if (args.slow_down) out << ", slowing down after repeated misses";
  return out.str();
}

std::string outcome(const hy::ExecutionResult& r) {
  if (r.accepted) return "accepted";
  if (r.violated) return "violated";
  return "not accepted";
}

double simulated_time(const hy::ExecutionResult& r) {
  return r.trajectory.samples.empty() ? 0 : r.trajectory.samples.back().t;
}

json summary_json(const SimulateArgs& args, const pl::Task& task, const Settings& s, const pl::Plan& plan,
                  const hy::ExecutionResult* r) {
  const pl::PlanStats& stats = plan.stats;
  json j = {{"world", args.world},
            {"formula", logic::to_string(task.formula())},
            {"from", {task.start().x(), task.start().y()}},
            {"mode", args.sample_dt ? "sampled" : "event-driven"},
            {"sample_dt", args.sample_dt ? json(*args.sample_dt) : json(nullptr)},
            {"sampling", args.sample_dt ? json(sampling_name(args)) : json(nullptr)},
            {"slow_down", args.slow_down},
            {"seed", args.seed},
            {"cost_model", args.cost},
            {"triangles", stats.triangles},
            {"buchi_states", stats.buchi_states},
            {"product_states", stats.product_states},
            {"full_product_states", stats.full_product_states},
            {"satisfiable", plan.satisfiable}};
  if (!r) {
    j["accepted"] = false;
    j["violated"] = false;
    j["diagnosis"] = plan.diagnosis ? json(plan.diagnosis->message) : json(nullptr);
    return j;
  }
  j["accepted"] = r->accepted;
  j["violated"] = r->violated;
  j["stop_reason"] = r->stop_reason;
  j["crossings"] = r->crossings;
  j["replans"] = r->trajectory.replans.size();
  j["teleports"] = r->trajectory.teleports.size();
  j["teleports_requested"] = s.adversary.teleports;
  j["divergences"] = r->divergences;
  j["missed_transitions"] = r->missed_transitions;
  j["min_speed_factor"] = r->min_speed_factor;
  j["no_progress"] = r->no_progress;
  j["simulator"] = {{"steps", r->simulator_stats.steps},
                    {"rhs_evaluations", r->simulator_stats.rhs_evaluations},
                    {"root_evaluations", r->simulator_stats.root_evaluations}};
  j["laps"] = r->laps_completed;
  j["laps_requested"] = s.execution.laps;
  j["halts"] = plan.halts;
  j["samples"] = r->trajectory.samples.size();
  j["simulated_time"] = simulated_time(*r);
  j["seconds"] = r->seconds;
  j["observed_word"] = logic::to_string(r->observed_word);
  j["observed_word_satisfies"] = logic::evaluate(task.formula(), r->observed_word);
  j["notes"] = r->notes;
  j["svg"] = args.svg.empty() ? json(nullptr) : json(args.svg);
  j["out"] = args.out.empty() ? json(nullptr) : json(args.out);
  return j;
}

void print_summary(const SimulateArgs& args, const pl::Task& task, const Settings& s, const pl::Plan& plan,
                   const hy::ExecutionResult* r) {
  const pl::PlanStats& stats = plan.stats;
  std::cout << "world:        " << args.world << '\n'
            << "formula:      " << logic::to_string(task.formula()) << '\n'
            << "start:        " << point_text(task.start()) << '\n'
            << "triangles:    " << stats.triangles << '\n'
            << "automaton:    " << stats.buchi_states << " Büchi states\n"
            << "product:      " << stats.product_states << " reachable states (|Q|·|S| + |S0|: "
            << stats.full_product_states << ")\n";
  if (!r) {
    std::cout << "plan:         none\n"
              << "diagnosis:    " << (plan.diagnosis ? plan.diagnosis->message : "") << '\n';
    return;
  }
  std::cout << "plan:         " << plan.prefix.size() << " prefix steps, "
            << (plan.halts ? "halts" : "then a cycle of " + std::to_string(plan.cycle.size()) + " steps")
            << " (" << args.cost << ")\n"
            << "supervision:  " << supervision_text(args) << '\n'
            << "adversary:    " << s.adversary.teleports << " random teleports (seed " << args.seed << ")\n"
            << "result:       " << outcome(*r) << " (" << r->stop_reason << ")\n"
            << "crossings:    " << r->crossings << '\n'
            << "teleports:    " << r->trajectory.teleports.size() << '\n'
            << "divergences:  " << r->divergences << '\n'
            << "missed:       " << r->missed_transitions << " transitions\n"
            << "replans:      " << r->trajectory.replans.size() << '\n';
  if (!plan.halts) std::cout << "laps:         " << r->laps_completed << " of " << s.execution.laps << '\n';
  std::ostringstream time;
  time << std::fixed << std::setprecision(3) << simulated_time(*r) << " s simulated, " << r->seconds
       << " s wall";
  std::cout << "time:         " << time.str() << '\n'
            << "word ⊨ φ:     " << (logic::evaluate(task.formula(), r->observed_word) ? "yes" : "no") << '\n';
  for (const std::string& note : r->notes) std::cout << "note:         " << note << '\n';
  if (!args.out.empty()) std::cout << "trajectory:   " << args.out << '\n';
  if (!args.svg.empty()) std::cout << "svg:          " << args.svg << '\n';
}

int run_simulate(const SimulateArgs& args) {
  const Settings settings = settings_of(args);
  const logic::Formula phi = read_specification(args.formula);
  pl::TaskOptions options;
  options.plan = settings.plan;
  options.start = start_option(args.from);
  apply_automaton_source(args.source, options);
  const pl::Task task = make_task(load_scene(args.world, args.mesh), phi, options);
  const pl::Plan& plan = task.plan();
  if (!plan.satisfiable) {
    if (args.json) print_json(summary_json(args, task, settings, plan, nullptr));
    else print_summary(args, task, settings, plan, nullptr);
    std::cerr << "tlmp: no plan: " << (plan.diagnosis ? plan.diagnosis->message : "unsatisfiable") << '\n';
    return kNegative;
  }
  hy::ExecutionResult result;
  try {
    result = hy::run_closed_loop(task.triangulation(), task.automaton(), task.planner(), task.start(),
                                 settings.execution,
                                 settings.adversary);
  } catch (const hy::SimulationError& e) {
    throw UsageError(std::string("simulation failed: ") + e.what());
  } catch (const hy::ControllerError& e) {
    throw UsageError(std::string("no controller: ") + e.what());
  }
  if (!args.out.empty()) {
    write_text(args.out, "trajectory file",
               hy::trajectory_json(result, plan, args.world, logic::to_string(task.formula())));
  }
  if (!args.svg.empty()) {
    write_text(args.svg, "SVG file",
               ab::draw_svg(task.scene().world, &task.triangulation(), ab::SvgOptions{}, hy::trajectory_overlays(result)));
  }
  if (args.json) print_json(summary_json(args, task, settings, plan, &result));
  else print_summary(args, task, settings, plan, &result);
  return result.accepted ? kSuccess : kNegative;
}

}  // namespace

void register_simulate_command(CLI::App& app, int& status) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* command = app.add_subcommand(
      "simulate", "simulate the closed-loop controller (Algorithm 3)");
  command->footer(wrapped(
      "The robot follows the plan under a supervisor that replans after divergences, against an "
      "adversary that teleports it (Definition 1). Exit 0 when the task is completed, 1 when it "
      "is violated or not completed (also when the run stops for making no progress: the same "
      "triangle and Büchi states seen again and again; the reason is stop_reason)."));
  command->add_option("WORLD", args->world, "world file (JSON)")->required();
  command->add_option("FORMULA", args->formula, "LTL formula over the world's region names")->required();
  add_automaton_options(*command, args->source);
  command->add_option("--from", args->from, "start point X,Y (default: the world's initial point)");
  command->add_option("--teleports", args->teleports,
                      "K: the adversary teleports the robot K times, at random instants, to random "
                      "points that keep the formula satisfiable (Definition 1)")
      ->capture_default_str();
  command->add_option("--seed", args->seed, "seed of the adversary's random choices")->capture_default_str();
  command->add_option("--sample-dt", args->sample_dt,
                      "sampled supervision: the supervisor sees the position only every DT seconds "
                      "(default: event-driven, every crossing)");
  command->add_option("--sampling", args->sampling,
                      "with --sample-dt: safe (default) holds the robot in the next triangle of the plan "
                      "after it crossed into it until the next sample, so no transition is missed; "
                      "plain lets the step's field act on after the crossing and can miss "
                      "transitions (the paper's Fig. 1)");
  command->add_flag("--slow-down", args->slow_down,
                    "with --sample-dt: after two replans in a row from the same Büchi state, halve "
                    "the robot's speed (down to 1/64) until one from another state, so that "
                    "samples see it in small regions (not in the paper's Algorithm 3)");
  command->add_option("--laps", args->laps, "rounds of a recurrence plan's cycle before stopping")
      ->capture_default_str();
  command->add_option("--cost", args->cost,
                      "hops: fewest triangle crossings (the paper's plan); length: Euclidean length")
      ->capture_default_str();
  command->add_option("--max-replans", args->max_replans,
                      "stop (not accepted) after this many replans (default 10000)");
  add_cycle_search_options(*command, args->max_cycle_work, args->threads, args->optimal);
  add_mesh_options(*command, args->mesh);
  command->add_option("--svg", args->svg,
                      "draw the world, its triangles and the trajectory to FILE, divergences circled");
  command->add_option("--out", args->out,
                      "write the trajectory to TRAJ.json: samples [[t,x,y],...], transitions, "
                      "teleports, replans, the plan, the world and the formula");
  command->add_flag("--json", args->json,
                    "print one JSON object: crossings, replans, teleports, divergences, "
                    "missed_transitions, violated, accepted, laps, seconds, sizes, ...");
  command->callback([args, &status] { status = run_simulate(*args); });
}

}  // namespace tlmp::cli
