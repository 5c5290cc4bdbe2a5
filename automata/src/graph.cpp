#include "tlmp/automata/graph.hpp"

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "graph_detail.hpp"
#include "memory_hints.hpp"

namespace tlmp::automata {

using detail::advise_huge_pages;

namespace {

/// "Not yet visited" in the per-vertex arrays below.
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

/// The CSR invariant, checked once per call: an out-of-range target would otherwise index the
/// per-vertex arrays out of bounds. One sequential pass, cheap next to the algorithms.
void check_csr(const CsrGraph& g, const char* caller) {
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument(std::string(caller) + ": malformed CsrGraph: " + what);
  };
  if (g.offsets.empty() || g.offsets.front() != 0) fail("offsets must start with 0");
  if (g.offsets.back() != g.targets.size()) {
    fail("offsets.back() = " + std::to_string(g.offsets.back()) + " but there are " +
         std::to_string(g.targets.size()) + " targets");
  }
  if (g.num_vertices() >= kNone) fail("too many vertices for 32-bit ids");
  for (std::size_t v = 0; v + 1 < g.offsets.size(); ++v) {
    if (g.offsets[v] > g.offsets[v + 1]) fail("offsets decrease at vertex " + std::to_string(v));
  }
  const std::size_t n = g.num_vertices();
  for (std::size_t e = 0; e < g.targets.size(); ++e) {
    if (g.targets[e] >= n) {
      fail("edge " + std::to_string(e) + " targets vertex " + std::to_string(g.targets[e]) +
           " of " + std::to_string(n));
    }
  }
}

/// Tarjan's algorithm with the call stack made explicit: a frame is a vertex, the position of
/// its next unexplored edge and its DFS index. Only `low` and `component` are kept per vertex
/// (the index lives in the frame, the only place the root test needs it): a vertex is visited
/// iff low != kNone, and on Tarjan's stack iff visited and still without a component. Updating
/// low[v] from low[w] of an on-stack w (instead of w's index) is the usual equivalent variant:
/// both name a vertex of v's component, so the root test is unchanged.
class Tarjan {
 public:
  /// The stacks are reserved for the deepest search (a path): address space only, touched
  /// as deep as the search goes, and never regrown.
  explicit Tarjan(const CsrGraph& g) : g_(g) {
    const std::size_t n = g.num_vertices();
    low_.reserve(n);
    component_.reserve(n);
    stack_.reserve(n);
    calls_.reserve(n);
    advise_huge_pages(low_);
    advise_huge_pages(component_);
    advise_huge_pages(stack_);
    advise_huge_pages(calls_);
    low_.assign(n, kNone);
    component_.assign(n, kNone);
  }

  Sccs run() {
    const auto n = static_cast<std::uint32_t>(g_.num_vertices());
    for (std::uint32_t root = 0; root < n; ++root) {
      if (low_[root] == kNone) search_from(root);
    }
    return Sccs{std::move(component_), count_, std::move(trivial_)};
  }

 private:
  struct Frame {
    std::uint32_t vertex;
    std::uint32_t next_edge;
    std::uint32_t index;
  };

  void search_from(std::uint32_t root) {
    discover(root);
    while (!calls_.empty()) {
      Frame& frame = calls_.back();
      const std::uint32_t v = frame.vertex;
      if (frame.next_edge < g_.end_edge(v)) {
        const std::uint32_t w = g_.targets[frame.next_edge++];
        if (low_[w] == kNone) {
          discover(w);  // invalidates `frame`
        } else if (component_[w] == kNone && low_[w] < low_[v]) {
          low_[v] = low_[w];
        }
        continue;
      }
      const bool is_root = low_[v] == frame.index;
      calls_.pop_back();
      if (is_root) emit_component(v);
      if (!calls_.empty()) {
        const std::uint32_t parent = calls_.back().vertex;
        if (low_[v] < low_[parent]) low_[parent] = low_[v];
      }
    }
  }

  void discover(std::uint32_t v) {
    low_[v] = next_index_;
    calls_.push_back(Frame{v, g_.first_edge(v), next_index_});
    ++next_index_;
    stack_.push_back(v);
  }

  /// Pops v's component off Tarjan's stack; it is numbered as it completes, so successors'
  /// components (completed earlier) have smaller numbers.
  void emit_component(std::uint32_t root) {
    std::size_t size = 0;
    std::uint32_t w = kNone;
    do {
      w = stack_.back();
      stack_.pop_back();
      component_[w] = count_;
      ++size;
    } while (w != root);
    trivial_.push_back(size == 1 && !has_self_loop(root));
    ++count_;
  }

  bool has_self_loop(std::uint32_t v) const {
    for (std::uint32_t w : g_.successors(v)) {
      if (w == v) return true;
    }
    return false;
  }

  const CsrGraph& g_;
  std::vector<std::uint32_t> low_;
  std::vector<std::uint32_t> component_;
  std::vector<bool> trivial_;
  std::vector<std::uint32_t> stack_;
  std::vector<Frame> calls_;
  std::uint32_t next_index_ = 0;
  std::uint32_t count_ = 0;
};

}  // namespace

CsrGraph reversed(const CsrGraph& g) {
  check_csr(g, "reversed");
  return detail::reversed_unchecked(g);
}

CsrGraph detail::reversed_unchecked(const CsrGraph& g) {
  const std::size_t n = g.num_vertices();
  CsrGraph r;
  // Counting sort by target: in-degrees, prefix sums, then sources in increasing order. The
  // offsets serve as the fill cursors (offsets[w] advances to w's end, which is offsets[w + 1]
  // before the shift), so no second array is needed; one shift by a slot restores them.
  r.offsets.assign(n + 1, 0);
  for (std::uint32_t w : g.targets) ++r.offsets[w + 1];
  for (std::size_t v = 0; v < n; ++v) r.offsets[v + 1] += r.offsets[v];
  r.targets.resize(g.targets.size());
  for (std::uint32_t v = 0; v < n; ++v) {
    for (std::uint32_t w : g.successors(v)) r.targets[r.offsets[w]++] = v;
  }
  for (std::size_t v = n; v > 0; --v) r.offsets[v] = r.offsets[v - 1];
  r.offsets[0] = 0;
  return r;
}

Sccs strongly_connected_components(const CsrGraph& g) {
  check_csr(g, "strongly_connected_components");
  return Tarjan(g).run();
}

std::vector<bool> reachable_from(const CsrGraph& g, std::span<const std::uint32_t> sources) {
  check_csr(g, "reachable_from");
  const std::size_t n = g.num_vertices();
  std::vector<bool> seen(n, false);
  std::vector<std::uint32_t> queue;
  for (std::uint32_t s : sources) {
    if (s >= n) {
      throw std::invalid_argument("reachable_from: source " + std::to_string(s) +
                                  " is not a vertex (the graph has " + std::to_string(n) + ")");
    }
    if (!seen[s]) {
      seen[s] = true;
      queue.push_back(s);
    }
  }
  for (std::size_t next = 0; next < queue.size(); ++next) {
    for (std::uint32_t w : g.successors(queue[next])) {
      if (!seen[w]) {
        seen[w] = true;
        queue.push_back(w);
      }
    }
  }
  return seen;
}

}  // namespace tlmp::automata
