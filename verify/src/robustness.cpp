// Spatial robustness (Fainekos & Pappas, "Robustness of temporal logic specifications for
// continuous-time signals", TCS 2009): the signed distance Dist_d to the regions, and the robust
// semantics of LTL_-X on the resampled path, by the discrete-time backward recurrences
//   ρ(g U h, i) = max(ρ(h, i), min(ρ(g, i), ρ(g U h, i + 1)))   and its dual for R.
// The samples form a lasso, as the pieces of the observation signal do (continuous.cpp): the
// last one is followed by itself (the final state held) or, in a periodic run, by the sample at
// cycle_from; there the recurrence is a least (U, F, M) or greatest (R, G, W) fixpoint in the
// (max, min) lattice, found by two backward passes from −∞ or +∞.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "tlmp/logic/print.hpp"
#include "tlmp/verify/continuous.hpp"

namespace tlmp::verify {
namespace {

using abstraction::Point;
using logic::Formula;
using logic::Op;
using Values = std::vector<double>;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Resampling finer than this many samples is refused rather than exhausting memory.
constexpr std::size_t kMaxSamples = 20'000'000;

std::string format_number(double v) {
  char buffer[64];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
  return std::string(buffer, end);
}

double segment_distance(const Point& x, const Point& a, const Point& b) {
  const Eigen::Vector2d d = b - a;
  const double length2 = d.squaredNorm();
  const double s = length2 > 0 ? std::clamp((x - a).dot(d) / length2, 0.0, 1.0) : 0.0;
  return (x - (a + s * d)).norm();
}

double ring_distance(const Point& x, const abstraction::Polygon& ring) {
  double best = kInfinity;
  for (std::size_t k = 0; k < ring.size(); ++k) {
    best = std::min(best, segment_distance(x, ring[k], ring[(k + 1) % ring.size()]));
  }
  return best;
}

// The path as robust semantics samples it, and the sample the last one is followed by.
struct Samples {
  std::vector<Point> points;
  std::size_t cycle_start = 0;
};

void check_path(const TimedPath& path) {
  const auto& p = path.points;
  if (p.empty()) throw std::invalid_argument("robustness: the path has no points");
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!std::isfinite(p[k].t) || !p[k].x.allFinite()) {
      throw std::invalid_argument("robustness: path point " + std::to_string(k) + " is not finite");
    }
    if (k > 0 && p[k].t < p[k - 1].t) {
      throw std::invalid_argument("robustness: path point " + std::to_string(k) +
                                  " is before the previous one in time");
    }
  }
  if (path.cycle_from && !(*path.cycle_from >= p.front().t && *path.cycle_from < p.back().t)) {
    throw std::invalid_argument("robustness: cycle_from " + format_number(*path.cycle_from) +
                                " is not in [first time, last time) of the path");
  }
}

// Cuts a → b into equal parts no longer than the resolution, appending the inner points.
void subdivide(const Point& a, const Point& b, double resolution, std::vector<Point>& out) {
  const Eigen::Vector2d step = b - a;
  const double parts = std::max(1.0, std::ceil(step.norm() / resolution));
  if (!std::isfinite(parts) || parts + static_cast<double>(out.size()) > kMaxSamples) {
    throw std::invalid_argument("robustness: resolution " + format_number(resolution) +
                                " is too fine for this path (more than " +
                                std::to_string(kMaxSamples) + " samples)");
  }
  for (std::size_t j = 1; static_cast<double>(j) < parts; ++j) {
    out.push_back(a + (static_cast<double>(j) / parts) * step);
  }
}

