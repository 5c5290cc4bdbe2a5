// The controller certificate's report as JSON and as text (certificate.hpp), and the names of
// the conditions.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "common.hpp"
#include "tlmp/verify/certificate.hpp"

namespace tlmp::verify {

using namespace detail;

std::string_view condition_name(Condition c) {
  switch (c) {
    case Condition::Geometry: return "geometry";
    case Condition::SharedEdge: return "shared-edge";
    case Condition::Invariance: return "invariance";
    case Condition::Flow: return "flow";
    case Condition::ExitSpeed: return "exit-speed";
    case Condition::InputBound: return "input-bound";
    case Condition::Convergence: return "convergence";
    case Condition::NumericalExit: return "numerical-exit";
    case Condition::NumericalTerminal: return "numerical-terminal";
    case Condition::ObservationPreserving: return "observation-preserving";
  }
  return "unknown";
}

namespace {

using nlohmann::json;

/// A number, or null when it is not finite (JSON has no infinity).
json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

template <class T>
json optional_json(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

json point_json(const Point& p) { return json::array({p.x(), p.y()}); }

json violation_json(const Violation& v) {
  return {{"triangle", v.triangle.value()},
          {"exit_edge", optional_json(v.exit_edge)},
          {"condition", std::string(condition_name(v.condition))},
          {"vertex", optional_json(v.vertex)},
          {"edge", optional_json(v.edge)},
          {"value", finite_or_null(v.value)},
          {"bound", finite_or_null(v.bound)},
          {"message", v.message}};
}

json certificate_json(const ControllerCertificate& c) {
  json j = {{"triangle", c.use.triangle.value()},
            {"successor", c.use.successor ? json(c.use.successor->value()) : json(nullptr)},
            {"terminal", !c.use.successor.has_value()},
            {"exit_edge", optional_json(c.exit_edge)},
            {"invariance_margin", finite_or_null(c.invariance_margin)},
            {"input_margin", finite_or_null(c.input_margin)},
            {"numerical_runs", c.numerical_runs},
            {"numerical_worst", finite_or_null(c.numerical_worst)},
            {"certified", c.certified}};
  if (c.use.successor) {
    j["flow_witness"] = point_json(c.flow_witness);
    j["flow_margin"] = finite_or_null(c.flow_margin);
    j["exit_speed"] = finite_or_null(c.exit_speed);
    j["exit_time_bound"] = finite_or_null(c.exit_time_bound);
  } else {
    j["equilibrium"] = point_json(c.equilibrium);
    j["equilibrium_barycentric_min"] = finite_or_null(c.equilibrium_barycentric_min);
    j["max_eigenvalue_real"] = finite_or_null(c.max_eigenvalue_real);
  }
  return j;
}

std::size_t certified_count(const CertificateReport& report) {
  return static_cast<std::size_t>(std::count_if(report.certificates.begin(), report.certificates.end(),
                                                 [](const ControllerCertificate& c) { return c.certified; }));
}

}  // namespace

std::string report_json(const CertificateReport& report, bool certificates) {
  json violations = json::array();
  for (const Violation& v : report.violations) violations.push_back(violation_json(v));
  json j = {{"certified", report.ok()},
            {"controllers", report.exit_controllers + report.terminal_controllers},
            {"exit_controllers", report.exit_controllers},
            {"terminal_controllers", report.terminal_controllers},
            {"certified_controllers", certified_count(report)},
            {"numerical_runs", report.numerical_runs},
            {"observation_preserving", report.observation_preserving},
            {"min_invariance_margin", finite_or_null(report.min_invariance_margin)},
            {"min_input_margin", finite_or_null(report.min_input_margin)},
            {"min_flow_margin", finite_or_null(report.min_flow_margin)},
            {"min_exit_speed", finite_or_null(report.min_exit_speed)},
            {"max_exit_time_bound", finite_or_null(report.max_exit_time_bound)},
            {"seconds", report.seconds},
            {"violations", violations}};
  if (certificates) {
    json list = json::array();
    for (const ControllerCertificate& c : report.certificates) list.push_back(certificate_json(c));
    j["certificates"] = list;
  }
  return j.dump(2);
}

std::string report_text(const CertificateReport& report) {
  std::ostringstream out;
  const std::size_t total = report.exit_controllers + report.terminal_controllers;
  out << "controllers:    " << total << " (" << report.exit_controllers << " exit, "
      << report.terminal_controllers << " terminal), " << certified_count(report) << " certified\n"
      << "numerical runs: " << report.numerical_runs
      << (report.numerical_runs == 0 ? " (numerical confirmation off)\n" : " (SUNDIALS CVODE)\n")
      << "observation:    " << (report.observation_preserving ? "preserving" : "NOT preserving") << '\n'
      << "weakest:        invariance margin " << number(report.min_invariance_margin)
      << ", input margin " << number(report.min_input_margin) << '\n';
  if (report.exit_controllers > 0) {
    out << "                flow margin " << number(report.min_flow_margin) << ", exit speed "
        << number(report.min_exit_speed) << ", exit-time bound " << number(report.max_exit_time_bound)
        << " s\n";
  }
  out << "time:           " << std::fixed << std::setprecision(3) << report.seconds << " s\n"
      << std::defaultfloat;
  if (report.ok()) {
    out << "result:         certified\n";
  } else {
    out << "result:         " << report.violations.size() << " violation"
        << (report.violations.size() == 1 ? "" : "s") << '\n';
    for (const Violation& v : report.violations) {
      out << "  [" << condition_name(v.condition) << "] " << v.message << '\n';
    }
  }
  return out.str();
}

}  // namespace tlmp::verify
