// The workspace P of the paper (Sec. II): validation of the boundary, holes, regions, initial point
// and mesh options of a world, the free space by CGAL's Boolean set operations, and the closed-set
// membership tests. The one translation unit of the world loader that includes CGAL (the JSON
// part is in world_json.cpp).
//
// Exactness: every geometric decision (simplicity, containment, emptiness, overlap) is exact:
// filtered predicates on the input doubles, the exact-constructions kernel (Epeck) wherever new
// points arise (Boolean operations, half-plane intersections). Only the results handed back in
// the Workspace (free space, clipped regions, the polygons of half-plane regions) are rounded
// to doubles, and only at vertices that are new intersection points.

#include "tlmp/abstraction/workspace.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Arr_consolidated_curve_data_traits_2.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/Surface_sweep_2_algorithms.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <variant>
#include <vector>

#include "tlmp/logic/formula.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/print.hpp"

namespace tlmp::abstraction {
namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using EPoint = Kernel::Point_2;
using ESegment = Kernel::Segment_2;
using ELine = Kernel::Line_2;
using EPolygon = CGAL::Polygon_2<Kernel>;
using EPolygonWithHoles = CGAL::Polygon_with_holes_2<Kernel>;
using EPolygonSet = CGAL::Polygon_set_2<Kernel>;
/// A closed vertex sequence (the last vertex connects to the first) with exact coordinates.
using ERing = std::vector<EPoint>;
/// An exact planar set: polygons with holes whose interiors are pairwise disjoint.
using Shape = std::vector<EPolygonWithHoles>;

// Input polygons and the membership tests work on doubles: the filtered predicates of the
// inexact-constructions kernel are exact on them and need no allocation per point.
using InputKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using IPoint = InputKernel::Point_2;
using IRing = std::vector<IPoint>;

/// Coordinates beyond this are a unit mistake, not a world (and keep exact arithmetic cheap).
constexpr double kMaxCoordinate = 1e9;
/// A mesh needing more triangles than this cannot be held in memory (~100 bytes a triangle).
constexpr double kMaxTriangles = 1e8;

// ---------------------------------------------------------------------------------------------
// Messages

/// The shortest decimal text that reads back as the same double.
std::string number_text(double value) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

std::string point_text(const Point& p) {
  return "(" + number_text(p.x()) + ", " + number_text(p.y()) + ")";
}

/// A name between double quotes, with bytes outside printable ASCII escaped, so that a message
/// always shows exactly which name was meant.
std::string quote_name(std::string_view text) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out = "\"";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (byte < 0x20 || byte >= 0x7f) {
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xf];
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string element_path(std::string_view path, std::size_t index) {
  return std::string(path) + "[" + std::to_string(index) + "]";
}

/// Throws WorldError as `SOURCE: PATH: MESSAGE` (DESIGN.md, "World files").
class Reporter {
 public:
  explicit Reporter(std::string_view source) : source_(source) {}

  [[noreturn]] void fail(std::string_view path, std::string_view message) const {
    std::string text = source_ + ": ";
    if (!path.empty()) text += std::string(path) + ": ";
    throw WorldError(text + std::string(message));
  }

