// tlmp.Formula and the word helpers: logic's interned formulas (Sec. IV-A), its printers,
// rewriting, classification, the semantics oracle on lasso words and the random formulas.
#include <cstdint>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "bindings.hpp"
#include "tlmp/logic/classify.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/logic/random.hpp"
#include "tlmp/logic/rewrite.hpp"

namespace tlmp::python {

namespace {

logic::Formula parse_text(const std::string& text) {
  auto result = logic::parse_formula(text);
  if (auto* error = std::get_if<logic::ParseError>(&result)) throw SourcedParseError{*error, text};
  return std::get<logic::Formula>(result);
}

std::vector<logic::Letter> letters_arg(py::handle sequence, const char* what) {
  std::vector<logic::Letter> letters;
  for (py::handle letter : py::iter(sequence)) {
    if (py::isinstance<py::str>(letter)) {
      throw UsageError(std::string("word ") + what + ": a letter is a set of names, not a string");
    }
    logic::Letter names;
    for (py::handle name : py::iter(letter)) names.insert(py::cast<std::string>(name));
    letters.push_back(std::move(names));
  }
  return letters;
}

py::dict classification_dict(const logic::Classification& c) {
  py::dict d;
  d["size"] = c.size;
  d["depth"] = c.depth;
  d["temporal_depth"] = c.temporal_depth;
  d["propositions"] = c.propositions;
  d["boolean"] = c.boolean;
  d["uses_next"] = c.uses_next;
  d["stutter_invariant"] = c.stutter_invariant;
  d["nnf"] = c.nnf;
  d["eventual"] = c.eventual;
  d["universal"] = c.universal;
  d["safety"] = c.safety;
  d["guarantee"] = c.guarantee;
  d["obligation"] = c.obligation;
  d["recurrence"] = c.recurrence;
  d["persistence"] = c.persistence;
  d["hierarchy_class"] = c.hierarchy_class;
  return d;
}

logic::Syntax syntax_arg(const std::string& name) {
  try {
    return logic::parse_syntax_name(name);
  } catch (const std::invalid_argument&) {
    throw UsageError("syntax '" + name + "': expected spot, spin, lbt, latex or unicode");
  }
}

std::vector<std::string> names_of(std::span<const logic::Formula> aps) {
  std::vector<std::string> names;
  for (logic::Formula ap : aps) names.push_back(ap.ap_name());
  return names;
}

}  // namespace

logic::Formula formula_arg(py::handle value) {
  if (py::isinstance<logic::Formula>(value)) return py::cast<logic::Formula>(value);
  if (py::isinstance<py::str>(value)) return parse_text(py::cast<std::string>(value));
  throw UsageError("expected a tlmp.Formula or formula text, got " +
                   py::cast<std::string>(py::str(value.get_type().attr("__name__"))));
}

logic::LassoWord word_arg(py::handle value) {
  if (py::isinstance<py::str>(value)) {
    const std::string text = py::cast<std::string>(value);
    auto parsed = logic::parse_lasso_word(text);
    if (auto* error = std::get_if<logic::ParseError>(&parsed)) throw SourcedParseError{*error, text};
    return std::get<logic::LassoWord>(parsed);
  }
  const py::sequence pair = py::reinterpret_borrow<py::sequence>(value);
  if (!py::isinstance<py::sequence>(value) || py::len(pair) != 2) {
    throw UsageError("a word is lasso text such as 'a; (b; {})' or a pair (prefix, cycle) of lists of sets of names");
  }
  logic::LassoWord w{letters_arg(pair[0], "prefix"), letters_arg(pair[1], "cycle")};
  if (w.cycle.empty()) throw UsageError("word: the cycle must not be empty (an infinite word repeats it)");
  return w;
}

py::tuple word_to_python(const logic::LassoWord& w) {
  return py::make_tuple(py::cast(w.prefix), py::cast(w.cycle));
}

void bind_logic(py::module_& m) {
  py::class_<logic::Formula> formula(m, "Formula", R"doc(
An LTL formula (interned: equal formulas are the same node, so == and hash are O(1)).
Made by tlmp.parse(text) or tlmp.random_formulas; str(f) is Spot's syntax, which parses back
to the same formula.)doc");
  formula
      .def("__str__", [](logic::Formula f) { return logic::to_string(f); })
      .def("__repr__", [](logic::Formula f) { return "tlmp.parse(" + py::repr(py::str(logic::to_string(f))).cast<std::string>() + ")"; })
      .def("__eq__", [](logic::Formula a, py::object b) {
             return py::isinstance<logic::Formula>(b) && a == py::cast<logic::Formula>(b);
           })
      .def("__hash__", [](logic::Formula f) { return f.hash(); })
      .def(py::pickle([](logic::Formula f) { return logic::to_string(f); },
                      [](const std::string& text) { return parse_text(text); }))
      .def("to_string", [](logic::Formula f, const std::string& syntax) { return logic::to_string(f, syntax_arg(syntax)); },
           py::arg("syntax") = "spot",
           "The formula in the syntax of Spot, SPIN/LTL2BA ('spin'), LBT ('lbt'), LaTeX or Unicode.")
      .def("nnf", &logic::to_nnf, "Negation normal form (R, W and M as the duals of U, M and W).")
      .def("simplify", [](logic::Formula f) { return logic::simplify(f); },
           "Equivalence-preserving simplification (docs/rewriting.md), in negation normal form.")
      .def("classify", [](logic::Formula f) { return classification_dict(logic::classify(f)); },
           "What `tlmp ltl classify` reports, as a dict: size, depth, propositions, the syntactic "
           "classes and hierarchy_class.")
      .def("propositions", [](logic::Formula f) { return names_of(f.aps()); },
           "The atomic propositions, sorted by name.")
      .def("evaluate", [](logic::Formula f, py::handle word) { return logic::evaluate(f, word_arg(word)); },
           py::arg("word"),
           "Truth at position 0 of a lasso word (the semantics oracle, Sec. IV-C): lasso text as "
           "`tlmp ltl eval --word` reads it, e.g. 'a; (b; {})', or a pair (prefix, cycle) of lists "
           "of sets of names.")
      .def_property_readonly("size", &logic::Formula::size, "Nodes of the formula written as a tree.")
      .def_property_readonly("depth", &logic::Formula::depth, "Height of the tree.")
      .def_property_readonly("uses_next", &logic::Formula::uses_next,
                             "Whether X occurs (planning needs LTL without next).");

  m.def("parse", &parse_text, py::arg("text"),
        "Parses a formula in Spot's, LTL2BA's or SPIN's spelling; raises tlmp.ParseError with the "
        "line and column.");
  m.def("parse_word", [](py::handle text) { return word_to_python(word_arg(text)); }, py::arg("text"),
        "Parses lasso text ('a; a b; (b; !a)') into the pair (prefix, cycle).");
  m.def("word_to_string", [](py::handle word) { return logic::to_string(word_arg(word)); }, py::arg("word"),
        "The word in lasso text, which parse_word reads back to an equal word.");
  m.def(
      "random_formulas",
      [](std::size_t n, std::uint64_t seed, std::size_t size, const std::vector<std::string>& aps, bool next) {
        if (size == 0 || size > logic::kMaxRandomFormulaSize) {
          throw UsageError("size " + std::to_string(size) + ": expected 1 to " +
                           std::to_string(logic::kMaxRandomFormulaSize));
        }
        if (aps.empty()) throw UsageError("aps: give at least one proposition");
        std::mt19937_64 rng(seed);
        const auto weights = next ? logic::OperatorWeights::ltl() : logic::OperatorWeights::ltl_without_next();
        std::vector<logic::Formula> out;
        out.reserve(n);
        for (std::size_t i = 0; i < n; ++i) out.push_back(logic::random_formula(rng, aps, size, weights));
        return out;
      },
      py::arg("n"), py::kw_only(), py::arg("seed") = 0, py::arg("size") = 15,
      py::arg("aps") = std::vector<std::string>{"a", "b", "c"}, py::arg("next") = true,
      "n random formulas in the manner of Spot's randltl (tree size `size` before "
      "normalisation), reproducible by `seed`; next=False draws LTL without X.");
  m.def(
      "random_words",
      [](std::size_t n, std::uint64_t seed, const std::vector<std::string>& aps, std::size_t max_prefix,
         std::size_t max_cycle) {
        if (max_cycle == 0) throw UsageError("max_cycle: must be at least 1");
        std::mt19937_64 rng(seed);
        py::list out;
        for (std::size_t i = 0; i < n; ++i) out.append(word_to_python(logic::random_lasso_word(rng, aps, max_prefix, max_cycle)));
        return out;
      },
      py::arg("n"), py::kw_only(), py::arg("seed") = 0, py::arg("aps") = std::vector<std::string>{"a", "b", "c"},
      py::arg("max_prefix") = 3, py::arg("max_cycle") = 3,
      "n random lasso words (prefix, cycle), each proposition true with probability 1/2.");
}

}  // namespace tlmp::python
