#include "tlmp/automata/product.hpp"

#include <algorithm>
#include <limits>
#include <new>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "memory_hints.hpp"

namespace tlmp::automata {

using detail::advise_huge_pages;

namespace product_detail {

std::uint32_t intern_letter(LetteredSystem& s, const Buchi& b,
                            const std::vector<std::string>& names) {
  Valuation v = 0;
  for (const std::string& name : names) {
    if (const auto i = b.proposition_index(name)) v |= Valuation{1} << *i;
  }
  // Few distinct letters (at most 2^|AP|, in practice a handful): a linear scan is enough.
  const auto it = std::ranges::find(s.letters, v);
  if (it != s.letters.end()) return static_cast<std::uint32_t>(it - s.letters.begin());
  s.letters.push_back(v);
  return static_cast<std::uint32_t>(s.letters.size() - 1);
}

}  // namespace product_detail

namespace {

constexpr std::uint32_t kNone = Product::kNone;

/// The dense index holds one uint32 per (q, s): beyond this many entries (16 GB) it is not a
/// sensible data structure any more, whatever the machine.
constexpr std::uint64_t kMaxIndexEntries = 4'000'000'000;

std::string sizes_of(std::size_t system_states, std::size_t buchi_states) {
  return "|Q| = " + std::to_string(system_states) + " system states, |S| = " +
         std::to_string(buchi_states) + " Büchi states";
}

/// Physical memory, when the platform says (POSIX sysconf); 0 when unknown.
std::uint64_t physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page_size = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page_size <= 0) return 0;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page_size);
}

/// Bad LetteredSystems are rejected with a message instead of indexing out of bounds.
void check_system(const LetteredSystem& d) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("build_product: malformed LetteredSystem: " + what);
  };
  const CsrGraph& g = d.graph;
  if (g.offsets.empty() || g.offsets.front() != 0 || g.offsets.back() != g.targets.size()) {
    fail("graph.offsets must run from 0 to graph.targets.size()");
  }
  const std::size_t n = g.num_vertices();
  if (n >= kNone) fail("too many states for 32-bit ids");
  for (std::size_t v = 0; v < n; ++v) {
    if (g.offsets[v] > g.offsets[v + 1]) fail("graph.offsets decrease at state " + std::to_string(v));
  }
  for (std::uint32_t w : g.targets) {
    if (w >= n) fail("an edge targets state " + std::to_string(w) + " of " + std::to_string(n));
  }
  if (d.letter.size() != n) {
    fail("letter has " + std::to_string(d.letter.size()) + " entries for " + std::to_string(n) +
         " states");
  }
  for (std::size_t q = 0; q < n; ++q) {
    if (d.letter[q] >= d.letters.size()) {
      fail("state " + std::to_string(q) + " has letter " + std::to_string(d.letter[q]) + " of " +
           std::to_string(d.letters.size()));
    }
  }
  for (std::uint32_t q0 : d.initial) {
    if (q0 >= n) fail("initial state " + std::to_string(q0) + " of " + std::to_string(n));
  }
}

/// B's successors of every state on every letter of D: row letter · |S| + s lists the distinct
/// s' with s → s' on that letter, sorted. Built once, so the product's inner loop evaluates no
/// guard and emits no duplicate from two B edges with different guards to one target.
CsrGraph successors_per_letter(const Buchi& b, const std::vector<Valuation>& letters) {
  CsrGraph table;
  table.offsets.reserve(letters.size() * b.num_states() + 1);
  std::vector<std::uint32_t> row;
  for (Valuation letter : letters) {
    for (std::size_t s = 0; s < b.num_states(); ++s) {
      row.clear();
      for (const Edge& e : b.out(StateId(static_cast<std::uint32_t>(s)))) {
        if (e.guard.matches(letter)) row.push_back(e.to.value());
      }
      std::ranges::sort(row);
      const auto tail = std::ranges::unique(row);
      row.erase(tail.begin(), tail.end());
      table.targets.insert(table.targets.end(), row.begin(), row.end());
      table.offsets.push_back(static_cast<std::uint32_t>(table.targets.size()));
    }
  }
  return table;
}

