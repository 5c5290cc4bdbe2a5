// The FTS of Def. 2: transitions are exactly the pairs of triangles sharing an edge (checked by
// brute force over vertex pairs), labels are the triangles' region sets, Q0 = {T(x0)}, and the
// connected components agree with a union-find over shared edges.
#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>

#include "tlmp/abstraction/fts.hpp"

namespace {

using namespace tlmp::abstraction;

Polygon rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

Region region(const std::string& name, Polygon polygon) {
  Region r;
  r.name = name;
  r.polygon = polygon;
  r.in_free_space = {{polygon, {}}};
  return r;
}

/// The boundary with holes strictly inside, disjoint: the free space is known without the loader.
Workspace room(Polygon boundary, std::vector<Polygon> holes, std::vector<Region> regions) {
  Workspace w;
  w.boundary = boundary;
  w.holes = holes;
  w.regions = std::move(regions);
  PolygonWithHoles piece{boundary, {}};
  for (Polygon h : holes) {
    std::reverse(h.begin(), h.end());
    piece.holes.push_back(h);
  }
  w.free_space = {piece};
  return w;
}

Workspace example_room() {
  return room(rect(0, 0, 10, 8), {rect(2, 2, 4, 4), rect(6, 1, 7, 5)},
              {region("area1", rect(0.5, 0.5, 1.5, 1.5)), region("area2", rect(8, 6, 9, 7)),
               region("both", rect(8.5, 6.5, 9.5, 7.5))});
}

/// Two rooms joined by nothing: a wall across the whole width.
Workspace split_room() {
  Workspace w;
  w.boundary = rect(0, 0, 10, 4);
  w.holes = {rect(4, -1, 6, 5)};
  w.free_space = {{rect(0, 0, 4, 4), {}}, {rect(6, 0, 10, 4), {}}};
  w.regions = {region("left", rect(1, 1, 2, 2)), region("right", rect(7, 1, 9, 3))};
  return w;
}

/// Three components: a room, and two islands enclosed by rings of walls inside a hole.
Workspace islands_room() {
  Workspace w;
  w.boundary = rect(0, 0, 12, 6);
  // Each island is enclosed by a square ring of four wall rectangles.
  for (double x : {1.0, 7.0}) {
    for (const Polygon& wall : {rect(x, 1, x + 4, 2), rect(x, 4, x + 4, 5), rect(x, 2, x + 1, 4), rect(x + 3, 2, x + 4, 4)}) {
      w.holes.push_back(wall);
    }
  }
  auto ccw = [](Polygon p) { return p; };
  auto cw = [](Polygon p) {
    std::reverse(p.begin(), p.end());
    return p;
  };
  w.free_space = {{rect(0, 0, 12, 6), {cw(rect(1, 1, 5, 5)), cw(rect(7, 1, 11, 5))}},
                  {ccw(rect(2, 2, 4, 4)), {}},
                  {ccw(rect(8, 2, 10, 4)), {}}};
  return w;
}

using Edge = std::pair<std::uint32_t, std::uint32_t>;

/// Pairs of triangles that share two vertices, by brute force over all vertex pairs.
std::set<Edge> shared_edges(const Triangulation& t) {
  std::map<Edge, std::vector<std::uint32_t>> users;
  for (std::uint32_t q = 0; q < t.num_triangles(); ++q) {
    const auto& v = t.triangles()[q].vertex;
    for (int i = 0; i < 3; ++i) {
      for (int j = i + 1; j < 3; ++j) users[{std::min(v[i], v[j]), std::max(v[i], v[j])}].push_back(q);
    }
  }
  std::set<Edge> pairs;
  for (const auto& [edge, ids] : users) {
    for (std::uint32_t a : ids) {
      for (std::uint32_t b : ids) {
        if (a != b) pairs.insert({a, b});
      }
    }
  }
  return pairs;
}

std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

void check_fts(const Triangulation& t, const Fts& fts) {
  REQUIRE(fts.num_states() == t.num_triangles());
  const std::set<Edge> expected = shared_edges(t);
  std::set<Edge> got;
  for (std::uint32_t q = 0; q < fts.num_states(); ++q) {
    for (TriangleId next : fts.successors(TriangleId(q))) {
      CHECK(got.insert({q, next.value()}).second);  // no duplicate transitions
    }
  }
  CHECK(got == expected);
  CHECK(fts.num_edges() == expected.size());
  for (const auto& [a, b] : got) CHECK(got.count({b, a}) == 1);  // symmetric

  for (std::uint32_t q = 0; q < fts.num_states(); ++q) {
    CHECK(fts.label(TriangleId(q)) == t.label_names(TriangleId(q)));
    CHECK(fts.label_id(TriangleId(q)) == t.triangles()[q].label);
    CHECK(fts.label_names().at(fts.label_id(TriangleId(q))) == fts.label(TriangleId(q)));
  }

  std::vector<std::uint32_t> parent(t.num_triangles());
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& [a, b] : expected) parent[find(parent, a)] = find(parent, b);
  std::set<std::uint32_t> roots;
  for (std::uint32_t q = 0; q < t.num_triangles(); ++q) roots.insert(find(parent, q));
  CHECK(fts.num_components() == roots.size());
  for (const auto& [a, b] : expected) CHECK(fts.component(TriangleId(a)) == fts.component(TriangleId(b)));
  // Same component iff same union-find root: a bijection between component ids and roots.
  std::map<std::uint32_t, std::uint32_t> root_of_component;
  for (std::uint32_t q = 0; q < t.num_triangles(); ++q) {
    const auto it = root_of_component.emplace(fts.component(TriangleId(q)), find(parent, q)).first;
    CHECK(it->second == find(parent, q));
  }
  CHECK(root_of_component.size() == roots.size());
}

}  // namespace