 private:
  std::string source_;
};

// ---------------------------------------------------------------------------------------------
// Rings

/// A ring of input vertices: the filtered predicates of the inexact-constructions kernel are
/// exact on them and about three times faster than the lazy exact kernel's.
IRing to_input_ring(const Polygon& polygon) {
  IRing ring;
  ring.reserve(polygon.size());
  for (const Point& p : polygon) ring.emplace_back(p.x(), p.y());
  return ring;
}

EPoint to_exact(const IPoint& p) { return EPoint(p.x(), p.y()); }
EPoint to_exact(const EPoint& p) { return p; }

template <class Ring>
ERing to_exact_ring(const Ring& ring) {
  ERing exact;
  exact.reserve(ring.size());
  for (const auto& p : ring) exact.push_back(to_exact(p));
  return exact;
}

template <class Ring>
EPolygon to_exact_polygon(const Ring& ring, bool reversed = false) {
  EPolygon polygon;
  for (const auto& p : ring) polygon.push_back(to_exact(p));
  if (reversed) polygon.reverse_orientation();
  return polygon;
}

Point to_point(const EPoint& p) { return {CGAL::to_double(p.x()), CGAL::to_double(p.y())}; }

/// Rounds to doubles; rounding may merge nearby intersection points, which are dropped again.
template <class Range>
Polygon to_polygon(const Range& vertices) {
  Polygon polygon;
  for (const EPoint& p : vertices) {
    const Point q = to_point(p);
    if (polygon.empty() || polygon.back() != q) polygon.push_back(q);
  }
  while (polygon.size() > 1 && polygon.front() == polygon.back()) polygon.pop_back();
  return polygon;
}

std::vector<PolygonWithHoles> to_output(const Shape& shape) {
  std::vector<PolygonWithHoles> out;
  for (const EPolygonWithHoles& piece : shape) {
    PolygonWithHoles p;
    p.outer = to_polygon(piece.outer_boundary());
    if (p.outer.size() < 3) continue;
    for (const EPolygon& hole : piece.holes()) {
      Polygon h = to_polygon(hole);
      if (h.size() >= 3) p.holes.push_back(std::move(h));
    }
    out.push_back(std::move(p));
  }
  return out;
}

/// The exact form of a set held in doubles that are exact (input vertices only).
Shape to_exact_shape(const std::vector<PolygonWithHoles>& pieces) {
  Shape shape;
  for (const PolygonWithHoles& piece : pieces) {
    EPolygonWithHoles exact(to_exact_polygon(to_input_ring(piece.outer)));
    for (const Polygon& hole : piece.holes) exact.add_hole(to_exact_polygon(to_input_ring(hole)));
    shape.push_back(std::move(exact));
  }
  return shape;
}

Polygon reversed(Polygon polygon) {
  std::reverse(polygon.begin(), polygon.end());
  return polygon;
}

/// The orientation of a simple ring: the turn at its lexicographically smallest vertex, which
/// is always convex (O(n), exact).
template <class Ring>
CGAL::Orientation ring_orientation(const Ring& ring) {
  const auto smallest = std::min_element(ring.begin(), ring.end(), [](const auto& a, const auto& b) {
    return CGAL::compare_xy(a, b) == CGAL::SMALLER;
  });
  const std::size_t i = static_cast<std::size_t>(smallest - ring.begin());
  const std::size_t n = ring.size();
  return CGAL::orientation(ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
}

template <class Ring>
bool all_collinear(const Ring& ring) {
  // No two consecutive vertices are equal here, so ring[0] and ring[1] define the line.
  return std::all_of(ring.begin() + 2, ring.end(), [&](const auto& p) { return CGAL::collinear(ring[0], ring[1], p); });
}

template <class Ring>
CGAL::Bbox_2 ring_bbox(const Ring& ring) {
  CGAL::Bbox_2 box;
  for (const auto& p : ring) box += p.bbox();
  return box;
}

template <class Point2>
bool strictly_inside(const std::vector<Point2>& ring, const Point2& p) {
  using K = typename CGAL::Kernel_traits<Point2>::Kernel;
  return CGAL::bounded_side_2(ring.begin(), ring.end(), p, K()) == CGAL::ON_BOUNDED_SIDE;
}

// ---------------------------------------------------------------------------------------------
// Predicates for the sweep

/// An input vertex as the sweep sees it. Its predicates filter in floating point and defer to
/// CGAL's exact predicate only when the filter cannot decide: the kernel's own layers cost
/// about a microsecond a call in unoptimised (Debug) builds, too much for 10^6-vertex polygons.
struct XY {
  double x;
  double y;
  bool operator==(const XY&) const = default;
};

XY to_xy(const IPoint& p) { return {p.x(), p.y()}; }

int compare_points(const XY& a, const XY& b) {
  if (a.x != b.x) return a.x < b.x ? -1 : 1;
  if (a.y != b.y) return a.y < b.y ? -1 : 1;
  return 0;
}

int compare_points(const EPoint& a, const EPoint& b) { return static_cast<int>(CGAL::compare_xy(a, b)); }

/// The sign of the orientation determinant of (a, b, c): 1 for a left turn. Shewchuk's
/// error bound for the floating-point determinant (rounding of the differences included)
/// certifies its sign; tiny magnitudes, where underflow would void the bound, go to CGAL.
int orient(const XY& a, const XY& b, const XY& c) {
  const double left = (a.x - c.x) * (b.y - c.y);
  const double right = (a.y - c.y) * (b.x - c.x);
  const double det = left - right;
  const double magnitude = std::abs(left) + std::abs(right);
  constexpr double kErrorBound = (3.0 + 16.0 * std::numeric_limits<double>::epsilon() / 2) *
                                 (std::numeric_limits<double>::epsilon() / 2);
  if (magnitude > 1e-280 && std::abs(det) > kErrorBound * magnitude) return det > 0 ? 1 : -1;
  return static_cast<int>(CGAL::orientation(IPoint(a.x, a.y), IPoint(b.x, b.y), IPoint(c.x, c.y)));
}

int orient(const EPoint& a, const EPoint& b, const EPoint& c) { return static_cast<int>(CGAL::orientation(a, b, c)); }

CGAL::Bbox_2 box_of(const XY& p) { return CGAL::Bbox_2(p.x, p.y, p.x, p.y); }
CGAL::Bbox_2 box_of(const EPoint& p) { return p.bbox(); }

/// Whether q lies on the closed segment [a, b], given that the three are collinear.
template <class P>
bool between(const P& a, const P& b, const P& q) {
  const int qa = compare_points(q, a);
  const int qb = compare_points(q, b);
  return qa == 0 || qb == 0 || qa != qb;
}

/// Whether the closed segments [a, b] and [c, d] have a point in common (exact).
template <class P>
bool segments_meet(const P& a, const P& b, const P& c, const P& d) {
  const int o1 = orient(a, b, c);
  const int o2 = orient(a, b, d);
  const int o3 = orient(c, d, a);
  const int o4 = orient(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && between(a, b, c)) || (o2 == 0 && between(a, b, d)) || (o3 == 0 && between(c, d, a)) ||
         (o4 == 0 && between(c, d, b));
}

/// Room for `extra` more elements, growing geometrically (many small rings must not make
/// reserve() reallocate every time).
template <class T>
void reserve_more(std::vector<T>& v, std::size_t extra) {
  if (v.size() + extra > v.capacity()) v.reserve(std::max(v.size() + extra, 2 * v.capacity()));
}

/// The sweep point type for rings of P: XY for input doubles, EPoint for exact points.
template <class P>
using SweepPoint = std::conditional_t<std::is_same_v<P, IPoint>, XY, EPoint>;

/// Points of either kernel as sweep points: input doubles become XY, exact points stay exact.
template <class P>
P sweep_point(const IPoint& p) {
  if constexpr (std::is_same_v<P, XY>)
    return to_xy(p);
  else
    return EPoint(p.x(), p.y());
}

template <class P>
P sweep_point(const EPoint& p) {
  static_assert(std::is_same_v<P, EPoint>, "an exact point cannot be a sweep point of doubles");
  return p;
}

// ---------------------------------------------------------------------------------------------
// Where rings meet: a plane sweep (Shamos–Hoey) over their edges

/// An edge of a ring (from vertex `index` to vertex `index + 1` mod the ring's size), or a
/// vertex of a ring.
struct EdgeRef {
  std::uint32_t ring = 0;
  std::uint32_t index = 0;
};

/// Two places where rings meet although they must not: two edges that touch, cross or overlap,
/// or (`coincident`) two distinct vertices at the same point (then `a` and `b` are vertices).
/// The only contact allowed is that of two consecutive edges of a ring at their common vertex.
struct Contact {
  EdgeRef a;
  EdgeRef b;
  bool coincident = false;
};

/// Finds a contact among edges of some rings, or proves there is none, in O(n log n) with exact
/// predicates on points P (XY or EPoint); with whole rings and no contact it also finds how they nest.
/// Rings must have at least three vertices and no two equal consecutive ones.
///
/// The sweep line moves in lexicographic (x, then y) order, so vertical edges need no special
/// case. Every vertex is a distinct point (checked first), so exactly one vertex, with its edges,
/// is processed at each event, removals before insertions. The status holds the edges crossing
/// the sweep line ordered bottom to top; as in Shamos–Hoey, two edges are tested whenever they
/// become neighbours there, which finds the leftmost contact before the order could become
/// inconsistent. An edge through a vertex being inserted is caught by the comparisons
/// themselves (a collinear orientation), which throw.
template <class P>
class ContactSweep {
 public:

  /// Adds the edges of a ring, all of them or (with `near`) only those whose bounding box meets
  /// `near`; `convert` maps the ring's points to P. `counter_clockwise` matters for nesting only.
  template <class Ring, class Convert>
  void add_ring(const Ring& ring, std::uint32_t ring_index, bool counter_clockwise, const CGAL::Bbox_2* near,
                Convert convert);
  template <class Ring>
  void add_ring(const Ring& ring, std::uint32_t ring_index, bool counter_clockwise = true,
                const CGAL::Bbox_2* near = nullptr) {
    add_ring(ring, ring_index, counter_clockwise, near, [](const auto& p) { return sweep_point<P>(p); });
  }

  /// The first contact found, or nothing.
  std::optional<Contact> run();

  /// After run() found no contact among whole rings: for each ring, the innermost ring that
  /// encloses it, if any.
  const std::vector<std::optional<std::uint32_t>>& enclosing() const { return enclosing_; }

 private:
  static constexpr std::uint32_t kAbsent = std::numeric_limits<std::uint32_t>::max();

  struct Segment {
    P left;
    P right;
    CGAL::Bbox_2 box;
    EdgeRef edge;
    std::uint32_t left_id;
    std::uint32_t right_id;
    /// Whether the interior of the edge's ring lies above the edge.
    bool interior_above;
  };
  /// A vertex, with the (one or two) edges taking part that end at it.
  struct Event {
    P point;
    EdgeRef vertex;
    std::uint32_t id;
    std::array<std::uint32_t, 2> segments{kAbsent, kAbsent};
  };
  /// A point located against the status (the lowest-leftmost vertex of a ring).
  struct Probe {
    P point;
  };
  /// Thrown from inside the status comparisons: the segments meet (`b == kAbsent`: segment `a`
  /// passes through the probed point).
  struct Found {
    std::uint32_t a;
    std::uint32_t b;
  };

  /// "Below" at the current sweep position, for segments that both cross the sweep line: the
  /// later-starting segment's left endpoint is compared with the other segment's line.
  class Below {
   public:
    using is_transparent = void;
    explicit Below(const std::vector<Segment>* segments) : segments_(segments) {}
    bool operator()(std::uint32_t a, std::uint32_t b) const;
    bool operator()(std::uint32_t a, const Probe& p) const;

   private:
    const std::vector<Segment>* segments_;
  };
  using Status = std::set<std::uint32_t, Below>;

  std::vector<Event> make_events() const;
  static std::optional<Contact> find_coincident(const std::vector<Event>& events);
  bool adjacent(const Segment& s, const Segment& t) const;
  bool conflict(std::uint32_t a, std::uint32_t b) const;
  void insert(std::uint32_t s, Status& status, std::vector<typename Status::iterator>& positions) const;
  void remove(std::uint32_t s, Status& status, std::vector<typename Status::iterator>& positions) const;
  void locate_ring(const Event& e, const Status& status);

  std::vector<Segment> segments_;
  std::vector<std::pair<P, EdgeRef>> vertices_;  // by vertex id
  std::uint32_t num_rings_ = 0;
  bool whole_rings_ = true;
  std::vector<std::optional<std::uint32_t>> enclosing_;
};

template <class P>
template <class Ring, class Convert>
void ContactSweep<P>::add_ring(const Ring& ring, std::uint32_t ring_index, bool counter_clockwise,
                               const CGAL::Bbox_2* near, Convert convert) {
  const auto n = static_cast<std::uint32_t>(ring.size());
  num_rings_ = std::max(num_rings_, ring_index + 1);
  whole_rings_ = whole_rings_ && near == nullptr;
  // Vertex ids are handed out on first use, so that only the vertices of edges taking part
  // are converted (a few of a large ring near a small region).
  const auto base = static_cast<std::uint32_t>(vertices_.size());
  if (near == nullptr) {
    reserve_more(vertices_, n);
    reserve_more(segments_, n);
  }
  if (near == nullptr)
    for (std::uint32_t i = 0; i < n; ++i) vertices_.emplace_back(convert(ring[i]), EdgeRef{ring_index, i});
  std::unordered_map<std::uint32_t, std::uint32_t> ids;
  auto id_of = [&](std::uint32_t i) {
    if (near == nullptr) return base + i;
    const auto [it, fresh] = ids.try_emplace(i, static_cast<std::uint32_t>(vertices_.size()));
    if (fresh) vertices_.emplace_back(convert(ring[i]), EdgeRef{ring_index, i});
    return it->second;
  };
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    if (near != nullptr && !CGAL::do_overlap(ring[i].bbox() + ring[j].bbox(), *near)) continue;
    const std::uint32_t from = id_of(i);
    const std::uint32_t to = id_of(j);
    const P p = vertices_[from].first;
    const P q = vertices_[to].first;
    const bool forward = compare_points(p, q) < 0;
    // A counter-clockwise ring has its interior on the left of each edge: above a rightward one.
    segments_.push_back(Segment{forward ? p : q, forward ? q : p, box_of(p) + box_of(q), EdgeRef{ring_index, i},
                                forward ? from : to, forward ? to : from, forward == counter_clockwise});
  }
}

template <class P>
bool ContactSweep<P>::Below::operator()(std::uint32_t a, std::uint32_t b) const {
  if (a == b) return false;
  const Segment& s = (*segments_)[a];
  const Segment& t = (*segments_)[b];
  const int order = compare_points(s.left, t.left);
  if (order == 0) {
    // A common left endpoint: the slopes decide; equal slopes overlap.
    const int o = orient(t.left, t.right, s.right);
    if (o == 0) throw Found{a, b};
    return o < 0;
  }
  if (order > 0) {
    const int o = orient(t.left, t.right, s.left);
    if (o == 0) throw Found{a, b};  // s starts on t
    return o < 0;
  }
  const int o = orient(s.left, s.right, t.left);
  if (o == 0) throw Found{a, b};  // t starts on s
  return o > 0;
}

template <class P>
bool ContactSweep<P>::Below::operator()(std::uint32_t a, const Probe& p) const {
  const Segment& s = (*segments_)[a];
  const int o = orient(s.left, s.right, p.point);
  if (o == 0) throw Found{a, kAbsent};
  return o > 0;
}

template <class P>
std::vector<typename ContactSweep<P>::Event> ContactSweep<P>::make_events() const {
  // Each vertex id gets the segments ending at it; ids are dense, so no sort is needed.
  std::vector<std::uint32_t> event_of(vertices_.size(), kAbsent);
  std::vector<Event> events;
  auto attach = [&](std::uint32_t id, std::uint32_t s) {
    if (event_of[id] == kAbsent) {
      event_of[id] = static_cast<std::uint32_t>(events.size());
      events.push_back(Event{vertices_[id].first, vertices_[id].second, id, {s, kAbsent}});
    } else {
      events[event_of[id]].segments[1] = s;
    }
  };
  for (std::uint32_t s = 0; s < segments_.size(); ++s) {
    attach(segments_[s].left_id, s);
    attach(segments_[s].right_id, s);
  }
  std::sort(events.begin(), events.end(),
            [](const Event& a, const Event& b) { return compare_points(a.point, b.point) < 0; });
  return events;
}

template <class P>
std::optional<Contact> ContactSweep<P>::find_coincident(const std::vector<Event>& events) {
  for (std::size_t i = 1; i < events.size(); ++i)
    if (events[i - 1].point == events[i].point) return Contact{events[i - 1].vertex, events[i].vertex, true};
  return std::nullopt;
}

template <class P>
bool ContactSweep<P>::adjacent(const Segment& s, const Segment& t) const {
  // Distinct ids are distinct points here, so consecutive edges are those sharing an id.
  return s.left_id == t.left_id || s.left_id == t.right_id || s.right_id == t.left_id || s.right_id == t.right_id;
}

template <class P>
bool ContactSweep<P>::conflict(std::uint32_t a, std::uint32_t b) const {
  const Segment& s = segments_[a];
  const Segment& t = segments_[b];
  if (adjacent(s, t)) {
    // Consecutive edges share one vertex v; they conflict only by folding back over each other.
    const bool shared_left = s.left_id == t.left_id || s.left_id == t.right_id;
    const P& v = shared_left ? s.left : s.right;
    const P& u = shared_left ? s.right : s.left;
    const P& w = (t.left_id == s.left_id || t.left_id == s.right_id) ? t.right : t.left;
    return orient(u, v, w) == 0 && !between(u, w, v);
  }
  return CGAL::do_overlap(s.box, t.box) && segments_meet(s.left, s.right, t.left, t.right);
}

template <class P>
void ContactSweep<P>::insert(std::uint32_t s, Status& status, std::vector<typename Status::iterator>& positions) const {
  const auto it = status.insert(s).first;
  positions[s] = it;
  if (it != status.begin() && conflict(*std::prev(it), s)) throw Found{*std::prev(it), s};
  const auto after = std::next(it);
  if (after != status.end() && conflict(s, *after)) throw Found{s, *after};
}

template <class P>
void ContactSweep<P>::remove(std::uint32_t s, Status& status, std::vector<typename Status::iterator>& positions) const {
  const auto it = positions[s];
  const auto after = std::next(it);
  if (it != status.begin() && after != status.end()) {
    const std::uint32_t below = *std::prev(it);
    const std::uint32_t above = *after;
    status.erase(it);
    if (conflict(below, above)) throw Found{below, above};
    return;
  }
  status.erase(it);
}

template <class P>
void ContactSweep<P>::locate_ring(const Event& e, const Status& status) {
  // The edge just below a ring's lowest-leftmost vertex bounds the face the ring lies in: the
  // interior of that edge's ring if it lies above the edge, else the face around that ring.
  const auto above = status.lower_bound(Probe{e.point});
  if (above == status.begin()) return;
  const Segment& below = segments_[*std::prev(above)];
  enclosing_[e.vertex.ring] =
      below.interior_above ? std::optional<std::uint32_t>(below.edge.ring) : enclosing_[below.edge.ring];
}

template <class P>
std::optional<Contact> ContactSweep<P>::run() {
  const std::vector<Event> events = make_events();
  if (auto coincident = find_coincident(events)) return coincident;
  enclosing_.assign(num_rings_, std::nullopt);
  std::vector<bool> seen(num_rings_, false);
  Status status{Below(&segments_)};
  std::vector<typename Status::iterator> positions(segments_.size(), status.end());
  const Event* current = nullptr;
  try {
    for (const Event& e : events) {
      current = &e;
      for (const std::uint32_t s : e.segments)
        if (s != kAbsent && segments_[s].right_id == e.id) remove(s, status, positions);
      if (whole_rings_ && !seen[e.vertex.ring]) {
        seen[e.vertex.ring] = true;
        locate_ring(e, status);
      }
      for (const std::uint32_t s : e.segments)
        if (s != kAbsent && segments_[s].left_id == e.id) insert(s, status, positions);
    }
  } catch (const Found& found) {
    // A probed vertex on an edge is reported against the edge leaving that vertex.
    const EdgeRef b = found.b == kAbsent ? current->vertex : segments_[found.b].edge;
    return Contact{segments_[found.a].edge, b, false};
  }
  return std::nullopt;
}

std::optional<Contact> find_self_contact(const IRing& ring) {
  ContactSweep<XY> sweep;
  sweep.add_ring(ring, 0);
  return sweep.run();
}

std::string edge_text(EdgeRef e, std::size_t n) {
  return std::to_string(e.index) + "-" + std::to_string((e.index + 1) % n);
}

/// What is wrong with a polygon whose own edges meet: which vertices or edges, and how.
std::string describe_self_contact(const IRing& ring, const Contact& c) {
  using Segment = InputKernel::Segment_2;
  const std::size_t n = ring.size();
  if (c.coincident) {
    const auto [i, j] = std::minmax(c.a.index, c.b.index);
    return "vertices " + std::to_string(i) + " and " + std::to_string(j) + " coincide";
  }
  const EdgeRef first = c.a.index < c.b.index ? c.a : c.b;
  const EdgeRef second = c.a.index < c.b.index ? c.b : c.a;
  const Segment s(ring[first.index], ring[(first.index + 1) % n]);
  const Segment t(ring[second.index], ring[(second.index + 1) % n]);
  const std::string edges = "edges " + edge_text(first, n) + " and " + edge_text(second, n);
  // Only the kind of the intersection is used, which exact predicates decide.
  const auto meet = CGAL::intersection(s, t);
  if (meet && boost::get<Segment>(&*meet) != nullptr) return edges + " overlap";
  const std::array<std::pair<std::size_t, const Segment*>, 4> ends = {
      std::pair{std::size_t{second.index}, &s}, std::pair{(second.index + 1) % n, &s},
      std::pair{std::size_t{first.index}, &t}, std::pair{(first.index + 1) % n, &t}};
  for (const auto& [index, other] : ends) {
    const bool own_vertex = other->source() == ring[index] || other->target() == ring[index];
    if (!own_vertex && other->has_on(ring[index])) {
      const EdgeRef on = other == &s ? first : second;
      return "vertex " + std::to_string(index) + " lies on edge " + edge_text(on, n);
    }
  }
  return edges + " cross";
}

// ---------------------------------------------------------------------------------------------
// Half-plane regions

/// A convex polygon with, for each vertex, the line supporting the edge leaving it, so that
/// clipping computes every new vertex as the intersection of two input lines (the exact
/// expressions stay shallow however many half-planes there are).
struct ConvexPiece {
  std::vector<EPoint> vertices;
  std::vector<ELine> edge_lines;
};

ConvexPiece box_piece(const CGAL::Bbox_2& box) {
  ConvexPiece piece;
  piece.vertices = {EPoint(box.xmin(), box.ymin()), EPoint(box.xmax(), box.ymin()),
                    EPoint(box.xmax(), box.ymax()), EPoint(box.xmin(), box.ymax())};
  for (std::size_t i = 0; i < 4; ++i) piece.edge_lines.emplace_back(piece.vertices[i], piece.vertices[(i + 1) % 4]);
  return piece;
}

EPoint line_intersection(const ELine& a, const ELine& b) {
  const auto meet = CGAL::intersection(a, b);
  return boost::get<EPoint>(*meet);  // callers only intersect lines that cross
}

/// Sutherland–Hodgman against one half-plane {x : line(x) ≤ 0}.
ConvexPiece clip(const ConvexPiece& piece, const ELine& line) {
  ConvexPiece out;
  const std::size_t n = piece.vertices.size();
  auto keep = [&](const EPoint& p, const ELine& l) {
    out.vertices.push_back(p);
    out.edge_lines.push_back(l);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const EPoint& p = piece.vertices[i];
    const EPoint& q = piece.vertices[(i + 1) % n];
    const CGAL::Oriented_side sp = line.oriented_side(p);
    const CGAL::Oriented_side sq = line.oriented_side(q);
    const ELine& edge = piece.edge_lines[i];
    if (sp == CGAL::ON_POSITIVE_SIDE) {
      if (sq == CGAL::ON_NEGATIVE_SIDE) keep(line_intersection(edge, line), edge);
    } else if (sq == CGAL::ON_POSITIVE_SIDE) {
      // Leaving: the kept part continues along the clipping line.
      if (sp == CGAL::ON_NEGATIVE_SIDE) {
        keep(p, edge);
        keep(line_intersection(edge, line), line);
      } else {
        keep(p, line);
      }
    } else {
      keep(p, edge);
    }
  }
  return out;
}

ELine halfplane_line(const HalfPlane& h) { return ELine(h.a.x(), h.a.y(), h.b); }

/// Whether the half-planes' normals leave some direction d with a·d ≤ 0 for all of them (then
/// a non-empty intersection is unbounded): they bound it iff every angular gap between
/// consecutive normals is below π. Returns such a direction.
std::optional<Point> unbounded_direction(const std::vector<HalfPlane>& halfplanes) {
  std::vector<Kernel::Direction_2> normals;
  for (const HalfPlane& h : halfplanes) normals.emplace_back(h.a.x(), h.a.y());
  std::sort(normals.begin(), normals.end());
  normals.erase(std::unique(normals.begin(), normals.end()), normals.end());
  const std::size_t n = normals.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Kernel::Vector_2 u = normals[i].vector();
    const Kernel::Vector_2 v = normals[(i + 1) % n].vector();
    if (n == 1 || CGAL::orientation(u, v) != CGAL::LEFT_TURN) {
      // The gap after u is at least π: the direction u turned by +90° makes a non-positive
      // product with every normal.
      const Point d(-CGAL::to_double(u.y()), CGAL::to_double(u.x()));
      return d / d.norm() + Point::Zero();  // + 0 turns -0 into 0 for the message
    }
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Names

bool is_identifier(std::string_view name) {
  auto letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (name.empty() || !letter(name.front())) return false;
  return std::all_of(name.begin() + 1, name.end(), [&](char c) { return letter(c) || digit(c); });
}

/// Whether the LTL parser reads the name back as this very proposition (not as an operator,
/// a keyword, or run-together operators such as `GFa`); otherwise what it reads instead.
std::optional<std::string> misread_as_formula(std::string_view name) {
  const logic::ParseResult parsed = logic::parse_formula(name);
  const auto* formula = std::get_if<logic::Formula>(&parsed);
  if (formula == nullptr) return "an operator";
  if (formula->is(logic::Op::Ap) && formula->ap_name() == name) return std::nullopt;
  if (formula->is_constant()) return "the constant " + logic::to_string(*formula);
  // Prefix notation shows the run-together operators apart: "GFx" is "G F x".
  return quote_name(logic::to_string(*formula, logic::Syntax::Lbt));
}

// ---------------------------------------------------------------------------------------------
// The builder

std::string region_path(std::size_t i) { return element_path("regions", i); }

/// A point of the input kernel as a point of kernel K.
template <class P>
P convert_point(const IPoint& p) {
  if constexpr (std::is_same_v<P, IPoint>)
    return p;
  else
    return EPoint(p.x(), p.y());
}

/// Whether p lies strictly inside an input ring, for a p of either kernel.
template <class P>
bool strictly_inside_input(const IRing& ring, const P& p) {
  if constexpr (std::is_same_v<P, IPoint>)
    return strictly_inside(ring, p);
  else
    return strictly_inside(to_exact_ring(ring), p);  // rare: a half-plane region
}

/// Whether two rings' interiors overlap, when their boundaries meet nowhere (then only if one
/// lies inside the other); nothing if the boundaries meet.
template <class Ring>
std::optional<bool> overlap_if_apart(const Ring& a, const Ring& b) {
  ContactSweep<SweepPoint<typename Ring::value_type>> sweep;
  sweep.add_ring(a, 0);
  sweep.add_ring(b, 1);
  if (sweep.run()) return std::nullopt;
  return strictly_inside(a, b.front()) || strictly_inside(b, a.front());
}

/// How a region's part in the free space was found.
enum class ClipKind : std::uint8_t {
  Boolean,     ///< by CGAL's Boolean intersection
  Empty,       ///< no part (the region lies outside the boundary or inside a hole)
  Everything,  ///< the region contains the whole free space
  Part,        ///< the region minus some holes that lie inside it (no boundary meets another)
};

class WorkspaceBuilder {
 public:
  WorkspaceBuilder(Workspace input, std::string_view source) : w_(std::move(input)), report_(source) {}
  Workspace build();

 private:
  void check_point(const std::string& path, const Point& p) const;
  IRing checked_vertices(const std::string& path, const Polygon& polygon) const;
  void check_simple(const std::string& path, const IRing& ring) const;
  static void orient_counter_clockwise(IRing& ring, Polygon& polygon);
  void check_boundary_and_holes();
  void check_names() const;
  ERing halfplane_ring(std::size_t r);
  void check_region_geometry();
  void check_initial_values() const;
  void check_mesh_values() const;
  bool hole_wholly_outside(std::size_t h) const;
  void compute_plain_free_space();
  void compute_free_space_by_boolean_ops();
  void clip_to_plain_free_space(EPolygonSet& set, const CGAL::Bbox_2& box) const;
  const Shape& free_shape();
  template <class Ring>
  std::optional<ClipKind> clip_plainly(const Ring& region, std::vector<std::size_t>& holes_inside) const;
  void clip_region(std::size_t r);
  void check_initial_in_free_space() const;
  void check_mesh_size() const;
  ERing exact_region_ring(std::size_t r) const;
  const Shape& exact_clipped(std::size_t r);
  bool regions_overlap(std::size_t i, std::size_t j);
  void find_overlaps();

  Workspace w_;
  Reporter report_;
  IRing boundary_;
  std::vector<IRing> holes_;
  std::vector<CGAL::Bbox_2> hole_boxes_;
  /// When the boundary and hole rings meet nowhere: the ring enclosing each (0: the boundary,
  /// 1 + h: hole h).
  std::optional<std::vector<std::optional<std::uint32_t>>> nesting_;
  /// Without Boolean operations: the holes that bound the free space (inside the boundary and
  /// in no other hole).
  std::optional<std::vector<std::size_t>> plain_holes_;
  std::optional<Shape> free_shape_;
  /// The free space as CGAL computed it, when it took Boolean operations.
  std::optional<EPolygonSet> free_set_;
  /// Polygon regions as input rings (empty for half-plane regions), half-plane regions as
  /// exact rings (empty for polygon regions).
  std::vector<IRing> region_input_;
  std::vector<ERing> region_exact_;
  std::vector<ClipKind> clip_kind_;
  std::vector<std::vector<std::size_t>> holes_inside_;
  std::vector<std::optional<Shape>> clipped_exact_;
};

bool within_range(const Point& p) {
  // Also false for NaN.
  return std::abs(p.x()) <= kMaxCoordinate && std::abs(p.y()) <= kMaxCoordinate;
}

void WorkspaceBuilder::check_point(const std::string& path, const Point& p) const {
  for (const double c : {p.x(), p.y()}) {
    if (!std::isfinite(c)) report_.fail(path, "coordinate is not a finite number");
    if (std::abs(c) > kMaxCoordinate)
      report_.fail(path, "coordinate " + number_text(c) + " is out of range (at most 1e9 in absolute value)");
  }
}

IRing WorkspaceBuilder::checked_vertices(const std::string& path, const Polygon& polygon) const {
  const std::size_t n = polygon.size();
  if (n < 3) report_.fail(path, "a polygon needs at least 3 vertices, got " + std::to_string(n));
  for (std::size_t i = 0; i < n; ++i)
    if (!within_range(polygon[i])) check_point(element_path(path, i), polygon[i]);
  for (std::size_t i = 1; i < n; ++i)
    if (polygon[i] == polygon[i - 1]) report_.fail(element_path(path, i), "repeated consecutive vertex");
  if (polygon[n - 1] == polygon[0])
    report_.fail(element_path(path, n - 1),
                 "repeated consecutive vertex (the last vertex equals the first; polygons close implicitly)");
  IRing ring = to_input_ring(polygon);
  if (all_collinear(ring)) report_.fail(path, "zero area (all vertices are collinear)");
  return ring;
}

void WorkspaceBuilder::check_simple(const std::string& path, const IRing& ring) const {
  if (const auto contact = find_self_contact(ring))
    report_.fail(path, "self-intersecting polygon: " + describe_self_contact(ring, *contact));
}

void WorkspaceBuilder::orient_counter_clockwise(IRing& ring, Polygon& polygon) {
  if (ring_orientation(ring) != CGAL::CLOCKWISE) return;
  std::reverse(ring.begin(), ring.end());
  std::reverse(polygon.begin(), polygon.end());
}

void WorkspaceBuilder::check_boundary_and_holes() {
  boundary_ = checked_vertices("boundary", w_.boundary);
  for (std::size_t h = 0; h < w_.holes.size(); ++h) holes_.push_back(checked_vertices(element_path("holes", h), w_.holes[h]));
  // One sweep over all rings settles the usual case (every ring simple and apart from the
  // others) and tells how they nest; only when rings meet somewhere is each polygon checked on
  // its own, so that the first bad one in the file is named.
  ContactSweep<XY> sweep;
  auto ccw = [](const IRing& ring) { return ring_orientation(ring) == CGAL::COUNTERCLOCKWISE; };
  sweep.add_ring(boundary_, 0, ccw(boundary_));
  for (std::size_t h = 0; h < holes_.size(); ++h) sweep.add_ring(holes_[h], static_cast<std::uint32_t>(h + 1), ccw(holes_[h]));
  if (!sweep.run()) {
    nesting_ = sweep.enclosing();
  } else {
    check_simple("boundary", boundary_);
    for (std::size_t h = 0; h < holes_.size(); ++h) check_simple(element_path("holes", h), holes_[h]);
  }
  orient_counter_clockwise(boundary_, w_.boundary);
  for (std::size_t h = 0; h < holes_.size(); ++h) {
    orient_counter_clockwise(holes_[h], w_.holes[h]);
    hole_boxes_.push_back(ring_bbox(holes_[h]));
  }
}

void WorkspaceBuilder::check_names() const {
  std::map<std::string, std::size_t, std::less<>> seen;
  for (std::size_t i = 0; i < w_.regions.size(); ++i) {
    const std::string path = region_path(i) + ".name";
    const std::string& name = w_.regions[i].name;
    if (!is_identifier(name)) report_.fail(path, quote_name(name) + " is not an identifier ([a-zA-Z_][a-zA-Z0-9_]*)");
    if (const auto misread = misread_as_formula(name))
      report_.fail(path, quote_name(name) + " cannot name an atomic proposition: the LTL parser reads it as " + *misread);
    const auto [it, inserted] = seen.emplace(name, i);
    if (!inserted)
      report_.fail(path, "duplicate region name " + quote_name(name) + " (also " + region_path(it->second) + ".name)");
  }
}

ERing WorkspaceBuilder::halfplane_ring(std::size_t r) {
  Region& region = w_.regions[r];
  const std::string path = region_path(r) + ".halfplanes";
  for (std::size_t k = 0; k < region.halfplanes.size(); ++k) {
    const HalfPlane& h = region.halfplanes[k];
    if (!std::isfinite(h.a.x()) || !std::isfinite(h.a.y()) || !std::isfinite(h.b))
      report_.fail(element_path(path, k), "coefficient is not a finite number");
    if (h.a.x() == 0 && h.a.y() == 0) report_.fail(element_path(path, k), "the normal (a1, a2) is zero");
  }
  // The region is the half-planes' intersection within the boundary's bounding box, where it
  // matters (DESIGN.md, "World files").
  ConvexPiece piece = box_piece(ring_bbox(boundary_));
  for (const HalfPlane& h : region.halfplanes) {
    piece = clip(piece, halfplane_line(h));
    if (piece.vertices.size() < 3) break;
  }
  if (piece.vertices.size() < 3 || all_collinear(piece.vertices))
    report_.fail(path, "empty region: the half-planes have no common interior inside the boundary's bounding box");
  if (const auto d = unbounded_direction(region.halfplanes))
    report_.fail(path, "unbounded region: the half-planes do not bound it in direction " + point_text(*d));
  region.polygon = to_polygon(piece.vertices);
  return std::move(piece.vertices);
}

void WorkspaceBuilder::check_region_geometry() {
  for (std::size_t r = 0; r < w_.regions.size(); ++r) {
    Region& region = w_.regions[r];
    if (!region.halfplanes.empty()) {
      region_input_.emplace_back();
      region_exact_.push_back(halfplane_ring(r));
      continue;
    }
    const std::string path = region_path(r) + ".polygon";
    IRing ring = checked_vertices(path, region.polygon);
    check_simple(path, ring);
    orient_counter_clockwise(ring, region.polygon);
    region_input_.push_back(std::move(ring));
    region_exact_.emplace_back();
  }
}

void WorkspaceBuilder::check_initial_values() const {
  if (w_.initial) check_point("initial", *w_.initial);
}

void WorkspaceBuilder::check_mesh_values() const {
  const MeshOptions& m = w_.mesh;
  auto positive = [&](const std::optional<double>& value, const char* path) {
    if (!value) return;
    if (!std::isfinite(*value)) report_.fail(path, "not a finite number");
    if (*value <= 0) report_.fail(path, "must be positive, got " + number_text(*value));
  };
  positive(m.max_area, "mesh.max_area");
  positive(m.max_edge, "mesh.max_edge");
  if (!std::isfinite(m.min_angle) || m.min_angle < 0 || m.min_angle > kMaxMinAngle)
    report_.fail("mesh.min_angle",
                 "must be between 0 and 30 degrees (refinement is proven to terminate up to 20.7), got " +
                     number_text(m.min_angle));
}

bool WorkspaceBuilder::hole_wholly_outside(std::size_t h) const {
  const IRing& hole = holes_[h];
  if (!CGAL::do_overlap(hole_boxes_[h], ring_bbox(boundary_))) return true;
  // Cheap certificates first; the Boolean intersection only for holes that cross the boundary
  // with no vertex strictly inside it.
  if (std::any_of(hole.begin(), hole.end(), [&](const IPoint& p) { return strictly_inside(boundary_, p); }))
    return false;
  if (std::any_of(boundary_.begin(), boundary_.end(), [&](const IPoint& p) { return strictly_inside(hole, p); }))
    return false;
  EPolygonSet common(to_exact_polygon(boundary_));
  common.intersection(to_exact_polygon(hole));
  return common.is_empty();
}

void WorkspaceBuilder::compute_plain_free_space() {
  const auto& enclosing = *nesting_;
  auto inside_boundary = [&](std::uint32_t ring) {
    for (auto e = enclosing[ring]; e; e = enclosing[*e])
      if (*e == 0) return true;
    return false;
  };
  auto encloses_boundary = [&](std::uint32_t ring) {
    for (auto e = enclosing[0]; e; e = enclosing[*e])
      if (*e == ring) return true;
    return false;
  };
  for (std::uint32_t h = 0; h < holes_.size(); ++h)
    if (!inside_boundary(h + 1) && !encloses_boundary(h + 1))
      report_.fail(element_path("holes", h), "the hole lies wholly outside the boundary");
  if (enclosing[0]) report_.fail("holes", "the holes cover the whole boundary: the free space is empty");
  PolygonWithHoles piece{w_.boundary, {}};
  plain_holes_.emplace();
  for (std::uint32_t h = 0; h < holes_.size(); ++h) {
    if (enclosing[h + 1] != std::optional<std::uint32_t>(0)) continue;  // inside another hole
    piece.holes.push_back(reversed(w_.holes[h]));
    plain_holes_->push_back(h);
  }
  w_.free_space = {std::move(piece)};
}

void WorkspaceBuilder::compute_free_space_by_boolean_ops() {
  for (std::size_t h = 0; h < holes_.size(); ++h)
    if (hole_wholly_outside(h)) report_.fail(element_path("holes", h), "the hole lies wholly outside the boundary");
  std::vector<EPolygon> holes;
  for (const IRing& hole : holes_) holes.push_back(to_exact_polygon(hole));
  EPolygonSet covered;
  covered.join(holes.begin(), holes.end());
  EPolygonSet free(to_exact_polygon(boundary_));
  free.difference(covered);
  if (free.is_empty()) report_.fail("holes", "the holes cover the whole boundary: the free space is empty");
  Shape shape;
  free.polygons_with_holes(std::back_inserter(shape));
  w_.free_space = to_output(shape);
  free_shape_ = std::move(shape);
  free_set_ = std::move(free);
}

void WorkspaceBuilder::clip_to_plain_free_space(EPolygonSet& set, const CGAL::Bbox_2& box) const {
  // Only the holes near the set can cut it: a polygon set of the whole free space would cost
  // time in the number of all holes for every region.
  set.intersection(to_exact_polygon(boundary_));
  std::vector<EPolygon> near;
  for (const std::size_t h : *plain_holes_)
    if (CGAL::do_overlap(hole_boxes_[h], box)) near.push_back(to_exact_polygon(holes_[h]));
  if (near.empty()) return;
  EPolygonSet cut;
  cut.join(near.begin(), near.end());
  set.difference(cut);
}

const Shape& WorkspaceBuilder::free_shape() {
  // Without Boolean operations the stored doubles are the input's, hence exact.
  if (!free_shape_) free_shape_ = to_exact_shape(w_.free_space);
  return *free_shape_;
}

template <class Ring>
std::optional<ClipKind> WorkspaceBuilder::clip_plainly(const Ring& region, std::vector<std::size_t>& holes_inside) const {
  using P = typename Ring::value_type;
  const CGAL::Bbox_2 box = ring_bbox(region);
  ContactSweep<SweepPoint<P>> sweep;
  sweep.add_ring(region, 0);
  sweep.add_ring(boundary_, 1, true, &box);
  std::uint32_t ring = 2;
  for (const std::size_t h : *plain_holes_)
    if (CGAL::do_overlap(hole_boxes_[h], box)) sweep.add_ring(holes_[h], ring++, true, &box);
  if (sweep.run()) return std::nullopt;
  // No boundary meets another: the region lies wholly inside or outside each ring, which one
  // vertex of it tells.
  const P& corner = region.front();
  if (!strictly_inside_input(boundary_, corner))
    return strictly_inside(region, convert_point<P>(boundary_.front())) ? ClipKind::Everything : ClipKind::Empty;
  for (const std::size_t h : *plain_holes_) {
    if (!CGAL::do_overlap(hole_boxes_[h], box)) continue;
    if (strictly_inside_input(holes_[h], corner)) return ClipKind::Empty;
    if (strictly_inside(region, convert_point<P>(holes_[h].front()))) holes_inside.push_back(h);
  }
  return ClipKind::Part;
}

void WorkspaceBuilder::clip_region(std::size_t r) {
  Region& region = w_.regions[r];
  const bool exact = !region_exact_[r].empty();
  std::vector<std::size_t> holes_inside;
  std::optional<ClipKind> kind;
  if (plain_holes_)
    kind = exact ? clip_plainly(region_exact_[r], holes_inside) : clip_plainly(region_input_[r], holes_inside);
  if (!kind) kind = ClipKind::Boolean;
  std::optional<Shape> shape;
  switch (*kind) {
    case ClipKind::Boolean: {
      EPolygonSet set(exact ? to_exact_polygon(region_exact_[r]) : to_exact_polygon(region_input_[r]));
      if (plain_holes_)
        clip_to_plain_free_space(set, exact ? ring_bbox(region_exact_[r]) : ring_bbox(region_input_[r]));
      else
        set.intersection(*free_set_);
      shape.emplace();
      set.polygons_with_holes(std::back_inserter(*shape));
      if (shape->empty()) kind = ClipKind::Empty;
      region.in_free_space = to_output(*shape);
      break;
    }
    case ClipKind::Everything: region.in_free_space = w_.free_space; break;
    case ClipKind::Part: {
      PolygonWithHoles piece{region.polygon, {}};
      for (const std::size_t h : holes_inside) piece.holes.push_back(reversed(w_.holes[h]));
      region.in_free_space = {std::move(piece)};
      break;
    }
    case ClipKind::Empty: break;
  }
  if (*kind == ClipKind::Empty) report_.fail(region_path(r), "no part of the region lies in the free space");
  clip_kind_.push_back(*kind);
  holes_inside_.push_back(std::move(holes_inside));
  clipped_exact_.push_back(std::move(shape));
}

void WorkspaceBuilder::check_initial_in_free_space() const {
  if (w_.initial && !free_space_contains(w_, *w_.initial))
    report_.fail("initial", "the point " + point_text(*w_.initial) + " is not in the free space");
}

void WorkspaceBuilder::check_mesh_size() const {
  // A triangle is at most max_area large, or, with max_edge, at most an equilateral one.
  if (!w_.mesh.max_area && !w_.mesh.max_edge) return;
  const double area = free_space_area(w_);
  auto check = [&](const char* path, double bound, double triangle_area) {
    const double triangles = area / triangle_area;
    if (triangles <= kMaxTriangles) return;
    std::array<char, 32> count{};
    std::snprintf(count.data(), count.size(), "%.3g", triangles);
    report_.fail(path, number_text(bound) + " is too small for this world: the mesh would need at least " +
                           count.data() + " triangles (at most 1e8)");
  };
  if (w_.mesh.max_area) check("mesh.max_area", *w_.mesh.max_area, *w_.mesh.max_area);
  if (w_.mesh.max_edge)
    check("mesh.max_edge", *w_.mesh.max_edge, std::sqrt(3.0) / 4 * *w_.mesh.max_edge * *w_.mesh.max_edge);
}

ERing WorkspaceBuilder::exact_region_ring(std::size_t r) const {
  return region_exact_[r].empty() ? to_exact_ring(region_input_[r]) : region_exact_[r];
}

const Shape& WorkspaceBuilder::exact_clipped(std::size_t r) {
  if (clip_kind_[r] == ClipKind::Everything) return free_shape();
  if (!clipped_exact_[r]) {
    // ClipKind::Part: the region's exact ring with the holes inside it.
    EPolygonWithHoles piece(to_exact_polygon(exact_region_ring(r)));
    for (const std::size_t h : holes_inside_[r]) piece.add_hole(to_exact_polygon(holes_[h], true));
    clipped_exact_[r] = Shape{std::move(piece)};
  }
  return *clipped_exact_[r];
}

bool WorkspaceBuilder::regions_overlap(std::size_t i, std::size_t j) {
  const std::optional<bool> apart = !region_input_[i].empty() && !region_input_[j].empty()
                                        ? overlap_if_apart(region_input_[i], region_input_[j])
                                        : overlap_if_apart(exact_region_ring(i), exact_region_ring(j));
  // Boundaries apart: the interiors overlap only if one polygon lies inside the other, and
  // then so do their parts in the free space (each is non-empty).
  if (apart) return *apart;
  EPolygonSet common;
  common.join(exact_clipped(i).begin(), exact_clipped(i).end());
  EPolygonSet other;
  other.join(exact_clipped(j).begin(), exact_clipped(j).end());
  common.intersection(other);  // regularised: touching along edges or at points is empty
  return !common.is_empty();
}

void WorkspaceBuilder::find_overlaps() {
  // Candidate pairs by a sweep over bounding boxes; most pairs of a world are far apart.
  std::vector<std::pair<CGAL::Bbox_2, std::size_t>> boxes;
  for (std::size_t r = 0; r < w_.regions.size(); ++r)
    boxes.emplace_back(region_exact_[r].empty() ? ring_bbox(region_input_[r]) : ring_bbox(region_exact_[r]), r);
  std::sort(boxes.begin(), boxes.end(), [](const auto& a, const auto& b) { return a.first.xmin() < b.first.xmin(); });
  w_.disjoint_regions = true;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    for (std::size_t l = k + 1; l < boxes.size() && boxes[l].first.xmin() <= boxes[k].first.xmax(); ++l) {
      if (!CGAL::do_overlap(boxes[k].first, boxes[l].first)) continue;
      if (regions_overlap(boxes[k].second, boxes[l].second)) {
        w_.disjoint_regions = false;
        return;
      }
    }
  }
}

Workspace WorkspaceBuilder::build() {
  // Local checks first, in the order of the file, then those that need the free space.
  check_boundary_and_holes();
  check_names();
  check_region_geometry();
  check_initial_values();
  check_mesh_values();
  if (nesting_)
    compute_plain_free_space();
  else
    compute_free_space_by_boolean_ops();
  for (std::size_t r = 0; r < w_.regions.size(); ++r) clip_region(r);
  check_initial_in_free_space();
  check_mesh_size();
  find_overlaps();
  return std::move(w_);
}

// ---------------------------------------------------------------------------------------------
// Closed-set membership on the stored doubles

IPoint query_point(const Point& p) { return IPoint(p.x(), p.y()); }

bool on_segment(const Point& a, const Point& b, const Point& x) {
  return std::min(a.x(), b.x()) <= x.x() && x.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= x.y() &&
         x.y() <= std::max(a.y(), b.y()) && CGAL::collinear(query_point(a), query_point(b), query_point(x));
}

/// Exact point location in a ring by the crossing number of a rightward ray (half-open rule on
/// y, so vertices on the ray count once), with boundary points detected first.
CGAL::Bounded_side locate_in_ring(const Polygon& ring, const Point& x) {
  bool inside = false;
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Point& a = ring[i];
    const Point& b = ring[(i + 1) % n];
    if (on_segment(a, b, x)) return CGAL::ON_BOUNDARY;
    if ((a.y() > x.y()) != (b.y() > x.y())) {
      const Point& low = a.y() < b.y() ? a : b;
      const Point& high = a.y() < b.y() ? b : a;
      if (CGAL::orientation(query_point(low), query_point(high), query_point(x)) == CGAL::LEFT_TURN) inside = !inside;
    }
  }
  return inside ? CGAL::ON_BOUNDED_SIDE : CGAL::ON_UNBOUNDED_SIDE;
}

