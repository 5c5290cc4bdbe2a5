// Triangulation and FTS construction at 10^3 … 10^6 triangles: wall time of triangulate and its
// CGAL share (insertion, refinement), FTS construction time, CPU time of both, peak memory. Each size runs in a child process so that its peak resident set (VmHWM) is its own.
//
//   bench_triangulate [--quick] [--csv FILE] [N ...]   (default: 1000 10000 100000 1000000)
//                     [--obstacles K ... [--obstacles-csv FILE]]
//
// Prints a table; --csv also writes one CSV row per size for experiments/run-all and plot.
// --obstacles adds the obstacles axis: the worlds of `make_world --seed 3 --obstacles K --size
// K/10 K/10` (the generator beside this program, experiments/make_world), loaded and
// triangulated without refinement, one child process each.
//
// The world: a 100 × 80 room with six obstacles and five regions (two overlapping, one
// crossing an obstacle, one crossing the boundary), refined by max_area (and a 20° minimum
// angle) to about N triangles. Build in Release (cmake --preset release).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "tlmp/abstraction/fts.hpp"
#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/abstraction/workspace.hpp"

#include "csv.hpp"

namespace {

using namespace tlmp::abstraction;
using tlmp::bench::csv_number;
using tlmp::bench::CsvFile;

constexpr std::string_view kUsage = R"(usage: bench_triangulate [options] [N ...]
  N ...        target triangle counts (default: 1000 10000 100000 1000000)
  --quick      the sizes 1000 and 10000 only (CI smoke), unless sizes are given
  --csv FILE   also write one CSV row per size:
               nominal,triangles,seconds_total,seconds_cgal,seconds_fts,peak_mb
  --obstacles K ...    also the worlds of make_world --seed 3 --obstacles K --size K/10 K/10
                       (the counts follow the option up to the next option)
  --obstacles-csv FILE one CSV row per obstacle count:
                       obstacles,triangles,seconds_total,seconds_cgal,seconds_fts,peak_mb
  --help       this text
)";

constexpr std::array kQuickTargets = {1e3, 1e4};

struct Options {
  std::vector<double> targets;
  std::optional<std::string> csv;
  std::vector<std::size_t> obstacles;
  std::optional<std::string> obstacles_csv;
};

Options parse_options(int argc, char** argv) {
  Options o;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--obstacles") {
      for (; i + 1 < argc && argv[i + 1][0] != '-'; ++i) {
        const std::string_view count = argv[i + 1];
        std::size_t k = 0;
        const auto [end, error] = std::from_chars(count.data(), count.data() + count.size(), k);
        if (error != std::errc() || end != count.data() + count.size() || k < 10)
          throw std::invalid_argument("--obstacles: not a count of at least 10: " + std::string(count));
        o.obstacles.push_back(k);
      }
      if (o.obstacles.empty()) throw std::invalid_argument("--obstacles needs at least one count");
      continue;
    }
    if (arg == "--obstacles-csv") {
      if (i + 1 >= argc) throw std::invalid_argument("--obstacles-csv needs a value");
      o.obstacles_csv = argv[++i];
      continue;
    }
    if (arg == "--help") {
      std::fputs(kUsage.data(), stdout);
      std::exit(0);
    } else if (arg == "--quick") {
      quick = true;
    } else if (arg == "--csv") {
      if (i + 1 >= argc) throw std::invalid_argument("--csv needs a value");
      o.csv = argv[++i];
    } else {
      double target = 0;
      const auto [end, error] = std::from_chars(arg.data(), arg.data() + arg.size(), target);
      if (error != std::errc() || end != arg.data() + arg.size() || !(target >= 1))
        throw std::invalid_argument("not an option nor a triangle count of at least 1: " + std::string(arg));
      o.targets.push_back(target);
    }
  }
  if (o.targets.empty()) {
    if (quick) o.targets.assign(kQuickTargets.begin(), kQuickTargets.end());
    else o.targets = {1e3, 1e4, 1e5, 1e6};
  }
  return o;
}

Polygon rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

