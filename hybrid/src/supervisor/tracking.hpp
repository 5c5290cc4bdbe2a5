#pragma once
// Remark 1's bookkeeping: the observation of each triangle as a letter of B, and the set of
// Büchi states consistent with the labels seen so far (the D' convention: a transition reads
// the label of the triangle entered).

#include <vector>

#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/automata/buchi.hpp"
#include "tlmp/logic/semantics.hpp"

namespace tlmp::hybrid::detail {

/// The observation h(q) of every triangle as a letter of B (its valuation) and as names (the
/// letter of the observed word), one computation per label set.
class Observations {
 public:
  Observations(const abstraction::Triangulation& t, const automata::Buchi& b);
  automata::Valuation valuation(abstraction::TriangleId q) const {
    return valuation_.at(t_->triangle(q).label);
  }
  const logic::Letter& letter(abstraction::TriangleId q) const {
    return letter_.at(t_->triangle(q).label);
  }

 private:
  const abstraction::Triangulation* t_;
  std::vector<automata::Valuation> valuation_;
  std::vector<logic::Letter> letter_;
};

/// The states B can be in after reading the labels seen so far.
class BuchiTracker {
 public:
  /// B's initial states stepped on the first label (D' reads h(T(x0)) on Start → T(x0)).
  BuchiTracker(const automata::Buchi& b, automata::Valuation first);
  /// Steps every tracked state on one more label.
  void read(automata::Valuation letter);
  const std::vector<automata::StateId>& states() const { return states_; }

 private:
  const automata::Buchi* b_;
  std::vector<automata::StateId> states_;
};

}  // namespace tlmp::hybrid::detail
