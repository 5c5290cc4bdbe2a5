// triangulate and Triangulation::locate (paper Sec. III): areas, labels, neighbours, edge kinds,
// refinement bounds, constraints kept, observation preservation, point location — each against
// an independent oracle (shoelace areas, the test's own point-in-polygon, brute-force location
// with its own orientation arithmetic). Workspaces are built by hand (free space included) so
// that these tests do not depend on the world loader.
#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <sstream>

#include "tlmp/abstraction/triangulation.hpp"

namespace {

using namespace tlmp::abstraction;

// ---- hand-built workspaces ----

Polygon rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

Polygon reversed(Polygon p) {
  std::reverse(p.begin(), p.end());
  return p;
}

Region region(const std::string& name, Polygon polygon) {
  Region r;
  r.name = name;
  r.polygon = polygon;
  r.in_free_space = {{polygon, {}}};  // correct only for regions inside the free space (SVG only)
  return r;
}

/// A rectangle with holes strictly inside it and pairwise disjoint, so the free space is known.
Workspace room(Polygon boundary, std::vector<Polygon> holes, std::vector<Region> regions) {
  Workspace w;
  w.name = "room";
  w.boundary = boundary;
  w.holes = holes;
  w.regions = std::move(regions);
  PolygonWithHoles piece{boundary, {}};
  for (const Polygon& h : holes) piece.holes.push_back(reversed(h));
  w.free_space = {piece};
  return w;
}

Workspace example_room() {
  return room(rect(0, 0, 10, 8), {rect(2, 2, 4, 4), rect(6, 1, 7, 5)},
              {region("area1", rect(0.5, 0.5, 1.5, 1.5)), region("area2", rect(8, 6, 9, 7)),
               region("tri", {{4.5, 5}, {8, 5.5}, {5, 7.5}}),
               region("ell", {{0.5, 5}, {3, 5}, {3, 5.5}, {1, 5.5}, {1, 7.5}, {0.5, 7.5}})});
}

/// Overlapping (a, b) and touching (a, c share part of the line x = 5) regions.
Workspace overlapping_room() {
  return room(rect(0, 0, 8, 8), {},
              {region("a", rect(1, 1, 5, 5)), region("b", rect(3, 3, 7, 7)), region("c", rect(5, 1, 7, 2.5))});
}

Workspace touching_room() {
  return room(rect(0, 0, 8, 8), {}, {region("a", rect(1, 1, 5, 5)), region("c", rect(5, 1, 7, 2.5))});
}

/// A hole touching the boundary (a notch in the left wall), a region crossing the right wall,
/// and a region half inside an interior hole: region polygons cross the walls.
Workspace notched_room() {
  Workspace w;
  w.name = "notched";
  w.boundary = rect(0, 0, 10, 8);
  w.holes = {rect(0, 3, 2, 5), rect(4, 4, 6, 6)};
  w.free_space = {{{{0, 0}, {10, 0}, {10, 8}, {0, 8}, {0, 5}, {2, 5}, {2, 3}, {0, 3}},
                   {reversed(rect(4, 4, 6, 6))}}};
  w.regions = {region("east", {{9, 1}, {12, 1.5}, {11.5, 3.25}, {9.5, 3}}),
               region("core", rect(5, 3, 7, 5)), region("west", rect(0.5, 2, 1.5, 6))};
  return w;
}

/// A wall across the whole room: two components of free space.
Workspace split_room() {
  Workspace w;
  w.name = "split";
  w.boundary = rect(0, 0, 10, 4);
  w.holes = {rect(4, -1, 6, 5)};
  w.free_space = {{rect(0, 0, 4, 4), {}}, {rect(6, 0, 10, 4), {}}};
  w.regions = {region("left", rect(1, 1, 2, 2)), region("right", rect(7, 1, 9, 3))};
  return w;
}

/// Triangular regions crossing each other at points that are not representable in double.
Workspace crossing_room() {
  return room(rect(0, 0, 8, 7), {rect(3.5, 2.5, 4.5, 3.0)},
              {region("t1", {{1, 1}, {7, 2}, {3, 6}}), region("t2", {{2, 5}, {6, 0.5}, {7, 6}}),
               region("sliver", {{0.3, 0.2}, {7.7, 0.25}, {7.7, 0.3}})});
}

std::vector<std::pair<std::string, Workspace>> all_rooms() {
  return {{"example", example_room()},   {"overlapping", overlapping_room()},
          {"touching", touching_room()}, {"notched", notched_room()},
          {"split", split_room()},       {"crossing", crossing_room()}};
}

std::vector<std::pair<std::string, MeshOptions>> mesh_settings() {
  MeshOptions none;
  MeshOptions area;
  area.max_area = 0.3;
  MeshOptions angle;
  angle.min_angle = 20;
  MeshOptions all;
  all.max_area = 0.5;
  all.max_edge = 0.8;
  all.min_angle = 25;
  return {{"unrefined", none}, {"max_area 0.3", area}, {"min_angle 20", angle}, {"all bounds", all}};
}

// ---- oracles ----

double shoelace(const Polygon& ring) {
  double a = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Point& p = ring[i];
    const Point& q = ring[(i + 1) % ring.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return a / 2;
}

double free_area(const Workspace& w) {
  double a = 0;
  for (const PolygonWithHoles& piece : w.free_space) {
    a += std::abs(shoelace(piece.outer));
    for (const Polygon& h : piece.holes) a -= std::abs(shoelace(h));
  }
  return a;
}

double segment_distance(const Point& x, const Point& a, const Point& b) {
  const Point d = b - a;
  const double s = std::clamp((x - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (x - a - s * d).norm();
}

double ring_distance(const Point& x, const Polygon& ring) {
  double d = INFINITY;
  for (std::size_t i = 0; i < ring.size(); ++i) d = std::min(d, segment_distance(x, ring[i], ring[(i + 1) % ring.size()]));
  return d;
}

/// Winding number (a different algorithm from the library's crossing test).
bool inside_ring(const Polygon& ring, const Point& x) {
  int winding = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Point& a = ring[i];
    const Point& b = ring[(i + 1) % ring.size()];
    const double cross = (b.x() - a.x()) * (x.y() - a.y()) - (x.x() - a.x()) * (b.y() - a.y());
    if (a.y() <= x.y() && b.y() > x.y() && cross > 0) ++winding;
    if (a.y() > x.y() && b.y() <= x.y() && cross < 0) --winding;
  }
  return winding != 0;
}

bool in_free_space(const Workspace& w, const Point& x) {
  for (const PolygonWithHoles& piece : w.free_space) {
    if (!inside_ring(piece.outer, x)) continue;
    if (std::none_of(piece.holes.begin(), piece.holes.end(), [&](const Polygon& h) { return inside_ring(h, x); })) return true;
  }
  return false;
}

bool dyadic(double v) { return std::ldexp(v, 20) == std::round(std::ldexp(v, 20)) && std::abs(v) < 1024; }
bool dyadic(const Point& p) { return dyadic(p.x()) && dyadic(p.y()); }

/// The sign of orient(a, b, x) in long double, or 0 with `certain` false when it is too close to
/// zero to be trusted. With dyadic inputs (multiples of 2^-20 below 2^10) the arithmetic is exact.
int oracle_orientation(const Point& a, const Point& b, const Point& x, bool& certain) {
  const long double t1 = (static_cast<long double>(b.x()) - a.x()) * (static_cast<long double>(x.y()) - a.y());
  const long double t2 = (static_cast<long double>(b.y()) - a.y()) * (static_cast<long double>(x.x()) - a.x());
  const long double det = t1 - t2;
  const bool exact = (dyadic(a) && dyadic(b) && dyadic(x)) || x == a || x == b;
  certain = exact || std::abs(det) > 1e-17L * (std::abs(t1) + std::abs(t2));
  return !certain ? 0 : det > 0 ? 1 : det < 0 ? -1 : 0;
}

/// Brute force over every triangle: the smallest id containing x and how; nullopt when the
/// oracle's arithmetic cannot decide a triangle that might contain x.
std::optional<Location> brute_locate(const Triangulation& t, const Point& x) {
  for (std::size_t id = 0; id < t.num_triangles(); ++id) {
    const auto& v = t.triangles()[id].vertex;
    int zeros = 0;
    bool outside = false, uncertain = false;
    for (int i = 0; i < 3; ++i) {
      bool certain = true;
      const int o = oracle_orientation(t.vertices()[v[(i + 1) % 3]], t.vertices()[v[(i + 2) % 3]], x, certain);
      outside = outside || o < 0;
      uncertain = uncertain || !certain;
      zeros += certain && o == 0 ? 1 : 0;
    }
    if (outside) continue;
    if (uncertain) return std::nullopt;
    return Location{zeros == 0 ? Location::Kind::Interior : zeros == 1 ? Location::Kind::OnEdge : Location::Kind::OnVertex,
                    TriangleId(static_cast<std::uint32_t>(id))};
  }
  return Location{};
}

double angle_at(const Point& a, const Point& b, const Point& c) {
  const Point u = b - a, v = c - a;
  return std::acos(std::clamp(u.dot(v) / (u.norm() * v.norm()), -1.0, 1.0)) * 180 / std::numbers::pi;
}

Point vertex(const Triangulation& t, const Triangle& tri, int i) { return t.vertices()[tri.vertex[i]]; }

// ---- property checks shared by the tests ----

void check_area(const Workspace& w, const Triangulation& t) {
  const double expected = free_area(w);
  CHECK(std::abs(t.area() - expected) <= 1e-9 * expected);
  for (const Triangle& tri : t.triangles()) CHECK(tri.area > 0);
}

/// Collects failures of a check over many items, for one assertion with the first few reasons
/// (one Catch assertion per probe would dominate the run time).
struct Failures {
  std::vector<std::string> reasons;
  std::size_t count = 0;
  void add(const std::string& reason) {
    if (reasons.size() < 5) reasons.push_back(reason);
    ++count;
  }
  void check() const {
    std::string all;
    for (const std::string& r : reasons) all += r + "\n";
    INFO(count << " failures, the first:\n" << all);
    CHECK(count == 0);
  }
};

std::string text(const Point& p) {
  std::ostringstream out;
  out.precision(17);
  out << '(' << p.x() << ", " << p.y() << ')';
  return out.str();
}

/// Random interior points of every triangle must agree with the region oracle, and every
/// triangle must lie on one side of every region (no vertex strictly on the wrong side).
void check_labels(const Workspace& w, const Triangulation& t, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0, 1);
  const double tolerance = 1e-9 * 16;
  Failures failures;
  for (std::size_t id = 0; id < t.num_triangles(); ++id) {
    const Triangle& tri = t.triangles()[id];
    const auto& label = t.label_sets()[tri.label];
    for (int k = 0; k < 4; ++k) {
      double a = unit(rng), b = unit(rng);
      if (a + b > 1) a = 1 - a, b = 1 - b;
      const Point x = vertex(t, tri, 0) + a * (vertex(t, tri, 1) - vertex(t, tri, 0)) +
                      b * (vertex(t, tri, 2) - vertex(t, tri, 0));
      for (std::uint32_t r = 0; r < w.regions.size(); ++r) {
        if (ring_distance(x, w.regions[r].polygon) < tolerance) continue;
        if (inside_ring(w.regions[r].polygon, x) != std::binary_search(label.begin(), label.end(), r)) {
          failures.add("triangle " + std::to_string(id) + ", region " + w.regions[r].name + ", point " + text(x));
        }
      }
    }
    for (std::uint32_t r = 0; r < w.regions.size(); ++r) {
      const bool labelled = std::binary_search(label.begin(), label.end(), r);
      for (int i = 0; i < 3; ++i) {
        const Point x = vertex(t, tri, i);
        if (ring_distance(x, w.regions[r].polygon) < tolerance) continue;
        if (inside_ring(w.regions[r].polygon, x) != labelled) {
          failures.add("triangle " + std::to_string(id) + " straddles region " + w.regions[r].name);
        }
      }
    }
  }
  failures.check();
}

using EdgeKey = std::pair<std::uint32_t, std::uint32_t>;
EdgeKey edge_key(std::uint32_t a, std::uint32_t b) { return {std::min(a, b), std::max(a, b)}; }

/// Neighbours are mutual and share the edge (reversed), Interior iff a neighbour exists,
/// Boundary edges lie on the boundary polygon and Hole edges on a hole, no edge is used by
/// more than two triangles, and every pair of triangles sharing an edge are neighbours.
void check_neighbours(const Workspace& w, const Triangulation& t) {
  std::map<EdgeKey, std::vector<std::uint32_t>> users;
  for (std::uint32_t id = 0; id < t.num_triangles(); ++id) {
    const Triangle& tri = t.triangles()[id];
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t a = tri.vertex[(i + 1) % 3], b = tri.vertex[(i + 2) % 3];
      users[edge_key(a, b)].push_back(id);
      CHECK((tri.edge_kind[i] == EdgeKind::Interior) == tri.neighbour[i].has_value());
      if (tri.neighbour[i]) {
        const Triangle& other = t.triangle(*tri.neighbour[i]);
        int back = -1;
        for (int j = 0; j < 3; ++j) {
          if (other.neighbour[j] && other.neighbour[j]->value() == id) back = j;
        }
        REQUIRE(back >= 0);
        CHECK(other.vertex[(back + 1) % 3] == b);
        CHECK(other.vertex[(back + 2) % 3] == a);
      } else {
        const Point pa = t.vertices()[a], pb = t.vertices()[b], mid = (pa + pb) / 2;
        const bool on_boundary = ring_distance(pa, w.boundary) < 1e-9 && ring_distance(pb, w.boundary) < 1e-9 &&
                                 ring_distance(mid, w.boundary) < 1e-9;
        bool on_hole = false;
        for (const Polygon& h : w.holes) {
          on_hole = on_hole || (ring_distance(pa, h) < 1e-9 && ring_distance(pb, h) < 1e-9 && ring_distance(mid, h) < 1e-9);
        }
        INFO("edge " << pa.transpose() << " -> " << pb.transpose());
        CHECK(tri.edge_kind[i] == (on_boundary ? EdgeKind::Boundary : EdgeKind::Hole));
        CHECK((on_boundary || on_hole));
      }
    }
  }
  for (const auto& [key, ids] : users) {
    CHECK(ids.size() <= 2);
    if (ids.size() == 2) {
      const Triangle& first = t.triangles()[ids[0]];
      CHECK(std::find(first.neighbour.begin(), first.neighbour.end(), TriangleId(ids[1])) != first.neighbour.end());
    }
  }
}

/// Every segment of the free space's rings and every region edge inside the free space is a
/// union of triangle edges: the lengths of the triangle edges lying on it add up to its length.
void check_constraints_kept(const Workspace& w, const Triangulation& t) {
  std::set<EdgeKey> edges;
  for (const Triangle& tri : t.triangles()) {
    for (int i = 0; i < 3; ++i) edges.insert(edge_key(tri.vertex[(i + 1) % 3], tri.vertex[(i + 2) % 3]));
  }
  auto covered = [&](const Point& a, const Point& b) {
    double length = 0;
    for (const auto& [u, v] : edges) {
      const Point& p = t.vertices()[u];
      const Point& q = t.vertices()[v];
      if (segment_distance(p, a, b) < 1e-9 && segment_distance(q, a, b) < 1e-9) length += (q - p).norm();
    }
    return length;
  };
  auto check_ring = [&](const Polygon& ring, bool only_inside) {
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Point& a = ring[i];
      const Point& b = ring[(i + 1) % ring.size()];
      if (only_inside && !(in_free_space(w, a) && in_free_space(w, b) && in_free_space(w, (a + b) / 2))) continue;
      INFO("segment " << a.transpose() << " -> " << b.transpose());
      CHECK(covered(a, b) == Approx((b - a).norm()).epsilon(1e-9));
    }
  };
  for (const PolygonWithHoles& piece : w.free_space) {
    check_ring(piece.outer, false);
    for (const Polygon& h : piece.holes) check_ring(h, false);
  }
  for (const Region& r : w.regions) check_ring(r.polygon, true);
}

