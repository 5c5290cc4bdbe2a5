// The continuous semantics of LTL_-X (paper Sec. IV-B) on the piecewise-constant observation
// signal, the explanation of a violation, and the verdict of a trajectory.
//
// Every subformula is constant on every piece (an instant or an open interval), so its truth is
// one bit per piece, computed backwards by the recurrences of continuous.hpp. Two shapes cover
// every temporal operator (the second is the dual of the first):
//   until-like   X(I) = h(I) ∨ (g(I) ∧ X(next)),  X(τ) = h(τ) ∨ (g(τ) ∧ g(I) ∧ X(I))
//   release-like X(I) = h(I) ∧ (g(I) ∨ X(next)),  X(τ) = h(τ) ∧ (g(τ) ∨ g(I) ∨ X(I))
// The pieces form a lasso: the last one is followed by the cycle's first (a periodic signal) or,
// holding the final state forever, by itself. On the cycle the recurrence is a fixpoint — the
// least for U, F, M (something must come), the greatest for R, G, W — found by two backward
// passes from the fixpoint's bottom or top: a witness or counterexample from the cycle's first
// piece lies within one lap, so the first pass gets that piece right and the second the rest.

#include "tlmp/verify/continuous.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <compare>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "tlmp/logic/print.hpp"
#include "tlmp/logic/rewrite.hpp"

namespace tlmp::verify {
namespace {

using logic::Formula;
using logic::Op;
using Bits = std::vector<bool>;

std::string quoted(Formula f) { return "'" + logic::to_string(f) + "'"; }

// A malformed signal would make the recurrences read the wrong neighbour, so its shape is
// checked once: pieces alternate between instants and open intervals, the last one an interval,
// a cycle starting at an instant.
void check_signal(const ObservationSignal& s) {
  if (s.pieces.empty()) throw std::invalid_argument("observation signal: no pieces");
  for (std::size_t i = 0; i < s.pieces.size(); ++i) {
    const SignalPiece& p = s.pieces[i];
    for (std::uint32_t label : p.labels) {
      if (label >= s.regions.size()) {
        throw std::invalid_argument("observation signal: piece " + std::to_string(i) +
                                    " has label " + std::to_string(label) + " but there are " +
                                    std::to_string(s.regions.size()) + " regions");
      }
    }
    if (i + 1 < s.pieces.size() && p.instant == s.pieces[i + 1].instant) {
      throw std::invalid_argument("observation signal: pieces " + std::to_string(i) + " and " +
                                  std::to_string(i + 1) + " are both " +
                                  (p.instant ? "instants" : "intervals"));
    }
  }
  if (s.pieces.back().instant) {
    throw std::invalid_argument(
        "observation signal: the last piece is an instant, not an interval (unbounded, on which "
        "the final state is held, or the end of the cycle)");
  }
  if (s.cycle_start && (*s.cycle_start >= s.pieces.size() || !s.pieces[*s.cycle_start].instant)) {
    throw std::invalid_argument("observation signal: the cycle start " +
                                std::to_string(*s.cycle_start) +
                                " is not an instant of the signal");
  }
}

// The first piece of the cycle the last piece loops back to (itself when the final state is
// held), and the time one lap takes (0 then).
std::size_t cycle_start(const ObservationSignal& s) {
  return s.cycle_start.value_or(s.pieces.size() - 1);
}

double period(const ObservationSignal& s) {
  return s.cycle_start ? s.pieces.back().end - s.pieces[*s.cycle_start].begin : 0;
}

// Rejects what the continuous semantics cannot read, naming it: X (time has no next instant)
// and propositions that are no region of the signal.
void check_formula(Formula f, const std::vector<std::string>& regions) {
  for (Formula ap : f.aps()) {
    if (std::find(regions.begin(), regions.end(), ap.ap_name()) == regions.end()) {
      throw std::invalid_argument("the proposition '" + ap.ap_name() +
                                  "' names no region of the workspace");
    }
  }
  if (!f.uses_next()) return;
  // Names the first X in prefix order.
  std::vector<Formula> stack{f};
  while (!stack.empty()) {
    const Formula g = stack.back();
    stack.pop_back();
    if (g.is(Op::Next)) {
      throw std::invalid_argument(
          "the continuous semantics has no next operator, but the "
          "formula contains " +
          quoted(g));
    }
    for (auto it = g.children().rbegin(); it != g.children().rend(); ++it) stack.push_back(*it);
  }
}

// Truth of subformulas on the pieces, memoised per (interned) node, so that the whole formula
// costs O(pieces × distinct subformulas).
class PieceEvaluator {
 public:
  explicit PieceEvaluator(const ObservationSignal& s) : s_(s) {}

