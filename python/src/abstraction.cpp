// tlmp.World and tlmp.Triangulation: the workspace of Sec. II (the world-file format of
// docs/worlds.md, as a file or a dict) and its observation-preserving triangulation (Sec. III),
// whose vertices and triangles are numpy arrays.
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "tlmp/abstraction/svg.hpp"
#include "tlmp/abstraction/triangulation.hpp"

namespace tlmp::python {

namespace ab = tlmp::abstraction;

py::array_t<double> points_array(const std::vector<ab::Point>& points) {
  py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
  auto view = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i) {
    view(static_cast<py::ssize_t>(i), 0) = points[i].x();
    view(static_cast<py::ssize_t>(i), 1) = points[i].y();
  }
  return out;
}

const ab::Workspace& workspace_arg(py::handle world) {
  if (py::isinstance<World>(world)) return py::cast<const World&>(world).workspace;
  if (py::isinstance<Triangulation>(world)) return py::cast<const Triangulation&>(world).scene->world;
  throw UsageError("expected a tlmp.World or tlmp.Triangulation");
}

planning::MeshOverrides mesh_arg(std::optional<double> max_area, std::optional<double> max_edge,
                                 std::optional<double> min_angle) {
  return planning::MeshOverrides{max_area, max_edge, min_angle};
}

std::shared_ptr<const planning::Scene> scene_arg(py::handle world, const planning::MeshOverrides& mesh) {
  if (py::isinstance<Triangulation>(world)) {
    if (mesh.max_area || mesh.max_edge || mesh.min_angle) {
      throw UsageError("mesh options apply to a tlmp.World, not to a tlmp.Triangulation (already made)");
    }
    return py::cast<const Triangulation&>(world).scene;
  }
  if (!py::isinstance<World>(world)) throw UsageError("expected a tlmp.World or tlmp.Triangulation");
  const World& w = py::cast<const World&>(world);
  py::gil_scoped_release release;
  return std::make_shared<const planning::Scene>(planning::make_scene(w.workspace, mesh, w.source));
}

namespace {

py::object json_module() { return py::module_::import("json"); }

py::object optional_point(const std::optional<ab::Point>& p) {
  if (!p) return py::none();
  return py::make_tuple(p->x(), p->y());
}

std::string svg_of(const Triangulation& t, const std::optional<std::string>& path, double width,
                   bool triangle_ids, bool region_names) {
  ab::SvgOptions options;
  options.width_px = width;
  options.triangle_ids = triangle_ids;
  options.region_names = region_names;
  std::string svg = ab::draw_svg(t.scene->world, &t.scene->triangulation, options);
  if (path) {
    std::ofstream out(*path);
    if (out) out << svg;
    if (!out) throw UsageError(*path + ": cannot write the SVG file");
  }
  return svg;
}

}  // namespace