void check_locate(const Triangulation& t, const std::vector<Point>& points) {
  std::size_t compared = 0;
  Failures failures;
  for (const Point& x : points) {
    const auto expected = brute_locate(t, x);
    if (!expected) continue;
    ++compared;
    const Location got = t.locate(x);
    if (got.kind != expected->kind || got.triangle != expected->triangle) {
      failures.add("point " + text(x) + ": kind " + std::to_string(static_cast<int>(got.kind)) + " expected " +
                   std::to_string(static_cast<int>(expected->kind)) + ", triangle " +
                   (got.triangle ? std::to_string(got.triangle->value()) : "none") + " expected " +
                   (expected->triangle ? std::to_string(expected->triangle->value()) : "none"));
    }
  }
  failures.check();
  CHECK(compared * 10 >= points.size() * 9);
}

std::vector<Point> probe_points(const Workspace& w, const Triangulation& t, std::mt19937_64& rng) {
  std::vector<Point> points;
  Point lo = w.boundary[0], hi = lo;
  for (const Point& p : w.boundary) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  std::uniform_real_distribution<double> ux(lo.x() - 1, hi.x() + 1), uy(lo.y() - 1, hi.y() + 1);
  for (int k = 0; k < 300; ++k) points.emplace_back(ux(rng), uy(rng));
  // Exactly on vertices, and on edges (midpoints of edges are exact when the ends are dyadic):
  // 300 of each, at random (the oracle is quadratic).
  std::uniform_int_distribution<std::size_t> any_vertex(0, t.vertices().size() - 1);
  std::uniform_int_distribution<std::size_t> any_triangle(0, t.num_triangles() - 1);
  for (int k = 0; k < 300; ++k) points.push_back(t.vertices()[any_vertex(rng)]);
  for (int k = 0; k < 300; ++k) {
    const Triangle& tri = t.triangles()[any_triangle(rng)];
    const int i = k % 3;
    const Point a = vertex(t, tri, i), b = vertex(t, tri, (i + 1) % 3);
    if (dyadic(a) && dyadic(b)) points.push_back((a + b) / 2);
  }
  // Far away, and on the lines of the boundary beyond its ends.
  points.emplace_back(1e300, -1e300);
  points.emplace_back(lo.x() - 5, lo.y());
  points.emplace_back(hi.x() + 0.5, hi.y());
  points.emplace_back(lo.x(), hi.y() + 2);
  return points;
}

}  // namespace

