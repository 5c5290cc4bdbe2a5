// make_world: a seeded generator of random-obstacle worlds for scaling studies (docs/worlds.md).
//
// The world is a W × H rectangle with K square regions area1…areaK, an initial point and N
// convex obstacles (holes) with a margin between any two of them and to the regions, the
// initial point and the boundary, so that the free space is connected (a rectangle minus
// disjoint convex sets in its interior) and every region lies wholly in it. With --corridors
// the obstacles are instead a grid of rectangular blocks separated by narrow corridors (many
// small triangles), those near a region or the initial point left out. The same seed gives
// the same file on every platform (the random numbers are drawn from std::mt19937_64 by hand,
// not through the implementation-defined standard distributions). The world is validated with
// make_workspace before it is written.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "tlmp/abstraction/workspace.hpp"

namespace {

using tlmp::abstraction::Point;
using tlmp::abstraction::Polygon;
using tlmp::abstraction::Region;
using tlmp::abstraction::Workspace;

constexpr std::string_view kUsage = R"(usage: make_world [options]
  --seed S          random seed (default 1)
  --obstacles N     number of convex obstacles (default 20)
  --size W H        the boundary is the rectangle [0, W] x [0, H] (default 10 8)
  --regions K       number of square regions area1..areaK (default 4)
  --fill F          fraction of the area covered by obstacles, 0 < F <= 0.5 (default 0.2)
  --corridors       obstacles: a grid of rectangular blocks 1-2.5 wide with corridors 0.5-1
                    wide between them and the walls (--obstacles and --fill unused)
  --max-area A      write "mesh": {"max_area": A} (about 1.25 x free area / A triangles)
  --min-angle D     write "mesh": {"min_angle": D} (0 <= D <= 20.7)
  --name NAME       the world's name (default random)
  --out FILE        write the world there (default: standard output)
  --help            this text
)";

struct Options {
  std::uint64_t seed = 1;
  std::size_t obstacles = 20;
  double width = 10;
  double height = 8;
  std::size_t regions = 4;
  double fill = 0.2;
  bool corridors = false;
  std::optional<double> max_area;
  std::optional<double> min_angle;
  std::string name = "random";
  std::string out;
};

/// Bad command line: the message is printed after `make_world: error: `.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <class T>
T parse_number(std::string_view flag, std::string_view text) {
  T value{};
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size())
    throw UsageError(std::string(flag) + ": not a number: " + std::string(text));
  return value;
}

Options parse_options(int argc, char** argv) {
  Options o;
  std::vector<std::string_view> args(argv + 1, argv + argc);
  std::size_t i = 0;
  auto next = [&](std::string_view flag) {
    if (i + 1 >= args.size()) throw UsageError(std::string(flag) + " needs a value");
    return args[++i];
  };
  for (; i < args.size(); ++i) {
    const std::string_view flag = args[i];
    if (flag == "--help") {
      std::cout << kUsage;
      std::exit(0);
    } else if (flag == "--seed") {
      o.seed = parse_number<std::uint64_t>(flag, next(flag));
    } else if (flag == "--obstacles") {
      o.obstacles = parse_number<std::size_t>(flag, next(flag));
    } else if (flag == "--size") {
      o.width = parse_number<double>(flag, next(flag));
      o.height = parse_number<double>(flag, next(flag));
    } else if (flag == "--regions") {
      o.regions = parse_number<std::size_t>(flag, next(flag));
    } else if (flag == "--fill") {
      o.fill = parse_number<double>(flag, next(flag));
    } else if (flag == "--corridors") {
      o.corridors = true;
    } else if (flag == "--max-area") {
      o.max_area = parse_number<double>(flag, next(flag));
    } else if (flag == "--min-angle") {
      o.min_angle = parse_number<double>(flag, next(flag));
    } else if (flag == "--name") {
      o.name = std::string(next(flag));
    } else if (flag == "--out") {
      o.out = std::string(next(flag));
    } else {
      throw UsageError("unknown option " + std::string(flag) + " (see --help)");
    }
  }
  if (!(o.width > 0 && o.height > 0 && o.width <= 1e6 && o.height <= 1e6))
    throw UsageError("--size: W and H must be in (0, 1e6]");
  if (!(o.fill > 0 && o.fill <= 0.5)) throw UsageError("--fill: must be in (0, 0.5]");
  return o;
}

