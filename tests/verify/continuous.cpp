#include "tlmp/verify/continuous.hpp"

#include <rapidcheck.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "support/property.hpp"
#include "tlmp/logic/formula.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/print.hpp"
#include "tlmp/logic/random.hpp"
#include "tlmp/logic/rewrite.hpp"
#include "tlmp/logic/semantics.hpp"
#include "tlmp/verify/signal.hpp"

namespace {

using tlmp::logic::Formula;
using tlmp::logic::Op;
using tlmp::verify::ObservationSignal;
using tlmp::verify::SignalPiece;

const std::vector<std::string> kRegions = {"a", "b", "c"};
constexpr double kInfinity = std::numeric_limits<double>::infinity();

Formula ltl(const char* text) { return tlmp::logic::parse_formula_or_throw(text); }

std::vector<std::uint32_t> labels_of(const std::string& names,
                                     const std::vector<std::string>& regions) {
  std::vector<std::uint32_t> out;
  std::istringstream in(names);
  for (std::string name; in >> name;) {
    const auto it = std::find(regions.begin(), regions.end(), name);
    REQUIRE(it != regions.end());
    out.push_back(static_cast<std::uint32_t>(it - regions.begin()));
  }
  std::sort(out.begin(), out.end());
  return out;
}

// A signal written as its pieces' labels: instant, interval, instant, …, the unbounded interval.
// The instants are at `times` (default 0, 1, 2, …).
// With `cycle_start`, the instants are at times[0…] and the last interval ends at the last time:
// pieces[cycle_start] … the last piece repeat forever.
ObservationSignal signal(const std::vector<std::string>& pieces,
                         const std::vector<std::string>& regions = kRegions,
                         std::vector<double> times = {},
                         std::optional<std::size_t> cycle_start = std::nullopt) {
  REQUIRE(pieces.size() % 2 == 0);
  const std::size_t instants = pieces.size() / 2;
  const std::size_t count = instants + (cycle_start ? 1 : 0);
  if (times.empty()) {
    for (std::size_t k = 0; k < count; ++k) times.push_back(static_cast<double>(k));
  }
  REQUIRE(times.size() == count);
  ObservationSignal s;
  s.regions = regions;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    SignalPiece p;
    p.instant = i % 2 == 0;
    p.begin = times[i / 2];
    p.end = p.instant ? p.begin : (i / 2 + 1 < count ? times[i / 2 + 1] : kInfinity);
    p.labels = labels_of(pieces[i], regions);
    s.pieces.push_back(p);
  }
  s.cycle_start = cycle_start;
  return s;
}

std::string describe(const ObservationSignal& s) {
  std::ostringstream out;
  for (const SignalPiece& p : s.pieces) {
    out << (p.instant ? "{" : "(") << p.begin;
    if (!p.instant) out << ", " << p.end;
    out << (p.instant ? "}:" : "):");
    for (std::uint32_t l : p.labels) out << s.regions[l];
    out << ' ';
  }
  if (s.cycle_start) out << "cycle from piece " << *s.cycle_start;
  return out.str();
}

// ---- the definitional oracle (Sec. IV-B) ----
//
// Truth at representative times: each instant its time; each bounded open interval three interior
// times; the unbounded last one three times beyond its start. ∃ s ≥ t ranges over the
// representatives; ∀ s' ∈ [t, s) over every representative of every piece that the real interval
// [t, s) meets. Both are exact as long as every subformula is constant on each piece, which the
// oracle checks rather than assumes. A periodic signal is unrolled by one more lap, its
// representatives reading the truth of their counterparts in the first lap (the future of a time
// and of that time one period later are the same): a witness s in a later lap has a counterpart
// in the second lap, with less to cover before it.

struct Representative {
  double t;
  std::size_t piece;  // the piece (of the signal) it lies in
  std::size_t first;  // its counterpart in the first lap (itself there)
  bool instant;
  double begin, end;  // the piece's times in this lap
};

