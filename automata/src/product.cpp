#include "tlmp/automata/product.hpp"

#include <algorithm>
#include <bit>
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

/// No state, no row (32-bit ids: products stop short of it).
constexpr std::uint32_t kNone = ~std::uint32_t{0};

/// The pair index keys (q, s) by 32-bit integers (PairIndex).
constexpr std::uint64_t kMaxKeys = std::uint64_t{1} << 32;
/// The breadth-first queue of `explore` reserves at most this many entries up front.
constexpr std::size_t kMaxReserve = std::size_t{1} << 26;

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

/// B's row of one (letter, s) as the inner loop reads it, in one load: a single successor (the
/// common case: B is often deterministic on a letter) is held directly, so that it costs no
/// second, dependent load; otherwise `first` is the row's offset in successors_per_letter.
struct BuchiRow {
  std::uint32_t first;
  std::uint32_t count;
};

std::vector<BuchiRow> buchi_rows(const CsrGraph& successors) {
  std::vector<BuchiRow> rows(successors.num_vertices());
  for (std::uint32_t row = 0; row < rows.size(); ++row) {
    const std::uint32_t count = successors.end_edge(row) - successors.first_edge(row);
    rows[row] = {count == 1 ? successors.targets[successors.first_edge(row)] : successors.first_edge(row),
                 count};
  }
  return rows;
}

