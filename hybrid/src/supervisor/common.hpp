#pragma once
// What every part of the supervisor shares: event-time comparison, the triangle's barycentric
// coordinates, and how points and times are written in messages.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "tlmp/abstraction/triangulation.hpp"
#include "tlmp/hybrid/controller.hpp"

namespace tlmp::hybrid::detail {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Two instants closer than this (relative) are the same event time.
inline constexpr double kSameTime = 1e-12;

/// Whether time t has reached the event time `event` (up to kSameTime).
inline bool reached(double t, double event) {
  return t >= event - kSameTime * std::max(1.0, std::abs(event));
}

inline std::string describe(const Point& x) {
  std::ostringstream out;
  out << '(' << x.x() << ", " << x.y() << ')';
  return out.str();
}

inline std::string describe_time(double t) {
  std::ostringstream out;
  out << t;
  return out.str();
}

/// The barycentric coordinate of x opposite vertex i of q (0 on edge i, 1 at vertex i).
inline double barycentric(const abstraction::Triangulation& t, TriangleId q, int i, const Point& x) {
  const abstraction::Triangle& triangle = t.triangle(q);
  const Point& a = t.vertices()[triangle.vertex[(i + 1) % 3]];
  const Point& b = t.vertices()[triangle.vertex[(i + 2) % 3]];
  const Point& c = t.vertices()[triangle.vertex[i]];
  const auto cross = [](const Point& u, const Point& v) { return u.x() * v.y() - u.y() * v.x(); };
  return cross(b - a, x - a) / cross(b - a, c - a);
}

/// x itself when it lies in the closed triangle q, else the nearest point of q along the
/// barycentric coordinates (negative ones set to 0): wall points found by root finding may lie
/// a rounding error outside, which the simulator would refuse as a start.
inline Point clamp_into(const abstraction::Triangulation& t, TriangleId q, const Point& x) {
  std::array<double, 3> lambda{};
  bool inside = true;
  for (int i = 0; i < 3; ++i) {
    lambda[i] = barycentric(t, q, i, x);
    if (lambda[i] < 0) {
      inside = false;
      lambda[i] = 0;
    }
  }
  if (inside) return x;
  const double sum = lambda[0] + lambda[1] + lambda[2];
  if (!(sum > 0)) return t.triangle(q).centroid;
  const abstraction::Triangle& triangle = t.triangle(q);
  Point y = Point::Zero();
  for (int i = 0; i < 3; ++i) y += (lambda[i] / sum) * t.vertices()[triangle.vertex[i]];
  return y;
}

}  // namespace tlmp::hybrid::detail
