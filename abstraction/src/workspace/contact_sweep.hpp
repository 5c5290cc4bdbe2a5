#pragma once
// Where rings meet: a plane sweep (Shamos–Hoey) over their edges, with exact predicates, which
// decides whether polygons are simple, whether rings are apart, and how apart rings nest.
// Included only by the loader's CGAL translation unit (builder.cpp).

#include <CGAL/Bbox_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "rings.hpp"

namespace tlmp::abstraction::detail {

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

inline XY to_xy(const IPoint& p) { return {p.x(), p.y()}; }

inline int compare_points(const XY& a, const XY& b) {
  if (a.x != b.x) return a.x < b.x ? -1 : 1;
  if (a.y != b.y) return a.y < b.y ? -1 : 1;
  return 0;
}

inline int compare_points(const EPoint& a, const EPoint& b) { return static_cast<int>(CGAL::compare_xy(a, b)); }

/// The sign of the orientation determinant of (a, b, c): 1 for a left turn. Shewchuk's
/// error bound for the floating-point determinant (rounding of the differences included)
/// certifies its sign; tiny magnitudes, where underflow would void the bound, go to CGAL.
inline int orient(const XY& a, const XY& b, const XY& c) {
  const double left = (a.x - c.x) * (b.y - c.y);
  const double right = (a.y - c.y) * (b.x - c.x);
  const double det = left - right;
  const double magnitude = std::abs(left) + std::abs(right);
  constexpr double kErrorBound = (3.0 + 16.0 * std::numeric_limits<double>::epsilon() / 2) *
                                 (std::numeric_limits<double>::epsilon() / 2);
  if (magnitude > 1e-280 && std::abs(det) > kErrorBound * magnitude) return det > 0 ? 1 : -1;
  return static_cast<int>(CGAL::orientation(IPoint(a.x, a.y), IPoint(b.x, b.y), IPoint(c.x, c.y)));
}

inline int orient(const EPoint& a, const EPoint& b, const EPoint& c) { return static_cast<int>(CGAL::orientation(a, b, c)); }

inline CGAL::Bbox_2 box_of(const XY& p) { return CGAL::Bbox_2(p.x, p.y, p.x, p.y); }
inline CGAL::Bbox_2 box_of(const EPoint& p) { return p.bbox(); }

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
// The sweep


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

inline std::optional<Contact> find_self_contact(const IRing& ring) {
  ContactSweep<XY> sweep;
  sweep.add_ring(ring, 0);
  return sweep.run();
}

inline std::string edge_text(EdgeRef e, std::size_t n) {
  return std::to_string(e.index) + "-" + std::to_string((e.index + 1) % n);
}

/// What is wrong with a polygon whose own edges meet: which vertices or edges, and how.
inline std::string describe_self_contact(const IRing& ring, const Contact& c) {
  using Segment = Epick::Segment_2;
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

}  // namespace tlmp::abstraction::detail