Region region(const std::string& name, Polygon polygon) {
  Region r;
  r.name = name;
  r.polygon = std::move(polygon);
  return r;
}

/// Built by hand (obstacles disjoint and inside the boundary, so the free space is known):
/// the benchmark measures triangulation, not the world loader.
Workspace bench_world() {
  Workspace w;
  w.name = "bench";
  w.boundary = rect(0, 0, 100, 80);
  w.holes = {rect(10, 10, 25, 20), rect(40, 5, 45, 50), rect(60, 30, 80, 35),
             rect(20, 50, 30, 70), rect(70, 55, 90, 60), rect(85, 10, 95, 20)};
  PolygonWithHoles piece{w.boundary, {}};
  for (Polygon h : w.holes) {
    std::reverse(h.begin(), h.end());
    piece.holes.push_back(h);
  }
  w.free_space = {piece};
  w.regions = {region("home", rect(2, 2, 8, 8)),
               region("a", {{50, 60}, {65, 62}, {58, 75}}),
               region("b", rect(55, 65, 70, 78)),
               region("door", rect(35, 20, 50, 25)),
               region("east", {{95, 40}, {105, 45}, {95, 50}})};
  return w;
}

double cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

double peak_mib() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // kB
  }
  return -1;
}

struct Row {
  double max_area = 0;
  std::size_t triangles = 0, vertices = 0, fts_edges = 0;
  double seconds_triangulate = 0, seconds_cgal = 0, seconds_fts = 0, cpu = 0, peak = 0;
};

Row run_size(double max_area) {
  const Workspace w = bench_world();
  MeshOptions options;
  options.max_area = max_area;
  options.min_angle = 20;
  TriangulationStats stats;
  const double cpu_start = cpu_seconds();
  const Triangulation t = triangulate(w, options, &stats);
  const auto start = std::chrono::steady_clock::now();
  const Fts fts(t, Point(5, 5));
  const double fts_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return {max_area, t.num_triangles(), t.vertices().size(), fts.num_edges(), stats.seconds_total,
          stats.seconds_cgal, fts_seconds, cpu_seconds() - cpu_start, peak_mib()};
}

/// The world of make_world --seed 3 --obstacles K --size K/10 K/10, written by the generator
/// next to this program (experiments/make_world), triangulated as its file says (no
/// refinement). The FTS starts at the world's initial point.
Row run_obstacles(std::size_t obstacles) {
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  const std::filesystem::path generator =
      std::filesystem::path(self).parent_path().parent_path() / "make_world" / "make_world";
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("bench_triangulate_" + std::to_string(getpid()) + ".json");
  const std::string side = std::to_string(static_cast<double>(obstacles) / 10);
  const std::string command = generator.string() + " --seed 3 --obstacles " + std::to_string(obstacles) +
                              " --size " + side + " " + side + " --out " + file.string() + " 2>/dev/null";
  if (std::system(command.c_str()) != 0) throw std::runtime_error("make_world failed: " + command);
  const Workspace w = load_world(file);
  std::filesystem::remove(file);
  TriangulationStats stats;
  const double cpu_start = cpu_seconds();
  const Triangulation t = triangulate(w, w.mesh, &stats);
  const auto start = std::chrono::steady_clock::now();
  if (!w.initial) throw std::runtime_error("make_world wrote no initial point");
  const Fts fts(t, *w.initial);
  const double fts_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return {0, t.num_triangles(), t.vertices().size(), fts.num_edges(), stats.seconds_total,
          stats.seconds_cgal, fts_seconds, cpu_seconds() - cpu_start, peak_mib()};
}

