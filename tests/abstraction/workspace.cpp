// World files and the free space (abstraction/workspace.hpp): every kind of bad input with its
// exact message; free-space areas, clipping, membership and overlap on hand-computed cases; two
// oracles with RapidCheck (simplicity against a brute-force O(n²) test on integer grids, and
// worlds of grid rectangles against a cell count); the example worlds; a 10^6-vertex polygon.
#include "tlmp/abstraction/workspace.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/property.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/print.hpp"

using namespace tlmp::abstraction;

namespace {

const std::filesystem::path kWorldsDir = std::filesystem::path(TLMP_BENCHMARKS_DIR) / ".." / "worlds";

using tlmp::test::check_property;

Workspace parse(const std::string& json) { return parse_world(json, "world.json"); }

/// The WorldError message for a world that must be rejected.
std::string error_of(const std::string& json) {
  try {
    parse(json);
  } catch (const WorldError& e) {
    return e.what();
  }
  return "(accepted)";
}

std::string error_of(Workspace w) {
  try {
    make_workspace(std::move(w), "gen");
  } catch (const WorldError& e) {
    return e.what();
  }
  return "(accepted)";
}

/// A world with the 10 × 8 rectangle as boundary and the given further fields.
std::string box_world(const std::string& fields = "") {
  return R"({"boundary": [[0,0],[10,0],[10,8],[0,8]])" + (fields.empty() ? "" : ", " + fields) + "}";
}

Polygon rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

double signed_area(const Polygon& p) {
  double twice = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Point& a = p[i];
    const Point& b = p[(i + 1) % p.size()];
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return twice / 2;
}

double area_of(const std::vector<PolygonWithHoles>& pieces) {
  double a = 0;
  for (const PolygonWithHoles& piece : pieces) {
    a += signed_area(piece.outer);
    for (const Polygon& h : piece.holes) a += signed_area(h);
  }
  return a;
}

Workspace box_workspace(std::vector<Polygon> holes = {}, std::vector<Region> regions = {}) {
  Workspace w;
  w.boundary = rect(0, 0, 10, 8);
  w.holes = std::move(holes);
  w.regions = std::move(regions);
  return make_workspace(std::move(w), "gen");
}

Region polygon_region(std::string name, Polygon polygon) {
  Region r;
  r.name = std::move(name);
  r.polygon = std::move(polygon);
  return r;
}

Region halfplane_region(std::string name, std::vector<HalfPlane> halfplanes) {
  Region r;
  r.name = std::move(name);
  r.halfplanes = std::move(halfplanes);
  return r;
}

struct Case {
  std::string json;
  std::string message;
};

void check_messages(const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    INFO(c.json);
    CHECK(error_of(c.json) == c.message);
  }
}

}  // namespace

// ---- JSON syntax ----

TEST_CASE("JSON syntax errors are reported as SOURCE:LINE:COLUMN") {
  check_messages({
      {"", "world.json:1:1: syntax error while parsing value - unexpected end of input; expected '[', '{', or a literal"},
      {R"({"boundary": [[0,0],[1,0])",
       "world.json:1:26: syntax error while parsing array - unexpected end of input; expected ']'"},
      {"{\n  \"boundary\": [[0,0],\n     [1,0],]\n}",
       "world.json:3:12: syntax error while parsing value - unexpected ']'; expected '[', '{', or a literal"},
      {R"({"boundary": tru})", "world.json:1:17: syntax error while parsing value - invalid literal"},
      {R"({"boundary": []} x)",
       "world.json:1:18: syntax error while parsing value - invalid literal; expected end of input"},
      {"{\"name\": \"a\x01\"}",
       "world.json:1:12: syntax error while parsing value - invalid string: control character U+0001 (SOH) must be "
       "escaped to \\u0001"},
  });
}

TEST_CASE("every proper prefix of a world is a syntax error with a position") {
  const std::string world = box_world(R"("regions": [{"name": "a", "polygon": [[1,1],[2,1],[2,2]]}], "initial": [5, 5])");
  REQUIRE(parse(world).regions.size() == 1);
  const std::regex positioned(R"(world\.json:1:\d+: syntax error while parsing .*)");
  for (std::size_t n = 0; n < world.size(); ++n) {
    INFO(world.substr(0, n));
    const std::string message = error_of(world.substr(0, n));
    CHECK(std::regex_match(message, positioned));
  }
}

TEST_CASE("numbers that overflow a double are rejected where they start") {
  check_messages({
      {R"({"boundary": [[1e400,0]]})", "world.json:1:16: number 1e400 is out of range"},
      {R"({"boundary": [[-1e400,0]]})", "world.json:1:16: number -1e400 is out of range"},
      {R"({"boundary": [[0,)" + std::string(400, '9') + "]]}",
       "world.json:1:18: number " + std::string(400, '9') + " is out of range"},
  });
}

TEST_CASE("deep nesting is an error, not a stack overflow") {
  const std::size_t depth = 100'000;
  const std::string json = R"({"boundary": )" + std::string(depth, '[') + std::string(depth, ']') + "}";
  CHECK(error_of(json) == "world.json: boundary[0]: expected a point [x, y], got an array of 1 element");
  CHECK(error_of(std::string(depth, '[')).starts_with("world.json:1:100001: syntax error while parsing value"));
  // The path of a field given twice deep down.
  std::string deep = "{\"boundary\": ";
  for (std::size_t i = 0; i < depth; ++i) deep += "[{\"a\": ";
  deep += "1, \"a\": 2";
  CHECK(error_of(deep).ends_with("[0].a: field given twice"));
  CHECK(error_of(deep).starts_with("world.json: boundary[0].a[0].a[0].a"));
}

TEST_CASE("a field given twice is an error, not a silent overwrite") {
  check_messages({
      {R"({"boundary": [], "boundary": []})", "world.json: boundary: field given twice"},
      {box_world(R"("regions": [{"name": "a", "name": "b"}])"), "world.json: regions[0].name: field given twice"},
      {box_world(R"("mesh": {"max_area": 1, "max_area": 2})"), "world.json: mesh.max_area: field given twice"},
  });
}

// ---- structure ----

TEST_CASE("structure errors name the field path and what was expected") {
  check_messages({
      {"[]", "world.json: expected an object at the top level, got an array"},
      {"3", "world.json: expected an object at the top level, got a number"},
      {"{}", "world.json: missing field \"boundary\""},
      {R"({"bondary": []})",
       "world.json: unknown field \"bondary\" (expected name, boundary, holes, regions, initial, mesh)"},
      {box_world(R"("b": 1, "a": 2)"),
       "world.json: unknown fields \"a\", \"b\" (expected name, boundary, holes, regions, initial, mesh)"},
      {R"({"boundary": "square"})", "world.json: boundary: expected a polygon (an array of points [x, y]), got a string"},
      {R"({"boundary": [[0,0],[1,0,2],[1,1]]})", "world.json: boundary[1]: expected a point [x, y], got an array of 3 elements"},
      {R"({"boundary": [[0,0],[1],[1,1]]})", "world.json: boundary[1]: expected a point [x, y], got an array of 1 element"},
      {R"({"boundary": [[0,0],[1,"0"],[1,1]]})", "world.json: boundary[1][1]: expected a number, got a string"},
      {R"({"boundary": [[0,0],[1,null],[1,1]]})", "world.json: boundary[1][1]: expected a number, got null"},
      {R"({"boundary": [[0,0],{"x":1},[1,1]]})", "world.json: boundary[1]: expected a point [x, y], got an object"},
      {box_world(R"("name": 7)"), "world.json: name: expected a string, got a number"},
      {box_world(R"("holes": {})"), "world.json: holes: expected an array of polygons, got an object"},
      {box_world(R"("holes": [[[1,1],[2,1],[2,2]], true])"),
       "world.json: holes[1]: expected a polygon (an array of points [x, y]), got a boolean"},
      {box_world(R"("regions": {"name": "a"})"), "world.json: regions: expected an array of regions, got an object"},
      {box_world(R"("regions": ["a"])"),
       "world.json: regions[0]: expected a region {\"name\", \"polygon\" or \"halfplanes\"}, got a string"},
      {box_world(R"("regions": [{"polygon": [[1,1],[2,1],[2,2]]}])"), "world.json: regions[0]: missing field \"name\""},
      {box_world(R"("regions": [{"name": "a"}])"), "world.json: regions[0]: missing field \"polygon\" or \"halfplanes\""},
      {box_world(R"("regions": [{"name": "a", "polygon": [[1,1],[2,1],[2,2]], "halfplanes": [[1,0,0]]}])"),
       "world.json: regions[0]: both \"polygon\" and \"halfplanes\" given (give one)"},
      {box_world(R"("regions": [{"name": "a", "polygon": [[1,1],[2,1],[2,2]], "colour": "red"}])"),
       "world.json: regions[0]: unknown field \"colour\" (expected name, polygon, halfplanes)"},
      {box_world(R"("regions": [{"name": ["a"], "polygon": [[1,1],[2,1],[2,2]]}])"),
       "world.json: regions[0].name: expected a string, got an array of 1 element"},
      {box_world(R"("regions": [{"name": "a", "halfplanes": 1}])"),
       "world.json: regions[0].halfplanes: expected an array of half-planes [a1, a2, b], got a number"},
      {box_world(R"("regions": [{"name": "a", "halfplanes": []}])"),
       "world.json: regions[0].halfplanes: no half-planes (the region would be the whole plane)"},
      {box_world(R"("regions": [{"name": "a", "halfplanes": [[1,0,-9],[1,0]]}])"),
       "world.json: regions[0].halfplanes[1]: expected a half-plane [a1, a2, b] (a1 x + a2 y + b <= 0), got an array of 2 "
       "elements"},
      {box_world(R"("regions": [{"name": "a", "halfplanes": [[1,0,"b"]]}])"),
       "world.json: regions[0].halfplanes[0][2]: expected a number, got a string"},
      {box_world(R"("initial": [1, 2, 3])"), "world.json: initial: expected a point [x, y], got an array of 3 elements"},
      {box_world(R"("mesh": 0.5)"),
       "world.json: mesh: expected an object {\"max_area\", \"max_edge\", \"min_angle\"}, got a number"},
      {box_world(R"("mesh": {"max_area": "small"})"), "world.json: mesh.max_area: expected a number, got a string"},
      {box_world(R"("mesh": {"max_angle": 20})"),
       "world.json: mesh: unknown field \"max_angle\" (expected max_area, max_edge, min_angle)"},
  });
}

