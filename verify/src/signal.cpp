// The exact observation signal of a trajectory (signal.hpp; paper Sec. IV-B, h_C(x(t))). The one
// translation unit of tlmp::verify that includes CGAL.
//
// Exactness: the path's points and the polygons' vertices are doubles, hence exact rationals.
// Whether a segment of the path meets an edge is decided by CGAL's filtered predicates on those
// doubles (exact); where it does, the parameter λ of the meeting point on the segment is an
// exact rational, and so is the time t_i + λ (t_{i+1} − t_i). Membership of the points between
// breakpoints (and of the breakpoints themselves) is decided exactly too: on the doubles for the
// path's own points, in rational arithmetic for points inside a segment. Times are rounded to
// double only when a piece is emitted, after the exact order of the breakpoints is known.
//
// The sets are those of region_contains and free_space_contains: the closed free space (the
// pieces of Workspace::free_space), and each region's polygon or half-planes, closed,
// intersected with it.
//
// Cost: per segment, a bounding-box test against every ring (outer boundary or hole of a piece
// of the free space, polygon of a region) and against each edge of the rings whose box it
// meets, and two sign tests per half-plane; rational arithmetic only for the few (segment,
// boundary) pairs that really meet.

#include "tlmp/verify/signal.hpp"

#include <CGAL/Bbox_2.h>
#include <CGAL/Exact_rational.h>
#include <CGAL/Polygon_2_algorithms.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tlmp/abstraction/cgal_kernel.hpp"

namespace tlmp::verify {
namespace {

namespace ab = tlmp::abstraction;

// The filtered predicates of the inexact-constructions kernel are exact on input doubles.
using cgal::Epick;
using cgal::ILine;
using cgal::IPoint;
using Rational = CGAL::Exact_rational;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct ExactVertex {
  Rational x;
  Rational y;
};

/// Where a point is relative to a boundary: 1 inside (the open set), 0 on the boundary,
/// -1 outside — CGAL's Bounded_side values.
using State = int;
constexpr State kInside = CGAL::ON_BOUNDED_SIDE;
constexpr State kOutside = CGAL::ON_UNBOUNDED_SIDE;

/// A closed polygonal curve (the last vertex connects to the first): the outer boundary or a
/// hole of a piece of the free space, or the polygon of a region.
struct Ring {
  std::vector<IPoint> vertices;
  std::vector<ExactVertex> exact;  ///< the same vertices as rationals, for points inside segments
  CGAL::Bbox_2 box;
};

/// The line of a half-plane a·x + b ≤ 0 of a region; inside is a·x + b < 0.
struct Line {
  ILine line;
  Rational a1;
  Rational a2;
  Rational b;
};

/// A piece of the free space: the closed outer ring minus the open interiors of its holes.
struct Piece {
  std::size_t outer = 0;
  std::vector<std::size_t> holes;
};

/// A region as the closed set region_contains tests: its polygon (one ring) or the
/// intersection of its half-planes (lines), intersected with the closed free space. Not the
/// regularised Region::in_free_space: where a region abuts a hole from outside, the common
/// edge is in both closed sets (the robot may slide along it), and no clipped vertex is rounded.
struct RegionShape {
  std::vector<std::size_t> rings;  ///< the polygon's ring (none for half-planes)
  std::vector<std::size_t> lines;  ///< the half-planes' lines
};

/// The state of a point with respect to every ring (indexed like Geometry::rings) and then
/// every line (offset by the number of rings).
using States = std::vector<State>;

/// What the signal reads at a point: the regions that hold and the free-space flag.
struct Reading {
  std::vector<std::uint32_t> labels;
  bool in_free_space = true;
  bool operator==(const Reading&) const = default;
};

/// The boundaries of the free space and of the regions, and the sets they bound.
class Geometry {
 public:
  explicit Geometry(const ab::Workspace& w) {
    for (const ab::PolygonWithHoles& p : w.free_space) {
      if (p.outer.size() < 3) continue;
      Piece piece{add_ring(p.outer), {}};
      for (const ab::Polygon& hole : p.holes)
        if (hole.size() >= 3) piece.holes.push_back(add_ring(hole));
      free_space_.push_back(std::move(piece));
    }
    std::vector<std::vector<std::size_t>> line_of_region;
    for (const ab::Region& region : w.regions) {
      RegionShape shape;
      if (region.halfplanes.empty()) shape.rings.push_back(add_ring(region.polygon));
      line_of_region.emplace_back();
      for (const ab::HalfPlane& h : region.halfplanes) {
        line_of_region.back().push_back(lines_.size());
        lines_.push_back(Line{ILine(h.a.x(), h.a.y(), h.b), Rational(h.a.x()), Rational(h.a.y()),
                              Rational(h.b)});
      }
      regions_.push_back(std::move(shape));
    }
    // Lines come after all rings in the states.
    for (std::size_t r = 0; r < regions_.size(); ++r)
      for (const std::size_t l : line_of_region[r]) regions_[r].lines.push_back(rings_.size() + l);
  }