std::vector<Representative> representatives(const ObservationSignal& s) {
  std::vector<Representative> out;
  const auto add = [&](std::size_t i, double shift, std::size_t first_lap_index) {
    const SignalPiece& p = s.pieces[i];
    std::vector<double> ts;
    if (p.instant) {
      ts = {p.begin};
    } else if (p.end == kInfinity) {
      ts = {p.begin + 0.5, p.begin + 1.0, p.begin + 7.0};
    } else {
      for (double f : {0.25, 0.5, 0.75}) ts.push_back(p.begin + f * (p.end - p.begin));
    }
    for (std::size_t k = 0; k < ts.size(); ++k) {
      const std::size_t index = out.size();
      out.push_back({ts[k] + shift, i, first_lap_index == SIZE_MAX ? index : first_lap_index + k,
                     p.instant, p.begin + shift, p.end + shift});
    }
  };
  std::vector<std::size_t> first_of_piece;
  for (std::size_t i = 0; i < s.pieces.size(); ++i) {
    first_of_piece.push_back(out.size());
    add(i, 0, SIZE_MAX);
  }
  if (s.cycle_start) {
    const double period = s.pieces.back().end - s.pieces[*s.cycle_start].begin;
    for (std::size_t i = *s.cycle_start; i < s.pieces.size(); ++i)
      add(i, period, first_of_piece[i]);
  }
  return out;
}

// Whether the representative's piece (in its lap) meets the real interval [t, s).
bool meets(const Representative& p, double t, double s) {
  if (p.instant) return t <= p.begin && p.begin < s;
  return std::max(p.begin, t) < std::min(p.end, s);
}

class Oracle {
 public:
  explicit Oracle(const ObservationSignal& s) : s_(s), reps_(representatives(s)) {
    while (first_lap_ < reps_.size() && reps_[first_lap_].first == first_lap_) ++first_lap_;
  }

  // Truth at each representative of the first lap.
  const std::vector<bool>& at(Formula f) {
    if (const auto it = memo_.find(f); it != memo_.end()) return it->second;
    std::vector<bool> v = compute(f);
    return memo_.emplace(f, std::move(v)).first->second;
  }

  // Truth on each piece; throws if a subformula is not constant on a piece.
  std::vector<bool> on_pieces(Formula f) {
    std::vector<int> value(s_.pieces.size(), -1);
    const auto& v = at(f);
    for (std::size_t r = 0; r < first_lap_; ++r) {
      int& slot = value[reps_[r].piece];
      if (slot != -1 && slot != static_cast<int>(v[r])) {
        throw std::logic_error("oracle: " + tlmp::logic::to_string(f) +
                               " is not constant on piece " + std::to_string(reps_[r].piece));
      }
      slot = v[r];
    }
    return {value.begin(), value.end()};
  }

 private:
  std::vector<bool> all(bool value) const { return std::vector<bool>(first_lap_, value); }
  static std::vector<bool> negation(std::vector<bool> v) {
    v.flip();
    return v;
  }

  // x[t] ⊨ g U h iff ∃ s ≥ t: x[s] ⊨ h and ∀ s' ∈ [t, s): x[s'] ⊨ g.
  std::vector<bool> until(const std::vector<bool>& g, const std::vector<bool>& h) const {
    std::vector<bool> out(first_lap_, false);
    for (std::size_t r = 0; r < first_lap_; ++r) {
      for (std::size_t q = 0; q < reps_.size() && !out[r]; ++q) {
        if (reps_[q].t < reps_[r].t || !h[reps_[q].first]) continue;
        bool g_throughout = true;
        for (const Representative& u : reps_) {
          if (meets(u, reps_[r].t, reps_[q].t) && !g[u.first]) g_throughout = false;
        }
        out[r] = g_throughout;
      }
    }
    return out;
  }