bool piece_contains(const PolygonWithHoles& piece, const Point& x) {
  if (locate_in_ring(piece.outer, x) == CGAL::ON_UNBOUNDED_SIDE) return false;
  return std::none_of(piece.holes.begin(), piece.holes.end(),
                      [&](const Polygon& hole) { return locate_in_ring(hole, x) == CGAL::ON_BOUNDED_SIDE; });
}

bool halfplanes_contain(const std::vector<HalfPlane>& halfplanes, const Point& x) {
  return std::all_of(halfplanes.begin(), halfplanes.end(), [&](const HalfPlane& h) {
    return InputKernel::Line_2(h.a.x(), h.a.y(), h.b).oriented_side(query_point(x)) != CGAL::ON_POSITIVE_SIDE;
  });
}

/// Twice the signed area (counter-clockwise positive), relative to the first vertex for
/// accuracy far from the origin.
double twice_signed_area(const Polygon& ring) {
  double sum = 0;
  const double x0 = ring[0].x();
  const double y0 = ring[0].y();
  for (std::size_t i = 1; i + 1 < ring.size(); ++i)
    sum += (ring[i].x() - x0) * (ring[i + 1].y() - y0) - (ring[i].y() - y0) * (ring[i + 1].x() - x0);
  return sum;
}

}  // namespace