// Every point the robot is at or arbitrarily close to, and each segment cut finer than the
// resolution (a jump, two points at one time, is not cut). Of the points at one time the robot
// is at the last one, the first one being the left limit (trajectory.hpp); points in between, and
// the points before the last of the first time, are never approached. In a periodic run the robot
// is back at x(cycle_from) at the last time, so of its points only the left limit counts.
Samples resample(const TimedPath& path, double resolution) {
  check_path(path);
  const auto& p = path.points;
  const std::optional<double> cycle_from = path.cycle_from;
  std::size_t end = p.size();
  if (cycle_from) {
    while (p[end - 2].t == p.back().t) --end;
  }
  Samples out;
  std::optional<std::size_t> cycle_start;
  for (std::size_t k = 0; k < end; ++k) {
    if (k > 0 && p[k].t > p[k - 1].t) {
      if (cycle_from && p[k - 1].t < *cycle_from && *cycle_from < p[k].t) {
        const double s = (*cycle_from - p[k - 1].t) / (p[k].t - p[k - 1].t);
        const Point at_cycle = p[k - 1].x + s * (p[k].x - p[k - 1].x);
        subdivide(p[k - 1].x, at_cycle, resolution, out.points);
        cycle_start = out.points.size();
        out.points.push_back(at_cycle);
        subdivide(at_cycle, p[k].x, resolution, out.points);
      } else {
        subdivide(p[k - 1].x, p[k].x, resolution, out.points);
      }
    }
    const bool last_of_its_time = k + 1 == end || p[k + 1].t != p[k].t;
    const bool left_limit = k > 0 && p[k - 1].t != p[k].t;
    if (last_of_its_time && cycle_from && p[k].t == *cycle_from) cycle_start = out.points.size();
    if (last_of_its_time || left_limit) out.points.push_back(p[k].x);
  }
  out.cycle_start = cycle_start.value_or(out.points.size() - 1);
  return out;
}

// The robust semantics on the samples, memoised per subformula node.
class RobustEvaluator {
 public:
  RobustEvaluator(const abstraction::Workspace& w, Samples samples)
      : w_(w), samples_(std::move(samples)) {}

  const Values& rho(Formula f) {
    if (const auto it = memo_.find(f); it != memo_.end()) return it->second;
    Values values = compute(f);
    return memo_.emplace(f, std::move(values)).first->second;
  }

 private:
  std::size_t size() const { return samples_.points.size(); }

  Values compute(Formula f) {
    const std::size_t n = size();
    switch (f.op()) {
      case Op::True:
        return Values(n, kInfinity);
      case Op::False:
        return Values(n, -kInfinity);
      case Op::Ap:
        return proposition(f.ap_name());
      case Op::Not:
        return map(rho(f.child(0)), [](double a) { return -a; });
      case Op::And:
      case Op::Or: {
        const bool conjunction = f.is(Op::And);
        Values out(n, conjunction ? kInfinity : -kInfinity);
        for (Formula c : f.children()) {
          const Values& v = rho(c);
          for (std::size_t i = 0; i < n; ++i) {
            out[i] = conjunction ? std::min(out[i], v[i]) : std::max(out[i], v[i]);
          }
        }
        return out;
      }
      case Op::Implies:
        return zip(rho(f.child(0)), rho(f.child(1)),
                   [](double a, double b) { return std::max(-a, b); });
      case Op::Equiv:
        return zip(rho(f.child(0)), rho(f.child(1)),
                   [](double a, double b) { return std::min(std::max(-a, b), std::max(-b, a)); });
      case Op::Finally:
        return until_like(Values(n, kInfinity), rho(f.child(0)), kLeast);
      case Op::Globally:
        return release_like(Values(n, -kInfinity), rho(f.child(0)), kGreatest);
      case Op::Until:
        return until_like(rho(f.child(0)), rho(f.child(1)), kLeast);
      case Op::WeakUntil:
        return until_like(rho(f.child(0)), rho(f.child(1)), kGreatest);
      case Op::Release:
        return release_like(rho(f.child(0)), rho(f.child(1)), kGreatest);
      case Op::StrongRelease:
        return release_like(rho(f.child(0)), rho(f.child(1)), kLeast);
      case Op::Next:
        break;
    }
    throw std::invalid_argument(
        "the continuous semantics has no next operator, but the formula "
        "contains '" +
        logic::to_string(f) + "'");
  }