  std::vector<bool> compute(Formula f) {
    std::vector<bool> out(first_lap_);
    switch (f.op()) {
      case Op::True:
        return all(true);
      case Op::False:
        return all(false);
      case Op::Ap: {
        const auto index = static_cast<std::uint32_t>(
            std::find(s_.regions.begin(), s_.regions.end(), f.ap_name()) - s_.regions.begin());
        for (std::size_t r = 0; r < first_lap_; ++r) {
          const auto& labels = s_.pieces[reps_[r].piece].labels;
          out[r] = std::find(labels.begin(), labels.end(), index) != labels.end();
        }
        return out;
      }
      case Op::Not:
        return negation(at(f.child(0)));
      case Op::And:
      case Op::Or: {
        const bool conjunction = f.is(Op::And);
        out = all(conjunction);
        for (Formula c : f.children()) {
          const auto& v = at(c);
          for (std::size_t r = 0; r < first_lap_; ++r)
            out[r] = conjunction ? out[r] && v[r] : out[r] || v[r];
        }
        return out;
      }
      case Op::Implies:
      case Op::Equiv: {
        const auto& a = at(f.child(0));
        const auto& b = at(f.child(1));
        for (std::size_t r = 0; r < first_lap_; ++r)
          out[r] = f.is(Op::Implies) ? !a[r] || b[r] : a[r] == b[r];
        return out;
      }
      case Op::Until:
        return until(at(f.child(0)), at(f.child(1)));
      case Op::Finally:  // true U g
        return until(all(true), at(f.child(0)));
      case Op::Globally:  // ¬ F ¬g
        return negation(until(all(true), negation(at(f.child(0)))));
      case Op::Release:  // ¬(¬g U ¬h)
        return negation(until(negation(at(f.child(0))), negation(at(f.child(1)))));
      case Op::WeakUntil: {  // (g U h) ∨ G g
        const auto u = until(at(f.child(0)), at(f.child(1)));
        const auto g = negation(until(all(true), negation(at(f.child(0)))));
        for (std::size_t r = 0; r < first_lap_; ++r) out[r] = u[r] || g[r];
        return out;
      }
      case Op::StrongRelease: {  // (g R h) ∧ F g
        const auto rel = negation(until(negation(at(f.child(0))), negation(at(f.child(1)))));
        const auto fin = until(all(true), at(f.child(0)));
        for (std::size_t r = 0; r < first_lap_; ++r) out[r] = rel[r] && fin[r];
        return out;
      }
      case Op::Next:
        break;
    }
    throw std::logic_error("oracle: no next in the continuous semantics");
  }

  const ObservationSignal& s_;
  std::vector<Representative> reps_;
  std::size_t first_lap_ = 0;  // reps_[0, first_lap_) are the first lap's
  std::unordered_map<Formula, std::vector<bool>> memo_;
};

// ---- generators ----

Formula random_ltl_without_next(std::uint64_t seed, std::size_t size) {
  std::mt19937_64 rng(seed);
  return tlmp::logic::random_formula(rng, kRegions, size,
                                     tlmp::logic::OperatorWeights::ltl_without_next());
}

// A random signal as a trajectory among regions a, b, c produces: random interval labels, and
// instants that read the interval before (leaving a closed region), the one after (entering
// it), both (crossing a shared boundary) or something else for an instant (a touch).
ObservationSignal random_signal() {
  const auto instants = static_cast<std::size_t>(*rc::gen::inRange(1, 7));
  const auto intervals = *rc::gen::container<std::vector<int>>(instants, rc::gen::inRange(0, 8));
  const auto kinds = *rc::gen::container<std::vector<int>>(instants, rc::gen::inRange(0, 4));
  const auto touches = *rc::gen::container<std::vector<int>>(instants, rc::gen::inRange(0, 8));
  const auto steps = *rc::gen::container<std::vector<int>>(instants, rc::gen::inRange(1, 4));
  const bool periodic = *rc::gen::arbitrary<bool>();
  const auto cycle_instant =
      static_cast<std::size_t>(*rc::gen::inRange<int>(0, static_cast<int>(instants)));
  ObservationSignal s;
  s.regions = kRegions;
  double t = 0;
  const auto labels = [](int mask) {
    std::vector<std::uint32_t> out;
    for (std::uint32_t k = 0; k < 3; ++k) {
      if (mask & (1 << k)) out.push_back(k);
    }
    return out;
  };
  for (std::size_t k = 0; k < instants; ++k) {
    const int before = k == 0 ? intervals[0] : intervals[k - 1];
    const int after = intervals[k];
    const int kind = kinds[k];
    const int instant = kind == 0   ? before
                        : kind == 1 ? after
                        : kind == 2 ? (before | after)
                                    : touches[k];
    const double end = k + 1 < instants || periodic ? t + 0.5 * steps[k] : kInfinity;
    s.pieces.push_back({true, t, t, labels(instant), true});
    s.pieces.push_back({false, t, end, labels(after), true});
    t = end;
  }
  if (periodic) s.cycle_start = 2 * cycle_instant;
  return s;
}