Workspace make_workspace(Workspace input, std::string_view source) {
  return WorkspaceBuilder(std::move(input), source).build();
}

double free_space_area(const Workspace& w) {
  double twice = 0;
  for (const PolygonWithHoles& piece : w.free_space) {
    twice += std::abs(twice_signed_area(piece.outer));
    for (const Polygon& hole : piece.holes) twice -= std::abs(twice_signed_area(hole));
  }
  return twice / 2;
}

bool free_space_contains(const Workspace& w, const Point& x) {
  return std::any_of(w.free_space.begin(), w.free_space.end(),
                     [&](const PolygonWithHoles& piece) { return piece_contains(piece, x); });
}

namespace {

/// The edges of constraint_segments, in their order.
std::vector<ConstraintSegment> constraint_edges(const Workspace& w) {
  std::vector<ConstraintSegment> edges;
  auto add_ring = [&](const Polygon& ring) {
    for (std::size_t i = 0; i < ring.size(); ++i) {
      if (ring[i] != ring[(i + 1) % ring.size()]) edges.push_back({ring[i], ring[(i + 1) % ring.size()]});
    }
  };
  for (const PolygonWithHoles& piece : w.free_space) {
    add_ring(piece.outer);
    for (const Polygon& hole : piece.holes) add_ring(hole);
  }
  for (const Region& r : w.regions) add_ring(r.polygon);
  return edges;
}

}  // namespace