TEST_CASE("transitions are the shared edges, labels the region sets, for several meshes") {
  for (const Workspace& w : {example_room(), split_room(), islands_room()}) {
    for (double max_area : {0.0, 1.0, 0.2}) {
      MeshOptions options;
      if (max_area > 0) options.max_area = max_area;
      options.min_angle = max_area > 0 ? 20 : 0;
      const Triangulation t = triangulate(w, options);
      check_fts(t, Fts(t));
    }
  }
}

TEST_CASE("labels: the dummy observation, single regions and overlaps") {
  const Triangulation t = triangulate(example_room(), {});
  const Fts fts(t);
  std::set<std::vector<std::string>> seen;
  for (std::uint32_t q = 0; q < fts.num_states(); ++q) seen.insert(fts.label(TriangleId(q)));
  CHECK(seen == std::set<std::vector<std::string>>{
                    {}, {"area1"}, {"area2"}, {"both"}, {"area2", "both"}});
  CHECK(fts.label_names().front().empty());
}

TEST_CASE("Q0 is T(x0), or every triangle without an initial point") {
  const Triangulation t = triangulate(example_room(), {});
  const Fts all(t);
  CHECK(all.initial_states().size() == t.num_triangles());
  for (std::uint32_t q = 0; q < t.num_triangles(); ++q) CHECK(all.initial_states()[q] == TriangleId(q));

  const Fts from(t, Point(1, 1));
  REQUIRE(from.initial_states().size() == 1);
  CHECK(from.initial_states()[0] == *t.locate({1, 1}).triangle);
  CHECK(from.label(from.initial_states()[0]) == std::vector<std::string>{"area1"});
  // A point on a vertex of the mesh: the smallest-id triangle containing it.
  const Fts corner(t, Point(10, 8));
  CHECK(corner.initial_states()[0] == *t.locate({10, 8}).triangle);

  CHECK_THROWS_AS(Fts(t, Point(3, 3)), std::invalid_argument);   // in a hole
  CHECK_THROWS_AS(Fts(t, Point(11, 3)), std::invalid_argument);  // beyond the boundary
  CHECK_THROWS_WITH(Fts(t, Point(3, 3)), Catch::Contains("outside the free space"));
}

TEST_CASE("connected components: one room, a split room, islands") {
  CHECK(Fts(triangulate(example_room(), {})).num_components() == 1);
  const Triangulation split = triangulate(split_room(), {});
  const Fts fts(split);
  CHECK(fts.num_components() == 2);
  const std::uint32_t left = fts.component(*split.locate({1, 1}).triangle);
  const std::uint32_t right = fts.component(*split.locate({8, 1}).triangle);
  CHECK(left != right);
  for (std::uint32_t q = 0; q < split.num_triangles(); ++q) {
    CHECK(fts.component(TriangleId(q)) == (split.triangles()[q].centroid.x() < 5 ? left : right));
  }
  MeshOptions fine;
  fine.max_area = 0.1;
  CHECK(Fts(triangulate(islands_room(), fine)).num_components() == 3);
}

TEST_CASE("successors of a missing state throw") {
  const Triangulation t = triangulate(example_room(), {});
  const Fts fts(t);
  CHECK_THROWS_AS(fts.successors(TriangleId(static_cast<std::uint32_t>(t.num_triangles()))), std::out_of_range);
  CHECK_THROWS(fts.label(TriangleId(static_cast<std::uint32_t>(t.num_triangles()))));
}

TEST_CASE("an empty triangulation gives an empty FTS") {
  const Triangulation empty({}, {}, {}, {{}}, true);
  const Fts fts(empty);
  CHECK(fts.num_states() == 0);
  CHECK(fts.num_edges() == 0);
  CHECK(fts.num_components() == 0);
  CHECK(fts.initial_states().empty());
  CHECK_THROWS_AS(Fts(empty, Point(0, 0)), std::invalid_argument);
}

TEST_CASE("random meshes of a room: the FTS matches the brute-force shared edges") {
  rc::prop("random area bound and regions", [] {
    std::vector<Region> regions;
    const int count = *rc::gen::inRange(0, 4);
    for (int r = 0; r < count; ++r) {
      // Tenths, summed as integers: 2.4 + 2.8 in doubles is an ulp below 5.2, and two edges an ulp
      // apart are a gap no refinement can resolve (triangulation.cpp tests that it is an error).
      const int x = *rc::gen::inRange(0, 80), y = *rc::gen::inRange(0, 60);
      const int wdt = *rc::gen::inRange(5, 30), hgt = *rc::gen::inRange(5, 30);
      regions.push_back(region("r" + std::to_string(r), rect(x / 10.0, y / 10.0, (x + wdt) / 10.0, (y + hgt) / 10.0)));
    }
    const Workspace w = room(rect(0, 0, 10, 8), {rect(2, 2, 4, 4)}, regions);
    MeshOptions options;
    options.max_area = *rc::gen::inRange(5, 200) / 100.0;
    // Overlapping rectangles a few tenths apart, crossing the hole: before the constraints were
    // cut at exact crossings (constraint_segments), refinement of some such rooms failed; every
    // draw must now triangulate.
    const Triangulation t = triangulate(w, options);
    const Fts fts(t);
    check_fts(t, fts);
    RC_ASSERT(fts.num_components() == 1u);
  });
}