// The signal read right-continuously: every instant takes its following interval's labels.
ObservationSignal random_right_continuous_signal() {
  ObservationSignal s = random_signal();
  for (std::size_t i = 0; i + 1 < s.pieces.size(); i += 2)
    s.pieces[i].labels = s.pieces[i + 1].labels;
  return s;
}

// The intervals' letters: the cycle is the last one, or those of the signal's cycle.
tlmp::logic::LassoWord interval_word(const ObservationSignal& s) {
  tlmp::logic::LassoWord w;
  const std::size_t cycle = s.cycle_start.value_or(s.pieces.size() - 1);
  for (std::size_t i = 1; i < s.pieces.size(); i += 2) {
    tlmp::logic::Letter letter;
    for (std::uint32_t l : s.pieces[i].labels) letter.insert(s.regions[l]);
    (i >= cycle ? w.cycle : w.prefix).push_back(letter);
  }
  return w;
}

bool is_subformula(Formula part, Formula whole) {
  if (part == whole) return true;
  for (Formula c : whole.children()) {
    if (is_subformula(part, c)) return true;
  }
  return false;
}

// ---- (a) agreement with the definitional oracle ----

TEST_CASE("truth_on_pieces agrees with the definition on random signals and formulas",
          "[continuous][property]") {
  tlmp::test::check_property("every piece, every random LTL_-X formula", 1500, [] {
    const ObservationSignal s = random_signal();
    const auto seed = *rc::gen::arbitrary<std::uint64_t>();
    const auto size = static_cast<std::size_t>(*rc::gen::inRange(1, 16));
    const Formula f = random_ltl_without_next(seed, size);
    RC_LOG() << "signal " << describe(s) << "\nformula " << tlmp::logic::to_string(f) << '\n';
    Oracle oracle(s);
    RC_ASSERT(tlmp::verify::truth_on_pieces(f, s) == oracle.on_pieces(f));
  });
}

TEST_CASE("the oracle's representatives make the closed-region examples come out by hand",
          "[continuous]") {
  // The oracle itself, on the cases the semantics is about (each decided by hand).
  const ObservationSignal left = signal({"a", "a", "a", ""});
  Oracle oracle(left);
  CHECK(oracle.on_pieces(ltl("a U !a")) == std::vector<bool>{false, false, false, true});
  const ObservationSignal touch = signal({"", "", "a", ""});
  Oracle touch_oracle(touch);
  CHECK(touch_oracle.on_pieces(ltl("F a")) == std::vector<bool>{true, true, true, false});
}

// ---- (b) right-continuous signals: continuous = discrete ----

TEST_CASE("on right-continuous signals the continuous semantics is the discrete one",
          "[continuous][property]") {
  tlmp::test::check_property(
      "satisfies == logic::evaluate on the word of the interval labels", 1000, [] {
        const ObservationSignal s = random_right_continuous_signal();
        const auto seed = *rc::gen::arbitrary<std::uint64_t>();
        const auto size = static_cast<std::size_t>(*rc::gen::inRange(1, 16));
        const Formula f = random_ltl_without_next(seed, size);
        const auto word = interval_word(s);
        RC_LOG() << "signal " << describe(s) << "\nword " << tlmp::logic::to_string(word)
                 << "\nformula " << tlmp::logic::to_string(f) << '\n';
        RC_ASSERT(tlmp::verify::satisfies(f, s) == tlmp::logic::evaluate(f, word));
      });
}

