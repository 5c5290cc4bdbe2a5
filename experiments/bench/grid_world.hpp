#pragma once
// The n × n benchmark grid of bench_plan and bench_bgl: 2n² triangles, regions a, b, c, d near
// the corners, the start point in the centre cell.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "tlmp/abstraction/triangulation.hpp"

namespace tlmp::bench {

namespace ab = tlmp::abstraction;

/// The n × n grid of unit cells, each split along its diagonal into two triangles (2n²), built
/// directly as a Triangulation. Regions a (bottom left), b (bottom right), c (top right) and d
/// (top left) are blocks of max(1, n/20) × max(1, n/20) cells, max(1, n/20) cells in from the
/// corners; the start point lies in the centre cell.
inline ab::Triangulation grid_world(std::size_t n, ab::Point& start) {
  const std::size_t block = std::max<std::size_t>(1, n / 20);
  const std::size_t margin = block;
  const auto vertex = [n](std::size_t i, std::size_t j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  std::vector<ab::Point> vertices;
  vertices.reserve((n + 1) * (n + 1));
  for (std::size_t j = 0; j <= n; ++j)
    for (std::size_t i = 0; i <= n; ++i) vertices.emplace_back(static_cast<double>(i), static_cast<double>(j));

  const auto low = [&](std::size_t k) { return k >= margin && k < margin + block; };
  const auto high = [&](std::size_t k) { return k + margin + block >= n && k + margin < n; };
  // Label index: 0 is the empty set, 1 + r the set {r} (the regions are disjoint).
  const auto label = [&](std::size_t i, std::size_t j) -> std::uint32_t {
    if (low(i) && low(j)) return 1;
    if (high(i) && low(j)) return 2;
    if (high(i) && high(j)) return 3;
    if (low(i) && high(j)) return 4;
    return 0;
  };
  // Cell (i, j) holds triangle 2(jn + i) = (v00, v10, v11), below the diagonal, and 2(jn + i) + 1
  // = (v00, v11, v01), above it. Edge k is opposite vertex k.
  const auto lower = [n](std::size_t i, std::size_t j) { return ab::TriangleId(static_cast<std::uint32_t>(2 * (j * n + i))); };
  const auto upper = [n](std::size_t i, std::size_t j) { return ab::TriangleId(static_cast<std::uint32_t>(2 * (j * n + i) + 1)); };
  std::vector<ab::Triangle> triangles(2 * n * n);
  const auto side = [](ab::Triangle& t, int k, std::optional<ab::TriangleId> across) {
    t.neighbour[k] = across;
    t.edge_kind[k] = across ? ab::EdgeKind::Interior : ab::EdgeKind::Boundary;
  };
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t i = 0; i < n; ++i) {
      ab::Triangle& a = triangles[lower(i, j).index()];
      a.vertex = {vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1)};
      side(a, 0, i + 1 < n ? std::optional(upper(i + 1, j)) : std::nullopt);  // right side
      side(a, 1, upper(i, j));                                                 // diagonal
      side(a, 2, j > 0 ? std::optional(upper(i, j - 1)) : std::nullopt);      // bottom side
      a.label = label(i, j);
      ab::Triangle& b = triangles[upper(i, j).index()];
      b.vertex = {vertex(i, j), vertex(i + 1, j + 1), vertex(i, j + 1)};
      side(b, 0, j + 1 < n ? std::optional(lower(i, j + 1)) : std::nullopt);  // top side
      side(b, 1, i > 0 ? std::optional(lower(i - 1, j)) : std::nullopt);      // left side
      side(b, 2, lower(i, j));                                                 // diagonal
      b.label = label(i, j);
    }
  }
  const double centre = static_cast<double>(n / 2);
  start = ab::Point(centre + 0.3, centre + 0.6);
  return ab::Triangulation(std::move(vertices), std::move(triangles), {"a", "b", "c", "d"},
                           {{}, {0}, {1}, {2}, {3}}, true);
}

}  // namespace tlmp::bench