// ---- polygons ----

TEST_CASE("degenerate polygons are rejected with the vertex or polygon at fault") {
  check_messages({
      {R"({"boundary": [[0,0],[1,0]]})", "world.json: boundary: a polygon needs at least 3 vertices, got 2"},
      {R"({"boundary": []})", "world.json: boundary: a polygon needs at least 3 vertices, got 0"},
      {R"({"boundary": [[0,0],[2e9,0],[1,1]]})",
       "world.json: boundary[1]: coordinate 2e+09 is out of range (at most 1e9 in absolute value)"},
      {R"({"boundary": [[0,0],[1,0],[1,-1e300]]})",
       "world.json: boundary[2]: coordinate -1e+300 is out of range (at most 1e9 in absolute value)"},
      {R"({"boundary": [[0,0],[1,0],[1,0],[1,1]]})", "world.json: boundary[2]: repeated consecutive vertex"},
      // A ring closed by repeating its first vertex loses that repeat; the rest is checked as given.
      {R"({"boundary": [[0,0],[1,0],[0,0]]})",
       "world.json: boundary: a polygon needs at least 3 vertices, got 2 (besides the last, which repeats the first)"},
      {R"({"boundary": [[0,0],[1,0],[1,1],[0,0],[0,0]]})",
       "world.json: boundary[3]: repeated consecutive vertex (the last vertex equals the first; polygons close "
       "implicitly)"},
      {R"({"boundary": [[0,0],[1,0],[1,1],[1,1],[0,0]]})", "world.json: boundary[3]: repeated consecutive vertex"},
      {R"({"boundary": [[0,0],[1,1],[3,3]]})", "world.json: boundary: zero area (all vertices are collinear)"},
      {box_world(R"("holes": [[[1,1],[2,1],[2,2]], [[3,3],[4,3],[4,3],[3,4]]])"),
       "world.json: holes[1][2]: repeated consecutive vertex"},
      {box_world(R"("regions": [{"name": "a", "polygon": [[1,1],[2,1],[2,2],[3,1],[3,3],[1,3],[2,2],[1,2]]}])"),
       "world.json: regions[0].polygon: self-intersecting polygon: vertices 2 and 6 coincide"},
      {box_world(R"("regions": [{"name": "a", "polygon": [[1,1],[2,1],[2,2],[3,2],[3,3],[2,3],[1,1.5e9]]}])"),
       "world.json: regions[0].polygon[6]: coordinate 1.5e+09 is out of range (at most 1e9 in absolute value)"},
  });
}

TEST_CASE("self-intersecting polygons: which edges cross, touch or overlap") {
  check_messages({
      // A bow tie: its two long edges cross.
      {R"({"boundary": [[0,0],[2,2],[2,0],[0,2]]})", "world.json: boundary: self-intersecting polygon: edges 0-1 and 2-3 cross"},
      // Vertex 3 touches edge 0-1 from above.
      {R"({"boundary": [[0,0],[4,0],[4,2],[2,0],[0,2]]})",
       "world.json: boundary: self-intersecting polygon: vertex 3 lies on edge 0-1"},
      // A spike that doubles back along its own edge: its tip's neighbour lies on the edge.
      {R"({"boundary": [[0,0],[4,0],[4,4],[4,2],[0,4]]})",
       "world.json: boundary: self-intersecting polygon: vertex 3 lies on edge 1-2"},
      // Two non-consecutive edges along the same line.
      {R"({"boundary": [[0,0],[4,0],[4,1],[3,1],[3,0],[1,0],[1,1],[0,1]]})",
       "world.json: boundary: self-intersecting polygon: edges 0-1 and 4-5 overlap"},
      // A pinched polygon visits the same point twice.
      {R"({"boundary": [[0,0],[2,0],[1,1],[2,2],[0,2],[1,1]]})",
       "world.json: boundary: self-intersecting polygon: vertices 2 and 5 coincide"},
      // The closing edge crosses another one.
      {box_world(R"("holes": [[[1,3],[1,1],[3,3],[3,1]]])"),
       "world.json: holes[0]: self-intersecting polygon: edges 1-2 and 3-0 cross"},
      {box_world(R"("holes": [[[1,1],[3,1],[3,3],[2,-1]]])"),
       "world.json: holes[0]: self-intersecting polygon: edges 0-1 and 2-3 cross"},
  });
}

// ---- holes and the free space ----

TEST_CASE("holes wholly outside the boundary or covering it") {
  check_messages({
      {box_world(R"("holes": [[[1,1],[2,1],[2,2]], [[20,1],[21,1],[21,2]]])"),
       "world.json: holes[1]: the hole lies wholly outside the boundary"},
      // Sharing an edge with the boundary from outside is still outside (Boolean path).
      {box_world(R"("holes": [[[10,2],[12,2],[12,4],[10,4]]])"), "world.json: holes[0]: the hole lies wholly outside the boundary"},
      // A hole around the boundary, not touching it.
      {box_world(R"("holes": [[[-1,-1],[11,-1],[11,9],[-1,9]]])"),
       "world.json: holes: the holes cover the whole boundary: the free space is empty"},
      // The boundary itself as a hole.
      {box_world(R"("holes": [[[0,0],[10,0],[10,8],[0,8]]])"),
       "world.json: holes: the holes cover the whole boundary: the free space is empty"},
      // Two overlapping walls that cover it together.
      {box_world(R"("holes": [[[-1,-1],[6,-1],[6,9],[-1,9]], [[5,-1],[11,-1],[11,9],[5,9]]])"),
       "world.json: holes: the holes cover the whole boundary: the free space is empty"},
  });
}