// ---- (c) known verdicts ----

struct Known {
  const char* formula;
  std::vector<std::string> signal;  // instant 0, (0, 1), instant 1, (1, ∞)…
  bool holds;
};

TEST_CASE("hand-decided verdicts of the continuous semantics", "[continuous]") {
  const Known kKnown[] = {
      // touching a for the single instant 1
      {"F a", {"", "", "a", ""}, true},
      {"G !a", {"", "", "a", ""}, false},
      // a holds on [0, 1] (a closed region left at 1): no first instant of !a after a
      {"a U !a", {"a", "a", "a", ""}, false},
      {"a U !a", {"a", "a", "", ""}, true},
      {"a U b", {"a", "a", "b", "b"}, true},
      {"a U b", {"a", "a", "a b", "a"}, true},
      {"a U b", {"a", "", "b", "b"}, false},
      // a only at the instant 0, b right after: [0, s) always meets (0, s), where a fails
      {"a U b", {"a", "b", "", ""}, false},
      {"a U b", {"a b", "", "", ""}, true},
      // b at 0 and a on (0, 1): every later s has some a in [0, s)
      {"a R b", {"b", "a", "", ""}, true},
      {"a R b", {"b", "", "", ""}, false},
      {"G a", {"a", "a", "a", ""}, false},
      {"G a", {"a", "a", "a", "a"}, true},
      {"F G !a", {"a", "a", "a", ""}, true},
      {"G F a", {"", "", "a", ""}, false},
      {"G F a", {"", "", "", "a"}, true},
      {"a W b", {"a", "a", "a", "a"}, true},
      {"a W b", {"a", "a", "", ""}, false},
      {"a W b", {"a", "a", "b", ""}, true},
      {"b M a", {"a", "a", "a b", ""}, true},
      {"b M a", {"a", "a", "a", ""}, false},
      {"G (a -> F b)", {"a", "", "b", ""}, true},
      {"G (a -> F b)", {"", "a", "b", "a"}, false},
      {"G (a <-> b)", {"a b", "a b", "a b", "a b"}, true},
      {"G (a <-> b)", {"a b", "a b", "a", "a b"}, false},
      {"F (a & b)", {"a", "b", "", ""}, false},
      {"F (a & b)", {"a", "a", "a b", "b"}, true},
      {"true", {"", ""}, true},
      {"false", {"", ""}, false},
      {"a", {"", "a"}, false},
      {"F a", {"", "a"}, true},
  };
  for (const Known& k : kKnown) {
    const ObservationSignal s = signal(k.signal);
    INFO(k.formula << " on " << describe(s));
    CHECK(tlmp::verify::satisfies(ltl(k.formula), s) == k.holds);
  }
}

TEST_CASE("hand-decided verdicts on periodic signals", "[continuous]") {
  // {0} (0, 1) {1}:a (1, 2), then again from 0: a touched for an instant every lap.
  const ObservationSignal touches = signal({"", "", "a", ""}, kRegions, {0, 1, 2}, 0);
  CHECK(tlmp::verify::satisfies(ltl("G F a"), touches));
  CHECK_FALSE(tlmp::verify::satisfies(ltl("F G !a"), touches));
  CHECK_FALSE(tlmp::verify::satisfies(ltl("G !a"), touches));
  // On (1, 2), !a U a waits for the next lap's instant 3.
  CHECK(tlmp::verify::satisfies(ltl("G (!a U a)"), touches));
  CHECK_FALSE(tlmp::verify::satisfies(ltl("G (!a U a)"), signal({"", "", "a", ""})));
  // a only at the instant 0, the cycle from the instant 1 on.
  const ObservationSignal once = signal({"a", "", "", "b"}, kRegions, {0, 1, 2}, 2);
  CHECK_FALSE(tlmp::verify::satisfies(ltl("G F a"), once));
  CHECK(tlmp::verify::satisfies(ltl("F G !a"), once));
  CHECK(tlmp::verify::satisfies(ltl("G F b"), once));
  CHECK(tlmp::verify::satisfies(ltl("a U b"), signal({"a", "a", "", "b"}, kRegions, {0, 1, 2},
                                                     2)) == false);  // the instant 1 has neither
  const auto failure = tlmp::verify::explain_violation(ltl("G !a"), touches);
  REQUIRE(failure);
  CHECK(failure->subformula == ltl("!a"));
  CHECK(failure->piece == 2);
  CHECK(failure->time == 1);
  CHECK(tlmp::verify::explain_violation(ltl("G F b"), once) == std::nullopt);
}

