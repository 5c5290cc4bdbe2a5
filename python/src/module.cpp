// tlmp._tlmp: the module, its exception types, and the translation of the libraries' exceptions
// into them, with the messages the command line prints after "tlmp: error: ".
#include <exception>
#include <string>
#include <string_view>

#include "bindings.hpp"
#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/automata/product.hpp"
#include "tlmp/automata/product_search.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/hybrid/controller.hpp"
#include "tlmp/hybrid/simulator.hpp"
#include "tlmp/verify/trajectory.hpp"

namespace tlmp::python {

namespace {

struct Types {
  py::object error, parse_error, world_error, limit_error;
};

Types& types() {
  static Types* t = new Types;  // never destroyed: the interpreter owns the objects at exit
  return *t;
}

py::object new_type(py::module_& m, const char* name, py::handle base, const char* doc) {
  const std::string qualified = std::string("tlmp.") + name;
  py::object type = py::reinterpret_steal<py::object>(
      PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base.ptr(), nullptr));
  if (!type) throw py::error_already_set();
  m.attr(name) = type;
  return type;
}

/// Raises `type(message)` with the given attributes set on the instance.
void raise(const py::object& type, const std::string& message, const py::dict& attributes = {}) {
  py::object instance = type(message);
  for (auto item : attributes) instance.attr(item.first) = item.second;
  PyErr_SetObject(type.ptr(), instance.ptr());
}

/// The field path of a WorldError message `SOURCE: FIELD: what` (docs/worlds.md), or None
/// when the message has none (a JSON syntax error `SOURCE:LINE:COLUMN: …`, a missing file).
py::object field_of(std::string_view message) {
  const auto first = message.find(": ");
  if (first == std::string_view::npos) return py::none();
  const std::string_view rest = message.substr(first + 2);
  const auto second = rest.find(": ");
  if (second == std::string_view::npos || second == 0) return py::none();
  const std::string_view field = rest.substr(0, second);
  if (field.find(' ') != std::string_view::npos) return py::none();
  return py::str(std::string(field));
}

void raise_world_error(const std::string& message) {
  py::dict attributes;
  attributes["field"] = field_of(message);
  raise(types().world_error, message, attributes);
}

void raise_parse_error(const logic::ParseError& error, const std::string& message) {
  py::dict attributes;
  attributes["line"] = error.line;
  attributes["column"] = error.column;
  raise(types().parse_error, message, attributes);
}

void translate(std::exception_ptr pointer) {
  const Types& t = types();
  try {
    std::rethrow_exception(pointer);
  } catch (const SourcedParseError& e) {
    raise_parse_error(e.error, e.error.to_string(e.source));
  } catch (const logic::ParseFailure& e) {
    raise_parse_error(e.error(), e.what());
  } catch (const abstraction::WorldError& e) {
    raise_world_error(e.what());
  } catch (const planning::TaskError& e) {
    if (e.kind() == planning::TaskError::Kind::World) raise_world_error(e.what());
    else raise(t.error, e.what());
  } catch (const automata::TranslationLimit& e) {
    raise(t.limit_error, e.what());
  } catch (const automata::ProductLimit& e) {
    raise(t.limit_error, e.what());
  } catch (const automata::SearchLimit& e) {
    raise(t.limit_error, e.what());
  } catch (const verify::TrajectoryError& e) {
    raise(t.error, e.what());
  } catch (const abstraction::TriangulationError& e) {
    raise(t.error, e.what());
  } catch (const hybrid::SimulationError& e) {
    raise(t.error, std::string("simulation failed: ") + e.what());
  } catch (const hybrid::ControllerError& e) {
    raise(t.error, std::string("no controller: ") + e.what());
  } catch (const logic::FormulaTooDeep& e) {
    raise(t.limit_error, e.what());
  } catch (const std::invalid_argument& e) {
    // The libraries' "throw unless" checks of user input (a start point outside the free
    // space, a bad mesh option, an empty cycle): bad values, so ValueErrors.
    raise(t.error, e.what());
  }
}

}  // namespace

void bind_errors(py::module_& m) {
  Types& t = types();
  t.error = new_type(m, "Error", PyExc_ValueError,
                     "Bad input to tlmp: the message is the command line's (after 'tlmp: error: ').");
  t.parse_error = new_type(m, "ParseError", t.error,
                           "Text that does not parse (a formula, a word, an automaton); `line` and "
                           "`column` are 1-based, as the command line prints them.");
  t.world_error = new_type(m, "WorldError", t.error,
                           "A world that cannot be read or is not valid; `field` is the field path "
                           "of the world format (e.g. 'regions[2].polygon[3]'), or None.");
  t.limit_error = new_type(m, "LimitError", t.error,
                           "A task past one of the explicit limits (Büchi states, product states, "
                           "cycle-search work, formula depth); the message names the limit.");
  py::register_exception_translator(&translate);
}

}  // namespace tlmp::python

PYBIND11_MODULE(_tlmp, m) {
  m.doc() = "The C++ core of the Python package tlmp (import tlmp, not this module).";
  tlmp::python::bind_errors(m);
  tlmp::python::bind_logic(m);
  tlmp::python::bind_automata(m);
  tlmp::python::bind_abstraction(m);
  tlmp::python::bind_planning(m);
  tlmp::python::bind_hybrid(m);
  tlmp::python::bind_verify(m);
}
