#include "tlmp/abstraction/ring_bands.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace tlmp::abstraction {

namespace {

/// Whether edge ab crosses the horizontal ray from x to the right (ring_contains' predicate).
bool crosses_ray(const Point& a, const Point& b, const Point& x) {
  return (a.y() > x.y()) != (b.y() > x.y()) &&
         x.x() < a.x() + (x.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
}

/// At most this many edge entries per edge in all the bands.
constexpr double kMaxEntriesPerEdge = 16;

}  // namespace

bool ring_contains(const Polygon& ring, const Point& x) {
  bool inside = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    if (crosses_ray(ring[i], ring[j], x)) inside = !inside;
  }
  return inside;
}

RingBands::RingBands(const Polygon& ring) : ring_(ring) {
  const std::size_t n = ring_.size();
  if (n < 3) throw std::invalid_argument("RingBands: a ring needs at least 3 vertices");
  if (n > std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("RingBands: more than 2^32 - 1 vertices");
  }
  double hi = ring_[0].y();
  lo_ = hi;
  double spans = 0;  // Σ |Δy| over the edges
  for (std::size_t i = 0; i < n; ++i) {
    const Point& a = ring_[i];
    const Point& b = ring_[(i + 1) % n];
    if (!std::isfinite(a.x()) || !std::isfinite(a.y())) {
      throw std::invalid_argument("RingBands: vertex " + std::to_string(i) + " is not finite");
    }
    lo_ = std::min(lo_, a.y());
    hi = std::max(hi, a.y());
    spans += std::abs(b.y() - a.y());
  }
  const double height = hi - lo_;
  // An edge meets about |Δy| / band height + 1 bands: the entries are about spans · bands /
  // height + n, kept below kMaxEntriesPerEdge · n.
  double bands = static_cast<double>(n);
  if (height > 0 && spans > 0) {
    bands = std::min(bands, (kMaxEntriesPerEdge - 1) * static_cast<double>(n) * height / spans);
  }
  bands = std::max(1.0, std::floor(bands));
  scale_ = height > 0 ? bands / height : 0;
  count_ = static_cast<std::size_t>(bands);

  std::vector<std::uint32_t> sizes(count_ + 1, 0);
  auto for_each_band = [&](std::size_t i, auto&& f) {
    const double ya = ring_[i].y();
    const double yb = ring_[(i + 1) % n].y();
    if (ya == yb) return;  // a horizontal edge never crosses the ray
    const std::size_t first = band_of(std::min(ya, yb));
    const std::size_t last = band_of(std::max(ya, yb));
    for (std::size_t b = first; b <= last; ++b) f(b);
  };
  for (std::size_t i = 0; i < n; ++i) for_each_band(i, [&](std::size_t b) { ++sizes[b + 1]; });
  for (std::size_t b = 0; b < count_; ++b) sizes[b + 1] += sizes[b];
  offsets_ = sizes;
  edges_.resize(offsets_.back());
  for (std::size_t i = 0; i < n; ++i) {
    for_each_band(i, [&](std::size_t b) { edges_[sizes[b]++] = static_cast<std::uint32_t>(i); });
  }
}

std::size_t RingBands::band_of(double y) const {
  const double b = std::floor((y - lo_) * scale_);
  // Below, above and NaN: the end bands (the ordinate then spans no listed edge anyway).
  if (!(b > 0)) return 0;
  return std::min(static_cast<std::size_t>(std::min(b, 1e18)), count_ - 1);
}

bool RingBands::contains(const Point& x) const {
  const std::size_t b = band_of(x.y());
  const std::size_t n = ring_.size();
  bool inside = false;
  for (std::uint32_t e = offsets_[b]; e < offsets_[b + 1]; ++e) {
    const std::uint32_t i = edges_[e];
    if (crosses_ray(ring_[(i + 1) % n], ring_[i], x)) inside = !inside;
  }
  return inside;
}

}  // namespace tlmp::abstraction
