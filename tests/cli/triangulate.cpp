// `tlmp triangulate` against the real binary: JSON and summary output, mesh options, the
// disconnected-free-space warning, SVG output, and exit status 2 with `tlmp: error: …` for bad
// worlds, bad options and unwritable SVG paths.
#include <catch2/catch.hpp>
#include "support/run_tlmp.hpp"
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using cli_test::Run;
using cli_test::tlmp;
using cli_test::write_file;
using cli_test::scratch_dir;
using cli_test::slurp;

const std::string kRoom = R"({
  "name": "room",
  "boundary": [[0,0],[10,0],[10,8],[0,8]],
  "holes": [[[2,2],[4,2],[4,4],[2,4]]],
  "regions": [{"name": "area1", "polygon": [[0.5,0.5],[1.5,0.5],[1.5,1.5],[0.5,1.5]]},
              {"name": "area2", "halfplanes": [[1,0,-9],[-1,0,8],[0,1,-7],[0,-1,6]]}],
  "initial": [5.0, 1.0],
  "mesh": {"max_area": 0.5, "min_angle": 20}
})";

const std::string kSplit = R"({
  "name": "split",
  "boundary": [[0,0],[10,0],[10,4],[0,4]],
  "holes": [[[4,-1],[6,-1],[6,5],[4,5]]],
  "regions": [{"name": "left", "polygon": [[1,1],[2,1],[2,2],[1,2]]},
              {"name": "right", "polygon": [[7,1],[9,1],[9,3],[7,3]]}]
})";

const std::string kOverlap = R"({
  "name": "overlap",
  "boundary": [[0,0],[8,0],[8,8],[0,8]],
  "regions": [{"name": "a", "polygon": [[1,1],[5,1],[5,5],[1,5]]},
              {"name": "b", "polygon": [[3,3],[7,3],[7,7],[3,7]]}]
})";

json triangulate_json(const std::vector<std::string>& args) {
  std::vector<std::string> all = {"triangulate", "--json"};
  all.insert(all.end(), args.begin(), args.end());
  const Run r = tlmp(all);
  INFO(r.err);
  REQUIRE(r.status == 0);
  return json::parse(r.out);
}

}  // namespace

TEST_CASE("JSON output reports the triangulation and the FTS") {
  const json j = triangulate_json({write_file("room.json", kRoom).string()});
  CHECK(j["world"] == "room");
  const auto triangles = j["triangles"].get<std::size_t>();
  CHECK(triangles > 20);
  CHECK(j["vertices"].get<std::size_t>() > 10);
  // Interior edges: (3 T − boundary edges) / 2 shared edges, each two transitions.
  CHECK(j["fts_edges"].get<std::size_t>() % 2 == 0);
  CHECK(j["fts_edges"].get<std::size_t>() < 3 * triangles);
  CHECK(j["fts_edges"].get<std::size_t>() > 2 * triangles);
  CHECK(j["regions"]["area1"].get<int>() > 0);
  CHECK(j["regions"]["area2"].get<int>() > 0);
  CHECK(j["components"] == 1);
  CHECK(j["disjoint_regions"] == true);
  CHECK(j["area"].get<double>() == Approx(80 - 4));
  CHECK(j["mesh"]["max_area"] == 0.5);
  CHECK(j["mesh"]["min_angle"] == 20);
  CHECK(j["initial_triangle"].is_number_integer());
  CHECK(j["seconds"].get<double>() >= j["seconds_cgal"].get<double>());
}

TEST_CASE("command-line mesh options override the world's") {
  const std::string room = write_file("room.json", kRoom).string();
  const auto coarse = triangulate_json({room, "--max-area", "4"})["triangles"].get<std::size_t>();
  const auto fine = triangulate_json({room, "--max-area", "0.1"})["triangles"].get<std::size_t>();
  const auto world = triangulate_json({room})["triangles"].get<std::size_t>();
  CHECK(coarse < world);
  CHECK(world < fine);
  CHECK(fine >= 76 / 0.1);
  const json edge = triangulate_json({room, "--max-edge", "0.3", "--min-angle", "25"});
  CHECK(edge["mesh"]["max_edge"] == 0.3);
  CHECK(edge["mesh"]["min_angle"] == 25);
  CHECK(edge["triangles"].get<std::size_t>() > fine);
}