TEST_CASE("triangle areas sum to the free-space area, labels agree with point-in-region") {
  std::mt19937_64 rng(7);
  for (const auto& [world_name, w] : all_rooms()) {
    for (const auto& [mesh_name, options] : mesh_settings()) {
      INFO(world_name << ", " << mesh_name);
      TriangulationStats stats;
      const Triangulation t = triangulate(w, options, &stats);
      REQUIRE(t.num_triangles() > 0);
      check_area(w, t);
      check_labels(w, t, rng);
      CHECK(stats.seconds_cgal <= stats.seconds_total);
      CHECK(stats.seconds_cgal > 0);
    }
  }
}

TEST_CASE("neighbours are mutual and edge kinds name the walls") {
  for (const auto& [world_name, w] : all_rooms()) {
    for (const auto& [mesh_name, options] : mesh_settings()) {
      INFO(world_name << ", " << mesh_name);
      check_neighbours(w, triangulate(w, options));
    }
  }
}

TEST_CASE("a hole touching the boundary: notch edges are Hole, the others Boundary") {
  const Workspace w = notched_room();
  const Triangulation t = triangulate(w, {});
  std::size_t boundary = 0, hole = 0;
  for (const Triangle& tri : t.triangles()) {
    for (int i = 0; i < 3; ++i) {
      const Point m = (vertex(t, tri, (i + 1) % 3) + vertex(t, tri, (i + 2) % 3)) / 2;
      const bool on_outer = (m.x() == 0 && (m.y() < 3 || m.y() > 5)) || m.x() == 10 || m.y() == 0 || m.y() == 8;
      const bool on_notch = (m.x() <= 2 && (m.y() == 3 || m.y() == 5)) || (m.x() == 2 && m.y() >= 3 && m.y() <= 5);
      const bool on_inner = (m.x() >= 4 && m.x() <= 6 && (m.y() == 4 || m.y() == 6)) ||
                            ((m.x() == 4 || m.x() == 6) && m.y() >= 4 && m.y() <= 6);
      INFO("edge midpoint " << m.transpose());
      if (tri.edge_kind[i] == EdgeKind::Boundary) {
        ++boundary;
        CHECK(on_outer);
      }
      if (tri.edge_kind[i] == EdgeKind::Hole) {
        ++hole;
        CHECK((on_notch || on_inner));
      }
      if (tri.edge_kind[i] == EdgeKind::Interior) CHECK(!(on_outer || on_notch || on_inner));
    }
  }
  CHECK(boundary >= 7);  // bottom, right (cut twice by the region "east"), top, left (two pieces)
  CHECK(hole >= 13);     // notch: 3 + 3 + 1 (cut by "west"); inner hole: 6 (cut by "core")
}

