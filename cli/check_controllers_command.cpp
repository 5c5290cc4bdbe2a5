// `tlmp check-controllers`: the bisimulation certificate of the triangle controllers (paper
// Sec. I and III; docs/verify.md "Controller certificate") on a world file — every (triangle,
// exit edge) pair and every terminal controller of its triangulation, or only the controllers
// the plan for FORMULA uses — with the algebraic margins, the SUNDIALS confirmation and the
// observation-preservation check, as text or JSON.
#include "check_controllers_command.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <limits>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common.hpp"
#include "planning_options.hpp"
#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/planning/plan.hpp"
#include "tlmp/planning/task.hpp"
#include "tlmp/verify/certificate.hpp"

namespace tlmp::cli {

namespace {

using nlohmann::json;
namespace ab = tlmp::abstraction;
namespace au = tlmp::automata;
namespace pl = tlmp::planning;
namespace ve = tlmp::verify;

/// The most random interior points per controller --interior-points accepts.
constexpr long long kMaxInteriorPoints = 100'000;

struct CheckArgs {
  std::string world;
  std::string formula;
  std::string from;
  std::string cost;
  pl::MeshOverrides mesh;
  bool no_numerical = false;
  std::string interior_points;
  std::string seed;
  bool certificates = false;
  bool json = false;
  AutomatonSource source;
};

ve::CertificateOptions certificate_options(const CheckArgs& args) {
  ve::CertificateOptions options;
  options.numerical = !args.no_numerical;
  if (!args.seed.empty()) options.seed = seed_number("--seed", args.seed);
  if (!args.interior_points.empty()) {
    options.interior_points = whole_number("--interior-points", args.interior_points, 1, kMaxInteriorPoints);
  }
  return options;
}

void print_header(const CheckArgs& args, const ab::Triangulation& t, const std::string& formula,
                  std::optional<std::size_t> uses) {
  std::cout << "world:          " << args.world << '\n'
            << "triangles:      " << t.num_triangles() << '\n';
  if (formula.empty()) {
    std::cout << "controllers of: every (triangle, exit edge) pair and every terminal controller\n";
    return;
  }
  std::cout << "formula:        " << formula << '\n';
  if (uses) std::cout << "controllers of: the plan (" << *uses << " controllers)\n";
}

int run_check_controllers(const CheckArgs& args) {
  const ve::CertificateOptions options = certificate_options(args);
  const bool planned = !args.formula.empty() || !args.source.automaton.empty();
  if (!planned && !args.source.translator.empty()) throw UsageError("--translator translates FORMULA: give one");
  if (!planned && (!args.from.empty() || !args.cost.empty())) {
    throw UsageError(std::string(!args.from.empty() ? "--from" : "--cost") +
                     " is only meaningful with FORMULA (the plan's controllers)");
  }
  if (!args.cost.empty()) cost_model(args.cost);
  std::optional<logic::Formula> phi;
  if (planned) phi = specification_or_automaton(args.formula, args.source);
  const std::shared_ptr<const pl::Scene> scene = load_scene(args.world, args.mesh);
  const ab::Workspace& w = scene->world;
  const ab::Triangulation& t = scene->triangulation;

  std::vector<ve::ControllerUse> uses;
  std::string formula;
  if (phi) {
    formula = args.formula.empty() ? "automaton " + args.source.automaton : logic::to_string(*phi);
    pl::TaskOptions task_options;
    apply_automaton_source(args.source, task_options);
    task_options.plan.cost = cost_model(args.cost.empty() ? "hops" : args.cost);
    task_options.start = start_option(args.from);
    const pl::Task task = make_task(scene, *phi, task_options);
    const pl::Plan& plan = task.plan();
    if (!plan.satisfiable) {
      const std::string diagnosis = plan.diagnosis ? plan.diagnosis->message : "unsatisfiable";
      if (args.json) {
        print_json({{"world", args.world},
                    {"formula", formula},
                    {"triangles", t.num_triangles()},
                    {"satisfiable", false},
                    {"diagnosis", diagnosis}});
      } else {
        print_header(args, t, formula, std::nullopt);
        std::cout << "plan:           none\n"
                  << "diagnosis:      " << diagnosis << '\n';
      }
      std::cerr << "tlmp: no plan: " << diagnosis << '\n';
      return kNegative;
    }
    uses = ve::plan_controllers(t, plan);
  } else {
    uses = ve::all_controllers(t);
  }

  const ve::CertificateReport report = ve::check_controllers(t, w, uses, options);
  if (args.json) {
    json j = json::parse(ve::report_json(report, args.certificates));
    j["world"] = args.world;
    j["formula"] = phi ? json(formula) : json(nullptr);
    j["triangles"] = t.num_triangles();
    j["numerical"] = options.numerical;
    j["seed"] = options.seed;
    j["interior_points"] = options.interior_points;
    if (phi) j["satisfiable"] = true;
    print_json(j);
  } else {
    print_header(args, t, formula, uses.size());
    std::cout << ve::report_text(report);
  }
  return report.ok() ? kSuccess : kNegative;
}

}  // namespace

void register_check_controllers_command(CLI::App& app, int& status) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* command = app.add_subcommand(
      "check-controllers", "certify the triangle controllers (bisimulation)");
  command->footer(wrapped(
      "Checks the bisimulation property of the triangle controllers: invariance, flow, input "
      "bound, exit-time bound, shared exit edge, terminal convergence, confirmed by SUNDIALS "
      "runs, and observation preservation; of every controller of the world, or of those the "
      "plan for FORMULA uses. Exit 0 when all are certified, 1 when something fails."));
  command->add_option("WORLD", args->world, "world file (JSON)")->required();
  command->add_option("FORMULA", args->formula,
                      "LTL formula over the world's region names: check only its plan's controllers");
  add_automaton_options(*command, args->source);
  command->add_option("--from", args->from, "start point X,Y of the plan (default: the world's initial point)");
  command->add_option("--cost", args->cost,
                      "the plan's cost model: hops (fewest triangle crossings, default) or length");
  add_mesh_options(*command, args->mesh);
  command->add_flag("--no-numerical", args->no_numerical,
                    "algebraic checks only (no SUNDIALS confirmation runs)");
  command->add_option("--interior-points", args->interior_points,
                      "random interior starting points per controller (default 5)");
  command->add_option("--seed", args->seed, "seed of the random interior points (default 0)");
  command->add_flag("--certificates", args->certificates,
                    "with --json: one object per controller with its margins and witness");
  command->add_flag("--json", args->json,
                    "print one JSON object: certified, controllers, exit_controllers, "
                    "terminal_controllers, numerical_runs, observation_preserving, the weakest "
                    "margins, seconds, violations [{triangle, exit_edge, condition, vertex, edge, "
                    "value, bound, message}]");
  command->callback([args, &status] { status = run_check_controllers(*args); });
}

}  // namespace tlmp::cli
