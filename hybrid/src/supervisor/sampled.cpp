// Sampled supervision (sampled.hpp).
#include "sampled.hpp"

namespace tlmp::hybrid::detail {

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