/// Uniform in [0, 1) from the top 53 bits, identical on every platform.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(uniform() * static_cast<double>(n)); }

 private:
  std::mt19937_64 engine_;
};

/// Coordinates on a 10^-6 grid, so that the file holds exactly what was validated. Margins
/// between shapes are far wider than this rounding.
double round6(double x) { return std::round(x * 1e6) / 1e6; }

struct Disc {
  Point centre;
  double radius;
};

/// A uniform grid of discs for the clearance tests of the obstacle placement (O(1) per test).
class DiscGrid {
 public:
  DiscGrid(double cell, double max_radius) : cell_(cell), max_radius_(max_radius) {}

  bool clear(const Disc& d, double gap) const {
    const double reach = d.radius + max_radius_ + gap;
    const auto [i0, j0] = cell_of({d.centre.x() - reach, d.centre.y() - reach});
    const auto [i1, j1] = cell_of({d.centre.x() + reach, d.centre.y() + reach});
    for (std::int64_t i = i0; i <= i1; ++i) {
      for (std::int64_t j = j0; j <= j1; ++j) {
        const auto it = cells_.find(key(i, j));
        if (it == cells_.end()) continue;
        for (const Disc& e : it->second)
          if ((d.centre - e.centre).norm() < d.radius + e.radius + gap) return false;
      }
    }
    return true;
  }

  void add(const Disc& d) {
    const auto [i, j] = cell_of(d.centre);
    cells_[key(i, j)].push_back(d);
  }

 private:
  std::pair<std::int64_t, std::int64_t> cell_of(const Point& p) const {
    return {static_cast<std::int64_t>(std::floor(p.x() / cell_)), static_cast<std::int64_t>(std::floor(p.y() / cell_))};
  }
  static std::int64_t key(std::int64_t i, std::int64_t j) { return i * 4'000'003 + j; }

  double cell_;
  double max_radius_;
  std::unordered_map<std::int64_t, std::vector<Disc>> cells_;
};

double distance_to_box(const Point& p, const Polygon& box) {
  const double dx = std::max({box[0].x() - p.x(), 0.0, p.x() - box[2].x()});
  const double dy = std::max({box[0].y() - p.y(), 0.0, p.y() - box[2].y()});
  return std::hypot(dx, dy);
}

Polygon square(double x0, double y0, double side) {
  return {{round6(x0), round6(y0)}, {round6(x0 + side), round6(y0)}, {round6(x0 + side), round6(y0 + side)},
          {round6(x0), round6(y0 + side)}};
}

/// K squares apart from each other and from the boundary, covering about a tenth of the area.
std::vector<Region> place_regions(const Options& o, Random& random) {
  const double side = std::min(std::min(o.width, o.height) / 8,
                               std::sqrt(0.1 * o.width * o.height / static_cast<double>(std::max<std::size_t>(o.regions, 1))));
  const double gap = side / 4;
  std::vector<Region> regions;
  for (std::size_t k = 0; k < o.regions; ++k) {
    bool placed = false;
    for (int attempt = 0; attempt < 1000 && !placed; ++attempt) {
      const double x = random.uniform(gap, o.width - gap - side);
      const double y = random.uniform(gap, o.height - gap - side);
      const Polygon box = square(x, y, side);
      const Point centre(x + side / 2, y + side / 2);
      placed = std::all_of(regions.begin(), regions.end(), [&](const Region& r) {
        return distance_to_box(centre, r.polygon) > side / 2 * std::sqrt(2.0) + gap;
      });
      if (placed) regions.push_back(Region{"area" + std::to_string(k + 1), box, {}, {}});
    }
    if (!placed) throw UsageError("could place only " + std::to_string(k) + " of " + std::to_string(o.regions) +
                                  " regions; ask for fewer --regions");
  }
  return regions;
}

