#pragma once
/// \file
/// The product automaton A = D' × B of the paper (Sec. V, Def. 5) with the stutter extension
/// (Def. 6), built on the fly from the reachable states only, for any labelled transition
/// system D — the triangle FTS of the abstraction module, or a plain graph in tests.
///
/// D' adds the `Start` state with an edge to every initial state of D and the dummy
/// observation; A's initial states are (Start, s0) for s0 ∈ S0, and (q, s) → (q', s') iff
/// q →_D' q' and s → s' in B on h(q') — the transition reads the label of the *target*, so
/// (q, s) means "in q, B in s after reading h(q)".
///
/// Stutter extension. Def. 6 adds a self-loop to product states without successors, which
/// models the robot halting in q (Assumption 1(iii): the last controller stops it at the
/// centroid), so that the word continues with h(q) forever. tlmp uses the sound form of that
/// rule: (q, s) gets the stutter loop iff B accepts h(q)^ω from s — then halting there
/// satisfies what is left of φ, whether or not (q, s) is blocking. Such states are `halting`;
/// a lasso whose cycle is that loop is accepting. (Every loop Def. 6 adds on a state from
/// which B accepts h(q)^ω is kept; a loop on a state from which it does not would give a plan
/// whose continuous run violates φ, so it is not added.)

#include <bit>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <ranges>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "tlmp/automata/buchi.hpp"
#include "tlmp/automata/graph.hpp"
#include "tlmp/core/strong_id.hpp"

namespace tlmp::automata {

/// Tag of ProductStateId.
struct ProductStateTag;
/// A state of the product A = D' × B (Def. 5): an index into the per-state vectors of Product
/// and Policy through `index()`. The (Start, s0) states are real states like any other; that a
/// state's D' component is Start is Product::system[p] == Product::kStart, a D' state, not an id.
using ProductStateId = core::StrongId<ProductStateTag>;

/// "No product state", for the per-state arrays whose entries may have none (Policy::next),
/// where std::optional would double the entry's 4 bytes on the hot backward pass. It is no state
/// of any product: build_product numbers at most 2^32 - 2 states. Interfaces that may return
/// nothing (Product::find, best_lasso's start) use std::optional instead.
inline constexpr ProductStateId kNoProductState{~std::uint32_t{0}};

/// D' as the product needs it: D's states 0 … n-1 in CSR form, the letter (valuation over B's
/// propositions) each state is observed as, the initial states Q0, and optional costs.
/// The Start state of D' is implicit (it is not a vertex of `graph`).
struct LetteredSystem {
  CsrGraph graph;
  /// letter[q] indexes `letters`: equal observations share a letter.
  std::vector<std::uint32_t> letter;
  /// Distinct valuations over the automaton's propositions (names B does not know are dropped:
  /// they cannot affect its guards).
  std::vector<Valuation> letters;
  std::vector<std::uint32_t> initial;
  /// Cost of each edge of `graph` (parallel to graph.targets); empty means unit costs (hops).
  std::vector<double> edge_cost;
  /// Cost of halting in q (the stutter loop), per state; empty means 0.
  std::vector<double> halt_cost;
  /// Cost of Start → q0 per entry of `initial`; empty means 0.
  std::vector<double> initial_cost;
};

/// The labelled-transition concept: num_states(), initial_states(),
/// successors(q) and label(q) (a range of proposition names), with q convertible from and to
/// an index through the system's own state type (a strong id with index() or a plain integer).
template <class D>
concept LabelledTransitionSystem = requires(const D& d) {
  { d.num_states() } -> std::convertible_to<std::size_t>;
  { d.initial_states() } -> std::ranges::range;
  { *std::ranges::begin(d.initial_states()) };
};

namespace product_detail {
template <class Id>
std::uint32_t to_index(Id id) {
  if constexpr (std::integral<Id>) {
    return static_cast<std::uint32_t>(id);
  } else {
    return static_cast<std::uint32_t>(id.index());
  }
}
/// The system's state with index i: a plain integer, or a strong id built from its rep_type.
template <class Id>
Id from_index(std::size_t i) {
  if constexpr (std::integral<Id>) {
    return static_cast<Id>(i);
  } else {
    return Id(static_cast<typename Id::rep_type>(i));
  }
}
/// Interns the valuation of one label (a range of names) over `b`'s propositions.
std::uint32_t intern_letter(LetteredSystem& s, const Buchi& b,
                            const std::vector<std::string>& names);
}  // namespace product_detail

/// The LetteredSystem of any labelled transition system `d` as seen by automaton `b`
/// (unit costs). A `label_id(q)` member, when `d` has one, is used to compute each distinct
/// label's letter once.
template <LabelledTransitionSystem D>
LetteredSystem lettered_system(const D& d, const Buchi& b) {
  using State = std::remove_cvref_t<std::ranges::range_value_t<decltype(d.initial_states())>>;
  LetteredSystem s;
  const std::size_t n = d.num_states();
  s.graph.offsets.assign(1, 0);
  s.graph.offsets.reserve(n + 1);
  s.letter.resize(n);
  std::vector<std::uint32_t> letter_of_label;  // label_id → letter, when d has label ids
  for (std::size_t i = 0; i < n; ++i) {
    const State q = product_detail::from_index<State>(i);
    for (const auto& t : d.successors(q)) s.graph.targets.push_back(product_detail::to_index(t));
    s.graph.offsets.push_back(static_cast<std::uint32_t>(s.graph.targets.size()));
    std::vector<std::string> names;
    if constexpr (requires { { d.label_id(q) } -> std::convertible_to<std::uint32_t>; }) {
      const std::uint32_t id = d.label_id(q);
      if (id >= letter_of_label.size()) letter_of_label.resize(id + 1, ~std::uint32_t{0});
      if (letter_of_label[id] == ~std::uint32_t{0}) {
        for (const auto& name : d.label(q)) names.emplace_back(name);
        letter_of_label[id] = product_detail::intern_letter(s, b, names);
      }
      s.letter[i] = letter_of_label[id];
    } else {
      for (const auto& name : d.label(q)) names.emplace_back(name);
      s.letter[i] = product_detail::intern_letter(s, b, names);
    }
  }
  for (const auto& q0 : d.initial_states()) s.initial.push_back(product_detail::to_index(q0));
  return s;
}

struct ProductOptions {
  /// Limit on reachable product states: beyond it build_product throws ProductLimit.
  std::size_t max_states = 100'000'000;
};

/// Thrown when the product exceeds ProductOptions::max_states (or 2^32 - 2 states).
class ProductLimit : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Which (q, s) pairs with q a state of D are product states, and their ids: one bit per key
/// (q << shift) | s (shift = ⌈log2 |S|⌉, so that a key splits into q and s without a
/// division), and per 64-bit word the id of its first set bit. The ids of the pairs are their
/// ranks in key order after the Start states, so the map is a bit test and a popcount on 1 bit
/// per pair (plus 1/16 of a word) instead of a 32-bit index entry per pair: a 20,000 × 16
/// product has a 40 KiB bitset, which stays in cache where a 1.25 MiB index does not.
struct PairIndex {
  unsigned shift = 0;
  std::vector<std::uint64_t> bits;
  std::vector<std::uint32_t> first_id;  ///< per word of `bits`