  const Bits& truth(Formula f) {
    if (const auto it = memo_.find(f); it != memo_.end()) return it->second;
    Bits bits = compute(f);
    return memo_.emplace(f, std::move(bits)).first->second;
  }

 private:
  std::size_t size() const { return s_.pieces.size(); }
  bool instant(std::size_t i) const { return s_.pieces[i].instant; }

  Bits compute(Formula f) {
    const std::size_t n = size();
    switch (f.op()) {
      case Op::True:
        return Bits(n, true);
      case Op::False:
        return Bits(n, false);
      case Op::Ap:
        return proposition(f.ap_name());
      case Op::Not:
        return map(truth(f.child(0)), [](bool a) { return !a; });
      case Op::And:
      case Op::Or: {
        const bool conjunction = f.is(Op::And);
        Bits out(n, conjunction);
        for (Formula c : f.children()) {
          const Bits& b = truth(c);
          for (std::size_t i = 0; i < n; ++i)
            out[i] = conjunction ? out[i] && b[i] : out[i] || b[i];
        }
        return out;
      }
      case Op::Implies:
        return zip(truth(f.child(0)), truth(f.child(1)), [](bool a, bool b) { return !a || b; });
      case Op::Equiv:
        return zip(truth(f.child(0)), truth(f.child(1)), [](bool a, bool b) { return a == b; });
      case Op::Finally:
        return until_like(Bits(n, true), truth(f.child(0)), Fixpoint::Least);
      case Op::Globally:
        return release_like(Bits(n, false), truth(f.child(0)), Fixpoint::Greatest);
      case Op::Until:
        return until_like(truth(f.child(0)), truth(f.child(1)), Fixpoint::Least);
      case Op::WeakUntil:
        return until_like(truth(f.child(0)), truth(f.child(1)), Fixpoint::Greatest);
      case Op::Release:
        return release_like(truth(f.child(0)), truth(f.child(1)), Fixpoint::Greatest);
      case Op::StrongRelease:
        return release_like(truth(f.child(0)), truth(f.child(1)), Fixpoint::Least);
      case Op::Next:
        break;
    }
    throw std::invalid_argument("the continuous semantics has no next operator: " + quoted(f));
  }

  Bits proposition(const std::string& name) const {
    const auto it = std::find(s_.regions.begin(), s_.regions.end(), name);
    if (it == s_.regions.end()) {
      throw std::invalid_argument("the proposition '" + name + "' names no region of the signal");
    }
    const auto index = static_cast<std::uint32_t>(it - s_.regions.begin());
    Bits out(size());
    for (std::size_t i = 0; i < size(); ++i) {
      const auto& labels = s_.pieces[i].labels;
      out[i] = std::find(labels.begin(), labels.end(), index) != labels.end();
    }
    return out;
  }

  template <class Fn>
  static Bits map(const Bits& a, Fn fn) {
    Bits out(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) out[i] = fn(a[i]);
    return out;
  }

  template <class Fn>
  static Bits zip(const Bits& a, const Bits& b, Fn fn) {
    Bits out(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) out[i] = fn(a[i], b[i]);
    return out;
  }

  enum class Fixpoint { Least, Greatest };

  // Solves X(i) = step(i, X(next(i))) backwards over the lasso of pieces (file comment).
  template <class Step>
  Bits backwards(Step step, Fixpoint fixpoint) const {
    const std::size_t n = size();
    const std::size_t c = cycle_start(s_);
    Bits out(n);
    bool after_last = fixpoint == Fixpoint::Greatest;
    for (int pass = 0; pass < 2; ++pass) {
      for (std::size_t i = n; i-- > c;) out[i] = step(i, i + 1 == n ? after_last : out[i + 1]);
      after_last = out[c];
    }
    for (std::size_t i = c; i-- > 0;) out[i] = step(i, out[i + 1]);
    return out;
  }

  std::size_t next(std::size_t i) const { return i + 1 == size() ? cycle_start(s_) : i + 1; }

  // g U h-shaped: an instant reaches later times only through the interval after it, on which
  // g must hold as well (g on [τ, s) meets that interval whatever s > τ).
  Bits until_like(const Bits& g, const Bits& h, Fixpoint fixpoint) const {
    return backwards(
        [&](std::size_t i, bool later) {
          return h[i] || (g[i] && (!instant(i) || g[next(i)]) && later);
        },
        fixpoint);
  }