bool clear_of_regions(const Disc& d, const std::vector<Region>& regions, double gap) {
  return std::all_of(regions.begin(), regions.end(),
                     [&](const Region& r) { return distance_to_box(d.centre, r.polygon) > d.radius + gap; });
}

Point place_initial(const Options& o, const std::vector<Region>& regions, Random& random) {
  for (int attempt = 0; attempt < 10000; ++attempt) {
    const Point p(round6(random.uniform(0.05, 0.95) * o.width), round6(random.uniform(0.05, 0.95) * o.height));
    if (clear_of_regions(Disc{p, 0}, regions, 0)) return p;
  }
  throw UsageError("no room for the initial point");
}

/// A convex polygon inscribed in the disc: m vertices at jittered, increasing angles.
Polygon obstacle(const Disc& d, Random& random) {
  const std::size_t m = 3 + random.below(6);
  const double start = random.uniform(0, 2 * std::numbers::pi);
  Polygon p;
  for (std::size_t i = 0; i < m; ++i) {
    const double t = start + 2 * std::numbers::pi * (static_cast<double>(i) + 0.4 * random.uniform()) /
                                 static_cast<double>(m);
    p.emplace_back(round6(d.centre.x() + d.radius * std::cos(t)), round6(d.centre.y() + d.radius * std::sin(t)));
  }
  return p;
}

std::vector<Polygon> place_obstacles(const Options& o, const std::vector<Region>& regions, const Point& initial,
                                     Random& random) {
  std::vector<Polygon> holes;
  if (o.obstacles == 0) return holes;
  // An inscribed polygon covers about 70% of its disc; radii vary by a factor of 2.3.
  const double mean = std::sqrt(o.fill * o.width * o.height / (static_cast<double>(o.obstacles) * 0.7 * std::numbers::pi));
  const double max_radius = std::min(1.4 * mean, std::min(o.width, o.height) / 4);
  if (max_radius < 1e-4) throw UsageError("obstacles would be smaller than 1e-4; ask for fewer --obstacles");
  const double gap = 0.1 * mean;
  DiscGrid grid(2 * max_radius + gap, max_radius);
  for (std::size_t k = 0; k < o.obstacles; ++k) {
    bool placed = false;
    for (int attempt = 0; attempt < 200 && !placed; ++attempt) {
      const double r = std::min(max_radius, mean * random.uniform(0.6, 1.4));
      const Disc d{{random.uniform(r + gap, o.width - r - gap), random.uniform(r + gap, o.height - r - gap)}, r};
      placed = (d.centre - initial).norm() > r + gap && clear_of_regions(d, regions, gap) && grid.clear(d, gap);
      if (placed) {
        grid.add(d);
        holes.push_back(obstacle(d, random));
      }
    }
    if (!placed)
      throw UsageError("could place only " + std::to_string(k) + " of " + std::to_string(o.obstacles) +
                       " obstacles; lower --fill or --obstacles");
  }
  return holes;
}

std::string number(double x) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, x).ptr;
  return std::string(buffer, end);
}