TEST_CASE("a U !a: closed regions versus the right-continuous reading", "[continuous]") {
  const ObservationSignal closed = signal({"a", "a", "a", ""});
  CHECK_FALSE(tlmp::verify::satisfies(ltl("a U !a"), closed));
  // Under the Entered convention instant 1 reads the interval after it.
  const ObservationSignal entered = signal({"a", "a", "", ""});
  CHECK(tlmp::verify::satisfies(ltl("a U !a"), entered));
  // The discrete semantics on the word a; ({}) agrees with the right-continuous reading.
  CHECK(tlmp::logic::evaluate(ltl("a U !a"), tlmp::logic::parse_lasso_word_or_throw("a; ({})")));
}

TEST_CASE("a single-instant corner touch violates G !obs and is explained", "[continuous]") {
  const ObservationSignal s = signal({"", "", "obs", "", "", ""}, {"obs"}, {0, 1.5, 4});
  const Formula f = ltl("G !obs");
  CHECK_FALSE(tlmp::verify::satisfies(f, s));
  const auto failure = tlmp::verify::explain_violation(f, s);
  REQUIRE(failure);
  CHECK(failure->subformula == ltl("!obs"));
  CHECK(failure->piece == 2);
  CHECK(failure->instant);
  CHECK(failure->time == 1.5);
  CHECK(failure->until == 1.5);
  CHECK_THAT(failure->explanation, Catch::Contains("!obs") && Catch::Contains("1.5"));
}

TEST_CASE("an eventuality never satisfied is named with its whole future", "[continuous]") {
  const ObservationSignal s = signal({"b", "", "b", ""});
  const auto failure = tlmp::verify::explain_violation(ltl("F a"), s);
  REQUIRE(failure);
  CHECK(failure->subformula == ltl("F a"));
  CHECK(failure->piece == 0);
  CHECK_THAT(failure->explanation, Catch::Contains(tlmp::logic::to_string(ltl("F a"))));

  // Inside G, the response that never comes is named where it was asked for.
  const ObservationSignal late = signal({"", "", "b", "a", "", ""}, kRegions, {0, 1, 2.5});
  const auto response = tlmp::verify::explain_violation(ltl("G (a -> F b)"), late);
  REQUIRE(response);
  CHECK(response->piece == 3);
  CHECK_FALSE(response->instant);
  CHECK(response->time == 1);
  CHECK(response->until == 2.5);
}

TEST_CASE("explanations of the earliest failure", "[continuous]") {
  // The earliest-failing conjunct: !b fails at instant 1, G a later on (1, 2).
  const ObservationSignal s = signal({"a", "a", "a b", "", "a", "a"});
  const auto failure = tlmp::verify::explain_violation(ltl("G a & G !b"), s);
  REQUIRE(failure);
  CHECK(failure->subformula == ltl("!b"));
  CHECK(failure->piece == 2);
  // Until: the left side fails at (0, 1) while b comes only at 1.
  const auto until = tlmp::verify::explain_violation(ltl("a U b"), signal({"a", "", "b", ""}));
  REQUIRE(until);
  CHECK(until->subformula == ltl("a"));
  CHECK(until->piece == 1);
  CHECK(tlmp::verify::explain_violation(ltl("a U b"), signal({"a", "a", "b", ""})) == std::nullopt);
}