  const std::vector<Ring>& rings() const { return rings_; }
  const std::vector<Line>& lines() const { return lines_; }
  std::size_t size() const { return rings_.size() + lines_.size(); }

  Reading read(const States& at) const {
    Reading r;
    r.in_free_space = std::any_of(free_space_.begin(), free_space_.end(), [&](const Piece& piece) {
      return at[piece.outer] != kOutside &&
             std::none_of(piece.holes.begin(), piece.holes.end(), [&](std::size_t h) { return at[h] == kInside; });
    });
    if (!r.in_free_space) return r;
    for (std::size_t i = 0; i < regions_.size(); ++i) {
      const RegionShape& shape = regions_[i];
      auto closed = [&](std::size_t k) { return at[k] != kOutside; };
      if (std::all_of(shape.rings.begin(), shape.rings.end(), closed) &&
          std::all_of(shape.lines.begin(), shape.lines.end(), closed))
        r.labels.push_back(static_cast<std::uint32_t>(i));
    }
    return r;
  }

 private:
  std::size_t add_ring(const ab::Polygon& polygon) {
    Ring ring;
    for (const ab::Point& p : polygon) {
      ring.vertices.emplace_back(p.x(), p.y());
      ring.exact.push_back({Rational(p.x()), Rational(p.y())});
      ring.box += ring.vertices.back().bbox();
    }
    rings_.push_back(std::move(ring));
    return rings_.size() - 1;
  }

  std::vector<Ring> rings_;
  std::vector<Line> lines_;
  std::vector<Piece> free_space_;
  std::vector<RegionShape> regions_;
};

// ---------------------------------------------------------------------------------------------
// Point location

State locate(const Ring& ring, const IPoint& p) {
  if (!CGAL::do_overlap(ring.box, p.bbox())) return kOutside;
  return CGAL::bounded_side_2(ring.vertices.begin(), ring.vertices.end(), p, Epick());
}

State locate(const Line& line, const IPoint& p) { return -static_cast<State>(line.line.oriented_side(p)); }

States locate_all(const Geometry& g, const IPoint& p) {
  States at;
  at.reserve(g.size());
  for (const Ring& ring : g.rings()) at.push_back(locate(ring, p));
  for (const Line& line : g.lines()) at.push_back(locate(line, p));
  return at;
}

/// A point of a segment a + λ (b − a), with exact coordinates.
struct ExactPoint {
  Rational x;
  Rational y;
};

int sign_of(const Rational& q) { return static_cast<int>(CGAL::sign(q)); }

/// The sign of the orientation of (c, d, p): 1 for a left turn.
int orientation(const ExactVertex& c, const ExactVertex& d, const ExactPoint& p) {
  const Rational det = (d.x - c.x) * (p.y - c.y) - (d.y - c.y) * (p.x - c.x);
  return sign_of(det);
}

bool within(const Rational& v, const Rational& a, const Rational& b) {
  return a <= b ? (a <= v && v <= b) : (b <= v && v <= a);
}

/// Exact point location by the crossing number of a rightward ray (half-open rule on y, so a
/// vertex on the ray counts once), boundary points detected first.
State locate_exact(const Ring& ring, const ExactPoint& p) {
  bool inside = false;
  const std::size_t n = ring.exact.size();
  for (std::size_t i = 0; i < n; ++i) {
    const ExactVertex& c = ring.exact[i];
    const ExactVertex& d = ring.exact[(i + 1) % n];
    const bool c_above = c.y > p.y;
    const bool d_above = d.y > p.y;
    if (within(p.x, c.x, d.x) && within(p.y, c.y, d.y) && orientation(c, d, p) == 0) return CGAL::ON_BOUNDARY;
    if (c_above != d_above) {
      const ExactVertex& low = c_above ? d : c;
      const ExactVertex& high = c_above ? c : d;
      if (orientation(low, high, p) > 0) inside = !inside;
    }
  }
  return inside ? kInside : kOutside;
}

State locate_exact(const Line& line, const ExactPoint& p) { return -sign_of(line.a1 * p.x + line.a2 * p.y + line.b); }

// ---------------------------------------------------------------------------------------------
// Where a segment meets the boundaries

/// A segment a → b of the path, a ≠ b, with its exact form.
struct Segment {
  IPoint a;
  IPoint b;
  CGAL::Bbox_2 box;
  ExactVertex ea;
  ExactVertex direction;  ///< b − a