TEST_CASE("edge kinds on a boundary of many edges: every wall edge on the circle is Boundary") {
  // 2,000 boundary edges, so the boundary's bucket grid has many cells; a square hole.
  Polygon circle;
  for (int i = 0; i < 2000; ++i) {
    const double t = 2 * std::numbers::pi * i / 2000;
    circle.emplace_back(10 + 9 * std::cos(t), 10 + 9 * std::sin(t));
  }
  MeshOptions refined;
  refined.max_area = 0.5;
  for (const MeshOptions& options : {MeshOptions{}, refined}) {
    const Workspace w = room(circle, {rect(8, 8, 12, 12)}, {region("a", rect(4, 4, 6, 6))});
    const Triangulation t = triangulate(w, options);
    double boundary = 0, hole = 0;
    for (const Triangle& tri : t.triangles()) {
      for (int i = 0; i < 3; ++i) {
        const double length = (vertex(t, tri, (i + 1) % 3) - vertex(t, tri, (i + 2) % 3)).norm();
        if (tri.edge_kind[i] == EdgeKind::Boundary) boundary += length;
        if (tri.edge_kind[i] == EdgeKind::Hole) hole += length;
      }
    }
    CHECK(boundary == Approx(2000 * 2 * 9 * std::sin(std::numbers::pi / 2000)).epsilon(1e-12));
    CHECK(hole == Approx(16).epsilon(1e-12));
  }
}

TEST_CASE("a region of 400 edges: labels, area and locate, with the slivers of its plain CDT") {
  // The observation check probes every triangle against the region: with a scan of the ring
  // per probe this was quadratic (a 32,000-gon took 74 s in Release). The unrefined CDT of a
  // many-sided convex region is a fan of slivers across it, each covering many locator cells:
  // at 256,000 edges the locator's lists outgrew 32-bit offsets (a crash) before it coarsened
  // its cells for them. (400 edges here: the test's own oracles scan the ring.)
  Polygon circle;
  for (int i = 0; i < 400; ++i) {
    const double t = 2 * std::numbers::pi * i / 400;
    circle.emplace_back(10 + 7 * std::cos(t), 10 + 7 * std::sin(t));
  }
  std::mt19937_64 rng(19);
  MeshOptions refined;
  refined.max_area = 8;
  for (const MeshOptions& options : {MeshOptions{}, refined}) {
    const Workspace w = room(rect(0, 0, 20, 20), {}, {region("a", circle)});
    const Triangulation t = triangulate(w, options);
    CHECK_FALSE(observation_violation(t, w));
    check_area(w, t);
    check_labels(w, t, rng);
    check_locate(t, probe_points(w, t, rng));
    double labelled = 0;
    for (const Triangle& tri : t.triangles()) {
      if (!t.label_sets()[tri.label].empty()) labelled += tri.area;
    }
    CHECK(labelled == Approx(400 * 49 * std::sin(2 * std::numbers::pi / 400) / 2).epsilon(1e-9));
  }
}