  // The dual shape (g R h = ¬(¬g U ¬h)): from an instant, g anywhere on the interval after it
  // releases h for every later time.
  Bits release_like(const Bits& g, const Bits& h, Fixpoint fixpoint) const {
    return backwards(
        [&](std::size_t i, bool later) {
          return h[i] && (g[i] || (instant(i) && g[next(i)]) || later);
        },
        fixpoint);
  }

  const ObservationSignal& s_;
  std::unordered_map<Formula, Bits> memo_;
};

std::string format_time(double t) {
  char buffer[64];
  const auto end =
      std::to_chars(buffer, buffer + sizeof buffer, t, std::chars_format::general, 6).ptr;
  return std::string(buffer, end);
}

// An occurrence of a piece in the run: a piece of a periodic signal's cycle recurs every lap.
struct Position {
  std::size_t piece = 0;
  std::size_t lap = 0;
  auto operator<=>(const Position&) const = default;
};

// The run's time interval of a position: [begin, end] of the piece shifted by the laps before.
std::pair<double, double> times(const ObservationSignal& s, Position at) {
  const SignalPiece& p = s.pieces[at.piece];
  const double shift = static_cast<double>(at.lap) * period(s);
  return {p.begin + shift, p.instant ? p.begin + shift : p.end + shift};
}

// Where a piece is, for a sentence: "at t = 2", "on 1 < t < 2", "for t > 5".
std::string where(const ObservationSignal& s, Position at) {
  const auto [begin, end] = times(s, at);
  if (s.pieces[at.piece].instant) return "at t = " + format_time(begin);
  if (!std::isfinite(end)) return "for t > " + format_time(begin);
  return "on " + format_time(begin) + " < t < " + format_time(end);
}

// From a piece on: "from t = 2 on", "after t = 1".
std::string from(const ObservationSignal& s, Position at) {
  const double begin = times(s, at).first;
  return s.pieces[at.piece].instant ? "from t = " + format_time(begin) + " on"
                                    : "after t = " + format_time(begin);
}

// Descends the NNF of a formula false at a position to the responsible subformula and the
// position where it fails (continuous.hpp, Failure).
class Explainer {
 public:
  Explainer(const ObservationSignal& s, PieceEvaluator& truth) : s_(s), truth_(truth) {}

  struct Found {
    Position at;
    Failure failure;
  };

  // Precondition: f is in NNF and false at `at`.
  Found explain(Formula f, Position at) {
    switch (f.op()) {
      case Op::Ap:
        return failure(f, at, logic::to_string(f) + " does not hold " + where(s_, at));
      case Op::Not:
        return failure(f, at, logic::to_string(f.child(0)) + " holds " + where(s_, at));
      case Op::False:
        return failure(f, at, "false holds at no time, so not " + where(s_, at) + " either", false);
      case Op::And: {
        std::optional<Found> earliest;
        for (Formula c : f.children()) {
          if (truth_.truth(c)[at.piece]) continue;
          Found candidate = explain(c, at);
          if (!earliest || candidate.at < earliest->at) earliest = std::move(candidate);
        }
        return std::move(*earliest);
      }
      case Op::Or:
        return failure(f, at, disjuncts(f) + " " + where(s_, at));
      case Op::Finally:
        return never(f, f.child(0), at);
      case Op::Globally:
        return explain(f.child(0), first(f.child(0), at, false));
      case Op::Until:
        if (!first_opt(f.child(1), at, true)) return never(f, f.child(1), at);
        return explain(f.child(0), first(f.child(0), at, false));
      case Op::WeakUntil:
        return explain(f.child(0), first(f.child(0), at, false));
      case Op::Release:
        return explain(f.child(1), first(f.child(1), at, false));
      case Op::StrongRelease:
        if (!first_opt(f.child(0), at, true)) return never(f, f.child(0), at);
        return explain(f.child(1), first(f.child(1), at, false));
      case Op::True:
      case Op::Next:
      case Op::Implies:
      case Op::Equiv:
        break;
    }
    throw std::logic_error("explain_violation: " + quoted(f) +
                           " cannot fail in negation normal form");
  }

 private:
  Found failure(Formula f, Position at, std::string sentence, bool violating = true) const {
    const auto [begin, end] = times(s_, at);
    Failure out;
    out.subformula = f;
    out.piece = at.piece;
    out.instant = s_.pieces[at.piece].instant;
    out.time = begin;
    out.until = end;
    out.explanation = violating ? std::move(sentence) + ", violating " + logic::to_string(f)
                                : std::move(sentence);
    return {at, std::move(out)};
  }

  // F g, g U h and g M h whose awaited operand never comes: the failure is the whole future of
  // the position, named there.
  Found never(Formula f, Formula awaited, Position at) const {
    return failure(f, at, logic::to_string(awaited) + " never holds " + from(s_, at));
  }