TEST_CASE("free space area of simple cases") {
  SECTION("no holes") { CHECK(free_space_area(box_workspace()) == 80); }
  SECTION("one hole inside") { CHECK(free_space_area(box_workspace({rect(2, 2, 4, 4)})) == 76); }
  SECTION("overlapping squares: 4 + 4 - 1") {
    const Workspace w = box_workspace({rect(2, 2, 4, 4), rect(3, 3, 5, 5)});
    CHECK(free_space_area(w) == 73);
    REQUIRE(w.free_space.size() == 1);
    CHECK(w.free_space[0].holes.size() == 1);
  }
  SECTION("squares sharing an edge or a corner") {
    CHECK(free_space_area(box_workspace({rect(2, 2, 3, 3), rect(3, 2, 4, 3)})) == 78);
    CHECK(free_space_area(box_workspace({rect(2, 2, 3, 3), rect(3, 3, 4, 4)})) == 78);
  }
  SECTION("holes touching the boundary") {
    const Workspace w = box_workspace({rect(0, 0, 2, 1), rect(8, 7, 10, 8)});
    CHECK(free_space_area(w) == 76);
    REQUIRE(w.free_space.size() == 1);
    CHECK(w.free_space[0].holes.empty());  // they notch the outer boundary
  }
  SECTION("a hole partly outside the boundary is clipped") {
    CHECK(free_space_area(box_workspace({rect(-1, -1, 1, 1)})) == 79);
  }
  SECTION("a hole inside another hole changes nothing") {
    CHECK(free_space_area(box_workspace({rect(2, 2, 6, 6), rect(3, 3, 4, 4)})) == 64);
  }
  SECTION("a wall across the box splits the free space in two") {
    const Workspace w = box_workspace({rect(4, -1, 5, 9)});
    CHECK(free_space_area(w) == 72);
    CHECK(w.free_space.size() == 2);
  }
  SECTION("walls drawn as overlapping rectangles, with a door") {
    // An L of two overlapping wall rectangles (open at the top) and a separate one, leaving a
    // door between x = 4.1 and x = 7.
    const Workspace w = box_workspace({rect(0, 3.9, 4, 4.1), rect(3.9, 3.9, 4.1, 7), rect(7, 3.9, 10, 4.1)});
    CHECK(free_space_area(w) == Approx(80 - 0.8 - 0.2 * 3.1 + 0.1 * 0.2 - 0.6).epsilon(1e-12));
    CHECK(w.free_space.size() == 1);
  }
  SECTION("a non-convex boundary") {
    Workspace w;
    w.boundary = {{0, 0}, {4, 0}, {4, 4}, {2, 2}, {0, 4}};  // 16 minus the notch triangle of area 4
    w.holes = {{{1, 0.5}, {3, 0.5}, {2, 1.5}}};              // area 1
    CHECK(free_space_area(make_workspace(w)) == 11);
  }
}

TEST_CASE("polygons are normalised to counter-clockwise, free-space holes clockwise") {
  Workspace w;
  w.boundary = {{0, 8}, {10, 8}, {10, 0}, {0, 0}};  // clockwise
  w.holes = {{{2, 4}, {4, 4}, {4, 2}, {2, 2}}};
  w.regions = {polygon_region("a", {{5, 6}, {6, 6}, {6, 5}, {5, 5}})};
  const Workspace out = make_workspace(w);
  CHECK(signed_area(out.boundary) == 80);
  CHECK(signed_area(out.holes[0]) == 4);
  CHECK(signed_area(out.regions[0].polygon) == 1);
  REQUIRE(out.free_space.size() == 1);
  CHECK(signed_area(out.free_space[0].outer) == 80);
  REQUIRE(out.free_space[0].holes.size() == 1);
  CHECK(signed_area(out.free_space[0].holes[0]) == -4);
  CHECK(area_of(out.free_space) == 76);
  CHECK(signed_area(out.regions[0].in_free_space.at(0).outer) == 1);
}

// ---- regions ----

TEST_CASE("region names: any name a formula can write, quoted where the LTL parser would misread it") {
  auto named = [](const std::string& name) {
    return box_world(R"("regions": [{"name": ")" + name + R"(", "polygon": [[1,1],[2,1],[2,2]]}])");
  };
  // Names without a spelling in a formula: a quoted name cannot be empty and ends at '"' or a
  // newline.
  const std::string no_spelling =
      " cannot name an atomic proposition: a formula cannot write a name holding '\"' or a newline (a quoted "
      "name ends there)";
  check_messages({
      {named(""), "world.json: regions[0].name: \"\" cannot name an atomic proposition: the name is empty"},
      {named("say \\\"hi\\\""), "world.json: regions[0].name: \"say \\\"hi\\\"\"" + no_spelling},
      {named("two\\nlines"), "world.json: regions[0].name: \"two\\x0alines\"" + no_spelling},
  });
  // Names the parser reads bare as themselves, and names formulas must quote: run-together
  // operators (Goal is G oal), keywords, operator letters, non-identifiers.
  for (const char* ok : {"area1", "_x", "F1", "G0x", "X9", "aUb", "Ux", "Mx", "Room_2", "f", "g", "x", "TRUE",
                         "Goal", "Fridge", "Xray", "Fa", "GFx", "Xroom", "true", "false", "X", "F", "G", "U",
                         "R", "V", "W", "M", "my area", "1st", "x->y", "a'b"}) {
    INFO(ok);
    CHECK(parse(named(ok)).regions.at(0).name == ok);
  }
  CHECK(parse(named("back\\\\slash")).regions.at(0).name == "back\\slash");
  CHECK(parse(named("caf\\u00e9")).regions.at(0).name == "caf\xc3\xa9");
  // Every accepted name reads back from a formula as printed (quoted where needed).
  for (const char* name : {"Goal", "GFx", "true", "my area", "1st", "area1"}) {
    INFO(name);
    const tlmp::logic::Formula p = tlmp::logic::Formula::ap(name);
    CHECK(tlmp::logic::parse_formula_or_throw(tlmp::logic::to_string(tlmp::logic::Formula::F(p))) ==
          tlmp::logic::Formula::F(p));
  }
}

TEST_CASE("duplicate region names") {
  CHECK(error_of(box_world(R"("regions": [{"name": "a", "polygon": [[1,1],[2,1],[2,2]]},
                                          {"name": "b", "polygon": [[3,1],[4,1],[4,2]]},
                                          {"name": "a", "polygon": [[5,1],[6,1],[6,2]]}])")) ==
        "world.json: regions[2].name: duplicate region name \"a\" (also regions[0].name)");
}

TEST_CASE("regions with no part in the free space") {
  check_messages({
      {box_world(R"("holes": [[[2,2],[5,2],[5,5],[2,5]]], "regions": [{"name": "a", "polygon": [[3,3],[4,3],[4,4]]}])"),
       "world.json: regions[0]: no part of the region lies in the free space"},
      {box_world(R"("regions": [{"name": "a", "polygon": [[1,1],[2,1],[2,2]]}, {"name": "b", "polygon": [[11,1],[12,1],[12,2]]}])"),
       "world.json: regions[1]: no part of the region lies in the free space"},
      // Touching the free space along an edge only is no part of it.
      {box_world(R"("regions": [{"name": "a", "polygon": [[10,1],[12,1],[12,2],[10,2]]}])"),
       "world.json: regions[0]: no part of the region lies in the free space"},
      // Inside the union of two touching holes, though in neither alone.
      {box_world(R"("holes": [[[2,2],[5,2],[5,5],[2,5]], [[5,2],[8,2],[8,5],[5,5]]],
                    "regions": [{"name": "a", "polygon": [[4.5,3],[5.5,3],[5.5,4],[4.5,4]]}])"),
       "world.json: regions[0]: no part of the region lies in the free space"},
  });
}

TEST_CASE("region clipping to the free space") {
  SECTION("a region overlapping a hole loses the overlap") {
    const Workspace w = box_workspace({rect(2, 2, 4, 4)}, {polygon_region("a", rect(3, 3, 6, 6))});
    CHECK(area_of(w.regions[0].in_free_space) == 8);
    CHECK(w.regions[0].polygon == rect(3, 3, 6, 6));  // the region as given
  }
  SECTION("a region around a hole gets a hole") {
    const Workspace w = box_workspace({rect(2, 2, 4, 4)}, {polygon_region("a", rect(1, 1, 5, 5))});
    REQUIRE(w.regions[0].in_free_space.size() == 1);
    CHECK(w.regions[0].in_free_space[0].holes.size() == 1);
    CHECK(area_of(w.regions[0].in_free_space) == 12);
  }
  SECTION("a region beyond the boundary is cut at it") {
    const Workspace w = box_workspace({}, {polygon_region("a", rect(8, 6, 12, 12))});
    CHECK(area_of(w.regions[0].in_free_space) == 4);
  }
  SECTION("a region containing the whole workspace is the free space") {
    const Workspace w = box_workspace({rect(2, 2, 4, 4)}, {polygon_region("a", rect(-1, -1, 11, 9))});
    CHECK(area_of(w.regions[0].in_free_space) == 76);
  }
  SECTION("a region cut in two by a wall") {
    const Workspace w = box_workspace({rect(4, -1, 5, 9)}, {polygon_region("a", rect(3, 3, 6, 4))});
    CHECK(w.regions[0].in_free_space.size() == 2);
    CHECK(area_of(w.regions[0].in_free_space) == 2);
  }
  SECTION("a non-convex region") {
    const Polygon l = {{1, 1}, {5, 1}, {5, 2}, {2, 2}, {2, 5}, {1, 5}};  // area 7
    const Workspace w = box_workspace({rect(4, 0.5, 6, 1.5)}, {polygon_region("a", l)});
    CHECK(area_of(w.regions[0].in_free_space) == Approx(7 - 0.5));
  }
  SECTION("the same result whether or not the hole touches another one (Boolean path)") {
    const Workspace plain = box_workspace({rect(2, 2, 4, 4)}, {polygon_region("a", rect(3, 3, 6, 6))});
    const Workspace boolean = box_workspace({rect(2, 2, 4, 4), rect(0, 0, 1, 1)}, {polygon_region("a", rect(3, 3, 6, 6))});
    CHECK(area_of(plain.regions[0].in_free_space) == area_of(boolean.regions[0].in_free_space));
  }
}