  Segment(const IPoint& from, const IPoint& to)
      : a(from),
        b(to),
        box(from.bbox() + to.bbox()),
        ea{Rational(from.x()), Rational(from.y())},
        direction{Rational(to.x()) - ea.x, Rational(to.y()) - ea.y} {}

  ExactPoint at(const Rational& lambda) const {
    return {ea.x + lambda * direction.x, ea.y + lambda * direction.y};
  }

  /// The parameter of a point known to lie on the segment's line.
  Rational parameter_of_collinear(const ExactVertex& q) const {
    return CGAL::is_zero(direction.x) ? (q.y - ea.y) / direction.y : (q.x - ea.x) / direction.x;
  }
};

bool boxes_meet(const CGAL::Bbox_2& box, const IPoint& c, const IPoint& d) {
  return std::max(c.x(), d.x()) >= box.xmin() && std::min(c.x(), d.x()) <= box.xmax() &&
         std::max(c.y(), d.y()) >= box.ymin() && std::min(c.y(), d.y()) <= box.ymax();
}

void add_inner(const Rational& lambda, std::vector<Rational>& breakpoints) {
  if (CGAL::is_positive(lambda) && lambda < 1) breakpoints.push_back(lambda);
}

/// Whether the closed segment meets the closed edge c → d; the parameters in (0, 1) of the
/// meeting points (both ends of an overlap) are added to `breakpoints`.
bool meet_edge(const Segment& s, const IPoint& c, const IPoint& d, const ExactVertex& ec, const ExactVertex& ed,
               std::vector<Rational>& breakpoints) {
  const int o1 = static_cast<int>(CGAL::orientation(s.a, s.b, c));
  const int o2 = static_cast<int>(CGAL::orientation(s.a, s.b, d));
  if (o1 == 0 && o2 == 0) {
    // Collinear: an overlap, if any, runs between the parameters of c and d clamped to [0, 1].
    const Rational lc = s.parameter_of_collinear(ec);
    const Rational ld = s.parameter_of_collinear(ed);
    const Rational& low = lc < ld ? lc : ld;
    const Rational& high = lc < ld ? ld : lc;
    if (high < 0 || low > 1) return false;
    add_inner(lc, breakpoints);
    add_inner(ld, breakpoints);
    return true;
  }
  if (o1 * o2 > 0) return false;
  const int o3 = static_cast<int>(CGAL::orientation(c, d, s.a));
  const int o4 = static_cast<int>(CGAL::orientation(c, d, s.b));
  if (o3 * o4 > 0) return false;
  // The lines cross at one point, which lies on both segments.
  if (o3 == 0 || o4 == 0) return true;  // at an end of the segment
  if (o1 == 0) {
    add_inner(s.parameter_of_collinear(ec), breakpoints);
  } else if (o2 == 0) {
    add_inner(s.parameter_of_collinear(ed), breakpoints);
  } else {
    const ExactVertex edge{ed.x - ec.x, ed.y - ec.y};
    const Rational numerator = (ec.x - s.ea.x) * edge.y - (ec.y - s.ea.y) * edge.x;
    const Rational denominator = s.direction.x * edge.y - s.direction.y * edge.x;
    add_inner(numerator / denominator, breakpoints);
  }
  return true;
}

/// Whether the segment meets the ring's boundary; the inner parameters are added to `breakpoints`.
bool meet_ring(const Segment& s, const Ring& ring, std::vector<Rational>& breakpoints) {
  if (!CGAL::do_overlap(ring.box, s.box)) return false;
  bool meets = false;
  const std::size_t n = ring.vertices.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    if (!boxes_meet(s.box, ring.vertices[i], ring.vertices[j])) continue;
    meets |= meet_edge(s, ring.vertices[i], ring.vertices[j], ring.exact[i], ring.exact[j], breakpoints);
  }
  return meets;
}

/// Whether the segment meets the line of a half-plane at a point where the side changes (a
/// segment lying on the line is on it throughout); the inner parameter is added to `breakpoints`.
bool meet_line(const Segment& s, const Line& line, std::vector<Rational>& breakpoints) {
  const State at_a = locate(line, s.a);
  const State at_b = locate(line, s.b);
  if (at_a == at_b) return false;  // on one side, or on the line, throughout
  if (at_a != 0 && at_b != 0) {
    // With x(λ) = s.a + λ (s.b − s.a), f(λ) = a·x(λ) + b is affine in λ: it vanishes at
    // λ = −f(0) / (a·(s.b − s.a)), strictly between 0 and 1 since f changes sign.
    const Rational f0 = line.a1 * s.ea.x + line.a2 * s.ea.y + line.b;
    const Rational slope = line.a1 * s.direction.x + line.a2 * s.direction.y;
    add_inner(-f0 / slope, breakpoints);
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Building the signal

/// The double nearest to q (ties either way): monotone, so the rounded times keep their order.
double nearest_double(const Rational& q) {
  const double d = CGAL::to_double(q);
  const Rational exact_d(d);
  if (exact_d == q) return d;
  const double other = std::nextafter(d, q > exact_d ? kInfinity : -kInfinity);
  const Rational middle = (exact_d + Rational(other)) / 2;
  const bool beyond_middle = q > exact_d ? q > middle : q < middle;
  return beyond_middle ? other : d;
}

/// Appends pieces in time order, keeping the signal minimal: an instant that reads the same as
/// the intervals on both sides of it is dropped and the intervals merged.
class SignalBuilder {
 public:
  explicit SignalBuilder(ObservationSignal& signal) : signal_(signal) {}

  void instant(double t, Reading reading) {
    signal_.pieces.push_back(SignalPiece{true, t, t, std::move(reading.labels), reading.in_free_space});
  }

  /// The instant just appended starts the signal's cycle: it is kept whatever its neighbours
  /// read, and becomes ObservationSignal::cycle_start.
  void start_cycle_here() { signal_.cycle_start = signal_.pieces.size() - 1; }

  /// An open interval from the last instant to `end`.
  void interval(double end, const Reading& reading) {
    std::vector<SignalPiece>& pieces = signal_.pieces;
    const std::size_t n = pieces.size();
    const bool pinned = signal_.cycle_start == n - 1;
    if (n >= 3 && !pinned && same(pieces[n - 1], reading) && same(pieces[n - 2], reading)) {
      pieces.pop_back();
      pieces.back().end = end;
      return;
    }
    const double begin = pieces.back().end;
    pieces.push_back(SignalPiece{false, begin, end, reading.labels, reading.in_free_space});
  }

 private:
  static bool same(const SignalPiece& piece, const Reading& reading) {
    return piece.labels == reading.labels && piece.in_free_space == reading.in_free_space;
  }

  ObservationSignal& signal_;
};

/// The pieces of segment a → b (a ≠ b) between the instants t0 and t1 (exclusive): its open
/// intervals and the inner instants where it meets a boundary.
class SegmentReader {
 public:
  SegmentReader(const Geometry& g, SignalBuilder& out) : g_(g), out_(out) {}

  /// `cycle_at`: a time strictly inside (t0, t1) where the signal's cycle starts (an instant
  /// of its own there, whatever the boundaries).
  void read(const IPoint& a, const IPoint& b, double t0, double t1, const States& at_a, const Reading& reading_a,
            std::optional<double> cycle_at = std::nullopt) {
    const Segment s(a, b);
    breakpoints_.clear();
    meeting_.clear();
    for (std::size_t r = 0; r < g_.rings().size(); ++r)
      if (meet_ring(s, g_.rings()[r], breakpoints_)) meeting_.push_back(r);
    for (std::size_t l = 0; l < g_.lines().size(); ++l)
      if (meet_line(s, g_.lines()[l], breakpoints_)) meeting_.push_back(g_.rings().size() + l);
    const Rational start(t0);
    const Rational span = Rational(t1) - start;
    std::optional<Rational> cycle_lambda;
    if (cycle_at) {
      cycle_lambda = (Rational(*cycle_at) - start) / span;
      breakpoints_.push_back(*cycle_lambda);
    }
    if (meeting_.empty() && !cycle_at) {
      // No boundary met: every point of the segment reads as its start.
      out_.interval(t1, reading_a);
      return;
    }
    std::sort(breakpoints_.begin(), breakpoints_.end());
    breakpoints_.erase(std::unique(breakpoints_.begin(), breakpoints_.end()), breakpoints_.end());
    States at = at_a;
    Rational previous(0);
    for (const Rational& lambda : breakpoints_) {
      const double t = nearest_double(start + lambda * span);
      out_.interval(t, read_at(s, (previous + lambda) / 2, at));
      out_.instant(t, read_at(s, lambda, at));
      if (cycle_lambda && lambda == *cycle_lambda) out_.start_cycle_here();
      previous = lambda;
    }
    out_.interval(t1, read_at(s, (previous + 1) / 2, at));
  }

 private:
  /// The reading at parameter λ: the boundaries that the segment does not meet keep their state.
  Reading read_at(const Segment& s, const Rational& lambda, States& at) const {
    const ExactPoint p = s.at(lambda);
    const std::size_t rings = g_.rings().size();
    for (const std::size_t k : meeting_)
      at[k] = k < rings ? locate_exact(g_.rings()[k], p) : locate_exact(g_.lines()[k - rings], p);
    return g_.read(at);
  }

  const Geometry& g_;
  SignalBuilder& out_;
  std::vector<Rational> breakpoints_;
  std::vector<std::size_t> meeting_;
};

void check_path(const TimedPath& path) {
  if (path.points.empty()) throw std::invalid_argument("observation_signal: the path has no points");
  if (path.cycle_from) {
    const double c = *path.cycle_from;
    if (!(c >= path.points.front().t && c < path.points.back().t)) {
      throw std::invalid_argument("observation_signal: cycle_from " + std::to_string(c) +
                                  " must lie in [first time, last time) of the path");
    }
  }
  for (std::size_t i = 0; i < path.points.size(); ++i) {
    const TimedPoint& p = path.points[i];
    if (!std::isfinite(p.t) || !std::isfinite(p.x.x()) || !std::isfinite(p.x.y()))
      throw std::invalid_argument("observation_signal: point " + std::to_string(i) + " is not finite");
    if (i > 0 && p.t < path.points[i - 1].t)
      throw std::invalid_argument("observation_signal: point " + std::to_string(i) +
                                  " is earlier than the point before it (times must not decrease)");
  }
}

/// The last index of the run of points with the time of point i.
std::size_t last_at_same_time(const TimedPath& path, std::size_t i) {
  while (i + 1 < path.points.size() && path.points[i + 1].t == path.points[i].t) ++i;
  return i;
}

IPoint input_point(const ab::Point& x) { return IPoint(x.x(), x.y()); }

void check_signal(const ObservationSignal& s) {
  if (s.pieces.empty()) throw std::invalid_argument("right_continuous: the signal has no pieces");
  for (std::size_t i = 0; i < s.pieces.size(); ++i)
    if (s.pieces[i].instant != (i % 2 == 0))
      throw std::invalid_argument("right_continuous: the pieces do not alternate instant, interval");
  if (s.pieces.size() % 2 != 0)
    throw std::invalid_argument("right_continuous: the signal does not end with an interval");
}

}  // namespace

ObservationSignal observation_signal(const abstraction::Workspace& w, const TimedPath& path) {
  check_path(path);
  const Geometry g(w);
  ObservationSignal signal;
  for (const ab::Region& r : w.regions) signal.regions.push_back(r.name);
  SignalBuilder out(signal);
  SegmentReader segments(g, out);

  // At a jump (several points at one time) the instant reads the last of them; the segment
  // before it ends at the first, its left limit.
  // A periodic path (cycle_from) goes up to its last time and then starts again at the instant
  // cycle_from: the last point is a left limit, never attained.
  const std::optional<double> cycle_from = path.cycle_from;
  std::size_t last = last_at_same_time(path, 0);
  IPoint here = input_point(path.points[last].x);
  States at_here = locate_all(g, here);
  Reading reading_here = g.read(at_here);
  out.instant(path.points[last].t, reading_here);
  if (cycle_from == path.points[last].t) out.start_cycle_here();
  while (last + 1 < path.points.size()) {
    const std::size_t first = last + 1;
    const std::size_t next_last = last_at_same_time(path, first);
    const double t0 = path.points[last].t;
    const double t1 = path.points[first].t;
    const IPoint end = input_point(path.points[first].x);
    // The cycle may start inside this segment: an instant of its own there.
    const std::optional<double> cycle_inside =
        cycle_from && *cycle_from > t0 && *cycle_from < t1 ? cycle_from : std::nullopt;
    if (end == here && !cycle_inside) {
      out.interval(t1, reading_here);
    } else if (end == here) {
      out.interval(*cycle_inside, reading_here);
      out.instant(*cycle_inside, reading_here);
      out.start_cycle_here();
      out.interval(t1, reading_here);
    } else {
      segments.read(here, end, t0, t1, at_here, reading_here, cycle_inside);
    }
    if (cycle_from && next_last + 1 == path.points.size()) return signal;  // wraps to cycle_from
    last = next_last;
    here = input_point(path.points[last].x);
    at_here = locate_all(g, here);
    reading_here = g.read(at_here);
    out.instant(t1, reading_here);
    if (cycle_from == t1) out.start_cycle_here();
  }
  out.interval(kInfinity, reading_here);
  return signal;
}

ObservationSignal right_continuous(const ObservationSignal& s) {
  check_signal(s);
  ObservationSignal result;
  result.regions = s.regions;
  SignalBuilder out(result);
  for (std::size_t i = 0; i < s.pieces.size(); i += 2) {
    const SignalPiece& after = s.pieces[i + 1];
    const Reading reading{after.labels, after.in_free_space};
    out.instant(s.pieces[i].begin, reading);
    if (s.cycle_start == i) out.start_cycle_here();
    out.interval(after.end, reading);
  }
  return result;
}

std::vector<std::string> piece_letter(const ObservationSignal& s, std::size_t i) {
  std::vector<std::string> letter;
  for (const std::uint32_t r : s.pieces.at(i).labels) letter.push_back(s.regions.at(r));
  return letter;
}

}  // namespace tlmp::verify