TEST_CASE("refinement respects max_area, max_edge and min_angle and keeps every constraint") {
  for (const auto& [world_name, w] : all_rooms()) {
    for (const auto& [mesh_name, options] : mesh_settings()) {
      INFO(world_name << ", " << mesh_name);
      const Triangulation t = triangulate(w, options);
      check_constraints_kept(w, t);
      for (const Triangle& tri : t.triangles()) {
        if (options.max_area) CHECK(tri.area <= *options.max_area * (1 + 1e-12));
        for (int i = 0; i < 3; ++i) {
          const double length = (vertex(t, tri, i) - vertex(t, tri, (i + 1) % 3)).norm();
          if (options.max_edge) CHECK(length <= *options.max_edge * (1 + 1e-12));
        }
      }
    }
  }
  // With only right angles in the input the angle bound holds everywhere (no small input angles
  // for Mesh_2 to protect).
  for (double bound : {10.0, 20.0, 28.0}) {
    MeshOptions options;
    options.min_angle = bound;
    const Workspace w = example_room();
    Workspace rectangles = room(w.boundary, w.holes, {w.regions[0], w.regions[1]});
    const Triangulation t = triangulate(rectangles, options);
    for (const Triangle& tri : t.triangles()) {
      for (int i = 0; i < 3; ++i) {
        CHECK(angle_at(vertex(t, tri, i), vertex(t, tri, (i + 1) % 3), vertex(t, tri, (i + 2) % 3)) >= bound - 1e-9);
      }
    }
  }
}

TEST_CASE("smaller area bounds give more triangles; unrefined output is the plain CDT") {
  const Workspace w = example_room();
  std::size_t previous = triangulate(w, {}).num_triangles();
  for (double a : {2.0, 0.5, 0.1, 0.02}) {
    MeshOptions options;
    options.max_area = a;
    const std::size_t n = triangulate(w, options).num_triangles();
    CHECK(n > previous);
    CHECK(static_cast<double>(n) >= free_area(w) / a);  // no triangle exceeds a
    previous = n;
  }
  // A plain rectangle is two triangles; with one square region in a corner, a small CDT.
  CHECK(triangulate(room(rect(0, 0, 4, 2), {}, {}), {}).num_triangles() == 2);
  const Triangulation corner = triangulate(room(rect(0, 0, 4, 4), {}, {region("r", rect(0, 0, 2, 2))}), {});
  CHECK(corner.area() == Approx(16));
  std::size_t in_r = 0;
  for (const Triangle& tri : corner.triangles()) in_r += corner.label_sets()[tri.label].empty() ? 0 : 1;
  CHECK(in_r == 2);
}

TEST_CASE("overlapping regions make a two-region label set; touching ones stay disjoint") {
  const Triangulation overlap = triangulate(overlapping_room(), {});
  CHECK_FALSE(overlap.disjoint_regions());
  CHECK(overlap.label_sets().front().empty());
  bool both = false;
  for (std::uint32_t id = 0; id < overlap.num_triangles(); ++id) {
    const auto names = overlap.label_names(TriangleId(id));
    if (names == std::vector<std::string>{"a", "b"}) {
      both = true;
      const Point c = overlap.triangles()[id].centroid;
      CHECK((c.x() > 3 && c.x() < 5 && c.y() > 3 && c.y() < 5));
    }
  }
  CHECK(both);
  double ab = 0;
  for (const Triangle& tri : overlap.triangles()) ab += overlap.label_sets()[tri.label].size() == 2 ? tri.area : 0;
  CHECK(ab == Approx(4));  // [3,5]²

  const Triangulation touching = triangulate(touching_room(), {});
  CHECK(touching.disjoint_regions());
  CHECK(touching.region_names() == std::vector<std::string>{"a", "c"});
  CHECK(touching.label_sets().size() == 3);
}

TEST_CASE("regions crossing walls are clipped to the free space") {
  const Workspace w = notched_room();
  const Triangulation t = triangulate(w, {});
  std::map<std::string, double> area;
  for (std::uint32_t id = 0; id < t.num_triangles(); ++id) {
    for (const std::string& name : t.label_names(TriangleId(id))) area[name] += t.triangles()[id].area;
  }
  CHECK(area["core"] == Approx(4 - 1));       // [5,7]×[3,5] minus the hole's corner [5,6]×[4,5]
  CHECK(area["west"] == Approx(4 - 2));       // [0.5,1.5]×[2,6] minus the notch [0.5,1.5]×[3,5]
  // east: the quadrilateral's part left of x = 10 (clipped here by Sutherland–Hodgman).
  const Polygon& east = w.regions[0].polygon;
  Polygon clipped;
  for (std::size_t i = 0; i < east.size(); ++i) {
    const Point& a = east[i];
    const Point& b = east[(i + 1) % east.size()];
    if (a.x() <= 10) clipped.push_back(a);
    if ((a.x() < 10) != (b.x() < 10)) clipped.push_back(a + (10 - a.x()) / (b.x() - a.x()) * (b - a));
  }
  CHECK(area["east"] == Approx(std::abs(shoelace(clipped))).epsilon(1e-12));
}

