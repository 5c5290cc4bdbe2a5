// The triangulation value type and its point location (no CGAL here: see triangulate.cpp).
#include "tlmp/abstraction/triangulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tlmp::abstraction {

namespace {

// ---- exact orientation of three double points ----
//
// locate() promises exact answers for points on edges and vertices, so the orientation test
// must be exact for double inputs. The usual two-stage scheme: evaluate the determinant in
// double and accept its sign when it exceeds the forward rounding-error bound of that
// evaluation (Shewchuk 1997, "Adaptive precision floating-point arithmetic", bound A:
// (3 + 16ε)ε with ε = 2^-53); otherwise evaluate it exactly as a floating-point expansion.

constexpr double kOrientErrorBound = (3.0 + 16.0 * 0x1p-53) * 0x1p-53;

/// a + b as the exact pair (sum, error) (Knuth's two-sum; no ordering of |a|, |b| needed).
void two_sum(double a, double b, double& sum, double& error) {
  sum = a + b;
  const double b_virtual = sum - a;
  const double a_virtual = sum - b_virtual;
  error = (a - a_virtual) + (b - b_virtual);
}

/// A non-overlapping expansion in increasing magnitude: the exact sum of its components.
struct Expansion {
  std::array<double, 12> component{};
  std::size_t size = 0;

  /// Adds x exactly (grow-expansion); the last non-zero component carries the sign.
  void add(double x) {
    double carry = x;
    for (std::size_t i = 0; i < size; ++i) {
      double sum = 0, error = 0;
      two_sum(carry, component[i], sum, error);
      component[i] = error;
      carry = sum;
    }
    component[size++] = carry;
  }

  int sign() const {
    for (std::size_t i = size; i-- > 0;) {
      if (component[i] > 0) return 1;
      if (component[i] < 0) return -1;
    }
    return 0;
  }
};

/// Sign of ax(by − cy) + bx(cy − ay) + cx(ay − by), computed exactly: each of the six products
/// is split exactly into two doubles with fma, and the twelve terms are summed as an expansion.
int exact_orientation(const Point& a, const Point& b, const Point& c) {
  const double products[6][2] = {{a.x(), b.y()}, {-a.x(), c.y()}, {b.x(), c.y()},
                                 {-b.x(), a.y()}, {c.x(), a.y()}, {-c.x(), b.y()}};
  Expansion sum;
  for (const auto& p : products) {
    const double product = p[0] * p[1];
    sum.add(std::fma(p[0], p[1], -product));
    sum.add(product);
  }
  return sum.sign();
}

/// +1 if c is left of the directed line a→b, −1 if right, 0 if the three points are collinear.
int orientation(const Point& a, const Point& b, const Point& c) {
  const double left = (a.x() - c.x()) * (b.y() - c.y());
  const double right = (a.y() - c.y()) * (b.x() - c.x());
  const double det = left - right;
  const double bound = kOrientErrorBound * (std::abs(left) + std::abs(right));
  if (det > bound) return 1;
  if (det < -bound) return -1;
  return exact_orientation(a, b, c);
}

double signed_area(const Point& a, const Point& b, const Point& c) {
  return 0.5 * ((b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x()));
}

}  // namespace

Triangulation::Triangulation(std::vector<Point> vertices, std::vector<Triangle> triangles,
                             std::vector<std::string> region_names,
                             std::vector<std::vector<std::uint32_t>> label_sets,
                             bool disjoint_regions)
    : vertices_(std::move(vertices)),
      triangles_(std::move(triangles)),
      region_names_(std::move(region_names)),
      label_sets_(std::move(label_sets)),
      disjoint_regions_(disjoint_regions) {
  if (label_sets_.empty() || !label_sets_.front().empty()) {
    throw std::invalid_argument("Triangulation: label_sets()[0] must be the empty set");
  }
  for (const auto& set : label_sets_) {
    for (std::uint32_t r : set) {
      if (r >= region_names_.size()) {
        throw std::invalid_argument("Triangulation: label set names region " + std::to_string(r) +
                                    " of " + std::to_string(region_names_.size()));
      }
    }
  }
  for (Triangle& t : triangles_) {
    for (std::uint32_t v : t.vertex) {
      if (v >= vertices_.size()) throw std::invalid_argument("Triangulation: vertex index out of range");
    }
    for (const auto& n : t.neighbour) {
      if (n && n->index() >= triangles_.size()) {
        throw std::invalid_argument("Triangulation: neighbour index out of range");
      }
    }
    if (t.label >= label_sets_.size()) throw std::invalid_argument("Triangulation: label out of range");
    const Point& a = vertices_[t.vertex[0]];
    const Point& b = vertices_[t.vertex[1]];
    const Point& c = vertices_[t.vertex[2]];
    if (orientation(a, b, c) <= 0) {
      throw std::invalid_argument("Triangulation: triangle vertices are not counter-clockwise");
    }
    t.centroid = (a + b + c) / 3.0;
    t.area = signed_area(a, b, c);
  }
  build_locator();
}

std::vector<std::string> Triangulation::label_names(TriangleId t) const {
  std::vector<std::string> names;
  for (std::uint32_t r : label_sets_.at(triangle(t).label)) names.push_back(region_names_[r]);
  return names;
}

double Triangulation::area() const {
  double sum = 0;
  for (const Triangle& t : triangles_) sum += t.area;
  return sum;
}