TEST_CASE("half-plane regions") {
  SECTION("a box given by four half-planes") {
    const Workspace w = parse(box_world(R"("regions": [{"name": "a", "halfplanes": [[1,0,-9],[-1,0,8],[0,1,-7],[0,-1,6]]}])"));
    const Region& r = w.regions[0];
    CHECK(r.halfplanes.size() == 4);
    CHECK(std::abs(signed_area(r.polygon) - 1) < 1e-12);
    CHECK(area_of(r.in_free_space) == Approx(1));
    CHECK(region_contains(w, 0, {8.5, 6.5}));
    CHECK(region_contains(w, 0, {9, 7}));  // a corner: closed set
    CHECK(region_contains(w, 0, {9, 6.5}));
    CHECK_FALSE(region_contains(w, 0, {std::nextafter(9.0, 10.0), 6.5}));
    CHECK_FALSE(region_contains(w, 0, {5, 5}));
  }
  SECTION("a triangle; its polygon is clipped to the boundary's bounding box") {
    // x + y - 12 <= 0, x >= 4, y >= 3: the corner (9, 3) and (4, 8) on the box, (4, 3).
    const Workspace w = parse(box_world(R"("regions": [{"name": "a", "halfplanes": [[1,1,-12],[-1,0,4],[0,-1,3]]}])"));
    CHECK(std::abs(signed_area(w.regions[0].polygon) - 12.5) < 1e-12);
    CHECK(region_contains(w, 0, {6, 6}));          // on the slanted edge
    CHECK_FALSE(region_contains(w, 0, {6, std::nextafter(6.0, 7.0)}));
  }
  SECTION("a half-plane region larger than the boundary is the free space") {
    const Workspace w = parse(box_world(R"("holes": [[[1,1],[2,1],[2,2],[1,2]]],
        "regions": [{"name": "a", "halfplanes": [[1,0,-100],[-1,0,-100],[0,1,-100],[0,-1,-100]]}])"));
    CHECK(area_of(w.regions[0].in_free_space) == Approx(79));
    CHECK(region_contains(w, 0, {0, 0}));
    CHECK_FALSE(region_contains(w, 0, {1.5, 1.5}));  // in the hole
  }
  check_messages({
      {box_world(R"("regions": [{"name": "a", "halfplanes": [[0,0,-1]]}])"),
       "world.json: regions[0].halfplanes[0]: the normal (a1, a2) is zero"},
      {box_world(R"("regions": [{"name": "a", "halfplanes": [[1,0,-2],[-1,0,3],[0,1,-5],[0,-1,1]]}])"),
       "world.json: regions[0].halfplanes: empty region: the half-planes have no common interior inside the boundary's "
       "bounding box"},
      {box_world(R"("regions": [{"name": "a", "halfplanes": [[1,0,-2],[-1,0,2],[0,1,-5],[0,-1,1]]}])"),
       "world.json: regions[0].halfplanes: empty region: the half-planes have no common interior inside the boundary's "
       "bounding box"},
      {box_world(R"("regions": [{"name": "a", "halfplanes": [[1,0,-30],[-1,0,20],[0,1,-5],[0,-1,1]]}])"),
       "world.json: regions[0].halfplanes: empty region: the half-planes have no common interior inside the boundary's "
       "bounding box"},
      {box_world(R"("regions": [{"name": "a", "halfplanes": [[1,0,-2]]}])"),
       "world.json: regions[0].halfplanes: unbounded region: the half-planes do not bound it in direction (0, 1)"},
      {box_world(R"("regions": [{"name": "a", "halfplanes": [[1,0,-2],[-1,0,1]]}])"),
       "world.json: regions[0].halfplanes: unbounded region: the half-planes do not bound it in direction (0, 1)"},
      {box_world(R"("regions": [{"name": "a", "halfplanes": [[1,0,-2],[0,1,-2],[-1,1,0]]}])"),
       "world.json: regions[0].halfplanes: unbounded region: the half-planes do not bound it in direction "
       "(-0.7071067811865475, -0.7071067811865475)"},
      {box_world(R"("regions": [{"name": "a", "halfplanes": [[0,1,-5],[-1,0,1],[0,-1,1]]}])"),
       "world.json: regions[0].halfplanes: unbounded region: the half-planes do not bound it in direction (1, 0)"},
  });
}

TEST_CASE("disjoint and overlapping regions") {
  const auto disjoint = [](std::vector<Polygon> holes, std::vector<Region> regions) {
    return box_workspace(std::move(holes), std::move(regions)).disjoint_regions;
  };
  CHECK(disjoint({}, {}));
  CHECK(disjoint({}, {polygon_region("a", rect(1, 1, 2, 2)), polygon_region("b", rect(3, 1, 4, 2))}));
  CHECK(disjoint({}, {polygon_region("a", rect(1, 1, 2, 2)), polygon_region("b", rect(2, 1, 3, 2))}));  // an edge
  CHECK(disjoint({}, {polygon_region("a", rect(1, 1, 2, 2)), polygon_region("b", rect(2, 2, 3, 3))}));  // a corner
  CHECK_FALSE(disjoint({}, {polygon_region("a", rect(1, 1, 3, 3)), polygon_region("b", rect(2, 2, 4, 4))}));
  CHECK_FALSE(disjoint({}, {polygon_region("a", rect(1, 1, 5, 5)), polygon_region("b", rect(2, 2, 3, 3))}));  // nested
  CHECK_FALSE(disjoint({}, {polygon_region("a", rect(1, 1, 3, 3)), polygon_region("b", rect(1, 1, 3, 3))}));  // equal
  // Overlapping polygons whose overlap lies in a hole: the clipped regions are disjoint.
  CHECK(disjoint({rect(2, 0.5, 3, 3.5)}, {polygon_region("a", rect(1, 1, 3, 3)), polygon_region("b", rect(2, 1, 4, 3))}));
  CHECK_FALSE(disjoint({rect(2, 0.5, 3, 2.5)}, {polygon_region("a", rect(1, 1, 3, 3)), polygon_region("b", rect(2, 1, 4, 3))}));
  // A half-plane region overlapping a polygon region.
  CHECK_FALSE(disjoint({}, {polygon_region("a", rect(1, 1, 3, 3)), halfplane_region("b", {{{1, 0}, -2}, {{-1, 0}, 0},
                                                                                      {{0, 1}, -2}, {{0, -1}, 0}})}));
  CHECK(disjoint({}, {polygon_region("a", rect(2, 1, 3, 3)), halfplane_region("b", {{{1, 0}, -2}, {{-1, 0}, 0},
                                                                                {{0, 1}, -2}, {{0, -1}, 0}})}));
}

// ---- membership ----

TEST_CASE("free_space_contains and region_contains: closed sets, exact") {
  const Workspace w = box_workspace({rect(2, 2, 4, 4), rect(3, 3, 5, 5)}, {polygon_region("a", rect(4, 1, 6, 3)),
                                                                           polygon_region("b", {{7, 1}, {9, 1}, {8, 3}})});
  SECTION("free space") {
    CHECK(free_space_contains(w, {1, 1}));
    CHECK(free_space_contains(w, {0, 0}));    // boundary vertex
    CHECK(free_space_contains(w, {5, 0}));    // boundary edge
    CHECK(free_space_contains(w, {2, 2}));    // hole vertex
    CHECK(free_space_contains(w, {3, 2}));    // hole edge
    CHECK(free_space_contains(w, {5, 5}));    // corner of the second hole
    CHECK(free_space_contains(w, {4, 3}));    // where the holes' edges cross
    CHECK_FALSE(free_space_contains(w, {3, 3}));  // a vertex of one hole inside the other
    CHECK_FALSE(free_space_contains(w, {3.5, 3.5}));
    CHECK_FALSE(free_space_contains(w, {-1, 4}));
    CHECK_FALSE(free_space_contains(w, {std::nextafter(10.0, 11.0), 4}));
    CHECK(free_space_contains(w, {10, 4}));
  }
  SECTION("regions") {
    CHECK(region_contains(w, 0, {5, 2}));
    CHECK(region_contains(w, 0, {4, 1}));  // vertex
    CHECK(region_contains(w, 0, {6, 2}));  // edge
    CHECK(region_contains(w, 0, {4, 2.5}));  // its edge along the hole's edge
    CHECK_FALSE(region_contains(w, 0, {6.5, 2}));
    CHECK(region_contains(w, 1, {8, 3}));  // apex
    CHECK(region_contains(w, 1, {7.5, 2}));  // on the slanted edge
    CHECK_FALSE(region_contains(w, 1, {7.5, std::nextafter(2.0, 3.0)}));
    CHECK_FALSE(region_contains(w, 1, {7, 3}));
    CHECK_THROWS_AS(region_contains(w, 2, {1, 1}), std::out_of_range);
  }
  SECTION("a region point in a hole is not in the region") {
    const Workspace v = box_workspace({rect(2, 2, 4, 4)}, {polygon_region("a", rect(1, 1, 5, 5))});
    CHECK_FALSE(region_contains(v, 0, {3, 3}));
    CHECK(region_contains(v, 0, {2, 3}));  // on the hole's edge
    CHECK(region_contains(v, 0, {1.5, 1.5}));
  }
}

// ---- initial point and mesh options ----

TEST_CASE("the initial point must be in the free space") {
  CHECK(parse(box_world(R"("initial": [1, 1])")).initial == Point(1, 1));
  CHECK(parse(box_world(R"("holes": [[[2,2],[4,2],[4,4],[2,4]]], "initial": [2, 3])")).initial == Point(2, 3));
  CHECK_FALSE(parse(box_world()).initial.has_value());
  check_messages({
      {box_world(R"("holes": [[[2,2],[4,2],[4,4],[2,4]]], "initial": [3, 3])"),
       "world.json: initial: the point (3, 3) is not in the free space"},
      {box_world(R"("initial": [-0.5, 3])"), "world.json: initial: the point (-0.5, 3) is not in the free space"},
      {box_world(R"("initial": [3, 1e10])"),
       "world.json: initial: coordinate 1e+10 is out of range (at most 1e9 in absolute value)"},
  });
}

TEST_CASE("mesh options") {
  const Workspace w = parse(box_world(R"("mesh": {"max_area": 0.5, "max_edge": 2, "min_angle": 20})"));
  CHECK(w.mesh.max_area == 0.5);
  CHECK(w.mesh.max_edge == 2);
  CHECK(w.mesh.min_angle == 20);
  CHECK(w.mesh.refines());
  CHECK_FALSE(parse(box_world()).mesh.refines());
  CHECK(parse(box_world(R"("mesh": {"min_angle": 20.7})")).mesh.min_angle == 20.7);
  CHECK(parse(box_world(R"("mesh": {"min_angle": 30})")).mesh.min_angle == 30);
  check_messages({
      {box_world(R"("mesh": {"max_area": 0})"), "world.json: mesh.max_area: must be positive, got 0"},
      {box_world(R"("mesh": {"max_area": -1})"), "world.json: mesh.max_area: must be positive, got -1"},
      {box_world(R"("mesh": {"max_edge": 0})"), "world.json: mesh.max_edge: must be positive, got 0"},
      {box_world(R"("mesh": {"min_angle": 30.5})"),
       "world.json: mesh.min_angle: must be between 0 and 30 degrees (refinement is proven to terminate up to "
       "20.7), got 30.5"},
      {box_world(R"("mesh": {"min_angle": -1})"),
       "world.json: mesh.min_angle: must be between 0 and 30 degrees (refinement is proven to terminate up to "
       "20.7), got -1"},
      {box_world(R"("mesh": {"max_area": 1e-12})"),
       "world.json: mesh.max_area: 1e-12 is too small for this world: the mesh would need at least 8e+13 "
       "triangles (at most 1e8)"},
      {box_world(R"("mesh": {"max_edge": 1e-6})"),
       "world.json: mesh.max_edge: 1e-06 is too small for this world: the mesh would need at least 1.85e+14 "
       "triangles (at most 1e8)"},
  });
}

TEST_CASE("make_workspace rejects values no JSON file can hold") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Workspace w;
  w.boundary = rect(0, 0, 10, 8);
  w.boundary[1].x() = nan;
  CHECK(error_of(w) == "gen: boundary[1]: coordinate is not a finite number");
  w.boundary = rect(0, 0, 10, 8);
  w.regions = {halfplane_region("a", {{{1, 0}, -9}, {{-1, inf}, 8}})};
  CHECK(error_of(w) == "gen: regions[0].halfplanes[1]: coefficient is not a finite number");
  w.regions.clear();
  w.mesh.max_area = inf;
  CHECK(error_of(w) == "gen: mesh.max_area: not a finite number");
  w.mesh.max_area.reset();
  w.mesh.min_angle = nan;
  CHECK(error_of(w).starts_with("gen: mesh.min_angle: must be between 0 and 30 degrees"));
}

