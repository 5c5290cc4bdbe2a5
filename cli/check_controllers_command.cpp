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
#include "tlmp/automata/emptiness.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/planning/plan.hpp"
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
  bool no_numerical = false;
  std::string interior_points;
  std::string seed;
  bool certificates = false;
  bool json = false;
};

/// A whole number in [min, max] given to `option`.
std::size_t whole_number(const std::string& option, const std::string& text, long long min, long long max) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(begin, &end, 10);
  if (text.empty() || end != begin + text.size() || errno == ERANGE || v < min || v > max) {
    throw UsageError(option + " '" + text + "': expected a whole number from " + std::to_string(min) +
                     " to " + std::to_string(max));
  }
  return static_cast<std::size_t>(v);
}

/// --seed: a whole number from 0 to 2^64 − 1 (a negative one is refused, not wrapped).
std::uint64_t seed_of(const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(begin, &end, 10);
  if (text.empty() || !std::isdigit(static_cast<unsigned char>(text.front())) ||
      end != begin + text.size() || errno == ERANGE) {
    throw UsageError("--seed '" + text + "': expected a whole number from 0 to " +
                     std::to_string(std::numeric_limits<std::uint64_t>::max()));
  }
  return static_cast<std::uint64_t>(v);
}

ve::CertificateOptions certificate_options(const CheckArgs& args) {
  ve::CertificateOptions options;
  options.numerical = !args.no_numerical;
  if (!args.seed.empty()) options.seed = seed_of(args.seed);
  if (!args.interior_points.empty()) {
    options.interior_points = whole_number("--interior-points", args.interior_points, 1, kMaxInteriorPoints);
  }
  return options;
}

/// The world and its triangulation (the world's mesh options), bad input as UsageError.
std::pair<ab::Workspace, ab::Triangulation> load(const CheckArgs& args) {
  ab::Workspace w;
  try {
    w = ab::load_world(args.world);
  } catch (const ab::WorldError& e) {
    throw UsageError(e.what());
  }
  try {
    ab::Triangulation t = ab::triangulate(w, w.mesh);
    return {std::move(w), std::move(t)};
  } catch (const ab::TriangulationError& e) {
    throw UsageError(args.world + ": " + e.what());
  }
}

/// As `tlmp plan` does: the translator groups the world's disjoint regions as exclusive, which
/// makes φ's automaton empty when φ needs two of them at once; the reason is then the world,
/// not φ, so the diagnosis is made with the plain automaton.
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

/// The plan for FORMULA from --from or the world's initial point (Algorithms 1–2), as `tlmp
/// plan` makes it.
pl::Plan plan_for(const CheckArgs& args, const ab::Workspace& w, const ab::Triangulation& t,
                  logic::Formula phi) {
  std::optional<ab::Point> start;
  if (!args.from.empty()) start = parse_point(args.from);
  else start = w.initial;
  if (!start) throw UsageError(args.world + ": the world has no initial point: give --from X,Y");
  if (!t.locate(*start).triangle) {
    throw UsageError("--from " + point_text(*start) + ": the point is not in the free space of " + args.world);
  }
  const au::TranslateOptions translate_options = pl::translate_options_for(t, phi);
  std::optional<au::Buchi> b;
  try {
    b.emplace(au::translate(phi, translate_options));
  } catch (const au::TranslationLimit& e) {
    throw UsageError(e.what());
  }
  for (const logic::Formula& ap : phi.aps()) {
    const auto& regions = t.region_names();
    if (std::find(regions.begin(), regions.end(), ap.ap_name()) == regions.end()) {
      std::cerr << "tlmp: warning: " << ap.ap_name() << " is not a region of " << args.world
                << ": it is false everywhere\n";
    }
  }
  pl::PlanOptions options;
  options.cost = cost_model(args.cost.empty() ? "hops" : args.cost);
  try {
    const pl::Planner planner(t, *b, *start, options);
    pl::Plan plan = planner.plan();
    refine_diagnosis(plan, t, phi, translate_options, *start);
    return plan;
  } catch (const au::ProductLimit& e) {
    throw UsageError(e.what());
  } catch (const au::SearchLimit& e) {
    throw UsageError(e.what());
  }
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
  if (args.formula.empty() && (!args.from.empty() || !args.cost.empty())) {
    throw UsageError(std::string(!args.from.empty() ? "--from" : "--cost") +
                     " is only meaningful with FORMULA (the plan's controllers)");
  }
  if (!args.cost.empty()) cost_model(args.cost);
  std::optional<logic::Formula> phi;
  if (!args.formula.empty()) phi = read_specification(args.formula);
  auto [w, t] = load(args);

  std::vector<ve::ControllerUse> uses;
  std::string formula;
  if (phi) {
    formula = logic::to_string(*phi);
    const pl::Plan plan = plan_for(args, w, t, *phi);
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
      "check-controllers",
      "certify the triangle controllers (the bisimulation property): invariance, flow, input bound, "
      "exit-time bound, shared exit edge, terminal convergence, confirmed by SUNDIALS runs, and "
      "observation preservation; of every controller of the world, or those the plan for FORMULA "
      "uses; exit 0 when all are certified, 1 when something fails");
  command->add_option("WORLD", args->world, "world file (JSON)")->required();
  command->add_option("FORMULA", args->formula,
                      "LTL formula over the world's region names: check only its plan's controllers");
  command->add_option("--from", args->from, "start point X,Y of the plan (default: the world's initial point)");
  command->add_option("--cost", args->cost,
                      "the plan's cost model: hops (fewest triangle crossings, default) or length");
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
