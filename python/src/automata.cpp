// tlmp.Buchi, tlmp.translate and tlmp.read_automaton: the translator (LTL2BA's pipeline),
// the peers' formats and the emptiness check with its witness (Sec. IV-D).
#include <chrono>
#include <string>
#include <variant>
#include <vector>

#include "bindings.hpp"
#include "tlmp/automata/buchi.hpp"
#include "tlmp/automata/emptiness.hpp"
#include "tlmp/automata/io.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/crosscheck/tool.hpp"
#include "tlmp/logic/print.hpp"

namespace tlmp::python {

namespace {

namespace au = tlmp::automata;

/// A guard in Spot's syntax ("a & !b", "true"), through the formula printer so that names that
/// are not identifiers come out quoted.
std::string guard_text(const au::Buchi& b, au::Cube c) {
  std::vector<logic::Formula> literals;
  for (std::size_t i = 0; i < b.propositions().size(); ++i) {
    const auto bit = std::uint64_t{1} << i;
    const logic::Formula ap = logic::Formula::ap(b.propositions()[i]);
    if (c.pos & bit) literals.push_back(ap);
    if (c.neg & bit) literals.push_back(logic::Formula::Not(ap));
  }
  return logic::to_string(logic::Formula::And(std::move(literals)));
}

std::vector<unsigned> state_values(const std::vector<au::StateId>& states) {
  std::vector<unsigned> out;
  for (au::StateId s : states) out.push_back(s.value());
  return out;
}

py::object lasso_python(const au::Buchi& b, const std::optional<au::Lasso>& lasso) {
  if (!lasso) return py::none();
  py::dict d;
  d["prefix"] = state_values(lasso->prefix);
  d["cycle"] = state_values(lasso->cycle);
  d["word"] = word_to_python(au::word_of(b, *lasso));
  return d;
}

}  // namespace

automata::Buchi run_translator(const std::string& command, logic::Formula phi, double timeout) {
  if (!(timeout > 0) || timeout > 86400) throw UsageError("timeout must be in (0, 86400] seconds");
  crosscheck::Tool tool;
  try {
    tool = crosscheck::parse_tool(command);
  } catch (const std::invalid_argument& e) {
    throw UsageError("translator '" + command + "': " + e.what());
  }
  const crosscheck::ToolRun run =
      crosscheck::run_tool(tool, phi, std::chrono::milliseconds(static_cast<long long>(timeout * 1000)));
  if (!run.automaton) {
    throw UsageError("translator '" + command + "' on " + logic::to_string(phi) + ": " +
                     std::string(crosscheck::to_string(run.status)) +
                     (run.message.empty() ? "" : ": " + run.message));
  }
  return *run.automaton;
}

void bind_automata(py::module_& m) {
  py::class_<au::Buchi>(m, "Buchi", R"doc(
A state-based Büchi automaton (Def. 3) over the proposition table `propositions`: states are
0 … num_states-1, guards are conjunctions of literals.)doc")
      .def_property_readonly("num_states", &au::Buchi::num_states)
      .def_property_readonly("num_edges", &au::Buchi::num_edges)
      .def_property_readonly("propositions", &au::Buchi::propositions, "The proposition table.")
      .def_property_readonly("name", [](const au::Buchi& b) { return b.name; })
      .def_property_readonly(
          "accepting",
          [](const au::Buchi& b) {
            std::vector<unsigned> out;
            for (std::size_t s = 0; s < b.num_states(); ++s) {
              if (b.is_accepting(au::StateId(static_cast<unsigned>(s)))) out.push_back(static_cast<unsigned>(s));
            }
            return out;
          },
          "The accepting states, ascending.")
      .def_property_readonly("initial", [](const au::Buchi& b) { return state_values(b.initial_states()); },
                             "The initial states.")
      .def(
          "edges",
          [](const au::Buchi& b) {
            py::list out;
            for (std::size_t s = 0; s < b.num_states(); ++s) {
              for (const au::Edge& e : b.out(au::StateId(static_cast<unsigned>(s)))) {
                out.append(py::make_tuple(e.from.value(), guard_text(b, e.guard), e.to.value()));
              }
            }
            return out;
          },
          "Every edge as (source, guard in Spot's syntax, target), by source state.")
      .def("to_hoa", &au::to_hoa, "HOA v1 (Spot's format), which read_automaton reads back.")
      .def("to_never", &au::to_never_claim, "A SPIN never claim in LTL2BA's layout.")
      .def("to_dot", &au::to_dot, "Graphviz DOT.")
      .def("accepts", [](const au::Buchi& b, py::handle word) { return au::accepts(b, word_arg(word)); },
           py::arg("word"), "Whether the automaton accepts the lasso word (text or (prefix, cycle)).")
      .def("find_lasso", [](const au::Buchi& b) { return lasso_python(b, au::find_accepting_lasso(b)); },
           "An accepting lasso {prefix, cycle (states), word (prefix, cycle)}, or None when the "
           "language is empty.")
      .def("__repr__", [](const au::Buchi& b) {
        return "<tlmp.Buchi " + std::to_string(b.num_states()) + " states, " + std::to_string(b.num_edges()) +
               " edges>";
      });

  m.def(
      "translate",
      [](py::handle f, std::optional<std::vector<std::vector<std::string>>> exclusive, std::size_t max_states,
         bool simplify, bool simulation, std::optional<std::string> translator, double timeout) {
        if (translator) {
          const logic::Formula phi = formula_arg(f);
          py::gil_scoped_release release;
          return run_translator(*translator, phi, timeout);
        }
        au::TranslateOptions options;
        if (exclusive) options.exclusive = *exclusive;
        options.max_states = max_states;
        options.simplify_formula = simplify;
        options.simulation = simulation;
        const logic::Formula phi = formula_arg(f);
        py::gil_scoped_release release;
        return au::translate(phi, options);
      },
      py::arg("formula"), py::kw_only(), py::arg("exclusive") = py::none(),
      py::arg("max_states") = au::TranslateOptions{}.max_states, py::arg("simplify") = true,
      py::arg("simulation") = true, py::arg("translator") = py::none(), py::arg("timeout") = 10.0,
      "LTL -> Büchi (Gastin-Oddoux's pipeline, `tlmp translate`). `exclusive`: groups of "
      "propositions of which at most one holds in a letter (disjoint regions); raises "
      "tlmp.LimitError past max_states. `translator`: an external tool instead, as a template "
      "of `tlmp crosscheck --tool` (e.g. 'spin -f %s >%N', 'ltl2tgba -B %f >%H'), killed after "
      "`timeout` seconds; its failure raises tlmp.Error.");
  m.def(
      "read_automaton",
      [](const std::string& text, const std::string& source) {
        au::ReadResult read = au::read_automaton(text);
        if (auto* error = std::get_if<logic::ParseError>(&read)) throw SourcedParseError{*error, source};
        return std::get<au::Buchi>(std::move(read));
      },
      py::arg("text"), py::arg("source") = "automaton",
      "Reads HOA (text starting with 'HOA:') or a SPIN never claim; `source` names the text in "
      "a tlmp.ParseError.");
}

}  // namespace tlmp::python