TEST_CASE("make_workspace is idempotent") {
  Workspace w;
  w.boundary = rect(0, 0, 10, 8);
  w.holes = {rect(2, 2, 4, 4), rect(3, 3, 5, 5)};
  w.regions = {polygon_region("a", rect(4, 1, 6, 3)),
               halfplane_region("b", {{{1, 0}, -9}, {{-1, 0}, 8}, {{0, 1}, -7}, {{0, -1}, 6}})};
  w.initial = Point(1, 1);
  const Workspace once = make_workspace(w);
  const Workspace twice = make_workspace(once);
  CHECK(twice.boundary == once.boundary);
  CHECK(twice.regions[1].polygon == once.regions[1].polygon);
  CHECK(area_of(twice.free_space) == area_of(once.free_space));
  CHECK(area_of(twice.regions[0].in_free_space) == area_of(once.regions[0].in_free_space));
}

// ---- files ----

TEST_CASE("load_world: files") {
  CHECK_THROWS_WITH(load_world(kWorldsDir / "no-such-world.json"),
                    (kWorldsDir / "no-such-world.json").string() + ": no such file");
  CHECK_THROWS_WITH(load_world(kWorldsDir), kWorldsDir.string() + ": is a directory, not a world file");
}

TEST_CASE("the example worlds load") {
  SECTION("example1: the paper's Fig. 1, four areas") {
    const Workspace w = load_world(kWorldsDir / "example1.json");
    CHECK(w.name == "example1");
    REQUIRE(w.regions.size() == 4);
    for (std::size_t i = 0; i < 4; ++i) CHECK(w.regions[i].name == "area" + std::to_string(i + 1));
    CHECK(w.disjoint_regions);
    CHECK(w.holes.size() >= 3);
    CHECK(w.holes.size() <= 5);
    REQUIRE(w.initial);
    CHECK(free_space_contains(w, *w.initial));
    CHECK(w.free_space.size() == 1);
    for (const Region& r : w.regions) CHECK(area_of(r.in_free_space) == Approx(std::abs(signed_area(r.polygon))));
  }
  SECTION("office: walls as overlapping rectangles, doors, six rooms and a corridor") {
    const Workspace w = load_world(kWorldsDir / "office.json");
    CHECK(w.name == "office");
    std::vector<std::string> names;
    for (const Region& r : w.regions) names.push_back(r.name);
    for (const char* room : {"room1", "room2", "room3", "room4", "room5", "room6", "corridor"})
      CHECK(std::find(names.begin(), names.end(), room) != names.end());
    CHECK(w.disjoint_regions);
    REQUIRE(w.initial);
    CHECK(free_space_contains(w, *w.initial));
    // Doors connect every room to the corridor: the free space is one piece.
    CHECK(w.free_space.size() == 1);
  }
}

// ---- scale ----

namespace {

/// A star-shaped polygon of n vertices (radius alternating 5 and 5.5 around (0, 0)).
Polygon star(std::size_t n) {
  Polygon p;
  p.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    const double r = i % 2 == 0 ? 5 : 5.5;
    p.emplace_back(r * std::cos(t), r * std::sin(t));
  }
  return p;
}

}  // namespace

