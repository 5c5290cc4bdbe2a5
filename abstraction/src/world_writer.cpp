// world_to_json: a workspace back in the world-file format of docs/worlds.md, so that a
// generated world (a campaign case, make_world) can be saved and replayed with the tlmp
// commands. nlohmann-json writes doubles in their shortest round-trip form.
#include <nlohmann/json.hpp>

#include "tlmp/abstraction/workspace.hpp"

namespace tlmp::abstraction {

namespace {

using nlohmann::json;

json point_json(const Point& p) { return json::array({p.x(), p.y()}); }

json polygon_json(const Polygon& polygon) {
  json out = json::array();
  for (const Point& p : polygon) out.push_back(point_json(p));
  return out;
}

json region_json(const Region& r) {
  json out = {{"name", r.name}};
  if (r.halfplanes.empty()) {
    out["polygon"] = polygon_json(r.polygon);
  } else {
    json rows = json::array();
    for (const HalfPlane& h : r.halfplanes) rows.push_back(json::array({h.a.x(), h.a.y(), h.b}));
    out["halfplanes"] = std::move(rows);
  }
  return out;
}

json mesh_json(const MeshOptions& m) {
  json out = json::object();
  if (m.max_area) out["max_area"] = *m.max_area;
  if (m.max_edge) out["max_edge"] = *m.max_edge;
  if (m.min_angle > 0) out["min_angle"] = m.min_angle;
  return out;
}

}  // namespace

std::string world_to_json(const Workspace& w) {
  json out = {{"name", w.name}, {"boundary", polygon_json(w.boundary)}};
  json holes = json::array();
  for (const Polygon& h : w.holes) holes.push_back(polygon_json(h));
  out["holes"] = std::move(holes);
  json regions = json::array();
  for (const Region& r : w.regions) regions.push_back(region_json(r));
  out["regions"] = std::move(regions);
  if (w.initial) out["initial"] = point_json(*w.initial);
  if (w.mesh.refines()) out["mesh"] = mesh_json(w.mesh);
  return out.dump(2) + "\n";
}

}  // namespace tlmp::abstraction