  static std::uint64_t key(std::uint32_t q, std::uint32_t s, unsigned shift) {
    return (std::uint64_t{q} << shift) | s;
  }
  bool contains(std::uint64_t key) const {
    return ((bits[key >> 6] >> (key & 63)) & 1) != 0;
  }
  /// The id of a key that `contains`.
  std::uint32_t id(std::uint64_t key) const {
    const std::uint64_t below = bits[key >> 6] & ((std::uint64_t{1} << (key & 63)) - 1);
    return first_id[key >> 6] + static_cast<std::uint32_t>(std::popcount(below));
  }
};

/// The reachable part of A = D' × B with the stutter extension. Product state p is the pair
/// (system[p.index()], buchi[p.index()]); system[p] == kStart for the (Start, s0) states, which
/// are exactly the initial ones and come first; the other states follow in increasing (q, s)
/// order, so that the Büchi states of one triangle sit side by side. The per-state vectors are
/// indexed by ProductStateId::index(); `graph` holds the ids' raw values (CsrGraph is untyped).
struct Product {
  /// The D' state Start in `system` (a state of D', not of A: no D state has this index).
  static constexpr std::uint32_t kStart = ~std::uint32_t{0};

  CsrGraph graph;  ///< →_A (without the stutter loops, which `halting` records)
  /// The D' component of each state: a state of the LetteredSystem, or kStart.
  std::vector<std::uint32_t> system;
  /// The Büchi component of each state (a StateId's value).
  std::vector<std::uint32_t> buchi;
  /// A's initial states (Start, s0), one per initial state s0 of B.
  std::vector<ProductStateId> initial;
  std::vector<bool> accepting;  ///< F_A = Q' × F
  std::vector<bool> halting;    ///< has the stutter loop: B accepts h(q)^ω from buchi[p]
  std::size_t system_states = 0;
  std::size_t buchi_states = 0;

  std::size_t num_states() const { return system.size(); }
  std::size_t num_edges() const { return graph.num_edges(); }
  std::size_t num_halting() const;
  /// The product state (q, s), if reachable; O(1) (`pairs`). For real states
  /// only: throws std::out_of_range unless q < system_states and s < buchi_states.
  std::optional<ProductStateId> find(std::uint32_t q, StateId s) const;
  /// Bytes held by the product's vectors (the figure reported next to its size).
  std::size_t memory_bytes() const;

  /// The reachable (q, s) pairs and their ids (find).
  PairIndex pairs;

  /// B's moves as the product read them, per letter of the LetteredSystem it was built from:
  /// row letter · |S| + s lists the distinct s' with s → s' on that letter, sorted. With
  /// `pairs` it gives A's predecessors without a reversed copy of `graph`: the predecessors of
  /// (q', s') are the reachable (q, s) with q → q' in D and s' in row h(q') · |S| + s, which is
  /// how the hops search walks A backwards (feedback_policy). build_product fills it; a
  /// Product assembled by hand leaves it without rows, and the searches then reverse `graph`.
  CsrGraph buchi_moves;
};

/// Builds the reachable product from the (Start, s0) states in two passes: a breadth-first
/// search marks the reachable pairs (and counts the edges, so that the CSR arrays are
/// allocated once at their size), then the states are numbered (Start states, then pairs in
/// (q, s) order) and their edges written in CSR order, each edge once: repeated D edges and B
/// edges with different guards to one target do not repeat it. Throws ProductLimit beyond
/// options.max_states or when the pair index cannot be held, std::invalid_argument for a
/// malformed LetteredSystem.
Product build_product(const LetteredSystem& d, const Buchi& b, const ProductOptions& options = {});

/// Whether B accepts letter^ω from each state: result[s] (the stutter condition above),
/// computed on the subgraph of edges whose guards `letter` satisfies.
std::vector<bool> accepts_forever(const Buchi& b, Valuation letter);

}  // namespace tlmp::automata