/// A JSON string literal.
std::string json_string(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += escaped;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

void write_polygon(std::ostream& out, const Polygon& p) {
  out << '[';
  for (std::size_t i = 0; i < p.size(); ++i)
    out << (i == 0 ? "" : ", ") << '[' << number(p[i].x()) << ", " << number(p[i].y()) << ']';
  out << ']';
}

void write_world(std::ostream& out, const Workspace& w) {
  out << "{\n  \"name\": " << json_string(w.name) << ",\n  \"boundary\": ";
  write_polygon(out, w.boundary);
  out << ",\n  \"holes\": [";
  for (std::size_t h = 0; h < w.holes.size(); ++h) {
    out << (h == 0 ? "\n    " : ",\n    ");
    write_polygon(out, w.holes[h]);
  }
  out << "\n  ],\n  \"regions\": [";
  for (std::size_t r = 0; r < w.regions.size(); ++r) {
    out << (r == 0 ? "\n    " : ",\n    ") << "{\"name\": \"" << w.regions[r].name << "\", \"polygon\": ";
    write_polygon(out, w.regions[r].polygon);
    out << '}';
  }
  out << "\n  ],\n  \"initial\": [" << number(w.initial->x()) << ", " << number(w.initial->y()) << ']';
  if (w.mesh.refines()) {
    out << ",\n  \"mesh\": {";
    const char* separator = "";
    if (w.mesh.max_area) {
      out << "\"max_area\": " << number(*w.mesh.max_area);
      separator = ", ";
    }
    if (w.mesh.min_angle > 0) out << separator << "\"min_angle\": " << number(w.mesh.min_angle);
    out << '}';
  }
  out << "\n}\n";
}

/// Spans along [0, length] of blocks 1–2.5 long between corridors 0.5–1 wide (also at both ends).
std::vector<std::pair<double, double>> block_spans(double length, Random& random) {
  std::vector<std::pair<double, double>> spans;
  double x = random.uniform(0.5, 1.0);
  for (;;) {
    const double block = random.uniform(1.0, 2.5);
    if (x + block + 0.5 > length) break;
    spans.emplace_back(x, x + block);
    x += block + random.uniform(0.5, 1.0);
  }
  return spans;
}

/// --corridors: the grid of blocks, without those within a corridor's width (0.5) of a region
/// or the initial point, so that both lie in the free space and stay connected to it.
std::vector<Polygon> place_blocks(const Options& o, const std::vector<Region>& regions, const Point& initial,
                                  Random& random) {
  constexpr double kClearance = 0.5;
  const auto columns = block_spans(o.width, random);
  const auto rows = block_spans(o.height, random);
  std::vector<Polygon> holes;
  for (const auto& [x0, x1] : columns) {
    for (const auto& [y0, y1] : rows) {
      const Polygon block = {{round6(x0), round6(y0)}, {round6(x1), round6(y0)}, {round6(x1), round6(y1)},
                             {round6(x0), round6(y1)}};
      const bool near_region = std::any_of(regions.begin(), regions.end(), [&](const Region& r) {
        // The boxes' gap: the larger of the gaps along x and y.
        const double gap = std::max({r.polygon[0].x() - x1, x0 - r.polygon[2].x(), r.polygon[0].y() - y1,
                                     y0 - r.polygon[2].y()});
        return gap < kClearance;
      });
      if (!near_region && distance_to_box(initial, block) >= kClearance) holes.push_back(block);
    }
  }
  return holes;
}

Workspace generate(const Options& o) {
  Random random(o.seed);
  Workspace w;
  w.name = o.name;
  w.boundary = {{0, 0}, {round6(o.width), 0}, {round6(o.width), round6(o.height)}, {0, round6(o.height)}};
  w.regions = place_regions(o, random);
  w.initial = place_initial(o, w.regions, random);
  w.holes = o.corridors ? place_blocks(o, w.regions, *w.initial, random)
                        : place_obstacles(o, w.regions, *w.initial, random);
  w.mesh.max_area = o.max_area;
  if (o.min_angle) w.mesh.min_angle = *o.min_angle;
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options options = parse_options(argc, argv);
    const Workspace input = generate(options);
    // The same validation as for a world file, so that what is written always loads.
    const Workspace checked = tlmp::abstraction::make_workspace(input, "make_world");
    std::ostringstream text;
    write_world(text, input);
    if (options.out.empty()) {
      std::cout << text.str();
    } else {
      std::ofstream file(options.out);
      file << text.str();
      if (!file) throw UsageError("cannot write " + options.out);
    }
    std::fprintf(stderr, "make_world: %zu obstacles, %zu regions, free area %.6g of %.6g\n", input.holes.size(),
                 input.regions.size(), tlmp::abstraction::free_space_area(checked), options.width * options.height);
    return 0;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "make_world: error: %s\n", e.what());
    return 2;
  } catch (const tlmp::abstraction::WorldError& e) {
    std::fprintf(stderr, "make_world: error: the generated world is invalid (a bug): %s\n", e.what());
    return 1;
  }
}
