#pragma once
// Shared by the binding files of tlmp._tlmp (one per module bound, docs/python.md): the value
// types the Python classes hold, the conversions of words, formulas and worlds from Python
// arguments, and the exceptions the binding code throws for module.cpp to translate.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/automata/buchi.hpp"
#include "tlmp/logic/formula.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/semantics.hpp"
#include "tlmp/planning/task.hpp"

namespace tlmp::hybrid {
struct ExecutionResult;
}

namespace tlmp::python {

namespace py = pybind11;

/// A parse error of text the user gave, with the name the message gives it (the text itself
/// for a formula or a word, as the command line does): becomes tlmp.ParseError.
struct SourcedParseError {
  logic::ParseError error;
  std::string source;
};

/// Bad input the binding code itself detects (a wrong keyword value): becomes tlmp.Error.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A world file or dict, read and validated; `source` names it in messages (the file name).
struct World {
  abstraction::Workspace workspace;
  std::string source;
};

/// A triangulated world (the Scene of Algorithm 1, lines 2-3), shared with the plans on it.
struct Triangulation {
  std::shared_ptr<const planning::Scene> scene;
};

/// The Task of a plan (Algorithm 1 on one world, formula and start), shared with the runs.
struct Plan {
  std::shared_ptr<const planning::Task> task;
};

/// A finished closed-loop run: the result, with the task it ran (for TRAJ.json's plan and
/// formula); `result` is null when the task has no plan.
struct Run {
  std::shared_ptr<const planning::Task> task;
  std::shared_ptr<const hybrid::ExecutionResult> result;
};

/// The trajectory of a run, shared with it.
struct Trajectory {
  std::shared_ptr<const hybrid::ExecutionResult> result;
};

/// The formula of an argument: a tlmp.Formula, or text parsed as `tlmp ltl` parses it.
logic::Formula formula_arg(py::handle value);
/// The word of an argument: lasso text (`'a; (b; {})'`) or a pair (prefix, cycle) of
/// sequences of sets of names. Throws SourcedParseError or UsageError.
logic::LassoWord word_arg(py::handle value);
/// A word as the pair (prefix, cycle) of lists of sets of names.
py::tuple word_to_python(const logic::LassoWord& w);

/// The scene an argument stands for: a tlmp.Triangulation as it is, or a tlmp.World
/// triangulated under its mesh field and `mesh` (the GIL released meanwhile).
std::shared_ptr<const planning::Scene> scene_arg(py::handle world, const planning::MeshOverrides& mesh);
/// The workspace of a tlmp.World or tlmp.Triangulation argument.
const abstraction::Workspace& workspace_arg(py::handle world);
/// The mesh keywords (max_area, max_edge, min_angle) as overrides of the world's mesh field.
planning::MeshOverrides mesh_arg(std::optional<double> max_area, std::optional<double> max_edge,
                                 std::optional<double> min_angle);
/// "hops" or "length"; anything else is a UsageError naming the keyword.
planning::CostModel cost_arg(const std::string& name);

/// An (N, 2) float64 array of points: one copy.
py::array_t<double> points_array(const std::vector<abstraction::Point>& points);

/// B from an external translator (crosscheck's tool templates, e.g. "spin -f %s >%N"), with a
/// time-out in seconds; a failure of the tool is a UsageError naming it and the formula.
automata::Buchi run_translator(const std::string& command, logic::Formula phi, double timeout);

void bind_logic(py::module_& m);
void bind_automata(py::module_& m);
void bind_abstraction(py::module_& m);
void bind_planning(py::module_& m);
void bind_hybrid(py::module_& m);
void bind_verify(py::module_& m);
/// Creates tlmp.Error and its subclasses and the translation of the libraries' exceptions.
void bind_errors(py::module_& m);

}  // namespace tlmp::python