TEST_CASE("a polygon of 10^6 vertices loads, or is rejected, without hanging") {
  Workspace w;
  w.boundary = star(1'000'000);
  w.holes = {rect(-1, -1, 1, 1)};
  w.regions = {polygon_region("a", rect(2, 2, 3, 3))};
  SECTION("valid") {
    const auto start = std::chrono::steady_clock::now();
    const Workspace out = make_workspace(w);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("make_workspace, 10^6-vertex boundary with a hole and a region: %.2f s\n", seconds);
    CHECK(out.boundary.size() == 1'000'000);
    CHECK(free_space_area(out) == Approx(std::abs(signed_area(w.boundary)) - 4));
    CHECK(area_of(out.regions[0].in_free_space) == 1);
  }
  SECTION("self-intersecting") {
    std::swap(w.boundary[10], w.boundary[500'000]);
    const std::string message = error_of(w);
    CHECK(std::regex_match(message, std::regex(R"(gen: boundary: self-intersecting polygon: edges \d+-\d+ and \d+-\d+ cross)")));
  }
}

TEST_CASE("a JSON world of 10^5 vertices parses") {
  const Polygon p = star(100'000);
  std::string json = R"({"boundary": [)";
  char buffer[64];
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::snprintf(buffer, sizeof buffer, "%s[%.17g,%.17g]", i == 0 ? "" : ",", p[i].x(), p[i].y());
    json += buffer;
  }
  json += "]}";
  CHECK(parse(json).boundary.size() == 100'000);
}

// ---- oracle 1: simplicity against a brute-force test on small integer grids ----

namespace {

using IPoint = std::array<long long, 2>;

int orient(const IPoint& a, const IPoint& b, const IPoint& c) {
  const long long d = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  return (d > 0) - (d < 0);
}

bool between(const IPoint& a, const IPoint& b, const IPoint& p) {
  return std::min(a[0], b[0]) <= p[0] && p[0] <= std::max(a[0], b[0]) && std::min(a[1], b[1]) <= p[1] &&
         p[1] <= std::max(a[1], b[1]);
}

bool on_segment(const IPoint& a, const IPoint& b, const IPoint& p) { return orient(a, b, p) == 0 && between(a, b, p); }

bool segments_meet(const IPoint& a, const IPoint& b, const IPoint& c, const IPoint& d) {
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return on_segment(a, b, c) || on_segment(a, b, d) || on_segment(c, d, a) || on_segment(c, d, b);
}

bool proper_cross(const IPoint& a, const IPoint& b, const IPoint& c, const IPoint& d) {
  return orient(a, b, c) * orient(a, b, d) < 0 && orient(c, d, a) * orient(c, d, b) < 0;
}

/// Collinear segments sharing more than a point.
bool overlap(const IPoint& a, const IPoint& b, const IPoint& c, const IPoint& d) {
  if (orient(a, b, c) != 0 || orient(a, b, d) != 0) return false;
  const int axis = a[0] != b[0] ? 0 : 1;
  const long long lo = std::max(std::min(a[axis], b[axis]), std::min(c[axis], d[axis]));
  const long long hi = std::min(std::max(a[axis], b[axis]), std::max(c[axis], d[axis]));
  return lo < hi;
}

/// O(n²): simple iff no two edges meet except consecutive ones at their common vertex (and
/// those do not fold back).
bool brute_force_simple(const std::vector<IPoint>& p) {
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const IPoint &a = p[i], &b = p[(i + 1) % n], &c = p[j], &d = p[(j + 1) % n];
      const bool consecutive = j == i + 1 || (i == 0 && j == n - 1);
      if (consecutive ? overlap(a, b, c, d) : segments_meet(a, b, c, d)) return false;
    }
  }
  return true;
}

/// Whether the detail of a self-intersection message is true of the polygon.
bool detail_holds(const std::vector<IPoint>& p, const std::string& detail) {
  const std::size_t n = p.size();
  std::smatch m;
  auto num = [&](int k) { return static_cast<std::size_t>(std::stoul(m[k].str())); };
  auto edge_ok = [&](std::size_t i, std::size_t j) { return i < n && j == (i + 1) % n; };
  if (std::regex_match(detail, m, std::regex(R"(vertices (\d+) and (\d+) coincide)")))
    return num(1) < num(2) && num(2) < n && p[num(1)] == p[num(2)];
  if (std::regex_match(detail, m, std::regex(R"(vertex (\d+) lies on edge (\d+)-(\d+))"))) {
    const std::size_t k = num(1), i = num(2), j = num(3);
    return k < n && edge_ok(i, j) && k != i && k != j && on_segment(p[i], p[j], p[k]);
  }
  if (std::regex_match(detail, m, std::regex(R"(edges (\d+)-(\d+) and (\d+)-(\d+) (cross|overlap))"))) {
    const std::size_t i = num(1), j = num(2), k = num(3), l = num(4);
    if (!edge_ok(i, j) || !edge_ok(k, l) || i == k) return false;
    return m[5] == "cross" ? proper_cross(p[i], p[j], p[k], p[l]) : overlap(p[i], p[j], p[k], p[l]);
  }
  return false;
}

}  // namespace

TEST_CASE("property: polygon validation agrees with a brute-force simplicity test") {
  check_property("random polygons on a 5 x 5 grid", 5000, [] {
    const int n = *rc::gen::inRange(3, 9);
    std::vector<IPoint> p;
    for (int i = 0; i < n; ++i) p.push_back({*rc::gen::inRange(0, 5), *rc::gen::inRange(0, 5)});
    Workspace w;
    for (const IPoint& q : p) w.boundary.emplace_back(static_cast<double>(q[0]), static_cast<double>(q[1]));
    const std::string message = error_of(w);
    RC_LOG() << message << "\n";
    // A ring written closed loses the repeat of its first vertex, then is checked as given.
    if (p.back() == p.front()) p.pop_back();
    const int m = static_cast<int>(p.size());
    if (m < 3) {
      RC_ASSERT(message.find("a polygon needs at least 3 vertices") != std::string::npos);
      return;
    }
    bool repeated = false;
    for (int i = 0; i < m; ++i) repeated = repeated || p[i] == p[(i + 1) % m];
    bool collinear = true;
    for (int i = 2; i < m; ++i) collinear = collinear && orient(p[0], p[1], p[i]) == 0;
    if (repeated) {
      RC_ASSERT(message.find("repeated consecutive vertex") != std::string::npos);
    } else if (collinear) {
      RC_ASSERT(message == "gen: boundary: zero area (all vertices are collinear)");
    } else if (!brute_force_simple(p)) {
      const std::string prefix = "gen: boundary: self-intersecting polygon: ";
      RC_ASSERT(message.starts_with(prefix));
      RC_ASSERT(detail_holds(p, message.substr(prefix.size())));
    } else {
      RC_ASSERT(message == "(accepted)");
      const Workspace out = make_workspace(w);
      RC_ASSERT(signed_area(out.boundary) > 0);
      RC_ASSERT(free_space_area(out) == std::abs(signed_area(w.boundary)));
    }
  });
}

// ---- oracle 2: worlds of grid rectangles against a cell count ----

namespace {

constexpr int kGridW = 6;
constexpr int kGridH = 5;

struct GridRect {
  int x0, y0, x1, y1;
  bool covers_cell(int i, int j) const { return x0 <= i && i < x1 && y0 <= j && j < y1; }
  bool contains(double x, double y) const { return x0 <= x && x <= x1 && y0 <= y && y <= y1; }
};

rc::Gen<GridRect> grid_rect() {
  return rc::gen::exec([] {
    const int x0 = *rc::gen::inRange(-1, kGridW + 1);
    const int y0 = *rc::gen::inRange(-1, kGridH + 1);
    const int x1 = *rc::gen::inRange(x0 + 1, kGridW + 2);
    const int y1 = *rc::gen::inRange(y0 + 1, kGridH + 2);
    return GridRect{x0, y0, x1, y1};
  });
}

Polygon to_polygon(const GridRect& r) { return rect(r.x0, r.y0, r.x1, r.y1); }

/// Cells of the boundary [0, W] × [0, H] not covered by a hole.
struct CellOracle {
  std::vector<GridRect> holes;
  bool free_cell(int i, int j) const {
    if (i < 0 || j < 0 || i >= kGridW || j >= kGridH) return false;
    return std::none_of(holes.begin(), holes.end(), [&](const GridRect& h) { return h.covers_cell(i, j); });
  }
  int free_cells() const {
    int n = 0;
    for (int i = 0; i < kGridW; ++i)
      for (int j = 0; j < kGridH; ++j) n += free_cell(i, j);
    return n;
  }
  int free_cells_in(const GridRect& r) const {
    int n = 0;
    for (int i = 0; i < kGridW; ++i)
      for (int j = 0; j < kGridH; ++j) n += free_cell(i, j) && r.covers_cell(i, j);
    return n;
  }
  /// A point with coordinates in multiples of 1/2 lies in the closed free space iff one of the
  /// cells around it is free.
  bool free_point(double x, double y) const {
    for (const double dx : {-0.25, 0.25})
      for (const double dy : {-0.25, 0.25})
        if (free_cell(static_cast<int>(std::floor(x + dx)), static_cast<int>(std::floor(y + dy)))) return true;
    return false;
  }
};

}  // namespace

TEST_CASE("property: grid worlds agree with a cell count") {
  check_property("free space, clipped regions, membership and overlap", 500, [] {
    CellOracle oracle;
    oracle.holes = *rc::gen::container<std::vector<GridRect>>(*rc::gen::inRange(0, 6), grid_rect());
    const auto regions = *rc::gen::container<std::vector<GridRect>>(*rc::gen::inRange(0, 4), grid_rect());
    Workspace w;
    w.boundary = rect(0, 0, kGridW, kGridH);
    for (const GridRect& h : oracle.holes) w.holes.push_back(to_polygon(h));
    for (std::size_t r = 0; r < regions.size(); ++r)
      w.regions.push_back(polygon_region("r" + std::to_string(r), to_polygon(regions[r])));
    const std::string message = error_of(w);
    RC_LOG() << message << "\n";
    for (std::size_t h = 0; h < oracle.holes.size(); ++h) {
      const GridRect& g = oracle.holes[h];
      const bool outside = g.x1 <= 0 || g.y1 <= 0 || g.x0 >= kGridW || g.y0 >= kGridH;
      if (outside) {
        RC_ASSERT(message == "gen: holes[" + std::to_string(h) + "]: the hole lies wholly outside the boundary");
        return;
      }
    }
    if (oracle.free_cells() == 0) {
      RC_ASSERT(message == "gen: holes: the holes cover the whole boundary: the free space is empty");
      return;
    }
    for (std::size_t r = 0; r < regions.size(); ++r) {
      if (oracle.free_cells_in(regions[r]) == 0) {
        RC_ASSERT(message == "gen: regions[" + std::to_string(r) + "]: no part of the region lies in the free space");
        return;
      }
    }
    RC_ASSERT(message == "(accepted)");
    const Workspace out = make_workspace(w);
    RC_ASSERT(free_space_area(out) == oracle.free_cells());
    RC_ASSERT(area_of(out.free_space) == oracle.free_cells());
    for (std::size_t r = 0; r < regions.size(); ++r)
      RC_ASSERT(area_of(out.regions[r].in_free_space) == oracle.free_cells_in(regions[r]));
    bool overlapping = false;
    for (int i = 0; i < kGridW; ++i)
      for (int j = 0; j < kGridH; ++j) {
        int in = 0;
        for (const GridRect& r : regions) in += oracle.free_cell(i, j) && r.covers_cell(i, j);
        overlapping = overlapping || in > 1;
      }
    RC_ASSERT(out.disjoint_regions == !overlapping);
    for (double x = -1; x <= kGridW + 1; x += 0.5) {
      for (double y = -1; y <= kGridH + 1; y += 0.5) {
        RC_ASSERT(free_space_contains(out, {x, y}) == oracle.free_point(x, y));
        for (std::size_t r = 0; r < regions.size(); ++r)
          RC_ASSERT(region_contains(out, r, {x, y}) == (regions[r].contains(x, y) && oracle.free_point(x, y)));
      }
    }
  });
}

// ---- oracle 4: constraint_segments against the unit edges of the lattice ----

namespace {

/// A unit edge of the integer lattice, from (x, y) one step right (horizontal) or up.
struct UnitEdge {
  int x, y;
  bool horizontal;
  auto operator<=>(const UnitEdge&) const = default;
};

using Piece = std::array<int, 4>;  // x0, y0, x1, y1 with (x0, y0) < (x1, y1)

std::vector<const Polygon*> constraint_rings(const Workspace& w) {
  std::vector<const Polygon*> rings;
  for (const PolygonWithHoles& piece : w.free_space) {
    rings.push_back(&piece.outer);
    for (const Polygon& hole : piece.holes) rings.push_back(&hole);
  }
  for (const Region& r : w.regions) rings.push_back(&r.polygon);
  return rings;
}

/// The pieces a sweep must return for rings of axis-parallel integer edges: the maximal runs of
/// covered unit edges along a line, cut wherever a piece must end — at an input vertex, and
/// where covered unit edges of both directions meet (a crossing, a T or a corner).
std::set<Piece> lattice_pieces(const std::vector<const Polygon*>& rings) {
  std::set<UnitEdge> covered;
  std::set<std::pair<int, int>> vertices;
  for (const Polygon* ring : rings) {
    for (std::size_t i = 0; i < ring->size(); ++i) {
      const Point& a = (*ring)[i];
      const Point& b = (*ring)[(i + 1) % ring->size()];
      vertices.insert({static_cast<int>(a.x()), static_cast<int>(a.y())});
      const bool horizontal = a.y() == b.y();
      const int lo = static_cast<int>(horizontal ? std::min(a.x(), b.x()) : std::min(a.y(), b.y()));
      const int hi = static_cast<int>(horizontal ? std::max(a.x(), b.x()) : std::max(a.y(), b.y()));
      for (int k = lo; k < hi; ++k) {
        covered.insert(horizontal ? UnitEdge{k, static_cast<int>(a.y()), true}
                                  : UnitEdge{static_cast<int>(a.x()), k, false});
      }
    }
  }
  auto has = [&](int x, int y, bool horizontal) { return covered.count({x, y, horizontal}) > 0; };
  auto must_end = [&](int x, int y) {
    return vertices.count({x, y}) > 0 ||
           ((has(x - 1, y, true) || has(x, y, true)) && (has(x, y - 1, false) || has(x, y, false)));
  };
  std::set<Piece> pieces;
  for (const UnitEdge& e : covered) {
    const int dx = e.horizontal ? 1 : 0, dy = e.horizontal ? 0 : 1;
    if (!must_end(e.x, e.y) && has(e.x - dx, e.y - dy, e.horizontal)) continue;  // not a run's start
    int x = e.x + dx, y = e.y + dy;
    while (!must_end(x, y) && has(x, y, e.horizontal)) x += dx, y += dy;
    pieces.insert({e.x, e.y, x, y});
  }
  return pieces;
}

}  // namespace

TEST_CASE("property: constraint_segments cuts grid worlds where the lattice oracle does") {
  check_property("holes and regions of grid rectangles: crossings, T's, overlaps", 300, [] {
    Workspace w;
    w.boundary = rect(0, 0, kGridW, kGridH);
    for (const GridRect& h : *rc::gen::container<std::vector<GridRect>>(*rc::gen::inRange(0, 4), grid_rect()))
      w.holes.push_back(to_polygon(h));
    const auto regions = *rc::gen::container<std::vector<GridRect>>(*rc::gen::inRange(0, 5), grid_rect());
    for (std::size_t r = 0; r < regions.size(); ++r)
      w.regions.push_back(polygon_region("r" + std::to_string(r), to_polygon(regions[r])));
    Workspace out;
    try {
      out = make_workspace(w);
    } catch (const WorldError& e) {
      RC_DISCARD(e.what());  // no free space, or a region wholly outside it
    }
    const std::vector<ConstraintSegment> segments = constraint_segments(out);
    std::set<Piece> ours;
    for (const ConstraintSegment& s : segments) {
      for (const Point& p : s) RC_ASSERT(p.x() == std::round(p.x()) && p.y() == std::round(p.y()));
      Piece piece{static_cast<int>(s[0].x()), static_cast<int>(s[0].y()), static_cast<int>(s[1].x()),
                  static_cast<int>(s[1].y())};
      if (std::pair(piece[0], piece[1]) > std::pair(piece[2], piece[3])) piece = {piece[2], piece[3], piece[0], piece[1]};
      RC_ASSERT(ours.insert(piece).second);  // overlapping edges give one piece, not two
    }
    RC_ASSERT(ours == lattice_pieces(constraint_rings(out)));
  });
}

TEST_CASE("property: constraint_segments in general position: every crossing splits both edges") {
  check_property("random triangles over random convex holes", 200, [] {
    Workspace w;
    w.boundary = rect(0, 0, 20, 20);
    auto polygon = [](double cx, double cy, double r, int m) {
      Polygon p;
      for (int i = 0; i < m; ++i) {
        const double t = 2 * std::numbers::pi * (i + *rc::gen::inRange(0, 50) / 100.0) / m;
        p.emplace_back(cx + r * std::cos(t), cy + r * std::sin(t));
      }
      return p;
    };
    for (int k = 0, n = *rc::gen::inRange(0, 4); k < n; ++k)  // in the corners' cells: apart
      w.holes.push_back(polygon(5 + 10 * (k % 2), 5 + 10 * (k / 2), 3.5, *rc::gen::inRange(3, 7)));
    for (int k = 0, n = *rc::gen::inRange(1, 5); k < n; ++k) {
      const double cx = 2 + *rc::gen::inRange(0, 1600) / 100.0 + 1e-3 * std::sqrt(2.0);
      const double cy = 2 + *rc::gen::inRange(0, 1600) / 100.0 + 1e-3 * std::sqrt(3.0);
      w.regions.push_back(polygon_region("r" + std::to_string(k), polygon(cx, cy, 1.5 + 0.37 * k, 3)));
    }
    Workspace out;
    try {
      out = make_workspace(w);
    } catch (const WorldError& e) {
      RC_DISCARD(e.what());
    }
    std::vector<ConstraintSegment> edges;
    for (const Polygon* ring : constraint_rings(out))
      for (std::size_t i = 0; i < ring->size(); ++i) edges.push_back({(*ring)[i], (*ring)[(i + 1) % ring->size()]});
    // Proper crossings by orientation signs, drawn so that none is near zero (else discarded).
    auto orient = [](const Point& a, const Point& b, const Point& c) {
      return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    };
    std::size_t crossings = 0;
    double total = 0;
    for (std::size_t i = 0; i < edges.size(); ++i) {
      total += (edges[i][1] - edges[i][0]).norm();
      for (std::size_t j = i + 1; j < edges.size(); ++j) {
        const auto& [a, b] = edges[i];
        const auto& [c, d] = edges[j];
        if (a == c || a == d || b == c || b == d) continue;  // ring neighbours meet at a vertex
        const double o[4] = {orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b)};
        if (std::any_of(std::begin(o), std::end(o), [](double v) { return std::abs(v) < 1e-9; }))
          RC_DISCARD("a vertex nearly on another edge");
        crossings += (o[0] > 0) != (o[1] > 0) && (o[2] > 0) != (o[3] > 0);
      }
    }
    const std::vector<ConstraintSegment> pieces = constraint_segments(out);
    RC_ASSERT(pieces.size() == edges.size() + 2 * crossings);
    double length = 0;
    for (const ConstraintSegment& s : pieces) {
      length += (s[1] - s[0]).norm();
      // Each piece lies on one input edge, to rounding.
      RC_ASSERT(std::any_of(edges.begin(), edges.end(), [&](const ConstraintSegment& e) {
        const Point d = (e[1] - e[0]).normalized();
        auto off = [&](const Point& p) { return std::abs(d.x() * (p.y() - e[0].y()) - d.y() * (p.x() - e[0].x())); };
        auto along = [&](const Point& p) { return (p - e[0]).dot(d); };
        const double len = (e[1] - e[0]).norm();
        return off(s[0]) < 1e-12 && off(s[1]) < 1e-12 && along(s[0]) > -1e-12 && along(s[1]) > -1e-12 &&
               along(s[0]) < len + 1e-12 && along(s[1]) < len + 1e-12;
      }));
    }
    RC_ASSERT(std::abs(length - total) < 1e-9);
  });
}

