#pragma once
// Shared by the commands on a world (plan, simulate, check-controllers, triangulate): the
// --from point, the --cost model, the mesh options, the options and the limit error of the
// accepting-cycle searches, and the task of Algorithm 1 with its errors as UsageError.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "common.hpp"
#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/automata/product_search.hpp"
#include "tlmp/planning/plan.hpp"
#include "tlmp/planning/task.hpp"

namespace tlmp::cli {

/// "X,Y" as a point: two finite numbers separated by one comma, else UsageError naming --from.
abstraction::Point parse_point(const std::string& text);

/// "(x, y)" for messages.
std::string point_text(const abstraction::Point& x);

/// "hops" or "length", else UsageError naming --cost.
planning::CostModel cost_model(const std::string& name);

/// --max-cycle-work N, --threads N and --optimal: planning::PlanOptions::max_cycle_work,
/// ::threads and ::optimal.
void add_cycle_search_options(CLI::App& command, std::size_t& max_cycle_work, unsigned& threads,
                              bool& optimal);

/// --max-area, --max-edge and --min-angle: planning::MeshOverrides of the world's mesh field.
void add_mesh_options(CLI::App& command, planning::MeshOverrides& mesh);

/// The start point of --from, or none (the world's initial point) when `from` is empty.
std::optional<abstraction::Point> start_option(const std::string& from);

/// planning::load_scene, with bad input as UsageError; shared, so that the task and the
/// command can both hold it.
std::shared_ptr<const planning::Scene> load_scene(const std::string& world,
                                                  const planning::MeshOverrides& mesh);

/// planning::Task on the scene (Algorithm 1), with bad input and the limits as UsageError and
/// the task's warnings printed on stderr.
planning::Task make_task(std::shared_ptr<const planning::Scene> scene, logic::Formula phi,
                         const planning::TaskOptions& options);

/// --translator CMD and --automaton FILE: where B comes from when not from tlmp's translator.
struct AutomatonSource {
  std::string translator;  ///< a tool command in ltlcross's convention (docs/crosscheck.md)
  std::string automaton;   ///< a HOA or never-claim file, - for standard input
  double timeout = 60;     ///< seconds the translator may take
};

/// Adds --translator CMD, --automaton FILE and --translator-timeout SECONDS to `command`.
void add_automaton_options(CLI::App& command, AutomatonSource& source);

/// The automaton of --automaton FILE (HOA, one automaton, or a never claim), with a bad file as
/// UsageError naming FILE:LINE:COLUMN.
automata::Buchi read_automaton_file(const std::string& file);

/// `translator`'s automaton for φ, a failure of the tool as UsageError with its message.
automata::Buchi run_translator(const std::string& translator, logic::Formula phi, double timeout);

/// Puts the source's automaton or translator into `options` (nothing when neither is given);
/// UsageError when both are.
void apply_automaton_source(const AutomatonSource& source, planning::TaskOptions& options);

/// FORMULA as the task's specification (read_specification), or with --automaton and no
/// FORMULA the formula true, standing only for the task's label; UsageError without either.
logic::Formula specification_or_automaton(const std::string& formula, const AutomatonSource& source);

/// The UsageError for a search that hit its limit: the library's message, with the option
/// that raises the limit.
UsageError search_limit_error(const automata::SearchLimit& e);

}  // namespace tlmp::cli