/// One step of D': a distinct successor q' and the first of its letter's rows of B
/// (h(q') · |S|), side by side so that an expansion reads one contiguous run instead of three
/// scattered arrays.
struct Step {
  std::uint32_t target;
  std::uint32_t letter_row;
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

SystemSteps system_steps(const LetteredSystem& d, std::uint32_t buchi_states) {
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
      out.steps.push_back(Step{q2, d.letter[q2] * buchi_states});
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

/// The key space of the pair index: |Q| << shift keys, which must fit 32-bit keys and a
/// bitset of half the physical memory; ProductLimit otherwise.
unsigned pair_shift(std::size_t system_states, std::size_t buchi_states) {
  const unsigned shift =
      buchi_states <= 1 ? 0u : static_cast<unsigned>(std::bit_width(buchi_states - 1));
  const std::uint64_t pairs =
      static_cast<std::uint64_t>(system_states) * static_cast<std::uint64_t>(buchi_states);
  const std::uint64_t keys = static_cast<std::uint64_t>(system_states) << shift;
  const std::uint64_t memory = physical_memory_bytes();
  if (keys > kMaxKeys || (memory != 0 && keys / 8 > memory / 2)) {
    std::ostringstream message;
    message << "build_product: the (q, s) pair index would span |Q| · 2^" << shift << " = "
            << keys << " keys for " << pairs << " pairs, more than "
            << (keys > kMaxKeys ? "the 2^32 keys it supports" : "half of the physical memory")
            << "; " << sizes_of(system_states, buchi_states);
    throw ProductLimit(message.str());
  }
  return shift;
}

/// emit's pair ids are popcounts: on x86-64 it is compiled twice, with the POPCNT instruction
/// and without (for the rare CPUs that lack it; the loader picks one), since the baseline ISA
/// makes std::popcount a library call that costs a fifth of the pass. Not under ThreadSanitizer:
/// its instrumented ifunc resolver runs before the sanitizer's runtime and crashes at load.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(__SANITIZE_THREAD__)
#define TLMP_POPCNT_CLONES __attribute__((target_clones("popcnt", "default")))
#else
#define TLMP_POPCNT_CLONES
#endif

/// Two passes over the reachable product (build_product): `explore` marks the reachable pairs
/// breadth-first and counts the edges; `emit` numbers the states and writes their edges and
/// flags, in id order. Both generate a state's successors the same way (`for_each_successor`);
/// generating them twice costs less than the random reads of a |Q| × |S| id index would.
class ProductBuilder {
 public:
  ProductBuilder(const LetteredSystem& d, const Buchi& b, const ProductOptions& options)
      : d_(d),
        b_(b),
        num_buchi_(static_cast<std::uint32_t>(b.num_states())),
        max_states_(std::min<std::size_t>(options.max_states, kNone - 1)),
        successors_(successors_per_letter(b, d.letters)),
        rows_(buchi_rows(successors_)),
        steps_(system_steps(d, num_buchi_)) {
    a_.system_states = d.graph.num_vertices();
    a_.buchi_states = b.num_states();
    a_.pairs.shift = pair_shift(a_.system_states, a_.buchi_states);
  }

  Product run() {
    add_start_states();
    explore();
    number_pairs();
    emit();
    a_.buchi_moves = successors_;
    return std::move(a_);
  }

 private:
  /// (Start, s0) for each distinct initial s0 of B: A's initial states (Def. 5: Q'_0 × S_0).
  void add_start_states() {
    std::vector<bool> seen(num_buchi_, false);
    for (StateId s0 : b_.initial_states()) {
      if (seen[s0.index()]) continue;
      seen[s0.index()] = true;
      count_state();
      start_buchi_.push_back(s0.value());
    }
  }

  std::uint32_t start_row() const { return static_cast<std::uint32_t>(a_.system_states); }

  /// f(q', s') for each edge (q, s) → (q', s') of A: q →_D' q' and s → s' on h(q') (Def. 5);
  /// `row` is q's row of steps_ (start_row() for Start).
  template <class F>
  void for_each_successor(std::uint32_t row_q, std::uint32_t s, F&& f) const {
    for (const Step step : steps_.of(row_q)) {
      const BuchiRow row = rows_[step.letter_row + s];
      if (row.count == 1) {
        f(step.target, row.first);
        continue;
      }
      for (std::uint32_t e = row.first; e < row.first + row.count; ++e) {
        f(step.target, successors_.targets[e]);
      }
    }
  }

  /// One more reachable state, or ProductLimit beyond max_states.
  void count_state() {
    if (states_ >= max_states_) {
      std::ostringstream message;
      message << "build_product: the product automaton D' × B has more than " << max_states_
              << " reachable states (reached " << states_ + 1
              << ", the limit ProductOptions::max_states is " << max_states_ << "); "
              << sizes_of(a_.system_states, a_.buchi_states);
      throw ProductLimit(message.str());
    }
    ++states_;
  }

  /// Pass 1: the reachable pairs, breadth-first from the Start states, into pairs.bits; the
  /// edges are counted on the way.
  void explore() {
    const unsigned shift = a_.pairs.shift;
    const std::uint64_t keys = std::uint64_t{a_.system_states} << shift;
    a_.pairs.bits.reserve(static_cast<std::size_t>((keys + 63) / 64));
    advise_huge_pages(a_.pairs.bits);
    a_.pairs.bits.assign(static_cast<std::size_t>((keys + 63) / 64), 0);
    std::uint64_t* const bits = a_.pairs.bits.data();
    std::vector<std::uint32_t> queue;  // keys: they fit 32 bits (pair_shift)
    queue.reserve(std::min<std::size_t>({static_cast<std::size_t>(keys), max_states_, kMaxReserve}));
    std::uint64_t edges = 0;
    const auto reach = [&](std::uint32_t q2, std::uint32_t s2) {
      ++edges;
      const std::uint32_t k = (q2 << shift) | s2;
      std::uint64_t& word = bits[k >> 6];
      const std::uint64_t bit = std::uint64_t{1} << (k & 63);
      if ((word & bit) != 0) return;
      count_state();
      word |= bit;
      queue.push_back(k);
    };
    for (const std::uint32_t s0 : start_buchi_) for_each_successor(start_row(), s0, reach);
    const std::uint32_t mask = (std::uint32_t{1} << shift) - 1;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::uint32_t k = queue[head];
      for_each_successor(k >> shift, k & mask, reach);
    }
    if (edges > std::numeric_limits<std::uint32_t>::max()) {
      throw ProductLimit("build_product: the product automaton has more than 2^32 - 1 edges; " +
                         sizes_of(a_.system_states, a_.buchi_states));
    }
    edges_ = static_cast<std::size_t>(edges);
  }

  /// The ids: the Start states first, then the reachable pairs by key (rank in pairs.bits).
  void number_pairs() {
    PairIndex& pairs = a_.pairs;
    pairs.first_id.resize(pairs.bits.size());
    auto next = static_cast<std::uint32_t>(start_buchi_.size());
    for (std::size_t w = 0; w < pairs.bits.size(); ++w) {
      pairs.first_id[w] = next;
      next += static_cast<std::uint32_t>(std::popcount(pairs.bits[w]));
    }
  }

  /// Pass 2: every state in id order, with its edges (CSR) and its flags — F_A = Q' × F (Start
  /// states included) and the stutter loops of the sound Def. 6 rule, which depend only on
  /// (letter, Büchi state) and are looked up in two small tables.
  TLMP_POPCNT_CLONES void emit() {
    const std::size_t n = states_;
    allocate(a_.system, n);
    allocate(a_.buchi, n);
    allocate(a_.graph.offsets, n + 1);
    allocate(a_.graph.targets, edges_);
    a_.accepting.assign(n, false);
    a_.halting.assign(n, false);
    const std::vector<std::uint8_t> accepting = accepting_states();
    const std::vector<std::uint8_t> halts = halting_table();
    const PairIndex& pairs = a_.pairs;
    const unsigned shift = pairs.shift;
    std::uint32_t* target = a_.graph.targets.data();
    std::uint32_t* const targets = target;
    const auto write = [&](std::uint32_t q2, std::uint32_t s2) {
      *target++ = pairs.id(PairIndex::key(q2, s2, shift));
    };
    std::uint32_t p = 0;
    a_.graph.offsets[0] = 0;
    const auto add = [&](std::uint32_t q, std::uint32_t s, std::uint32_t row) {
      a_.system[p] = q;
      a_.buchi[p] = s;
      if (accepting[s] != 0) a_.accepting[p] = true;
      if (q != Product::kStart && halts[std::size_t{d_.letter[q]} * num_buchi_ + s] != 0) {
        a_.halting[p] = true;
      }
      for_each_successor(row, s, write);
      a_.graph.offsets[++p] = static_cast<std::uint32_t>(target - targets);
    };
    for (const std::uint32_t s0 : start_buchi_) {
      a_.initial.push_back(ProductStateId(p));
      add(Product::kStart, s0, start_row());
    }
    for (std::size_t w = 0; w < pairs.bits.size(); ++w) {
      for (std::uint64_t bits = pairs.bits[w]; bits != 0; bits &= bits - 1) {
        const std::uint64_t k = w * 64 + static_cast<unsigned>(std::countr_zero(bits));
        const auto q = static_cast<std::uint32_t>(k >> shift);
        add(q, static_cast<std::uint32_t>(k & ((std::uint64_t{1} << shift) - 1)), q);
      }
    }
  }

  /// v sized n without a copy or a regrowth (huge pages for the large ones).
  static void allocate(std::vector<std::uint32_t>& v, std::size_t n) {
    v.reserve(n);
    advise_huge_pages(v);
    v.resize(n);
  }

  std::vector<std::uint8_t> accepting_states() const {
    std::vector<std::uint8_t> accepting(num_buchi_);
    for (std::uint32_t s = 0; s < num_buchi_; ++s) accepting[s] = b_.is_accepting(StateId(s)) ? 1 : 0;
    return accepting;
  }

  /// halts[letter · |S| + s]: B accepts letter^ω from s.
  std::vector<std::uint8_t> halting_table() const {
    std::vector<std::uint8_t> halts(d_.letters.size() * num_buchi_);
    for (std::size_t l = 0; l < d_.letters.size(); ++l) {
      const std::vector<bool> forever = accepts_forever(b_, d_.letters[l]);
      for (std::size_t s = 0; s < num_buchi_; ++s) halts[l * num_buchi_ + s] = forever[s] ? 1 : 0;
    }
    return halts;
  }

  const LetteredSystem& d_;
  const Buchi& b_;
  const std::uint32_t num_buchi_;
  const std::size_t max_states_;
  const CsrGraph successors_;  ///< successors_per_letter; kept as Product::buchi_moves
  const std::vector<BuchiRow> rows_;  ///< successors_ as for_each_successor reads it
  const SystemSteps steps_;
  std::vector<std::uint32_t> start_buchi_;  ///< s0 of each Start state, by id
  std::size_t states_ = 0;
  std::size_t edges_ = 0;
  Product a_;
};
}  // namespace

