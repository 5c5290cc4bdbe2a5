// Sampled supervision (sampled.hpp).
#include "sampled.hpp"

namespace tlmp::hybrid::detail {

void SampleCounter::catch_up(double t, double dt) {
  // The first k with k·dt ≥ t (up to rounding), so that index_ + 1 = k.
  const double k = std::ceil(t / dt * (1 - 1e-12));
  if (k >= 1) index_ = std::max(index_, static_cast<std::size_t>(k) - 1);
}

SampleView SampleCounter::take_sample(bool moved) {
  ++index_;
  SampleView view;
  view.missed = unseen_ - (moved && unseen_ > 0 ? 1 : 0);
  unseen_ = 0;
  view.reason = teleported_ ? "teleport" : crossing_reason();
  teleported_ = false;
  crossings_ = 0;
  return view;
}

}  // namespace tlmp::hybrid::detail