/// One step of D': a distinct successor q' and its letter h(q'), side by side so that an
/// expansion reads one contiguous run instead of three scattered arrays.
struct Step {
  std::uint32_t target;
  std::uint32_t letter;
};

/// D' as the inner loop reads it: row q lists q's distinct successors, row |Q| (Start) the
/// distinct initial states. Repeated edges of D are dropped here, once, rather than on every
/// product state: they would give the same product edges.
struct SystemSteps {
  std::vector<std::uint32_t> offsets;
  std::vector<Step> steps;

  std::span<const Step> of(std::uint32_t row) const {
    return {steps.data() + offsets[row], steps.data() + offsets[row + 1]};
  }
};

SystemSteps system_steps(const LetteredSystem& d) {
  const std::size_t n = d.graph.num_vertices();
  SystemSteps out;
  out.offsets.reserve(n + 2);
  out.offsets.push_back(0);
  out.steps.reserve(d.graph.num_edges() + d.initial.size());
  std::vector<std::uint32_t> listed_for(n, kNone);  // listed_for[q'] == row: q' is in the row
  auto add_row = [&](std::uint32_t row, std::span<const std::uint32_t> successors) {
    for (const std::uint32_t q2 : successors) {
      if (listed_for[q2] == row) continue;
      listed_for[q2] = row;
      out.steps.push_back(Step{q2, d.letter[q2]});
    }
    if (out.steps.size() > std::numeric_limits<std::uint32_t>::max()) {
      throw ProductLimit("build_product: the system has more than 2^32 - 1 edges");
    }
    out.offsets.push_back(static_cast<std::uint32_t>(out.steps.size()));
  };
  for (std::uint32_t q = 0; q < n; ++q) add_row(q, d.graph.successors(q));
  add_row(static_cast<std::uint32_t>(n), d.initial);
  return out;
}

/// The |Q| · |S| index, all kNone, or ProductLimit when it cannot sensibly be held.
std::vector<std::uint32_t> dense_index(std::size_t system_states, std::size_t buchi_states) {
  const std::uint64_t entries =
      static_cast<std::uint64_t>(system_states) * static_cast<std::uint64_t>(buchi_states);
  const std::uint64_t bytes = entries * sizeof(std::uint32_t);
  const std::uint64_t memory = physical_memory_bytes();
  if (entries > kMaxIndexEntries || (memory != 0 && bytes > memory / 2)) {
    std::ostringstream message;
    message << "build_product: the dense |Q| × |S| index would have " << entries
            << " entries (" << bytes / (1024 * 1024) << " MiB), more than "
            << (entries > kMaxIndexEntries ? "the 4e9 entries it supports"
                                           : "half of the physical memory")
            << "; " << sizes_of(system_states, buchi_states);
    throw ProductLimit(message.str());
  }
  try {
    std::vector<std::uint32_t> index;
    index.reserve(static_cast<std::size_t>(entries));
    advise_huge_pages(index);
    index.assign(static_cast<std::size_t>(entries), kNone);
    return index;
  } catch (const std::bad_alloc&) {
    throw ProductLimit("build_product: cannot allocate the dense |Q| × |S| index (" +
                       std::to_string(bytes / (1024 * 1024)) + " MiB); " +
                       sizes_of(system_states, buchi_states));
  }
}

/// Breadth-first construction of the reachable product; the state vectors are the queue.
class ProductBuilder {
 public:
  ProductBuilder(const LetteredSystem& d, const Buchi& b, const ProductOptions& options)
      : d_(d),
        b_(b),
        num_buchi_(static_cast<std::uint32_t>(b.num_states())),
        max_states_(std::min<std::size_t>(options.max_states, kNone - 1)),
        successors_(successors_per_letter(b, d.letters)),
        steps_(system_steps(d)) {
    a_.system_states = d.graph.num_vertices();
    a_.buchi_states = b.num_states();
    a_.index = dense_index(a_.system_states, a_.buchi_states);
    reserve();
  }

  Product run() {
    add_start_states();
    for (std::uint32_t p = 0; p < a_.system.size(); ++p) expand(p);
    shrink_unused();
    set_flags();
    return std::move(a_);
  }

