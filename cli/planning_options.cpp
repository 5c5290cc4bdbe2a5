#include "planning_options.hpp"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include <chrono>
#include <fstream>
#include <iterator>
#include <variant>

#include "common.hpp"
#include "tlmp/automata/io.hpp"
#include "tlmp/automata/product.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/crosscheck/tool.hpp"
#include "tlmp/logic/print.hpp"

namespace tlmp::cli {

namespace {

/// One coordinate of --from: a finite number and nothing else.
double coordinate(const std::string& text, const std::string& whole) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (text.empty() || end != begin + text.size() || !std::isfinite(v)) {
    throw UsageError("--from '" + whole + "': expected X,Y (two finite numbers separated by a comma)");
  }
  return v;
}

}  // namespace

abstraction::Point parse_point(const std::string& text) {
  const auto comma = text.find(',');
  if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos) {
    throw UsageError("--from '" + text + "': expected X,Y (two finite numbers separated by a comma)");
  }
  return {coordinate(text.substr(0, comma), text), coordinate(text.substr(comma + 1), text)};
}

std::string point_text(const abstraction::Point& x) {
  std::ostringstream out;
  out << '(' << x.x() << ", " << x.y() << ')';
  return out.str();
}

planning::CostModel cost_model(const std::string& name) {
  if (name == "hops") return planning::CostModel::Hops;
  if (name == "length") return planning::CostModel::Length;
  throw UsageError("--cost '" + name + "': unknown cost model (use hops or length)");
}

UsageError search_limit_error(const automata::SearchLimit& e) {
  return UsageError(std::string(e.what()) + " (option --max-cycle-work N)");
}

void add_cycle_search_options(CLI::App& command, std::size_t& max_cycle_work, unsigned& threads,
                              bool& optimal) {
  command.add_flag("--optimal", optimal,
                   "search every accepting cycle exactly: the optimal plan, at a cost that grows "
                   "with the square of the product for recurrence tasks (default: a few "
                   "cycles, the plan optimal when lower bounds prove it)");
  command.add_option("--max-cycle-work", max_cycle_work,
                     "stop with an error beyond this many edge relaxations in the searches for "
                     "the accepting cycles (recurrence tasks: one search per accepting product "
                     "state)")
      ->check(at_least_one())
      ->capture_default_str();
  command.add_option("--threads", threads,
                     "threads for the accepting-cycle searches (0: the machine's, when there is "
                     "enough work); the plan is the same on any number")
      ->check(whole_number_at_most(kMaxThreads))
      ->capture_default_str();
}

void add_mesh_options(CLI::App& command, planning::MeshOverrides& mesh) {
  command.add_option("--max-area", mesh.max_area,
                     "refine until no triangle is larger (overrides the world's mesh.max_area)");
  command.add_option("--max-edge", mesh.max_edge,
                     "refine until no edge is longer (overrides mesh.max_edge)");
  command.add_option("--min-angle", mesh.min_angle,
                     "minimum angle in degrees, at most 30 (overrides mesh.min_angle)");
}

std::optional<abstraction::Point> start_option(const std::string& from) {
  if (from.empty()) return std::nullopt;
  return parse_point(from);
}

std::shared_ptr<const planning::Scene> load_scene(const std::string& world,
                                                  const planning::MeshOverrides& mesh) {
  try {
    return std::make_shared<const planning::Scene>(planning::load_scene(world, mesh));
  } catch (const planning::TaskError& e) {
    throw UsageError(e.what());
  }
}

planning::Task make_task(std::shared_ptr<const planning::Scene> scene, logic::Formula phi,
                         const planning::TaskOptions& options) {
  if (!options.start && !scene->world.initial) {
    throw UsageError(scene->label + ": the world has no initial point: give --from X,Y");
  }
  try {
    planning::Task task(std::move(scene), phi, options);
    for (const std::string& warning : task.warnings()) std::cerr << "tlmp: warning: " << warning << '\n';
    return task;
  } catch (const planning::TaskError& e) {
    throw UsageError(e.what());
  } catch (const automata::TranslationLimit& e) {
    throw UsageError(e.what());
  } catch (const automata::ProductLimit& e) {
    throw UsageError(e.what());
  } catch (const automata::SearchLimit& e) {
    throw search_limit_error(e);
  }
}

void add_automaton_options(CLI::App& command, AutomatonSource& source) {
  command.add_option("--translator", source.translator,
                     "translate FORMULA with this tool instead of tlmp's translator, e.g. "
                     "'ltl2tgba -B %f' or 'spin -f %s >%N' (docs/crosscheck.md)");
  command.add_option("--automaton", source.automaton,
                     "use this automaton (HOA or never claim, - for stdin) instead of "
                     "translating FORMULA; its propositions must name regions");
  command.add_option("--translator-timeout", source.timeout, "seconds the --translator may take")
      ->capture_default_str();
}

automata::Buchi read_automaton_file(const std::string& file) {
  std::string text;
  if (file == "-") {
    text.assign(std::istreambuf_iterator<char>(std::cin), {});
  } else {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw UsageError(file + ": cannot open file");
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  automata::ReadResult read = automata::read_automaton(text);
  if (auto* error = std::get_if<logic::ParseError>(&read)) throw UsageError(error->to_string(file));
  return std::get<automata::Buchi>(std::move(read));
}

automata::Buchi run_translator(const std::string& translator, logic::Formula phi, double timeout) {
  if (!(timeout > 0) || timeout > 86400) throw UsageError("--translator-timeout must be in (0, 86400] seconds");
  crosscheck::Tool tool;
  try {
    tool = crosscheck::parse_tool(translator);
  } catch (const std::invalid_argument& e) {
    throw UsageError("--translator '" + translator + "': " + e.what());
  }
  const auto run = crosscheck::run_tool(
      tool, phi, std::chrono::milliseconds(static_cast<long long>(timeout * 1000)));
  if (!run.automaton) {
    throw UsageError("--translator '" + translator + "' on " + logic::to_string(phi) + ": " +
                     std::string(crosscheck::to_string(run.status)) +
                     (run.message.empty() ? "" : ": " + run.message));
  }
  return *run.automaton;
}

void apply_automaton_source(const AutomatonSource& source, planning::TaskOptions& options) {
  if (!source.translator.empty() && !source.automaton.empty()) {
    throw UsageError("give --translator CMD or --automaton FILE, not both");
  }
  if (!source.automaton.empty()) options.automaton = read_automaton_file(source.automaton);
  if (!source.translator.empty()) {
    const AutomatonSource copy = source;
    options.translator = [copy](logic::Formula phi) {
      return run_translator(copy.translator, phi, copy.timeout);
    };
  }
}

logic::Formula specification_or_automaton(const std::string& formula, const AutomatonSource& source) {
  if (!formula.empty()) return read_specification(formula);
  if (source.automaton.empty()) throw UsageError("give FORMULA (or --automaton FILE)");
  if (!source.translator.empty()) throw UsageError("--translator translates FORMULA: give one");
  return logic::Formula::tt();
}

}  // namespace tlmp::cli
