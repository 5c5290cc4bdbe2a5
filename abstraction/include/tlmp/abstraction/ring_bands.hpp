#pragma once
/// \file
/// Point-in-ring tests for rings of any size: the crossing-number test with the ring's edges
/// bucketed in horizontal bands, so that a query reads only the edges spanning its ordinate.
/// The triangulation's observation check probes every triangle against every region; a scan of
/// the ring per probe would make it quadratic in a region's vertex count (docs/abstraction.md).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "tlmp/abstraction/workspace.hpp"

namespace tlmp::abstraction {

/// The crossing-number test, by a scan of every edge: the parity of the edges (a, b) with
/// min(a.y, b.y) ≤ x.y < max(a.y, b.y) that cross the horizontal ray from x to the right.
/// Reliable away from the ring (callers first rule out points near it).
bool ring_contains(const Polygon& ring, const Point& x);

/// ring_contains with the edges in bands of equal height between the ring's lowest and highest
/// ordinates: an edge is listed in every band its ordinates meet, and a query tries the edges
/// of its band with ring_contains' own predicate. An edge the scan would count spans x.y, so it
/// is in x's band (the band of an ordinate is monotone in it): the answer is the scan's,
/// bit for bit. There are about as many bands as edges, fewer when long edges would make the
/// lists longer than 16 entries per edge in all (a comb of tall teeth), so that the index
/// stays linear in size.
class RingBands {
 public:
  explicit RingBands(const Polygon& ring);

  bool contains(const Point& x) const;

  /// The number of bands and of edge entries in them (for tests and docs).
  std::size_t bands() const { return count_; }
  std::size_t entries() const { return edges_.size(); }

 private:
  std::size_t band_of(double y) const;

  Polygon ring_;
  double lo_ = 0;
  double scale_ = 0;  ///< bands per unit of ordinate
  std::size_t count_ = 1;  ///< bands
  std::vector<std::uint32_t> offsets_;  ///< CSR: band b lists edges_[offsets_[b], offsets_[b+1])
  std::vector<std::uint32_t> edges_;  ///< edge i runs from ring_[i] to ring_[(i + 1) % n]
};

}  // namespace tlmp::abstraction
