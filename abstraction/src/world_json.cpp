// World files (docs/worlds.md): JSON syntax and structure. The JSON is read into a
// Workspace of plain values here; make_workspace (workspace/builder.cpp) then checks the geometry and
// computes the free space, with the same field paths in its messages.

#include "tlmp/core/json_dom.hpp"

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tlmp/abstraction/workspace.hpp"

namespace tlmp::abstraction {
namespace {

using Json = nlohmann::json;
using core::json::described;
using core::json::element_path;
using core::json::field_path;
using core::json::type_name;

/// Reads the checked JSON document into a Workspace of plain values; throws WorldError with
/// `SOURCE: PATH: MESSAGE` for a wrong structure.
class WorldReader {
 public:
  explicit WorldReader(std::string_view source) : source_(source) {}

  Workspace read(const Json& root) const {
    if (!root.is_object()) fail("", std::string("expected an object at the top level, got ") + type_name(root));
    check_fields(root, "", {"name", "boundary", "holes", "regions", "initial", "mesh"});
    if (!root.contains("boundary")) fail("", "missing field \"boundary\"");
    Workspace w;
    if (root.contains("name")) w.name = read_string(root["name"], "name");
    w.boundary = read_polygon(root["boundary"], "boundary");
    if (root.contains("holes")) w.holes = read_holes(root["holes"]);
    if (root.contains("regions")) w.regions = read_regions(root["regions"]);
    if (root.contains("initial")) w.initial = read_point(root["initial"], "initial");
    if (root.contains("mesh")) w.mesh = read_mesh(root["mesh"]);
    return w;
  }

 private:
  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    std::string text = std::string(source_) + ": ";
    if (!path.empty()) text += path + ": ";
    throw WorldError(text + message);
  }

  [[noreturn]] void expected(const std::string& path, const char* what, const Json& got) const {
    fail(path, std::string("expected ") + what + ", got " + described(got));
  }

  void check_fields(const Json& object, const std::string& path, std::initializer_list<std::string_view> known) const {
    std::vector<std::string> unknown;
    for (const auto& [name, value] : object.items())
      if (std::find(known.begin(), known.end(), name) == known.end()) unknown.push_back(name);
    if (unknown.empty()) return;
    std::string list;
    for (const std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
    std::string names;
    for (const std::string& u : unknown) names += (names.empty() ? "\"" : ", \"") + u + "\"";
    fail(path, (unknown.size() == 1 ? "unknown field " : "unknown fields ") + names + " (expected " + list + ")");
  }

  double read_number(const Json& value, const std::string& path) const {
    if (!value.is_number()) expected(path, "a number", value);
    return value.get<double>();
  }

  std::string read_string(const Json& value, const std::string& path) const {
    if (!value.is_string()) expected(path, "a string", value);
    return value.get<std::string>();
  }

  Point read_point(const Json& value, const std::string& path) const {
    if (!value.is_array() || value.size() != 2) expected(path, "a point [x, y]", value);
    return {read_number(value[0], element_path(path, 0)), read_number(value[1], element_path(path, 1))};
  }

  Polygon read_polygon(const Json& value, const std::string& path) const {
    if (!value.is_array()) expected(path, "a polygon (an array of points [x, y])", value);
    Polygon polygon;
    polygon.reserve(value.size());
    for (std::size_t i = 0; i < value.size(); ++i) polygon.push_back(read_point(value[i], element_path(path, i)));
    return polygon;
  }

  std::vector<Polygon> read_holes(const Json& value) const {
    if (!value.is_array()) expected("holes", "an array of polygons", value);
    std::vector<Polygon> holes;
    for (std::size_t i = 0; i < value.size(); ++i) holes.push_back(read_polygon(value[i], element_path("holes", i)));
    return holes;
  }

  HalfPlane read_halfplane(const Json& value, const std::string& path) const {
    if (!value.is_array() || value.size() != 3) expected(path, "a half-plane [a1, a2, b] (a1 x + a2 y + b <= 0)", value);
    HalfPlane h;
    h.a = {read_number(value[0], element_path(path, 0)), read_number(value[1], element_path(path, 1))};
    h.b = read_number(value[2], element_path(path, 2));
    return h;
  }

  Region read_region(const Json& value, const std::string& path) const {
    if (!value.is_object()) expected(path, "a region {\"name\", \"polygon\" or \"halfplanes\"}", value);
    check_fields(value, path, {"name", "polygon", "halfplanes"});
    if (!value.contains("name")) fail(path, "missing field \"name\"");
    const bool polygon = value.contains("polygon");
    const bool halfplanes = value.contains("halfplanes");
    if (polygon && halfplanes) fail(path, "both \"polygon\" and \"halfplanes\" given (give one)");
    if (!polygon && !halfplanes) fail(path, "missing field \"polygon\" or \"halfplanes\"");
    Region region;
    region.name = read_string(value["name"], field_path(path, "name"));
    if (polygon) region.polygon = read_polygon(value["polygon"], field_path(path, "polygon"));
    if (halfplanes) {
      const std::string rows_path = field_path(path, "halfplanes");
      const Json& rows = value["halfplanes"];
      if (!rows.is_array()) expected(rows_path, "an array of half-planes [a1, a2, b]", rows);
      if (rows.empty()) fail(rows_path, "no half-planes (the region would be the whole plane)");
      for (std::size_t k = 0; k < rows.size(); ++k)
        region.halfplanes.push_back(read_halfplane(rows[k], element_path(rows_path, k)));
    }
    return region;
  }

  std::vector<Region> read_regions(const Json& value) const {
    if (!value.is_array()) expected("regions", "an array of regions", value);
    std::vector<Region> regions;
    for (std::size_t i = 0; i < value.size(); ++i) regions.push_back(read_region(value[i], element_path("regions", i)));
    return regions;
  }

  MeshOptions read_mesh(const Json& value) const {
    if (!value.is_object()) expected("mesh", "an object {\"max_area\", \"max_edge\", \"min_angle\"}", value);
    check_fields(value, "mesh", {"max_area", "max_edge", "min_angle"});
    MeshOptions mesh;
    if (value.contains("max_area")) mesh.max_area = read_number(value["max_area"], "mesh.max_area");
    if (value.contains("max_edge")) mesh.max_edge = read_number(value["max_edge"], "mesh.max_edge");
    if (value.contains("min_angle")) mesh.min_angle = read_number(value["min_angle"], "mesh.min_angle");
    return mesh;
  }

  std::string_view source_;
};

/// The JSON document, or WorldError with `SOURCE:LINE:COLUMN: MESSAGE` for bad syntax.
Json parse_json(std::string_view text, std::string_view source) {
  return core::json::parse_strict<WorldError>(text, source);
}

}  // namespace

Workspace parse_world(std::string_view json_text, std::string_view source) {
  const Json root = parse_json(json_text, source);
  return make_workspace(WorldReader(source).read(root), source);
}

Workspace load_world(const std::filesystem::path& file) {
  const std::string source = file.string();
  std::error_code ignored;
  if (!std::filesystem::exists(file, ignored)) throw WorldError(source + ": no such file");
  if (std::filesystem::is_directory(file, ignored)) throw WorldError(source + ": is a directory, not a world file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw WorldError(source + ": cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw WorldError(source + ": cannot read the file");
  return parse_world(text.str(), source);
}

}  // namespace tlmp::abstraction