  // "a holds and Fb does not hold": each disjunct's failure, a negated proposition as the
  // proposition holding.
  static std::string disjuncts(Formula f) {
    const auto children = f.children();
    std::string out;
    for (std::size_t k = 0; k < children.size(); ++k) {
      out += k == 0 ? "" : k + 1 == children.size() ? " and " : ", ";
      const Formula d = children[k];
      if (d.is(Op::Not) && d.child(0).is(Op::Ap)) {
        out += logic::to_string(d.child(0)) + " holds";
      } else {
        const bool compound = d.num_children() > 1;
        out +=
            (compound ? "(" + logic::to_string(d) + ")" : logic::to_string(d)) + " does not hold";
      }
    }
    return out;
  }

  // The first position from `at` on where f has `value`: the rest of this lap, then — in a
  // periodic signal — the next lap's cycle up to the piece `at` (after it, the values repeat).
  std::optional<Position> first_opt(Formula f, Position at, bool value) {
    const Bits& bits = truth_.truth(f);
    for (std::size_t j = at.piece; j < bits.size(); ++j) {
      if (bits[j] == value) return Position{j, at.lap};
    }
    if (!s_.cycle_start) return std::nullopt;
    for (std::size_t j = *s_.cycle_start; j < at.piece; ++j) {
      if (bits[j] == value) return Position{j, at.lap + 1};
    }
    return std::nullopt;
  }

  // The first position from `at` on where f has `value`; the callers' case analysis guarantees
  // one exists.
  Position first(Formula f, Position at, bool value) {
    if (const auto j = first_opt(f, at, value)) return *j;
    throw std::logic_error("explain_violation: no piece where " + quoted(f) + " is " +
                           (value ? "true" : "false"));
  }

  const ObservationSignal& s_;
  PieceEvaluator& truth_;
};

// 1/200 of the diagonal of the free space's bounding box (VerifyOptions).
double default_resolution(const abstraction::Workspace& w) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  const auto extend = [&](const abstraction::Polygon& polygon) {
    for (const auto& v : polygon) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  };
  for (const auto& piece : w.free_space) extend(piece.outer);
  if (w.free_space.empty()) extend(w.boundary);
  const double diagonal = (hi - lo).norm();
  if (!std::isfinite(diagonal) || diagonal <= 0) {
    throw std::invalid_argument("verify_trajectory: the workspace has an empty free space");
  }
  return diagonal / 200;
}

}  // namespace

std::vector<bool> truth_on_pieces(Formula f, const ObservationSignal& s) {
  check_signal(s);
  check_formula(f, s.regions);
  PieceEvaluator evaluator(s);
  return evaluator.truth(f);
}

bool satisfies(Formula f, const ObservationSignal& s) { return truth_on_pieces(f, s).front(); }

std::optional<Failure> explain_violation(Formula f, const ObservationSignal& s) {
  check_signal(s);
  check_formula(f, s.regions);
  const Formula nnf = logic::to_nnf(f);
  PieceEvaluator evaluator(s);
  if (evaluator.truth(nnf).front()) return std::nullopt;
  return Explainer(s, evaluator).explain(nnf, Position{}).failure;
}

Verdict verify_trajectory(const abstraction::Workspace& w, Formula f, const TimedPath& path,
                          const VerifyOptions& options) {
  std::vector<std::string> names;
  for (const auto& r : w.regions) names.push_back(r.name);
  check_formula(f, names);
  if (!(options.robustness_resolution >= 0)) {
    throw std::invalid_argument("verify_trajectory: the robustness resolution must be ≥ 0, not " +
                                format_time(options.robustness_resolution));
  }

  ObservationSignal signal = observation_signal(w, path);
  if (options.boundaries == BoundaryConvention::Entered) signal = right_continuous(signal);

  Verdict verdict;
  verdict.pieces = signal.pieces.size();
  verdict.duration = path.points.back().t - path.points.front().t;
  verdict.formula_holds = satisfies(f, signal);
  for (const SignalPiece& p : signal.pieces) {
    if (!p.in_free_space) {
      verdict.leaves_free_space_at = p.begin;
      break;
    }
  }
  verdict.satisfied = verdict.formula_holds && !verdict.leaves_free_space_at;
  if (!verdict.formula_holds) verdict.failure = explain_violation(f, signal);
  if (options.robustness) {
    verdict.robustness_resolution =
        options.robustness_resolution > 0 ? options.robustness_resolution : default_resolution(w);
    verdict.robustness = robustness(w, f, path, verdict.robustness_resolution);
  }
  return verdict;
}

}  // namespace tlmp::verify