  Values proposition(const std::string& name) const {
    const auto it = std::find_if(w_.regions.begin(), w_.regions.end(),
                                 [&](const abstraction::Region& r) { return r.name == name; });
    if (it == w_.regions.end()) {
      throw std::invalid_argument("the proposition '" + name +
                                  "' names no region of the workspace");
    }
    const auto region = static_cast<std::size_t>(it - w_.regions.begin());
    Values out(size());
    for (std::size_t i = 0; i < size(); ++i)
      out[i] = signed_distance(w_, region, samples_.points[i]);
    return out;
  }

  template <class Fn>
  static Values map(const Values& a, Fn fn) {
    Values out(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) out[i] = fn(a[i]);
    return out;
  }

  template <class Fn>
  static Values zip(const Values& a, const Values& b, Fn fn) {
    Values out(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) out[i] = fn(a[i], b[i]);
    return out;
  }

  // The bottom and top of the lattice, where the fixpoint iterations on the cycle start.
  static constexpr double kLeast = -kInfinity;
  static constexpr double kGreatest = kInfinity;

  // Solves X(i) = step(i, X(next(i))) backwards over the lasso of samples (file comment).
  template <class Step>
  Values backwards(Step step, double start) const {
    const std::size_t n = size();
    const std::size_t c = samples_.cycle_start;
    Values out(n);
    double after_last = start;
    for (int pass = 0; pass < 2; ++pass) {
      for (std::size_t i = n; i-- > c;) out[i] = step(i, i + 1 == n ? after_last : out[i + 1]);
      after_last = out[c];
    }
    for (std::size_t i = c; i-- > 0;) out[i] = step(i, out[i + 1]);
    return out;
  }

  // sup over j ≥ i of min(h(j), inf over [i, j) of g).
  Values until_like(const Values& g, const Values& h, double start) const {
    return backwards(
        [&](std::size_t i, double later) { return std::max(h[i], std::min(g[i], later)); }, start);
  }

  Values release_like(const Values& g, const Values& h, double start) const {
    return backwards(
        [&](std::size_t i, double later) { return std::min(h[i], std::max(g[i], later)); }, start);
  }

  const abstraction::Workspace& w_;
  Samples samples_;
  std::unordered_map<Formula, Values> memo_;
};

}  // namespace

double signed_distance(const abstraction::Workspace& w, std::size_t region, const Point& x) {
  if (region >= w.regions.size()) {
    throw std::out_of_range("signed_distance: region index " + std::to_string(region) +
                            " is out of range (the workspace has " +
                            std::to_string(w.regions.size()) + " regions)");
  }
  // The boundary of the region within the free space is that of its clipped polygons; the
  // distance to it is the distance to the region from outside and to its complement from inside.
  double distance = kInfinity;
  for (const auto& piece : w.regions[region].in_free_space) {
    distance = std::min(distance, ring_distance(x, piece.outer));
    for (const auto& hole : piece.holes) distance = std::min(distance, ring_distance(x, hole));
  }
  return abstraction::region_contains(w, region, x) ? distance : -distance;
}

double robustness(const abstraction::Workspace& w, Formula f, const TimedPath& path,
                  double resolution) {
  if (!(resolution > 0)) {
    throw std::invalid_argument("robustness: the resolution must be positive, not " +
                                format_number(resolution));
  }
  for (Formula ap : f.aps()) {
    const bool known =
        std::any_of(w.regions.begin(), w.regions.end(),
                    [&](const abstraction::Region& r) { return r.name == ap.ap_name(); });
    if (!known) {
      throw std::invalid_argument("the proposition '" + ap.ap_name() +
                                  "' names no region of the workspace");
    }
  }
  if (f.uses_next()) {
    throw std::invalid_argument("the continuous semantics has no next operator, but the formula '" +
                                logic::to_string(f) + "' uses X");
  }
  RobustEvaluator evaluator(w, resample(path, resolution));
  return evaluator.rho(f).front();
}

}  // namespace tlmp::verify