// ---- generated worlds: disjoint convex obstacles, as experiments/make_world draws them ----

TEST_CASE("property: worlds of random convex obstacles load") {
  check_property("convex obstacles apart from each other", 100, [] {
    const int n = *rc::gen::inRange(0, 40);
    Workspace w;
    w.boundary = rect(0, 0, 20, 20);
    double expected = 400;
    // One obstacle per cell of a 7 × 7 grid at most, so they never touch.
    std::vector<int> cells;
    for (int c = 0; c < 49; ++c) cells.push_back(c);
    const auto order = *rc::gen::container<std::vector<int>>(49, rc::gen::inRange(0, 1000));
    std::sort(cells.begin(), cells.end(), [&](int a, int b) { return order[a] < order[b]; });
    for (int k = 0; k < n; ++k) {
      const double cx = 20.0 / 7 * (cells[k] % 7 + 0.5);
      const double cy = 20.0 / 7 * (cells[k] / 7 + 0.5);
      const int m = *rc::gen::inRange(3, 9);
      const double r = 1.0 + *rc::gen::inRange(0, 40) / 100.0;
      Polygon p;
      for (int i = 0; i < m; ++i) {
        const double t = 2 * std::numbers::pi * (i + *rc::gen::inRange(0, 50) / 100.0) / m;
        p.emplace_back(cx + r * std::cos(t), cy + r * std::sin(t));
      }
      expected -= std::abs(signed_area(p));
      w.holes.push_back(std::move(p));
    }
    w.regions = {polygon_region("a", rect(0, 0, 20, 1)), polygon_region("b", rect(0, 19, 20, 20))};
    const Workspace out = make_workspace(w);
    RC_ASSERT(std::abs(free_space_area(out) - expected) < 1e-9);
    RC_ASSERT(out.free_space.size() == 1u);
    RC_ASSERT(out.free_space[0].holes.size() == static_cast<std::size_t>(n));
    RC_ASSERT(out.disjoint_regions);
  });
}

