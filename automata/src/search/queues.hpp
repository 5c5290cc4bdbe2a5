#pragma once
/// \file
/// Private to the product search: its priority queues. Integral keys go to bucket queues (the
/// monotone buckets of the unit-cost A* cycle searches, Dial's ring for the backward pass),
/// real keys to a binary heap.

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <queue>
#include <utility>
#include <vector>

namespace tlmp::automata::search_detail {

/// A* keys with unit costs: one FIFO bucket per integral key from the first one, popped in
/// increasing key order (keys pushed are never below the key last popped: the bound is
/// consistent); the buckets keep their capacity across searches.
class MonotoneBuckets {
 public:
  void reset(std::uint64_t first_key) {
    for (std::size_t k = 0; k < used_; ++k) buckets_[k].clear();
    base_ = first_key;
    current_ = 0;
    head_ = 0;
    used_ = 0;
  }
  void push(std::uint64_t key, std::uint32_t v) {
    const std::size_t k = key - base_;
    if (k >= buckets_.size()) buckets_.resize(k + 1);
    buckets_[k].push_back(v);
    used_ = std::max(used_, k + 1);
  }
  bool pop(std::uint64_t& key, std::uint32_t& v) {
    while (current_ < used_ && head_ == buckets_[current_].size()) {
      ++current_;
      head_ = 0;
    }
    if (current_ == used_) return false;
    key = base_ + current_;
    v = buckets_[current_][head_++];
    return true;
  }

 private:
  std::vector<std::vector<std::uint32_t>> buckets_;
  std::uint64_t base_ = 0;
  std::size_t current_ = 0;
  std::size_t head_ = 0;  ///< the next item of the current bucket (FIFO)
  std::size_t used_ = 0;
};

/// Dial's bucket queue for integral costs: keys in [floor, floor + C] sit in a ring of FIFO
/// buckets (a power of two above C, so that a key's bucket is a mask, not a division), and
/// push and pop are O(1) (pop scans at most C + 1 buckets). For unit costs it is a
/// breadth-first queue.
class BucketQueue {
 public:
  explicit BucketQueue(double max_edge_cost)
      : buckets_(std::bit_ceil(static_cast<std::size_t>(max_edge_cost) + 1)),
        mask_(buckets_.size() - 1) {}

  bool empty() const { return count_ == 0; }

  void push(double key, std::uint32_t v) {
    const auto k = static_cast<std::uint64_t>(key);
    buckets_[k & mask_].items.push_back(v);
    // min_key() may have scanned past the key just settled outside the queue, and a zero-cost
    // edge from there pushes that key again.
    floor_ = std::min(floor_, k);
    ++count_;
  }

  /// The least key queued (the queue is not empty). Invariant: floor ≤ every key queued, and
  /// every key queued is at most the key last settled plus C.
  double min_key() {
    while (current().head == current().items.size()) ++floor_;
    return static_cast<double>(floor_);
  }

  std::pair<double, std::uint32_t> pop() {
    const double key = min_key();
    Bucket& b = current();
    const std::uint32_t v = b.items[b.head++];
    if (b.head == b.items.size()) {
      b.items.clear();
      b.head = 0;
    }
    --count_;
    return {key, v};
  }

  /// A key settled outside the queue (a goal's own value, never above min_key()).
  void advance(double key) { floor_ = std::max(floor_, static_cast<std::uint64_t>(key)); }

 private:
  /// Every key queued in a bucket is the same: the ring spans more than [floor, floor + C].
  struct Bucket {
    std::vector<std::uint32_t> items;
    std::size_t head = 0;
  };
  Bucket& current() { return buckets_[floor_ & mask_]; }

  std::vector<Bucket> buckets_;
  std::uint64_t mask_;
  std::uint64_t floor_ = 0;
  std::size_t count_ = 0;
};

/// A binary heap on (key, state) for real costs.
class HeapQueue {
 public:
  bool empty() const { return heap_.empty(); }
  void push(double key, std::uint32_t v) { heap_.emplace(key, v); }
  double min_key() const { return heap_.top().first; }
  std::pair<double, std::uint32_t> pop() {
    const auto top = heap_.top();
    heap_.pop();
    return top;
  }
  void advance(double) {}

 private:
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap_;
};

/// Multi-source backward Dijkstra from the goals, on entry cost[g] = V(g), next[g] = g's own
/// step and own_cycle_cost[g] finite for the goals (`goals` sorted by (V, id)). A goal keeps
}  // namespace tlmp::automata::search_detail