TEST_CASE("the summary names the counts") {
  const Run r = tlmp({"triangulate", write_file("room.json", kRoom).string()});
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("triangles:") && Catch::Contains("area1") && Catch::Contains("components:  1"));
  CHECK(r.err.empty());
}

TEST_CASE("a disconnected free space is a warning, not an error") {
  const Run r = tlmp({"triangulate", "--json", write_file("split.json", kSplit).string()});
  CHECK(r.status == 0);
  CHECK(json::parse(r.out)["components"] == 2);
  CHECK_THAT(r.err, Catch::StartsWith("tlmp: warning: ") && Catch::Contains("2 connected components"));
}

TEST_CASE("overlapping regions are reported") {
  const json j = triangulate_json({write_file("overlap.json", kOverlap).string()});
  CHECK(j["disjoint_regions"] == false);
  CHECK(j["label_sets"] == 4);  // {}, {a}, {b}, {a, b}
}

TEST_CASE("an SVG file of the triangulation, with triangle ids on request") {
  const std::string svg = (scratch_dir() / "room.svg").string();
  const Run r = tlmp({"triangulate", "--json", "--ids", "--svg", svg, write_file("room.json", kRoom).string()});
  REQUIRE(r.status == 0);
  const auto triangles = json::parse(r.out)["triangles"].get<std::size_t>();
  const std::string text = slurp(svg);
  CHECK_THAT(text, Catch::StartsWith("<?xml") && Catch::Contains("<svg") && Catch::EndsWith("</svg>\n"));
  std::size_t paths = 0;
  for (std::size_t at = text.find("class=\"triangle\""); at != std::string::npos; at = text.find("class=\"triangle\"", at + 1)) ++paths;
  CHECK(paths == triangles);
  CHECK_THAT(text, Catch::Contains(">area1</text>") && Catch::Contains(">0</text>"));
}

TEST_CASE("bad input exits 2 with tlmp: error") {
  const std::string room = write_file("room.json", kRoom).string();
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"triangulate"}, "WORLD"},
      {{"triangulate", (scratch_dir() / "missing.json").string()}, "missing.json"},
      {{"triangulate", write_file("syntax.json", "{\"boundary\": [[0,0],").string()}, "syntax.json:"},
      {{"triangulate", write_file("unknown.json", R"({"boundary": [[0,0],[1,0],[0,1]], "colour": 3})").string()}, "colour"},
      {{"triangulate", room, "--max-area", "-1"}, "max_area"},
      {{"triangulate", room, "--max-area", "lots"}, "--max-area"},
      {{"triangulate", room, "--min-angle", "40"}, "min_angle"},
      {{"triangulate", room, "--svg", "/nonexistent-dir/x/room.svg"}, "room.svg"},
  };
  for (const Case& c : cases) {
    const Run r = tlmp(c.args);
    INFO(c.args.back() << ": " << r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::StartsWith("tlmp: error: ") && Catch::Contains(c.message));
    CHECK(r.out.empty());
  }
}

TEST_CASE("help") {
  const Run r = tlmp({"triangulate", "--help"});
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("--max-area") && Catch::Contains("--svg"));
}

TEST_CASE("the example worlds triangulate") {
  for (const char* name : {"example1.json", "office.json"}) {
    const fs::path world = fs::path(TLMP_WORLDS_DIR) / name;
    if (!fs::exists(world)) continue;  // written in the same issue as this test
    const json j = triangulate_json({world.string()});
    INFO(name);
    CHECK(j["components"] == 1);
    CHECK(j["triangles"].get<std::size_t>() > 0);
  }
  const fs::path example1 = fs::path(TLMP_WORLDS_DIR) / "example1.json";
  if (fs::exists(example1)) {
    // The paper's Example 1 has 98 triangles; the world's mesh field is tuned to come close.
    const auto triangles = triangulate_json({example1.string()})["triangles"].get<std::size_t>();
    CHECK(triangles >= 80);
    CHECK(triangles <= 130);
  }
}