std::size_t Product::num_halting() const {
  return static_cast<std::size_t>(std::ranges::count(halting, true));
}

std::optional<ProductStateId> Product::find(std::uint32_t q, StateId s) const {
  if (q >= system_states || s.index() >= buchi_states) {
    throw std::out_of_range("Product::find: (" + std::to_string(q) + ", " +
                            std::to_string(s.value()) + ") is not a pair of a system state (< " +
                            std::to_string(system_states) + ") and a Büchi state (< " +
                            std::to_string(buchi_states) + "); Start states are not indexed");
  }
  const std::uint64_t key = PairIndex::key(q, s.value(), pairs.shift);
  if (!pairs.contains(key)) return std::nullopt;
  return ProductStateId(pairs.id(key));
}

std::size_t Product::memory_bytes() const {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  auto bits = [](const std::vector<bool>& v) { return (v.capacity() + 7) / 8; };
  return bytes(graph.offsets) + bytes(graph.targets) + bytes(system) + bytes(buchi) +
         bytes(initial) + bytes(pairs.bits) + bytes(pairs.first_id) + bits(accepting) +
         bits(halting) + bytes(buchi_moves.offsets) + bytes(buchi_moves.targets);
}

Product build_product(const LetteredSystem& d, const Buchi& b, const ProductOptions& options) {
  check_system(d);
  if (b.num_states() >= kNone) {
    throw ProductLimit("build_product: the Büchi automaton has too many states for 32-bit ids");
  }
  if (static_cast<std::uint64_t>(d.letters.size()) * b.num_states() >= kNone) {
    throw ProductLimit("build_product: " + std::to_string(d.letters.size()) + " letters × " +
                       std::to_string(b.num_states()) +
                       " Büchi states are too many rows of B's moves for 32-bit ids");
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