std::vector<ConstraintSegment> constraint_segments(const Workspace& w) {
  const std::vector<ConstraintSegment> input = constraint_edges(w);
  // Each edge carries its index through the sweep; a piece where edges overlap carries all of
  // theirs.
  using Traits = CGAL::Arr_consolidated_curve_data_traits_2<CGAL::Arr_segment_traits_2<Kernel>, std::uint32_t>;
  std::vector<Traits::Curve_2> edges;
  std::vector<EPoint> edge_source;
  for (const auto& [a, b] : input) {
    edge_source.emplace_back(a.x(), a.y());
    edges.emplace_back(ESegment(edge_source.back(), EPoint(b.x(), b.y())), static_cast<std::uint32_t>(edges.size()));
  }
  std::vector<Traits::X_monotone_curve_2> pieces;
  Traits traits;
  CGAL::compute_subcurves(edges.begin(), edges.end(), std::back_inserter(pieces), false, traits);

  // In the order of the edges, and along each edge from its first vertex: the order in which
  // inserting the rings one by one would have met them, so that a world without crossings gets
  // the triangulation it always had.
  struct Placed {
    std::uint32_t edge;
    Kernel::FT distance;  // squared, from the edge's first vertex to the piece's near end
    EPoint from, to;
  };
  std::vector<Placed> placed;
  placed.reserve(pieces.size());
  for (const auto& piece : pieces) {
    const std::uint32_t edge = *std::min_element(piece.data().begin(), piece.data().end());
    const EPoint& origin = edge_source[edge];
    EPoint from = piece.source(), to = piece.target();
    if (CGAL::compare_distance_to_point(origin, to, from) == CGAL::SMALLER) std::swap(from, to);
    placed.push_back({edge, CGAL::squared_distance(origin, from), from, to});
  }
  std::sort(placed.begin(), placed.end(), [](const Placed& a, const Placed& b) {
    return a.edge != b.edge ? a.edge < b.edge : a.distance < b.distance;
  });
  // Rounded from the exact value (not the lazy kernel's interval), so that every piece that
  // ends at a crossing gets the same double point, whichever pair of edges made it.
  auto rounded = [](const EPoint& p) {
    return Point(CGAL::to_double(CGAL::exact(p.x())), CGAL::to_double(CGAL::exact(p.y())));
  };
  std::vector<ConstraintSegment> segments;
  segments.reserve(placed.size());
  for (const Placed& p : placed) {
    const ConstraintSegment s{rounded(p.from), rounded(p.to)};
    if (s[0] != s[1]) segments.push_back(s);
  }
  return segments;
}

bool region_contains(const Workspace& w, std::size_t region, const Point& x) {
  const Region& r = w.regions.at(region);
  const bool in_region =
      r.halfplanes.empty() ? locate_in_ring(r.polygon, x) != CGAL::ON_UNBOUNDED_SIDE : halfplanes_contain(r.halfplanes, x);
  return in_region && free_space_contains(w, x);
}

}  // namespace tlmp::abstraction
