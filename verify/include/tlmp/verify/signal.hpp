#pragma once
/// \file
/// The observation signal of a trajectory (paper Sec. IV-B, h_C(x(t))): which regions hold at
/// every instant, computed exactly — the intersections of the path's segments with the region
/// boundaries in exact rational arithmetic (CGAL), regions being closed sets, so that a single
/// instant at which the path touches a region (through a vertex, tangent to an edge, a jump
/// landing on a boundary) is kept as its own instant.
///
/// The signal is piecewise constant: an alternating sequence instant {τ0}, open interval
/// (τ0, τ1), instant {τ1}, …, instant {τn}, and the unbounded interval (τn, ∞) on which the
/// final state is held. Every breakpoint where the labels change is an instant of the sequence;
/// an instant whose labels equal both neighbouring intervals' is dropped (the signal is
/// minimal), so consecutive pieces may share labels only around a single-instant change.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "tlmp/abstraction/workspace.hpp"
#include "tlmp/verify/trajectory.hpp"

namespace tlmp::verify {

struct SignalPiece {
  bool instant = true;
  /// An instant's time (begin == end), or an open interval (begin, end); the last piece ends
  /// at +∞. Times are the exact breakpoints rounded to double (distinct pieces may round to
  /// the same double; their order is exact).
  double begin = 0;
  double end = 0;
  /// The regions (indices into ObservationSignal::regions, sorted) that hold throughout.
  std::vector<std::uint32_t> labels;
  /// Whether the robot is in the closed free space throughout (false: in a hole or outside).
  bool in_free_space = true;
};

struct ObservationSignal {
  std::vector<std::string> regions;  ///< the workspace's region names, by index
  std::vector<SignalPiece> pieces;   ///< instant, interval, instant, …, interval to +∞
  /// A periodic signal (from a TimedPath with cycle_from): pieces[cycle_start] (an instant)
  /// up to the last piece (then a bounded interval) repeat forever, the last piece being
  /// followed by pieces[cycle_start] again. Nothing: the last piece is unbounded.
  std::optional<std::size_t> cycle_start;
};

/// How the labels of an instant where they change are read.
enum class BoundaryConvention : std::uint8_t {
  /// Regions are closed sets (the default): at an instant on a region's boundary the region
  /// holds; a touch of a region for one instant holds it for that instant.
  Closed,
  /// Right-continuous: every instant reads the labels of the interval after it, as the
  /// supervisor sees a crossing (the label of the triangle entered). Under it the continuous
  /// and the discrete semantics agree for LTL without next (stutter invariance).
  Entered,
};

/// The exact observation signal of `path` in `w` (regions as closed subsets of the free space:
/// Region::in_free_space). Jumps are instants of the signal with the label of their target;
/// the left limit before a jump is not attained. Throws std::invalid_argument for an empty
/// path or times not in order.
ObservationSignal observation_signal(const abstraction::Workspace& w, const TimedPath& path);

/// The signal read under the Entered convention: each instant takes its following interval's
/// labels (and free-space flag), and the result is made minimal again.
ObservationSignal right_continuous(const ObservationSignal& s);

/// The letter (region names) of piece i.
std::vector<std::string> piece_letter(const ObservationSignal& s, std::size_t i);

}  // namespace tlmp::verify
