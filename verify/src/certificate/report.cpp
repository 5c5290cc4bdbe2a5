// The controller certificate's report (certificate.hpp): each controller built and checked by
// the algebraic and, when asked, the numerical half, the weakest margins over them, and the
// observation-preserving property of the triangulation.

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

#include "common.hpp"
#include "tlmp/verify/certificate.hpp"

namespace tlmp::verify {

using namespace detail;

namespace {

namespace ab = tlmp::abstraction;
namespace hy = tlmp::hybrid;
using Clock = std::chrono::steady_clock;

/// The triangle observation_violation's message names ("… triangle N …"), if any.
std::optional<TriangleId> named_triangle(const std::string& message) {
  const std::string key = "triangle ";
  const std::size_t at = message.find(key);
  if (at == std::string::npos) return std::nullopt;
  std::size_t end = at + key.size();
  std::uint64_t id = 0;
  bool digits = false;
  while (end < message.size() && std::isdigit(static_cast<unsigned char>(message[end])) && id < (1ULL << 32)) {
    id = 10 * id + static_cast<std::uint64_t>(message[end] - '0');
    digits = true;
    ++end;
  }
  if (!digits || id >= (1ULL << 32)) return std::nullopt;
  return TriangleId(static_cast<std::uint32_t>(id));
}

void validate_uses(const ab::Triangulation& t, std::span<const ControllerUse> uses) {
  for (const ControllerUse& use : uses) {
    if (use.triangle.index() >= t.num_triangles()) {
      throw std::invalid_argument("check_controllers: triangle " + std::to_string(use.triangle.value()) +
                                  " is out of range (the triangulation has " +
                                  std::to_string(t.num_triangles()) + " triangles)");
    }
    if (use.successor && !hy::shared_edge(t, use.triangle, *use.successor)) {
      throw std::invalid_argument("check_controllers: triangle " + std::to_string(use.successor->value()) +
                                  " is not a neighbour of triangle " +
                                  std::to_string(use.triangle.value()));
    }
  }
}

/// One controller judged: its certificate, its violations, and whether it could be built at
/// all (only built controllers have margins).
struct Judgement {
  ControllerCertificate cert;
  std::vector<Violation> found;
  bool built = true;
};

std::vector<Violation> not_built(TriangleId q, std::optional<int> edge, Condition c,
                                 const std::string& what) {
  Recorder r(q, edge);
  r.add(c, std::nullopt, edge, 0, 0, what);
  return r.take();
}

/// The exit controller of `use`: built, checked algebraically, and confirmed numerically.
Judgement judge_exit(const ab::Triangulation& t, const ControllerUse& use,
                     const CertificateOptions& options) {
  Judgement j;
  j.cert.use = use;
  const int edge = *hy::shared_edge(t, use.triangle, *use.successor);
  j.cert.exit_edge = edge;
  try {
    const hy::ExitController c = hy::make_exit_controller(t, use.triangle, edge, options.controllers);
    j.found = check_exit_controller(t, c, *use.successor, options.controllers, &j.cert);
    if (options.numerical) {
      std::vector<Violation> numerical = simulate_exit_controller(t, c, options, &j.cert);
      j.found.insert(j.found.end(), numerical.begin(), numerical.end());
    }
  } catch (const hy::ControllerError& failure) {
    j.found = not_built(use.triangle, edge, Condition::ExitSpeed,
                        std::string("no exit controller could be built: ") + failure.what());
    j.built = false;
  } catch (const std::invalid_argument& failure) {
    j.found = not_built(use.triangle, edge, Condition::Geometry,
                        std::string("no exit controller could be built: ") + failure.what());
    j.built = false;
  }
  return j;
}

/// The terminal controller of `use`'s triangle, likewise.
Judgement judge_terminal(const ab::Triangulation& t, const ControllerUse& use,
                         const CertificateOptions& options) {
  Judgement j;
  j.cert.use = use;
  try {
    const hy::TerminalController c = hy::make_terminal_controller(t, use.triangle, options.controllers);
    j.found = check_terminal_controller(t, c, options.controllers, &j.cert);
    if (options.numerical) {
      std::vector<Violation> numerical = simulate_terminal_controller(t, c, options, &j.cert);
      j.found.insert(j.found.end(), numerical.begin(), numerical.end());
    }
  } catch (const std::invalid_argument& failure) {
    j.found = not_built(use.triangle, std::nullopt, Condition::Geometry,
                        std::string("no terminal controller could be built: ") + failure.what());
    j.built = false;
  }
  return j;
}

/// The weakest margins (only built controllers count; exit-only figures over exit controllers).
void weakest_margins(CertificateReport& report, const std::vector<bool>& built) {
  bool first = true, first_exit = true;
  for (std::size_t k = 0; k < report.certificates.size(); ++k) {
    const ControllerCertificate& c = report.certificates[k];
    if (!built[k]) continue;
    if (first) {
      report.min_invariance_margin = c.invariance_margin;
      report.min_input_margin = c.input_margin;
      first = false;
    }
    report.min_invariance_margin = std::min(report.min_invariance_margin, c.invariance_margin);
    report.min_input_margin = std::min(report.min_input_margin, c.input_margin);
    if (!c.use.successor) continue;
    if (first_exit) {
      report.min_flow_margin = c.flow_margin;
      report.min_exit_speed = c.exit_speed;
      first_exit = false;
    }
    report.min_flow_margin = std::min(report.min_flow_margin, c.flow_margin);
    report.min_exit_speed = std::min(report.min_exit_speed, c.exit_speed);
    report.max_exit_time_bound = std::max(report.max_exit_time_bound, c.exit_time_bound);
  }
}

/// The observation-preserving property of the triangulation, a violation when it fails.
void check_observations(CertificateReport& report, const ab::Triangulation& t, const ab::Workspace& w) {
  if (const std::optional<std::string> failure = ab::observation_violation(t, w)) {
    report.observation_preserving = false;
    Violation v;
    v.triangle = named_triangle(*failure).value_or(TriangleId(0));
    v.condition = Condition::ObservationPreserving;
    v.message = *failure;
    report.violations.push_back(std::move(v));
  }
}

}  // namespace

CertificateReport check_controllers(const ab::Triangulation& t, const ab::Workspace& w,
                                    std::span<const ControllerUse> uses,
                                    const CertificateOptions& options) {
  const auto start = Clock::now();
  validate_options(options, "check_controllers");
  validate_uses(t, uses);
  CertificateReport report;
  std::vector<bool> built;
  for (const ControllerUse& use : uses) {
    if (use.successor) {
      ++report.exit_controllers;
    } else {
      ++report.terminal_controllers;
    }
    Judgement j = use.successor ? judge_exit(t, use, options) : judge_terminal(t, use, options);
    j.cert.certified = j.found.empty();
    report.numerical_runs += j.cert.numerical_runs;
    report.certificates.push_back(j.cert);
    built.push_back(j.built);
    for (Violation& v : j.found) report.violations.push_back(std::move(v));
  }
  weakest_margins(report, built);
  check_observations(report, t, w);
  report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return report;
}

}  // namespace tlmp::verify