void bind_abstraction(py::module_& m) {
  py::class_<World>(m, "World", R"doc(
A workspace (Sec. II): boundary, holes, regions of interest (the atomic propositions), an
initial point and mesh options, validated as the command line validates world files.)doc")
      .def_static(
          "load",
          [](const std::string& path) {
            return World{ab::load_world(path), path};
          },
          py::arg("path"), "Reads a world file (docs/worlds.md); raises tlmp.WorldError naming the field.")
      .def_static(
          "from_dict",
          [](py::handle d, const std::string& source) {
            const std::string text = py::cast<std::string>(json_module().attr("dumps")(d));
            return World{ab::parse_world(text, source), source};
          },
          py::arg("d"), py::arg("source") = "world",
          "A world from a dict in the world-file format; `source` names it in messages.")
      .def("to_dict", [](const World& w) { return json_module().attr("loads")(ab::world_to_json(w.workspace)); },
           "The world in the world-file format, which from_dict reads back to the same world.")
      .def("to_json", [](const World& w) { return ab::world_to_json(w.workspace); }, "The world file's text.")
      .def_property_readonly("name", [](const World& w) { return w.workspace.name; })
      .def_property_readonly("source", [](const World& w) { return w.source; },
                             "How messages name the world (its file, or from_dict's source).")
      .def_property_readonly(
          "regions",
          [](const World& w) {
            std::vector<std::string> names;
            for (const ab::Region& r : w.workspace.regions) names.push_back(r.name);
            return names;
          },
          "The region names, in file order.")
      .def_property_readonly("initial", [](const World& w) { return optional_point(w.workspace.initial); },
                             "The initial point (x, y), or None.")
      .def_property_readonly("boundary", [](const World& w) { return points_array(w.workspace.boundary); },
                             "The boundary polygon, (N, 2), counter-clockwise.")
      .def_property_readonly("disjoint_regions", [](const World& w) { return w.workspace.disjoint_regions; })
      .def(
          "triangulate",
          [](py::handle self, std::optional<double> max_area, std::optional<double> max_edge,
             std::optional<double> min_angle) {
            return Triangulation{scene_arg(self, mesh_arg(max_area, max_edge, min_angle))};
          },
          py::kw_only(), py::arg("max_area") = py::none(), py::arg("max_edge") = py::none(),
          py::arg("min_angle") = py::none(),
          "The constrained Delaunay triangulation (Sec. III) under the world's mesh options, "
          "each keyword given replacing the world's own value (as --max-area etc. do).")
      .def("__repr__", [](const World& w) {
        return "<tlmp.World " + w.source + ": " + std::to_string(w.workspace.regions.size()) + " regions>";
      });

  py::class_<Triangulation>(m, "Triangulation", R"doc(
The triangulation Δ of a world (Sec. III): triangles are the equivalence classes q = T(x) of
the FTS; plan() and simulate() accept it in place of the world to share one triangulation.)doc")
      .def_property_readonly("vertices", [](const Triangulation& t) { return points_array(t.scene->triangulation.vertices()); },
                             "Vertex coordinates, numpy (N, 2) float64.")
      .def_property_readonly(
          "triangles",
          [](const Triangulation& t) {
            const auto& triangles = t.scene->triangulation.triangles();
            py::array_t<std::uint32_t> out({static_cast<py::ssize_t>(triangles.size()), py::ssize_t{3}});
            auto view = out.mutable_unchecked<2>();
            for (std::size_t i = 0; i < triangles.size(); ++i) {
              for (int k = 0; k < 3; ++k) view(static_cast<py::ssize_t>(i), k) = triangles[i].vertex[k];
            }
            return out;
          },
          "Vertex indices of each triangle (counter-clockwise), numpy (M, 3) uint32.")
      .def_property_readonly(
          "neighbours",
          [](const Triangulation& t) {
            const auto& triangles = t.scene->triangulation.triangles();
            py::array_t<std::int64_t> out({static_cast<py::ssize_t>(triangles.size()), py::ssize_t{3}});
            auto view = out.mutable_unchecked<2>();
            for (std::size_t i = 0; i < triangles.size(); ++i) {
              for (int k = 0; k < 3; ++k) {
                const auto& n = triangles[i].neighbour[k];
                view(static_cast<py::ssize_t>(i), k) = n ? static_cast<std::int64_t>(n->value()) : -1;
              }
            }
            return out;
          },
          "The triangle across edge k (opposite vertex k), or -1 at a wall; numpy (M, 3) int64.")
      .def_property_readonly(
          "centroids",
          [](const Triangulation& t) {
            std::vector<ab::Point> c;
            for (const ab::Triangle& tri : t.scene->triangulation.triangles()) c.push_back(tri.centroid);
            return points_array(c);
          },
          "numpy (M, 2) float64.")
      .def_property_readonly(
          "labels",
          [](const Triangulation& t) {
            const ab::Triangulation& tr = t.scene->triangulation;
            std::vector<std::vector<std::string>> out;
            out.reserve(tr.num_triangles());
            for (std::size_t i = 0; i < tr.num_triangles(); ++i) {
              out.push_back(tr.label_names(ab::TriangleId(static_cast<std::uint32_t>(i))));
            }
            return out;
          },
          "The region names of each triangle (its observation h(q)).")
      .def_property_readonly("num_triangles", [](const Triangulation& t) { return t.scene->triangulation.num_triangles(); })
      .def_property_readonly("area", [](const Triangulation& t) { return t.scene->triangulation.area(); })
      .def_property_readonly("world", [](const Triangulation& t) { return World{t.scene->world, t.scene->label}; },
                             "The world (a copy).")
      .def(
          "locate",
          [](const Triangulation& t, double x, double y) -> py::object {
            const ab::Location where = t.scene->triangulation.locate(ab::Point(x, y));
            if (!where.triangle) return py::none();
            return py::int_(where.triangle->value());
          },
          py::arg("x"), py::arg("y"),
          "The triangle containing (x, y) (the smallest id on a shared edge), or None outside.")
      .def("to_svg", &svg_of, py::arg("path") = py::none(), py::kw_only(), py::arg("width") = 900.0,
           py::arg("triangle_ids") = false, py::arg("region_names") = true,
           "The world and its triangles as SVG text, also written to `path` when given.")
      .def("__len__", [](const Triangulation& t) { return t.scene->triangulation.num_triangles(); })
      .def("__repr__", [](const Triangulation& t) {
        return "<tlmp.Triangulation " + std::to_string(t.scene->triangulation.num_triangles()) + " triangles>";
      });
}

}  // namespace tlmp::python