// The grid has about one cell per triangle, so a well-shaped mesh puts O(1) triangles in each
// cell. Each triangle is listed in every cell its bounding box overlaps. Cell coordinates are
// computed by the same monotone floating-point formula for bounding boxes and for queries, so a
// triangle containing x is always listed in x's cell.
void Triangulation::build_locator() {
  cell_start_.assign(1, 0);
  cell_triangles_.clear();
  grid_cols_ = grid_rows_ = 0;
  if (triangles_.empty()) return;
  Point lo = vertices_[triangles_[0].vertex[0]], hi = lo;
  for (const Triangle& t : triangles_) {
    for (std::uint32_t v : t.vertex) {
      lo = lo.cwiseMin(vertices_[v]);
      hi = hi.cwiseMax(vertices_[v]);
    }
  }
  const Point extent = hi - lo;
  const double n = static_cast<double>(triangles_.size());
  cell_size_ = std::sqrt(extent.x() * extent.y() / n);
  // Guard against thin boxes: never more than about 4n cells along one axis.
  cell_size_ = std::max({cell_size_, extent.x() / (4 * n), extent.y() / (4 * n),
                         std::numeric_limits<double>::min()});
  grid_min_ = lo;
  const auto size_grid = [&] {
    grid_cols_ = static_cast<std::size_t>(extent.x() / cell_size_) + 1;
    grid_rows_ = static_cast<std::size_t>(extent.y() / cell_size_) + 1;
  };
  size_grid();

  auto cell_range = [&](std::uint32_t t) {
    Point a = vertices_[triangles_[t].vertex[0]], b = a;
    for (std::uint32_t v : triangles_[t].vertex) {
      a = a.cwiseMin(vertices_[v]);
      b = b.cwiseMax(vertices_[v]);
    }
    auto column = [&](double x) {
      return std::min(static_cast<std::size_t>((x - grid_min_.x()) / cell_size_), grid_cols_ - 1);
    };
    auto row = [&](double y) {
      return std::min(static_cast<std::size_t>((y - grid_min_.y()) / cell_size_), grid_rows_ - 1);
    };
    return std::array<std::size_t, 4>{column(a.x()), column(b.x()), row(a.y()), row(b.y())};
  };
  const auto num = static_cast<std::uint32_t>(triangles_.size());
  // Long thin triangles (an unrefined mesh of a many-sided region: a 256,000-gon gives slivers
  // across it) each cover many cells, and the lists could grow quadratically, past memory and
  // 32-bit offsets. The cells double in side until the lists hold at most 16 entries per
  // triangle: well-shaped meshes keep their grid, slivers get coarser cells.
  const auto entries = [&] {
    std::uint64_t sum = 0;
    for (std::uint32_t t = 0; t < num; ++t) {
      const auto r = cell_range(t);
      sum += static_cast<std::uint64_t>(r[1] - r[0] + 1) * (r[3] - r[2] + 1);
    }
    return sum;
  };
  while (entries() > 16 * static_cast<std::uint64_t>(num) && (grid_cols_ > 1 || grid_rows_ > 1)) {
    cell_size_ *= 2;
    size_grid();
  }
  const std::size_t cells = grid_cols_ * grid_rows_;
  std::vector<std::uint32_t> count(cells + 1, 0);
  for (std::uint32_t t = 0; t < num; ++t) {
    const auto r = cell_range(t);
    for (std::size_t row = r[2]; row <= r[3]; ++row) {
      for (std::size_t col = r[0]; col <= r[1]; ++col) ++count[row * grid_cols_ + col + 1];
    }
  }
  for (std::size_t c = 0; c < cells; ++c) count[c + 1] += count[c];
  cell_start_ = count;
  cell_triangles_.resize(cell_start_.back());
  // Filled in increasing triangle id, so every cell's list is sorted.
  for (std::uint32_t t = 0; t < num; ++t) {
    const auto r = cell_range(t);
    for (std::size_t row = r[2]; row <= r[3]; ++row) {
      for (std::size_t col = r[0]; col <= r[1]; ++col) cell_triangles_[count[row * grid_cols_ + col]++] = t;
    }
  }
}

Location Triangulation::locate(const Point& x) const {
  if (triangles_.empty() || !x.allFinite()) return {};
  const Point offset = (x - grid_min_) / cell_size_;
  // Compared as doubles before the conversion, which would overflow far outside the grid.
  if (offset.x() < 0 || offset.y() < 0 || offset.x() >= static_cast<double>(grid_cols_) ||
      offset.y() >= static_cast<double>(grid_rows_)) {
    return {};
  }
  const std::size_t cell = static_cast<std::size_t>(offset.y()) * grid_cols_ +
                           static_cast<std::size_t>(offset.x());
  for (std::uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
    const Triangle& t = triangles_[cell_triangles_[k]];
    int zeros = 0;
    bool inside = true;
    for (int i = 0; i < 3 && inside; ++i) {
      const int o = orientation(vertices_[t.vertex[(i + 1) % 3]], vertices_[t.vertex[(i + 2) % 3]], x);
      if (o < 0) inside = false;
      if (o == 0) ++zeros;
    }
    if (!inside) continue;
    const auto kind = zeros == 0   ? Location::Kind::Interior
                      : zeros == 1 ? Location::Kind::OnEdge
                                   : Location::Kind::OnVertex;
    return {kind, TriangleId(cell_triangles_[k])};
  }
  return {};
}

}  // namespace tlmp::abstraction
