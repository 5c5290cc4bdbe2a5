// Remark 1's bookkeeping (tracking.hpp).
#include "tracking.hpp"

#include <algorithm>
#include <cstdint>
#include <utility>

namespace tlmp::hybrid::detail {

namespace ab = tlmp::abstraction;
namespace au = tlmp::automata;

Observations::Observations(const ab::Triangulation& t, const au::Buchi& b) : t_(&t) {
  for (const auto& set : t.label_sets()) {
    logic::Letter letter;
    for (std::uint32_t region : set) letter.insert(t.region_names().at(region));
    valuation_.push_back(au::valuation_of(b, letter));
    letter_.push_back(std::move(letter));
  }
}

BuchiTracker::BuchiTracker(const au::Buchi& b, au::Valuation first) : b_(&b), states_(b.initial_states()) {
  std::sort(states_.begin(), states_.end());
  states_.erase(std::unique(states_.begin(), states_.end()), states_.end());
  read(first);
}

void BuchiTracker::read(au::Valuation letter) {
  std::vector<bool> next(b_->num_states(), false);
  for (au::StateId s : states_) {
    for (const au::Edge& e : b_->out(s)) {
      if (e.guard.matches(letter)) next[e.to.index()] = true;
    }
  }
  states_.clear();
  for (std::size_t s = 0; s < next.size(); ++s) {
    if (next[s]) states_.push_back(au::StateId(static_cast<std::uint32_t>(s)));
  }
}

}  // namespace tlmp::hybrid::detail
