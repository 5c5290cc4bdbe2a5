// `tlmp triangulate`: a world's triangulation and finite transition system, as a summary or as
// JSON, optionally drawn as SVG.
#include "triangulate_command.hpp"

#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "common.hpp"
#include "planning_options.hpp"
#include "tlmp/abstraction/fts.hpp"
#include "tlmp/abstraction/svg.hpp"
#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/abstraction/workspace.hpp"

namespace tlmp::cli {

namespace {

using nlohmann::json;
namespace ab = tlmp::abstraction;

struct TriangulateOptions {
  std::string world;
  planning::MeshOverrides mesh;
  std::string svg;
  bool ids = false;
  bool json = false;
};

json mesh_json(const ab::MeshOptions& mesh) {
  json j = {{"min_angle", mesh.min_angle}};
  j["max_area"] = mesh.max_area ? json(*mesh.max_area) : json(nullptr);
  j["max_edge"] = mesh.max_edge ? json(*mesh.max_edge) : json(nullptr);
  return j;
}

/// Triangles per region (a triangle in two overlapping regions counts for both).
std::map<std::string, std::size_t> region_counts(const ab::Triangulation& t) {
  std::map<std::string, std::size_t> counts;
  for (const std::string& name : t.region_names()) counts[name] = 0;
  for (const ab::Triangle& tri : t.triangles()) {
    for (std::uint32_t r : t.label_sets()[tri.label]) ++counts[t.region_names()[r]];
  }
  return counts;
}

void write_svg(const std::string& file, const ab::Workspace& w, const ab::Triangulation& t, bool ids) {
  ab::SvgOptions svg;
  svg.triangle_ids = ids;
  std::ofstream out(file);
  if (out) out << ab::draw_svg(w, &t, svg);
  if (!out) throw UsageError(file + ": cannot write the SVG file");
}

void print_summary(const ab::Workspace& w, const ab::Triangulation& t, const ab::Fts& fts,
                   const ab::MeshOptions& mesh, const ab::TriangulationStats& stats,
                   const std::string& svg) {
  std::cout << "world:       " << w.name << '\n'
            << "triangles:   " << t.num_triangles() << " (" << t.vertices().size() << " vertices, "
            << fts.num_edges() / 2 << " shared edges)\n"
            << "regions:     ";
  const char* separator = "";
  for (const auto& [name, count] : region_counts(t)) {
    std::cout << separator << name << " (" << count << ")";
    separator = ", ";
  }
  if (t.region_names().empty()) std::cout << "none";
  std::cout << (t.disjoint_regions() ? "" : "  (overlapping)") << '\n'
            << "components:  " << fts.num_components() << '\n';
  if (w.initial) std::cout << "initial:     triangle " << fts.initial_states().front() << '\n';
  std::vector<std::string> bounds;
  if (mesh.max_area) bounds.push_back("max_area " + number_text(*mesh.max_area));
  if (mesh.max_edge) bounds.push_back("max_edge " + number_text(*mesh.max_edge));
  if (mesh.min_angle > 0) bounds.push_back("min_angle " + number_text(mesh.min_angle));
  std::cout << "mesh:        ";
  if (bounds.empty()) std::cout << "unrefined";
  for (std::size_t i = 0; i < bounds.size(); ++i) std::cout << (i ? ", " : "") << bounds[i];
  std::ostringstream time;
  time << std::fixed << std::setprecision(3) << stats.seconds_total << " s (CGAL "
       << std::setprecision(0) << (stats.seconds_total > 0 ? 100 * stats.seconds_cgal / stats.seconds_total : 0)
       << "%)";
  std::cout << "\ntime:        " << time.str() << '\n';
  if (!svg.empty()) std::cout << "svg:         " << svg << '\n';
}

int run_triangulate(const TriangulateOptions& options) {
  const std::shared_ptr<const planning::Scene> scene = load_scene(options.world, options.mesh);
  const ab::Workspace& w = scene->world;
  const ab::MeshOptions& mesh = scene->mesh;
  const ab::TriangulationStats& stats = scene->stats;
  const ab::Triangulation* t = &scene->triangulation;
  const ab::Fts fts(*t, w.initial);
  if (fts.num_components() > 1) {
    std::cerr << "tlmp: warning: " << options.world << ": the free space has " << fts.num_components()
              << " connected components; no path leaves the component it starts in\n";
  }
  if (!options.svg.empty()) write_svg(options.svg, w, *t, options.ids);
  if (!options.json) {
    print_summary(w, *t, fts, mesh, stats, options.svg);
    return kSuccess;
  }
  json regions = json::object();
  for (const auto& [name, count] : region_counts(*t)) regions[name] = count;
  json j = {{"world", w.name},
            {"triangles", t->num_triangles()},
            {"vertices", t->vertices().size()},
            {"fts_edges", fts.num_edges()},
            {"regions", regions},
            {"label_sets", t->label_sets().size()},
            {"components", fts.num_components()},
            {"disjoint_regions", t->disjoint_regions()},
            {"area", t->area()},
            {"mesh", mesh_json(mesh)},
            {"seconds", stats.seconds_total},
            {"seconds_cgal", stats.seconds_cgal}};
  j["initial_triangle"] = w.initial ? json(fts.initial_states().front().value()) : json(nullptr);
  if (!options.svg.empty()) j["svg"] = options.svg;
  print_json(j);
  return kSuccess;
}

}  // namespace

void register_triangulate_command(CLI::App& app, int& status) {
  auto options = std::make_shared<TriangulateOptions>();
  CLI::App* command = app.add_subcommand("triangulate", "triangulate a world into its transition system");
  command->footer(wrapped("The triangulation of the free space that respects every region, and its FTS (Definition 2)."));
  command->add_option("WORLD", options->world, "world file (JSON)")->required();
  add_mesh_options(*command, options->mesh);
  command->add_option("--svg", options->svg, "draw the world and its triangles to FILE");
  command->add_flag("--ids", options->ids, "write the triangle ids in the SVG");
  command->add_flag("--json", options->json,
                    "print one JSON object: triangles, vertices, fts_edges (transitions, both "
                    "directions), regions (name: triangles), components, disjoint_regions, seconds");
  command->callback([options, &status] { status = run_triangulate(*options); });
}

}  // namespace tlmp::cli