 private:
  /// Reserves for every pair that could be reached (up to a cap), so that large products
  /// never regrow and copy: untouched capacity costs address space, not memory, and
  /// `shrink_unused` returns it when the reachable part turns out much smaller.
  void reserve() {
    constexpr std::size_t kMaxReserve = std::size_t{1} << 26;
    const std::size_t pairs = a_.system_states * a_.buchi_states + a_.buchi_states;
    const std::size_t states = std::min({pairs, max_states_ + 1, kMaxReserve});
    a_.system.reserve(states);
    a_.buchi.reserve(states);
    a_.graph.offsets.reserve(states + 1);
    // Edges per state ≈ D's mean out-degree × B's mean successors per letter (an
    // overestimate when B's choices are not all reachable; growth covers the other case).
    const double d_degree = a_.system_states == 0
                                ? 0.0
                                : static_cast<double>(steps_.steps.size()) / a_.system_states;
    const double b_degree =
        successors_.num_vertices() == 0
            ? 0.0
            : static_cast<double>(successors_.num_edges()) / successors_.num_vertices();
    const double edges = static_cast<double>(states) * d_degree * b_degree + 16;
    a_.graph.targets.reserve(static_cast<std::size_t>(std::min(edges, 4.0 * kMaxReserve)));
    advise_huge_pages(a_.system);
    advise_huge_pages(a_.buchi);
    advise_huge_pages(a_.graph.offsets);
    advise_huge_pages(a_.graph.targets);
  }

  /// Gives back reserved capacity when less than half of it was used (cheap then: the copy
  /// is of the small used part).
  void shrink_unused() {
    auto shrink = [](auto& v) {
      if (v.size() < v.capacity() / 2) v.shrink_to_fit();
    };
    shrink(a_.system);
    shrink(a_.buchi);
    shrink(a_.graph.offsets);
    shrink(a_.graph.targets);
  }

  std::uint32_t add_state(std::uint32_t q, std::uint32_t s) {
    if (a_.system.size() >= max_states_) {
      std::ostringstream message;
      message << "build_product: the product automaton D' × B has more than " << max_states_
              << " reachable states (reached " << a_.system.size() + 1
              << ", the limit ProductOptions::max_states is " << max_states_ << "); "
              << sizes_of(a_.system_states, a_.buchi_states);
      throw ProductLimit(message.str());
    }
    a_.system.push_back(q);
    a_.buchi.push_back(s);
    return static_cast<std::uint32_t>(a_.system.size() - 1);
  }

  /// (Start, s0) for each distinct initial s0 of B: A's initial states (Def. 5: Q'_0 × S_0).
  void add_start_states() {
    std::vector<bool> seen(num_buchi_, false);
    for (StateId s0 : b_.initial_states()) {
      if (seen[s0.index()]) continue;
      seen[s0.index()] = true;
      a_.initial.push_back(add_state(Product::kStart, s0.value()));
    }
  }

  std::uint32_t start_row() const { return static_cast<std::uint32_t>(a_.system_states); }

  /// Appends p's edges: (q, s) → (q', s') for q →_D' q' and s → s' on h(q') (Def. 5).
  void expand(std::uint32_t p) {
    const std::uint32_t q = a_.system[p];
    const std::uint32_t s = a_.buchi[p];
    const std::uint32_t row_q = q == Product::kStart ? start_row() : q;
    for (const Step step : steps_.of(row_q)) {
      const std::size_t row = std::size_t{step.letter} * num_buchi_ + s;
      const std::size_t base = std::size_t{step.target} * num_buchi_;
      const std::uint32_t end = successors_.offsets[row + 1];
      for (std::uint32_t e = successors_.offsets[row]; e < end; ++e) {
        const std::uint32_t s2 = successors_.targets[e];
        std::uint32_t& slot = a_.index[base + s2];
        if (slot == kNone) slot = add_state(step.target, s2);
        a_.graph.targets.push_back(slot);
      }
    }
    if (a_.graph.targets.size() > std::numeric_limits<std::uint32_t>::max()) {
      throw ProductLimit("build_product: the product automaton has more than 2^32 - 1 edges; " +
                         sizes_of(a_.system_states, a_.buchi_states));
    }
    a_.graph.offsets.push_back(static_cast<std::uint32_t>(a_.graph.targets.size()));
  }