// ---- oracle 3: the sweep-based shortcut against CGAL's Boolean operations ----

namespace {

rc::Gen<Polygon> grid_triangle() {
  return rc::gen::suchThat(rc::gen::exec([] {
                             Polygon t;
                             for (int i = 0; i < 3; ++i)
                               t.emplace_back(*rc::gen::inRange(1, 7), *rc::gen::inRange(1, 7));
                             return t;
                           }),
                           [](const Polygon& t) { return signed_area(t) != 0; });
}

std::optional<Workspace> try_make(const Workspace& w, std::string& message) {
  try {
    return make_workspace(w);
  } catch (const WorldError& e) {
    message = e.what();
    return std::nullopt;
  }
}

}  // namespace

TEST_CASE("property: worlds built with and without Boolean operations agree") {
  check_property("random triangles; a hole touching the boundary forces the Boolean path", 300, [] {
    Workspace w;
    w.boundary = rect(0, 0, 10, 10);
    w.holes = *rc::gen::container<std::vector<Polygon>>(*rc::gen::inRange(0, 4), grid_triangle());
    const auto regions = *rc::gen::container<std::vector<Polygon>>(*rc::gen::inRange(1, 4), grid_triangle());
    for (std::size_t r = 0; r < regions.size(); ++r) w.regions.push_back(polygon_region("r" + std::to_string(r), regions[r]));
    Workspace forced = w;
    forced.holes.push_back({{10, 10}, {9, 10}, {10, 9}});  // area 1/2, away from everything else
    std::string message, forced_message;
    const auto a = try_make(w, message);
    const auto b = try_make(forced, forced_message);
    RC_ASSERT(a.has_value() == b.has_value());
    if (!a) {
      RC_ASSERT(message == forced_message);
      return;
    }
    RC_ASSERT(std::abs(free_space_area(*a) - free_space_area(*b) - 0.5) < 1e-9);
    for (std::size_t r = 0; r < regions.size(); ++r)
      RC_ASSERT(std::abs(area_of(a->regions[r].in_free_space) - area_of(b->regions[r].in_free_space)) < 1e-9);
    RC_ASSERT(a->disjoint_regions == b->disjoint_regions);
    // Points well away from every line through two grid points, so that the rounding of new
    // intersection vertices cannot matter.
    for (int i = 0; i < 8; ++i) {
      for (int j = 0; j < 8; ++j) {
        const Point x(i + 0.3141, j + 0.2718);
        RC_ASSERT(free_space_contains(*a, x) == free_space_contains(*b, x));
        for (std::size_t r = 0; r < regions.size(); ++r) RC_ASSERT(region_contains(*a, r, x) == region_contains(*b, r, x));
      }
    }
  });
}

TEST_CASE("world_to_json writes a world that reads back to the same workspace") {
  const Workspace w = load_world(kWorldsDir / "office.json");
  const Workspace back = parse_world(world_to_json(w), "written");
  CHECK(back.name == w.name);
  CHECK(back.boundary == w.boundary);
  CHECK(back.holes == w.holes);
  REQUIRE(back.regions.size() == w.regions.size());
  for (std::size_t i = 0; i < w.regions.size(); ++i) {
    CHECK(back.regions[i].name == w.regions[i].name);
    CHECK(back.regions[i].polygon == w.regions[i].polygon);
    CHECK(back.regions[i].halfplanes.size() == w.regions[i].halfplanes.size());
  }
  CHECK(back.initial == w.initial);
  CHECK(back.mesh.max_area == w.mesh.max_area);
  CHECK(back.mesh.min_angle == w.mesh.min_angle);
  CHECK(world_to_json(back) == world_to_json(w));
}