/// Runs one size in a child process and reads its row back through a pipe.
template <class Run>
Row run_isolated(Run run) {
  int fd[2];
  if (pipe(fd) != 0) std::exit(1);
  const pid_t child = fork();
  if (child == 0) {
    close(fd[0]);
    // The child leaves by _exit only: the parent's buffered output is not the child's to flush.
    try {
      const Row row = run();
      if (write(fd[1], &row, sizeof row) != static_cast<ssize_t>(sizeof row)) _exit(1);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_triangulate: %s\n", e.what());
      _exit(1);
    }
    _exit(0);
  }
  close(fd[1]);
  Row row;
  const bool ok = read(fd[0], &row, sizeof row) == static_cast<ssize_t>(sizeof row);
  close(fd[0]);
  int status = 0;
  waitpid(child, &status, 0);
  if (!ok || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "bench_triangulate: a run failed\n");
    std::exit(1);
  }
  return row;
}

}  // namespace

int main(int argc, char** argv) try {
  const Options options = parse_options(argc, argv);
  std::optional<CsvFile> csv = tlmp::bench::open_csv(
      options.csv, {"nominal", "triangles", "seconds_total", "seconds_cgal", "seconds_fts", "peak_mb"});

  // Calibration: the number of triangles is about free area / (k · max_area); k from a small run.
  const double free_area = 100 * 80 - (15 * 10 + 5 * 45 + 20 * 5 + 10 * 20 + 20 * 5 + 10 * 10);
  const Row probe = run_isolated([&] { return run_size(free_area / 2000); });
  double k = free_area / (static_cast<double>(probe.triangles) * probe.max_area);

  std::printf("%10s %10s %10s %10s %10s %9s %7s %8s %9s %9s\n", "target", "max_area", "triangles",
              "vertices", "fts_edges", "wall_s", "cgal%", "fts_s", "cpu_s", "peak_MiB");
  for (double target : options.targets) {
    Row r = run_isolated([&] { return run_size(free_area / (k * target)); });
    // The count is not quite proportional to 1/max_area (the band along the constraints): one
    // correction brings it within a few percent of the target.
    k *= target / static_cast<double>(r.triangles);
    if (std::abs(static_cast<double>(r.triangles) / target - 1) > 0.03) r = run_isolated([&] { return run_size(free_area / (k * target)); });
    std::printf("%10.0f %10.4g %10zu %10zu %10zu %9.3f %6.1f%% %8.3f %9.3f %9.1f\n", target, r.max_area,
                r.triangles, r.vertices, r.fts_edges, r.seconds_triangulate,
                100 * r.seconds_cgal / r.seconds_triangulate, r.seconds_fts, r.cpu, r.peak);
    std::fflush(stdout);
    if (csv) {
      csv->row({csv_number(target), std::to_string(r.triangles), csv_number(r.seconds_triangulate),
                csv_number(r.seconds_cgal), csv_number(r.seconds_fts), r.peak < 0 ? "" : csv_number(r.peak)});
    }
  }
  if (!options.obstacles.empty()) {
    std::optional<CsvFile> obstacles_csv = tlmp::bench::open_csv(
        options.obstacles_csv, {"obstacles", "triangles", "seconds_total", "seconds_cgal", "seconds_fts", "peak_mb"});
    std::printf("\nmake_world --seed 3 --obstacles K --size K/10 K/10, no refinement:\n\n");
    std::printf("%10s %10s %10s %10s %9s %7s %8s %9s %9s\n", "obstacles", "triangles", "vertices", "fts_edges",
                "wall_s", "cgal%", "fts_s", "cpu_s", "peak_MiB");
    for (const std::size_t k : options.obstacles) {
      const Row r = run_isolated([&] { return run_obstacles(k); });
      std::printf("%10zu %10zu %10zu %10zu %9.3f %6.1f%% %8.3f %9.3f %9.1f\n", k, r.triangles, r.vertices,
                  r.fts_edges, r.seconds_triangulate, 100 * r.seconds_cgal / r.seconds_triangulate, r.seconds_fts,
                  r.cpu, r.peak);
      std::fflush(stdout);
      if (obstacles_csv) {
        obstacles_csv->row({std::to_string(k), std::to_string(r.triangles), csv_number(r.seconds_triangulate),
                            csv_number(r.seconds_cgal), csv_number(r.seconds_fts), r.peak < 0 ? "" : csv_number(r.peak)});
      }
    }
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_triangulate: error: %s\n", e.what());
  return 2;
}
