// Plans the paper's Example 1 (or any world and LTL₋X formula) with the installed tlmp
// libraries: parse φ, then planning::load_task runs Algorithm 1 — load and triangulate the
// world (Sec. III), translate φ into a Büchi automaton (Sec. IV), and search the product
// D' × B for an optimal plan (Sec. V).
//   plan_example [WORLD.json [FORMULA]]
// Exit status: 0 with a plan, 1 when none exists, 2 for bad input.
#include <exception>
#include <iostream>
#include <string>
#include <variant>

#include "tlmp/logic/parse.hpp"
#include "tlmp/planning/task.hpp"

namespace pl = tlmp::planning;

int main(int argc, char** argv) {
  const std::string world_file = argc > 1 ? argv[1] : "experiments/worlds/example1.json";
  const std::string formula = argc > 2 ? argv[2] : "F area1 & F area2 & F area3 & F area4";
  try {
    const tlmp::logic::ParseResult parsed = tlmp::logic::parse_formula(formula);
    if (const auto* error = std::get_if<tlmp::logic::ParseError>(&parsed)) {
      std::cerr << error->to_string(formula) << '\n';
      return 2;
    }
    const tlmp::logic::Formula phi = std::get<tlmp::logic::Formula>(parsed);

    const pl::Task task = pl::load_task(world_file, phi);
    for (const std::string& warning : task.warnings()) std::cerr << "warning: " << warning << '\n';
    const pl::Plan& plan = task.plan();

    if (!plan.satisfiable) {
      std::cout << "no plan: " << (plan.diagnosis ? plan.diagnosis->message : "") << '\n';
      return 1;
    }
    std::cout << "plan for " << formula << " on " << world_file << '\n'
              << "  cost:  " << plan.cost << '\n'
              << "  steps: " << plan.prefix.size() + plan.cycle.size() << " (prefix "
              << plan.prefix.size() << ", cycle " << plan.cycle.size() << ")\n"
              << "  halts: " << (plan.halts ? "yes" : "no") << '\n'
              << "  sizes: " << task.triangulation().num_triangles() << " triangles, "
              << task.automaton().num_states() << " Büchi states, " << plan.stats.product_states
              << " product states\n";
    return 0;
  } catch (const pl::TaskError& e) {  // the world, the mesh, the start point or φ
    std::cerr << "plan_example: error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {  // a limit of translation, product or search
    std::cerr << "plan_example: error: " << e.what() << '\n';
    return 2;
  }
}