  /// F_A = Q' × F (Start states included), and the stutter loops of the sound Def. 6 rule.
  /// Both flags depend only on (letter, Büchi state), so they are looked up in two small
  /// tables rather than recomputed per product state.
  void set_flags() {
    const std::size_t S = num_buchi_;
    std::vector<std::uint8_t> accepting_state(S);
    for (std::size_t s = 0; s < S; ++s) {
      accepting_state[s] = b_.is_accepting(StateId(static_cast<std::uint32_t>(s))) ? 1 : 0;
    }
    std::vector<std::uint8_t> halts(d_.letters.size() * S);
    for (std::size_t l = 0; l < d_.letters.size(); ++l) {
      const std::vector<bool> forever = accepts_forever(b_, d_.letters[l]);
      for (std::size_t s = 0; s < S; ++s) halts[l * S + s] = forever[s] ? 1 : 0;
    }
    const std::size_t n = a_.system.size();
    a_.accepting.assign(n, false);
    a_.halting.assign(n, false);
    for (std::size_t p = 0; p < n; ++p) {
      const std::uint32_t q = a_.system[p];
      const std::uint32_t s = a_.buchi[p];
      if (accepting_state[s] != 0) a_.accepting[p] = true;
      if (q != Product::kStart && halts[std::size_t{d_.letter[q]} * S + s] != 0) a_.halting[p] = true;
    }
  }

  const LetteredSystem& d_;
  const Buchi& b_;
  const std::uint32_t num_buchi_;
  const std::size_t max_states_;
  const CsrGraph successors_;
  const SystemSteps steps_;
  Product a_;
};

}  // namespace

std::size_t Product::num_halting() const {
  return static_cast<std::size_t>(std::ranges::count(halting, true));
}

std::optional<std::uint32_t> Product::find(std::uint32_t q, StateId s) const {
  if (q >= system_states || s.index() >= buchi_states) {
    throw std::out_of_range("Product::find: (" + std::to_string(q) + ", " +
                            std::to_string(s.value()) + ") is not a pair of a system state (< " +
                            std::to_string(system_states) + ") and a Büchi state (< " +
                            std::to_string(buchi_states) + "); Start states are not indexed");
  }
  const std::uint32_t p = index[std::size_t{q} * buchi_states + s.index()];
  if (p == kNone) return std::nullopt;
  return p;
}

std::size_t Product::memory_bytes() const {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  auto bits = [](const std::vector<bool>& v) { return (v.capacity() + 7) / 8; };
  return bytes(graph.offsets) + bytes(graph.targets) + bytes(system) + bytes(buchi) +
         bytes(initial) + bytes(index) + bits(accepting) + bits(halting);
}

Product build_product(const LetteredSystem& d, const Buchi& b, const ProductOptions& options) {
  check_system(d);
  if (b.num_states() >= kNone) {
    throw ProductLimit("build_product: the Büchi automaton has too many states for 32-bit ids");
  }
  return ProductBuilder(d, b, options).run();
}

std::vector<bool> accepts_forever(const Buchi& b, Valuation letter) {
  // letter^ω is accepted from s iff s reaches, on edges reading `letter`, a cycle through an
  // accepting state, i.e. a non-trivial SCC of that subgraph holding one.
  CsrGraph g;
  g.offsets.reserve(b.num_states() + 1);
  for (std::size_t s = 0; s < b.num_states(); ++s) {
    for (const Edge& e : b.out(StateId(static_cast<std::uint32_t>(s)))) {
      if (e.guard.matches(letter)) g.targets.push_back(e.to.value());
    }
    g.offsets.push_back(static_cast<std::uint32_t>(g.targets.size()));
  }
  const Sccs sccs = strongly_connected_components(g);
  std::vector<bool> good(sccs.count, false);
  for (std::size_t s = 0; s < b.num_states(); ++s) {
    const std::uint32_t c = sccs.component[s];
    if (b.is_accepting(StateId(static_cast<std::uint32_t>(s))) && !sccs.trivial[c]) good[c] = true;
  }
  std::vector<std::uint32_t> goals;
  for (std::size_t s = 0; s < b.num_states(); ++s) {
    if (good[sccs.component[s]]) goals.push_back(static_cast<std::uint32_t>(s));
  }
  return reachable_from(reversed(g), goals);
}

}  // namespace tlmp::automata
