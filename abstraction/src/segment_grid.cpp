#include "tlmp/abstraction/segment_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace tlmp::abstraction {

double distance_to_segment(const Point& x, const Point& a, const Point& b) {
  const Point d = b - a;
  const double length2 = d.squaredNorm();
  const double s = length2 > 0 ? std::clamp((x - a).dot(d) / length2, 0.0, 1.0) : 0.0;
  return (x - (a + s * d)).norm();
}

SegmentGrid::SegmentGrid(std::vector<Segment> segments, double radius, Bound bound, const Point& cell)
    : segments_(std::move(segments)), radius_(radius), bound_(bound), cell_(cell) {
  if (!(radius_ >= 0 && std::isfinite(radius_) && cell_.x() > 0 && cell_.y() > 0 &&
        std::isfinite(cell_.x()) && std::isfinite(cell_.y()))) {
    throw std::invalid_argument("SegmentGrid: the radius must be finite and nonnegative and the "
                                "cell sides finite and positive");
  }
  if (segments_.empty()) return;
  lo_ = hi_ = segments_[0][0];
  for (const Segment& s : segments_) {
    for (const Point& p : s) {
      lo_ = lo_.cwiseMin(p);
      hi_ = hi_.cwiseMax(p);
    }
  }
  cols_ = static_cast<std::size_t>((hi_.x() - lo_.x()) / cell_.x()) + 1;
  rows_ = static_cast<std::size_t>((hi_.y() - lo_.y()) / cell_.y()) + 1;
  cells_.resize(cols_ * rows_);
  const double step = cell_.minCoeff() / 2;
  // A point of a segment is within step / 2 of a sample; the window allows a whole step, so
  // that the rounding of the samples' positions cannot move one out of it.
  reach_cols_ = std::ceil((radius_ + step) / cell_.x());
  reach_rows_ = std::ceil((radius_ + step) / cell_.y());
  for (std::uint32_t i = 0; i < segments_.size(); ++i) {
    const Point& a = segments_[i][0];
    const Point& b = segments_[i][1];
    const auto steps = static_cast<std::size_t>((b - a).norm() / step) + 1;
    for (std::size_t k = 0; k <= steps; ++k) {
      const auto [col, row] = cell_of(a + (b - a) * (static_cast<double>(k) / static_cast<double>(steps)));
      auto& bucket = cells_[row * cols_ + col];
      if (bucket.empty() || bucket.back() != i) bucket.push_back(i);
    }
  }
}

bool SegmentGrid::near(const Point& x) const {
  if (segments_.empty()) return false;
  // The window in doubles first: a point far outside (or NaN) has no cell index to cast to.
  const double cx = std::floor((x.x() - lo_.x()) / cell_.x());
  const double cy = std::floor((x.y() - lo_.y()) / cell_.y());
  const double last_col = static_cast<double>(cols_ - 1), last_row = static_cast<double>(rows_ - 1);
  if (!(cx + reach_cols_ >= 0 && cx - reach_cols_ <= last_col && cy + reach_rows_ >= 0 &&
        cy - reach_rows_ <= last_row)) {
    return false;
  }
  const auto col0 = static_cast<std::size_t>(std::max(cx - reach_cols_, 0.0));
  const auto col1 = static_cast<std::size_t>(std::min(cx + reach_cols_, last_col));
  const auto row0 = static_cast<std::size_t>(std::max(cy - reach_rows_, 0.0));
  const auto row1 = static_cast<std::size_t>(std::min(cy + reach_rows_, last_row));
  for (std::size_t row = row0; row <= row1; ++row) {
    for (std::size_t col = col0; col <= col1; ++col) {
      for (std::uint32_t i : cells_[row * cols_ + col]) {
        const double d = distance_to_segment(x, segments_[i][0], segments_[i][1]);
        if (bound_ == Bound::Open ? d < radius_ : d <= radius_) return true;
      }
    }
  }
  return false;
}

std::pair<std::size_t, std::size_t> SegmentGrid::cell_of(const Point& p) const {
  const auto clamp = [](double v, std::size_t n) {
    return std::min(static_cast<std::size_t>(std::max(v, 0.0)), n - 1);
  };
  return {clamp((p.x() - lo_.x()) / cell_.x(), cols_), clamp((p.y() - lo_.y()) / cell_.y(), rows_)};
}

}  // namespace tlmp::abstraction