TEST_CASE("explain_violation names a subformula that fails where it says",
          "[continuous][property]") {
  tlmp::test::check_property("the failure is consistent with truth_on_pieces", 1000, [] {
    const ObservationSignal s = random_signal();
    const auto seed = *rc::gen::arbitrary<std::uint64_t>();
    const auto size = static_cast<std::size_t>(*rc::gen::inRange(1, 16));
    const Formula f = random_ltl_without_next(seed, size);
    RC_LOG() << "signal " << describe(s) << "\nformula " << tlmp::logic::to_string(f) << '\n';
    const auto failure = tlmp::verify::explain_violation(f, s);
    Oracle oracle(s);
    RC_ASSERT(failure.has_value() == !oracle.on_pieces(f).front());
    if (!failure) return;
    RC_LOG() << "failure " << tlmp::logic::to_string(failure->subformula) << " at piece "
             << failure->piece << ": " << failure->explanation << '\n';
    RC_ASSERT(failure->piece < s.pieces.size());
    RC_ASSERT(is_subformula(failure->subformula, tlmp::logic::to_nnf(f)));
    RC_ASSERT(!oracle.on_pieces(failure->subformula)[failure->piece]);
    const SignalPiece& p = s.pieces[failure->piece];
    RC_ASSERT(failure->instant == p.instant);
    // In a periodic signal the failure may come in a later lap.
    const double shift = failure->time - p.begin;
    const double period = s.cycle_start ? s.pieces.back().end - s.pieces[*s.cycle_start].begin : 0;
    RC_ASSERT(shift >= 0);
    if (shift > 0) {
      RC_ASSERT(failure->piece >= *s.cycle_start);
      RC_ASSERT(std::abs(shift / period - std::round(shift / period)) < 1e-9);
    }
    RC_ASSERT(failure->until == (p.instant ? failure->time : p.end + shift));
    RC_ASSERT(failure->explanation.find(tlmp::logic::to_string(failure->subformula)) !=
              std::string::npos);
  });
}

// ---- errors ----

TEST_CASE("formulas the continuous semantics cannot read are rejected", "[continuous][errors]") {
  const ObservationSignal s = signal({"a", ""});
  CHECK_THROWS_AS(tlmp::verify::truth_on_pieces(ltl("F X a"), s), std::invalid_argument);
  CHECK_THROWS_WITH(tlmp::verify::truth_on_pieces(ltl("F X a"), s),
                    Catch::Contains(tlmp::logic::to_string(ltl("X a"))));
  CHECK_THROWS_WITH(tlmp::verify::satisfies(ltl("a U X b"), s), Catch::Contains("next"));
  CHECK_THROWS_AS(tlmp::verify::explain_violation(ltl("X a"), s), std::invalid_argument);
  CHECK_THROWS_AS(tlmp::verify::truth_on_pieces(ltl("F d"), s), std::invalid_argument);
  CHECK_THROWS_WITH(tlmp::verify::truth_on_pieces(ltl("a & F goal"), s), Catch::Contains("'goal'"));
  CHECK_THROWS_WITH(tlmp::verify::explain_violation(ltl("G zone"), s), Catch::Contains("'zone'"));
}

TEST_CASE("malformed signals are rejected", "[continuous][errors]") {
  ObservationSignal empty;
  empty.regions = kRegions;
  CHECK_THROWS_AS(tlmp::verify::truth_on_pieces(ltl("a"), empty), std::invalid_argument);
  ObservationSignal ends_in_instant = signal({"a", "", "b", ""});
  ends_in_instant.pieces.pop_back();
  CHECK_THROWS_WITH(tlmp::verify::truth_on_pieces(ltl("a"), ends_in_instant),
                    Catch::Contains("last piece"));
  ObservationSignal two_instants = signal({"a", "", "b", ""});
  two_instants.pieces.erase(two_instants.pieces.begin() + 1);
  CHECK_THROWS_WITH(tlmp::verify::truth_on_pieces(ltl("a"), two_instants),
                    Catch::Contains("both instants"));
  ObservationSignal bad_label = signal({"a", ""});
  bad_label.pieces[1].labels = {7};
  CHECK_THROWS_AS(tlmp::verify::truth_on_pieces(ltl("a"), bad_label), std::invalid_argument);
}

}  // namespace