TEST_CASE("locate agrees with brute force, on vertices, on edges and outside") {
  std::mt19937_64 rng(11);
  for (const auto& [world_name, w] : all_rooms()) {
    for (const auto& [mesh_name, options] : mesh_settings()) {
      INFO(world_name << ", " << mesh_name);
      const Triangulation t = triangulate(w, options);
      check_locate(t, probe_points(w, t, rng));
      // Vertices are OnVertex of the smallest-id triangle using them.
      const std::size_t stride = std::max<std::size_t>(1, t.vertices().size() / 200);
      for (std::uint32_t v = 0; v < t.vertices().size(); v += stride) {
        std::optional<std::uint32_t> first;
        for (std::uint32_t id = 0; id < t.num_triangles() && !first; ++id) {
          const auto& tv = t.triangles()[id].vertex;
          if (std::find(tv.begin(), tv.end(), v) != tv.end()) first = id;
        }
        const Location l = t.locate(t.vertices()[v]);
        CHECK(l.kind == Location::Kind::OnVertex);
        CHECK(l.triangle == TriangleId(*first));
      }
    }
  }
  // Points in a hole and beyond the boundary are Outside.
  const Triangulation t = triangulate(example_room(), {});
  CHECK(t.locate({3, 3}).kind == Location::Kind::Outside);
  CHECK_FALSE(t.locate({3, 3}).triangle);
  CHECK(t.locate({-0.001, 4}).kind == Location::Kind::Outside);
  CHECK(t.locate({10, 8}).kind == Location::Kind::OnVertex);
  CHECK(t.locate({5, 0}).kind == Location::Kind::OnEdge);
  CHECK(t.locate({std::nan(""), 1}).kind == Location::Kind::Outside);
}

TEST_CASE("locate on an edge shared by two triangles picks the smaller id") {
  const Triangulation t = triangulate(room(rect(0, 0, 4, 2), {}, {}), {});
  REQUIRE(t.num_triangles() == 2);
  // The diagonal of the rectangle is the shared edge; its midpoint (2, 1) is exact.
  const Location l = t.locate({2, 1});
  CHECK(l.kind == Location::Kind::OnEdge);
  CHECK(l.triangle == TriangleId(0));
}

TEST_CASE("triangulate is deterministic and rejects bad options") {
  MeshOptions options;
  options.max_area = 0.2;
  options.min_angle = 20;
  const Triangulation a = triangulate(crossing_room(), options);
  const Triangulation b = triangulate(crossing_room(), options);
  REQUIRE(a.num_triangles() == b.num_triangles());
  CHECK(a.vertices() == b.vertices());
  for (std::size_t i = 0; i < a.num_triangles(); ++i) {
    CHECK(a.triangles()[i].vertex == b.triangles()[i].vertex);
    CHECK(a.triangles()[i].label == b.triangles()[i].label);
  }
  TriangulationStats stats;
  triangulate(example_room(), {}, &stats);
  CHECK(stats.constraints == 4 + 4 + 4 + 4 + 4 + 3 + 6);

  for (auto bad : {std::optional<double>(-1.0), std::optional<double>(0.0), std::optional<double>(INFINITY)}) {
    MeshOptions o;
    o.max_area = bad;
    CHECK_THROWS_AS(triangulate(example_room(), o), std::invalid_argument);
    MeshOptions e;
    e.max_edge = bad;
    CHECK_THROWS_AS(triangulate(example_room(), e), std::invalid_argument);
  }
  MeshOptions steep;
  steep.min_angle = 45;
  CHECK_THROWS_AS(triangulate(example_room(), steep), std::invalid_argument);
  Workspace empty = example_room();
  empty.free_space.clear();
  CHECK_THROWS_AS(triangulate(empty, {}), std::invalid_argument);
}

TEST_CASE("the value type rejects inconsistent data") {
  const std::vector<Point> v = {{0, 0}, {1, 0}, {0, 1}};
  Triangle ccw;
  ccw.vertex = {0, 1, 2};
  CHECK_NOTHROW(Triangulation(v, {ccw}, {}, {{}}, true));
  const Triangulation one(v, {ccw}, {}, {{}}, true);
  CHECK(one.triangles()[0].area == Approx(0.5));
  CHECK(one.triangles()[0].centroid.isApprox(Point(1.0 / 3, 1.0 / 3)));
  Triangle cw;
  cw.vertex = {0, 2, 1};
  CHECK_THROWS_AS(Triangulation(v, {cw}, {}, {{}}, true), std::invalid_argument);
  Triangle out_of_range = ccw;
  out_of_range.vertex[2] = 3;
  CHECK_THROWS_AS(Triangulation(v, {out_of_range}, {}, {{}}, true), std::invalid_argument);
  CHECK_THROWS_AS(Triangulation(v, {ccw}, {}, {{0}}, true), std::invalid_argument);
  Triangle labelled = ccw;
  labelled.label = 1;
  CHECK_THROWS_AS(Triangulation(v, {labelled}, {"r"}, {{}}, true), std::invalid_argument);
}

TEST_CASE("locate is exact next to an edge, where the rounding-error filter gives up") {
  // Edge 2 runs along y = x from (12, 12) to (24, 24); the points (12.5 + i u, 12.5 + j u),
  // u the spacing of doubles there, are inside iff j > i and on the edge iff j == i.
  const Triangulation t({{12, 12}, {24, 24}, {12, 24}}, {Triangle{{0, 1, 2}, {}, {}, 0, {}, 0}}, {}, {{}}, true);
  const double u = std::nextafter(12.5, 13.0) - 12.5;
  for (int i = -3; i <= 3; ++i) {
    for (int j = -3; j <= 3; ++j) {
      const Location l = t.locate({12.5 + i * u, 12.5 + j * u});
      INFO("i = " << i << ", j = " << j);
      CHECK(l.kind == (j > i ? Location::Kind::Interior : j == i ? Location::Kind::OnEdge : Location::Kind::Outside));
    }
  }
  // Far from the origin the filter's bound is relative, the answer the same.
  const Triangulation far({{1e6 + 12, 12}, {1e6 + 24, 24}, {1e6 + 12, 24}}, {Triangle{{0, 1, 2}, {}, {}, 0, {}, 0}},
                          {}, {{}}, true);
  CHECK(far.locate({1e6 + 18, 18}).kind == Location::Kind::OnEdge);
  CHECK(far.locate({1e6 + 18, std::nextafter(18.0, 0.0)}).kind == Location::Kind::Outside);
  CHECK(far.locate({1e6 + 18, std::nextafter(18.0, 19.0)}).kind == Location::Kind::Interior);
}

