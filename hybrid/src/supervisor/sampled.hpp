#pragma once
// Sampled supervision (paper Fig. 1): the supervisor sees the position only every sample_dt,
// so it counts the transitions it did not see and names the divergence it sees at a sample.

#include <cstddef>
#include <algorithm>
#include <cmath>

namespace tlmp::hybrid::detail {

/// What a sample instant shows the supervisor.
struct SampleView {
  std::size_t missed = 0;  ///< transitions since the last sample it will never see
  const char* reason = ""; ///< the name of the divergence, should T(x) not be the expected triangle
};

/// The transitions since the supervisor last looked (crossings and teleports), and the sample
/// clock. Under event-driven supervision it is told of every transition at once (seen_now).
class SampleCounter {
 public:
  /// The time of the next sample instant, for an interval of dt.
  double next_sample_time(double dt) const { return static_cast<double>(index_ + 1) * dt; }
  /// Moves the clock past the sample instants before t that were not taken (safe sampling
  /// does not stop at instants that can show nothing new), so that the next one is the first
  /// at or after t.
  void catch_up(double t, double dt);
  void count_crossing() {
    ++unseen_;
    ++crossings_;
  }
  void count_teleport() { ++unseen_; }
  /// A teleport the supervisor will see only at the next sample.
  void count_unseen_teleport() { teleported_ = true; }
  /// Event-driven: the supervisor sees the last transition now; what it calls a divergence there.
  const char* crossing_reason() const {
    return crossings_ > 1 ? "missed transition" : "unexpected triangle";
  }
  void seen_now() { unseen_ = 0; }
  void forget_crossings() { crossings_ = 0; }
  /// The sample instant: moves the clock on, and tells what it shows (`moved`: the robot is
  /// in another triangle than the supervisor last saw it in; only one transition is then seen).
  SampleView take_sample(bool moved);

 private:
  std::size_t index_ = 0;
  std::size_t unseen_ = 0;
  std::size_t crossings_ = 0;
  bool teleported_ = false;
};

}  // namespace tlmp::hybrid::detail