TEST_CASE("worlds from make_workspace: walls of overlapping rectangles, half-planes") {
  // Checked against the loader's own oracles: free_space_area, free_space_contains, region_contains.
  Workspace input;
  input.name = "walls";
  input.boundary = rect(0, 0, 12, 8);
  input.holes = {rect(3, 0, 4, 5), rect(3, 4, 8, 5), rect(10, -1, 13, 2), rect(6, 6, 7, 7), rect(6.5, 6.5, 7.5, 7.25)};
  Region crossing;
  crossing.name = "crossing";
  crossing.polygon = rect(2, 3, 5, 6);
  Region overlapping;
  overlapping.name = "overlapping";
  overlapping.polygon = {{1, 1}, {6, 2}, {2, 7}};
  Region halfplanes;
  halfplanes.name = "halfplanes";
  halfplanes.halfplanes = {{{-1, 0}, 9}, {{1, 0}, -11.5}, {{0, -1}, 1.0 / 3}, {{0, 1}, -7.5}};
  input.regions = {crossing, overlapping, halfplanes};
  const Workspace w = make_workspace(input, "walls");
  std::mt19937_64 rng(5);
  for (const auto& [mesh_name, options] : mesh_settings()) {
    INFO(mesh_name);
    const Triangulation t = triangulate(w, options);
    CHECK(std::abs(t.area() - free_space_area(w)) <= 1e-9 * free_space_area(w));
    CHECK_FALSE(t.disjoint_regions());
    std::uniform_real_distribution<double> unit(0, 1);
    Failures failures;
    for (std::uint32_t id = 0; id < t.num_triangles(); ++id) {
      const Triangle& tri = t.triangles()[id];
      if (!free_space_contains(w, tri.centroid)) failures.add("centroid outside the free space: " + text(tri.centroid));
      const auto& label = t.label_sets()[tri.label];
      for (int k = 0; k < 3; ++k) {
        double a = unit(rng), b = unit(rng);
        if (a + b > 1) a = 1 - a, b = 1 - b;
        const Point x = vertex(t, tri, 0) + a * (vertex(t, tri, 1) - vertex(t, tri, 0)) +
                        b * (vertex(t, tri, 2) - vertex(t, tri, 0));
        for (std::uint32_t r = 0; r < w.regions.size(); ++r) {
          if (ring_distance(x, w.regions[r].polygon) < 1e-8) continue;
          if (region_contains(w, r, x) != std::binary_search(label.begin(), label.end(), r)) {
            failures.add("triangle " + std::to_string(id) + ", region " + w.regions[r].name + ", point " + text(x));
          }
        }
      }
    }
    failures.check();
    check_neighbours(w, t);
    check_constraints_kept(w, t);
    check_locate(t, probe_points(w, t, rng));
  }
}

TEST_CASE("random worlds: area, labels, neighbours, constraints and locate") {
  rc::prop("random rectangles with random holes and regions", [] {
    const double width = *rc::gen::inRange(4, 20), height = *rc::gen::inRange(4, 20);
    // Holes in distinct cells of a 3×3 grid, so they are disjoint and inside the boundary.
    std::vector<Polygon> holes;
    const auto cells = *rc::gen::unique<std::vector<int>>(*rc::gen::inRange(0, 4), rc::gen::inRange(0, 9));
    for (int c : cells) {
      const double cx = width * (c % 3) / 3, cy = height * (c / 3) / 3;
      const double w3 = width / 3, h3 = height / 3;
      const double f = *rc::gen::inRange(10, 40) / 100.0;
      holes.push_back(rect(cx + f * w3, cy + f * h3, cx + (1 - f) * w3, cy + (1 - f) * h3));
    }
    std::vector<Region> regions;
    const int count = *rc::gen::inRange(0, 5);
    for (int r = 0; r < count; ++r) {
      // A convex polygon around a centre: random radii at increasing angles (may cross walls).
      const Point centre(*rc::gen::inRange(0, 1000) * width / 1000, *rc::gen::inRange(0, 1000) * height / 1000);
      const int corners = *rc::gen::inRange(3, 6);
      const double radius = *rc::gen::inRange(5, 40) * std::min(width, height) / 100;
      Polygon p;
      for (int k = 0; k < corners; ++k) {
        const double angle = 2 * std::numbers::pi * (k + *rc::gen::inRange(0, 80) / 100.0) / corners;
        p.emplace_back(centre.x() + radius * std::cos(angle), centre.y() + radius * std::sin(angle));
      }
      regions.push_back(region("r" + std::to_string(r), p));
    }
    const Workspace w = room(rect(0, 0, width, height), holes, regions);
    MeshOptions options;
    if (*rc::gen::arbitrary<bool>()) options.max_area = width * height / *rc::gen::inRange(20, 400);
    if (*rc::gen::arbitrary<bool>()) options.min_angle = *rc::gen::inRange(0, 26);
    const Triangulation t = triangulate(w, options);
    std::mt19937_64 rng(*rc::gen::arbitrary<std::uint64_t>());
    check_area(w, t);
    check_labels(w, t, rng);
    check_neighbours(w, t);
    check_locate(t, probe_points(w, t, rng));
    RC_ASSERT(t.num_triangles() > 0);
  });
}

TEST_CASE("observation_violation finds a mislabelled triangle and passes triangulate's output") {
  const Workspace w = example_room();
  const Triangulation t = triangulate(w, MeshOptions{});
  CHECK_FALSE(observation_violation(t, w).has_value());
  // The same triangles with one label changed: a triangle of area1 loses its label, and one
  // triangle outside every region gains area1's.
  std::vector<Triangle> triangles = t.triangles();
  std::optional<std::size_t> inside_area1, outside_all;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const auto& set = t.label_sets()[triangles[i].label];
    if (!inside_area1 && set == std::vector<std::uint32_t>{0}) inside_area1 = i;
    if (!outside_all && set.empty()) outside_all = i;
  }
  REQUIRE(inside_area1);
  REQUIRE(outside_all);
  auto relabelled = [&](std::size_t id, std::uint32_t label) {
    std::vector<Triangle> copy = triangles;
    copy[id].label = label;
    return Triangulation(t.vertices(), copy, t.region_names(), t.label_sets(), t.disjoint_regions());
  };
  const std::uint32_t area1_label = triangles[*inside_area1].label;
  const auto lost = observation_violation(relabelled(*inside_area1, 0), w);
  REQUIRE(lost);
  CHECK_THAT(*lost, Catch::Matchers::Contains("triangle " + std::to_string(*inside_area1) +
                                              " is not labelled area1") &&
                        Catch::Matchers::Contains("inside the region"));
  const auto gained = observation_violation(relabelled(*outside_all, area1_label), w);
  REQUIRE(gained);
  CHECK_THAT(*gained, Catch::Matchers::Contains("triangle " + std::to_string(*outside_all) +
                                                " is labelled area1") &&
                          Catch::Matchers::Contains("outside the region"));
  Workspace fewer = w;
  fewer.regions.pop_back();
  const auto mismatch = observation_violation(t, fewer);
  REQUIRE(mismatch);
  CHECK_THAT(*mismatch, Catch::Matchers::Contains("4 regions, the workspace 3"));
}

TEST_CASE("campaign worlds whose crossings CGAL once constructed inexactly refine within their bounds") {
  // experiments/campaign --dump-world SEED: overlapping rectangles crossing holes, max_area 1.5.
  // With crossings constructed by the CDT in doubles, refinement failed an assertion in CGAL
  // (338, 351, 845), made a flat triangle (430) or hit the vertex limit (836); with exact
  // crossings (constraint_segments) each refines like any other world.
  for (const char* seed : {"338", "351", "430", "836", "845"}) {
    INFO("seed " << seed);
    const Workspace w =
        load_world(std::filesystem::path(TLMP_TEST_DATA_DIR) / "campaign-worlds" / ("seed" + std::string(seed) + ".json"));
    REQUIRE(w.mesh.max_area);
    const Triangulation t = triangulate(w, w.mesh);
    check_constraints_kept(w, t);
    double area = 0;
    for (const Triangle& tri : t.triangles()) {
      CHECK(tri.area <= *w.mesh.max_area * (1 + 1e-12));
      area += tri.area;
    }
    CHECK(area == Approx(free_space_area(w)).epsilon(1e-12));
    CHECK(!observation_violation(t, w));
  }
}

TEST_CASE("refinement that needs too many vertices stops at its limit with a TriangulationError") {
  // A 0.001° angle between two region edges: at min_angle 30 refinement would add about 5·10^5
  // vertices, beyond the limit of 10^5 plus 20 times what the (absent) size bounds ask for.
  const double tip = 8 * std::tan(0.001 * std::numbers::pi / 180);
  const Workspace w = room(rect(0, 0, 10, 8), {}, {region("sliver", {{1, 1}, {9, 1}, {9, 1 + tip}})});
  MeshOptions options;
  options.min_angle = 30;
  CHECK_THROWS_WITH(triangulate(w, options),
                    Catch::Contains("mesh refinement stopped at its vertex limit: more than 1000") &&
                        Catch::Contains("its shortest constraint piece is ") &&
                        Catch::Contains(", 1.0000") && Catch::Contains("or use a smaller min_angle"));
  // The angle bound is the cause: with a size bound alone the same world refines.
  options.min_angle = 0;
  options.max_area = 1;
  CHECK(triangulate(w, options).num_triangles() > 0);
  // Two parallel region edges an ulp apart (2.4 + 2.8 is an ulp below 5.2 in doubles): no size
  // bound resolves that gap; the message says where refinement piles up (in the gap, y 3.5–3.6;
  // along the sliver above).
  const Workspace gap = room(rect(0, 0, 10, 8), {},
                             {region("left", rect(2.4, 3.5, 2.4 + 2.8, 5.4)), region("right", rect(5.2, 2.7, 5.7, 3.6))});
  REQUIRE(2.4 + 2.8 != 5.2);
  MeshOptions size_only;
  size_only.max_area = 0.05;
  CHECK_THROWS_WITH(triangulate(gap, size_only), Catch::Contains("mesh refinement stopped at its vertex limit") &&
                                                     Catch::Contains(" long, at (5.") && Catch::Contains(", 3.5"));
}

TEST_CASE("rings closed by repeating their first vertex triangulate as the same world without the repeats") {
  const std::filesystem::path worlds = std::filesystem::path(TLMP_BENCHMARKS_DIR) / ".." / "worlds";
  for (const char* name : {"example1.json", "office.json"}) {
    INFO(name);
    const Workspace open_rings = load_world(worlds / name);
    // The same world with every given ring closed (GeoJSON's habit), written and read back.
    Workspace closed = open_rings;
    auto close = [](Polygon& ring) { ring.push_back(ring.front()); };
    close(closed.boundary);
    for (Polygon& hole : closed.holes) close(hole);
    for (Region& r : closed.regions)
      if (r.halfplanes.empty()) close(r.polygon);
    const std::string json = world_to_json(closed);
    const Workspace read = parse_world(json, name);
    CHECK(read.boundary == open_rings.boundary);
    CHECK(read.holes == open_rings.holes);
    REQUIRE(read.regions.size() == open_rings.regions.size());
    for (std::size_t r = 0; r < read.regions.size(); ++r) CHECK(read.regions[r].polygon == open_rings.regions[r].polygon);
    // make_workspace accepts closed rings alike.
    CHECK(make_workspace(closed).boundary == open_rings.boundary);

    const MeshOptions mesh = open_rings.mesh;
    const Triangulation a = triangulate(open_rings, mesh);
    const Triangulation b = triangulate(read, mesh);
    CHECK(a.vertices() == b.vertices());
    REQUIRE(a.num_triangles() == b.num_triangles());
    for (std::size_t i = 0; i < a.num_triangles(); ++i) {
      const Triangle& s = a.triangles()[i];
      const Triangle& u = b.triangles()[i];
      CHECK(s.vertex == u.vertex);
      CHECK(s.neighbour == u.neighbour);
      CHECK(s.label == u.label);
    }
    CHECK(a.label_sets() == b.label_sets());
  }
}
