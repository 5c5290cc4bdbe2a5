#include "tlmp/automata/emptiness.hpp"

#include <algorithm>
#include <cstdint>
#include <deque>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace tlmp::automata {

namespace {

/// "No state" / "not yet numbered" in the dense per-state arrays below.
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

StateId state_id(std::size_t i) { return StateId(static_cast<std::uint32_t>(i)); }

/// The letter read on an edge: any letter satisfying the cube will do; the one with exactly the
/// positive literals true is always one (a stored guard is satisfiable, so pos ∩ neg = ∅).
Valuation letter_on(const Edge& e) { return e.guard.pos; }

/// The automaton's state graph in CSR form, edges in `out` order (guards dropped), so that
/// the shared Tarjan of graph.cpp explores it in the order the tests document.
CsrGraph state_graph(const Buchi& a) {
  CsrGraph g;
  g.offsets.reserve(a.num_states() + 1);
  g.targets.reserve(a.num_edges());
  for (std::size_t s = 0; s < a.num_states(); ++s) {
    for (const Edge& e : a.out(state_id(s))) g.targets.push_back(e.to.value());
    g.offsets.push_back(static_cast<std::uint32_t>(g.targets.size()));
  }
  return g;
}

/// A path of states with the letter read on each of its steps.
struct Path {
  std::vector<StateId> states;
  std::vector<Valuation> letters;  ///< letters[i]: from states[i] to states[i+1]
};

/// Walks BFS parent pointers back from `end`.
Path path_to(std::uint32_t end, const std::vector<std::uint32_t>& parent,
             const std::vector<Valuation>& parent_letter) {
  Path path;
  for (std::uint32_t s = end; s != kNone; s = parent[s]) {
    path.states.push_back(state_id(s));
    if (parent[s] != kNone) path.letters.push_back(parent_letter[s]);
  }
  std::reverse(path.states.begin(), path.states.end());
  std::reverse(path.letters.begin(), path.letters.end());
  return path;
}

/// Shortest path (breadth-first, all initial states as sources) from an initial state to a
/// state satisfying `is_target`; the caller guarantees one is reachable.
template <class IsTarget>
Path shortest_path_to(const Buchi& a, IsTarget is_target) {
  std::vector<std::uint32_t> parent(a.num_states(), kNone);
  std::vector<Valuation> parent_letter(a.num_states(), 0);
  std::vector<bool> seen(a.num_states(), false);
  std::deque<std::uint32_t> queue;
  for (StateId s : a.initial_states()) {
    if (is_target(s.index())) return path_to(s.value(), parent, parent_letter);
    seen[s.index()] = true;
    queue.push_back(s.value());
  }
  while (!queue.empty()) {
    const std::uint32_t u = queue.front();
    queue.pop_front();
    for (const Edge& e : a.out(state_id(u))) {
      const std::uint32_t v = e.to.value();
      if (seen[v]) continue;
      seen[v] = true;
      parent[v] = u;
      parent_letter[v] = letter_on(e);
      // Every state of distance d is discovered before any of distance d+1, so the first
      // target discovered is a nearest one.
      if (is_target(v)) return path_to(v, parent, parent_letter);
      queue.push_back(v);
    }
  }
  throw std::logic_error("shortest_path_to: no target reachable");
}

/// Shortest cycle through `start` that stays inside its component (breadth-first from `start`
/// until an edge back to it). The states of the cycle are returned without repeating `start`;
/// the last letter closes the cycle.
Path shortest_cycle_through(const Buchi& a, const Sccs& sccs, std::uint32_t start) {
  const std::uint32_t c = sccs.component[start];
  std::vector<std::uint32_t> parent(a.num_states(), kNone);
  std::vector<Valuation> parent_letter(a.num_states(), 0);
  std::vector<bool> seen(a.num_states(), false);
  std::deque<std::uint32_t> queue{start};
  seen[start] = true;
  while (!queue.empty()) {
    const std::uint32_t u = queue.front();
    queue.pop_front();
    for (const Edge& e : a.out(state_id(u))) {
      const std::uint32_t v = e.to.value();
      if (v == start) {
        Path cycle = path_to(u, parent, parent_letter);
        cycle.letters.push_back(letter_on(e));
        return cycle;
      }
      if (seen[v] || sccs.component[v] != c) continue;
      seen[v] = true;
      parent[v] = u;
      parent_letter[v] = letter_on(e);
      queue.push_back(v);
    }
  }
  throw std::logic_error("shortest_cycle_through: the component is trivial");
}

Lasso make_lasso(Path prefix, Path cycle) {
  // The prefix path ends at cycle[0]: that state belongs to the cycle, not the prefix.
  prefix.states.pop_back();
  return Lasso{std::move(prefix.states), std::move(cycle.states), std::move(prefix.letters),
               std::move(cycle.letters)};
}

// ---- nested depth-first search ----

/// Nested DFS (Courcoubetis, Vardi, Wolper, Yannakakis 1992) with the refinement of Holzmann,
/// Peled and Yannakakis (1996) that SPIN implements: the inner search, started from an
/// accepting state in the outer search's postorder, stops as soon as it meets any state on the
/// outer stack (all of them reach the seed, so this closes a cycle through the seed). Inner
/// marks are shared by all inner searches, which keeps the whole search linear. Both searches
/// keep explicit stacks of (state, next edge), so the witness is read off the two stacks.
class NestedDfs {
 public:
  explicit NestedDfs(const Buchi& a)
      : a_(a),
        outer_seen_(a.num_states(), false),
        inner_seen_(a.num_states(), false),
        on_outer_stack_(a.num_states(), false) {}

  std::optional<Lasso> run() {
    for (StateId root : a_.initial_states()) {
      if (outer_seen_[root.index()]) continue;
      if (auto lasso = outer_search(root.value())) return lasso;
    }
    return std::nullopt;
  }

 private:
  struct Frame {
    std::uint32_t state;
    std::size_t next_edge;
  };

  std::optional<Lasso> outer_search(std::uint32_t root) {
    push_outer(root);
    while (!outer_.empty()) {
      Frame& frame = outer_.back();
      const auto edges = a_.out(state_id(frame.state));
      if (frame.next_edge < edges.size()) {
        const std::uint32_t w = edges[frame.next_edge++].to.value();
        if (!outer_seen_[w]) push_outer(w);  // invalidates `frame`
        continue;
      }
      const std::uint32_t v = frame.state;
      if (a_.is_accepting(state_id(v))) {
        if (auto hit = inner_search(v)) return lasso_from_stacks(*hit);
      }
      on_outer_stack_[v] = false;
      outer_.pop_back();
    }
    return std::nullopt;
  }

  void push_outer(std::uint32_t v) {
    outer_seen_[v] = true;
    on_outer_stack_[v] = true;
    outer_.push_back(Frame{v, 0});
  }

  /// Searches from `seed` for a state on the outer stack; returns it, with the path from the
  /// seed left on `inner_`.
  std::optional<std::uint32_t> inner_search(std::uint32_t seed) {
    inner_.clear();
    inner_seen_[seed] = true;
    inner_.push_back(Frame{seed, 0});
    while (!inner_.empty()) {
      Frame& frame = inner_.back();
      const auto edges = a_.out(state_id(frame.state));
      if (frame.next_edge < edges.size()) {
        const std::uint32_t w = edges[frame.next_edge++].to.value();
        if (on_outer_stack_[w]) return w;
        if (!inner_seen_[w]) {
          inner_seen_[w] = true;
          inner_.push_back(Frame{w, 0});  // invalidates `frame`
        }
        continue;
      }
      inner_.pop_back();
    }
    return std::nullopt;
  }

  /// The letter of the edge a frame last took (its next_edge was advanced past it).
  Valuation letter_taken(const Frame& frame) const {
    return letter_on(a_.out(state_id(frame.state))[frame.next_edge - 1]);
  }

  /// Outer stack S[0..k] (S[k] the seed), inner stack I[0..j-1] (I[0] the seed) whose top
  /// reaches `hit` = S[i]: the lasso is S[0..i-1] (S[i..k] I[1..j-1])^ω.
  Lasso lasso_from_stacks(std::uint32_t hit) const {
    std::size_t i = 0;
    while (outer_[i].state != hit) ++i;
    Lasso lasso;
    for (std::size_t l = 0; l < i; ++l) {
      lasso.prefix.push_back(state_id(outer_[l].state));
      lasso.prefix_letters.push_back(letter_taken(outer_[l]));
    }
    for (std::size_t l = i; l < outer_.size(); ++l) {
      lasso.cycle.push_back(state_id(outer_[l].state));
      if (l + 1 < outer_.size()) lasso.cycle_letters.push_back(letter_taken(outer_[l]));
    }
    for (std::size_t l = 0; l < inner_.size(); ++l) {
      if (l > 0) lasso.cycle.push_back(state_id(inner_[l].state));
      lasso.cycle_letters.push_back(letter_taken(inner_[l]));
    }
    return lasso;
  }

  const Buchi& a_;
  std::vector<bool> outer_seen_;
  std::vector<bool> inner_seen_;
  std::vector<bool> on_outer_stack_;
  std::vector<Frame> outer_;
  std::vector<Frame> inner_;
};

// ---- products ----

/// Builds the reachable part of a product automaton whose states are encoded as 64-bit keys:
/// `successors(key, emit)` calls `emit(successor_key, guard)` for each edge, and
/// `accepting(key)` gives the acceptance of a state. Product state ids follow discovery order.
template <class Accepting, class Successors>
Buchi explore_product(std::vector<std::string> propositions,
                      const std::vector<std::uint64_t>& initial_keys, Accepting accepting,
                      Successors successors) {
  Buchi product(std::move(propositions));
  std::unordered_map<std::uint64_t, StateId> ids;
  std::vector<std::uint64_t> keys;  // keys[id]: doubles as the exploration queue
  auto id_of = [&](std::uint64_t key) {
    auto [it, inserted] = ids.try_emplace(key, StateId{});
    if (inserted) {
      it->second = product.add_state(accepting(key));
      keys.push_back(key);
    }
    return it->second;
  };
  for (std::uint64_t key : initial_keys) product.add_initial(id_of(key));
  for (std::size_t next = 0; next < keys.size(); ++next) {
    const std::uint64_t key = keys[next];
    const StateId from = state_id(next);
    successors(key,
               [&](std::uint64_t to, Cube guard) { product.add_edge(from, id_of(to), guard); });
  }
  return product;
}

/// The union of the two proposition tables: a's in order, then b's that a lacks.
std::vector<std::string> union_of_propositions(const Buchi& a, const Buchi& b) {
  std::vector<std::string> all = a.propositions();
  for (const auto& p : b.propositions()) {
    if (!a.proposition_index(p)) all.push_back(p);
  }
  return all;
}

}  // namespace

Sccs strongly_connected_components(const Buchi& a) {
  return strongly_connected_components(state_graph(a));
}

std::optional<Lasso> find_accepting_lasso(const Buchi& a) {
  // Paper Sec. IV-D / V: SCCs of the reachable part; a non-trivial SCC with an accepting state
  // carries an accepting run, and a lasso through its nearest accepting state is the plan. A
  // component holding one reachable state holds only reachable ones (they reach each other).
  const CsrGraph g = state_graph(a);
  std::vector<std::uint32_t> initial;
  for (StateId s : a.initial_states()) initial.push_back(s.value());
  const std::vector<bool> reachable = reachable_from(g, initial);
  const Sccs sccs = strongly_connected_components(g);
  auto is_target = [&](std::size_t s) {
    return reachable[s] && !sccs.trivial[sccs.component[s]] && a.is_accepting(state_id(s));
  };
  bool any = false;
  for (std::size_t s = 0; s < a.num_states() && !any; ++s) any = is_target(s);
  if (!any) return std::nullopt;
  Path prefix = shortest_path_to(a, is_target);
  Path cycle = shortest_cycle_through(a, sccs, prefix.states.back().value());
  return make_lasso(std::move(prefix), std::move(cycle));
}

std::optional<Lasso> find_accepting_lasso_ndfs(const Buchi& a) { return NestedDfs(a).run(); }

bool is_accepting_lasso(const Buchi& a, const Lasso& lasso) {
  if (lasso.cycle.empty()) return false;
  if (lasso.prefix_letters.size() != lasso.prefix.size()) return false;
  if (lasso.cycle_letters.size() != lasso.cycle.size()) return false;
  auto valid = [&](StateId s) { return s.index() < a.num_states(); };
  if (!std::ranges::all_of(lasso.prefix, valid) || !std::ranges::all_of(lasso.cycle, valid)) {
    return false;
  }
  const std::size_t num_props = a.propositions().size();
  const Valuation alphabet = num_props >= 64 ? ~Valuation{0} : (Valuation{1} << num_props) - 1;
  auto in_alphabet = [&](Valuation v) { return (v & ~alphabet) == 0; };
  if (!std::ranges::all_of(lasso.prefix_letters, in_alphabet) ||
      !std::ranges::all_of(lasso.cycle_letters, in_alphabet)) {
    return false;
  }
  const StateId start = lasso.prefix.empty() ? lasso.cycle.front() : lasso.prefix.front();
  if (std::ranges::find(a.initial_states(), start) == a.initial_states().end()) return false;

  auto step = [&](StateId from, StateId to, Valuation letter) {
    return std::ranges::any_of(
        a.out(from), [&](const Edge& e) { return e.to == to && e.guard.matches(letter); });
  };
  // The run visits prefix…, cycle…, then cycle[0] again.
  std::vector<StateId> run = lasso.prefix;
  run.insert(run.end(), lasso.cycle.begin(), lasso.cycle.end());
  run.push_back(lasso.cycle.front());
  std::vector<Valuation> letters = lasso.prefix_letters;
  letters.insert(letters.end(), lasso.cycle_letters.begin(), lasso.cycle_letters.end());
  for (std::size_t i = 0; i < letters.size(); ++i) {
    if (!step(run[i], run[i + 1], letters[i])) return false;
  }
  return std::ranges::any_of(lasso.cycle, [&](StateId s) { return a.is_accepting(s); });
}

logic::LassoWord word_of(const Buchi& a, const Lasso& lasso) {
  logic::LassoWord w;
  for (Valuation v : lasso.prefix_letters) w.prefix.push_back(letter_of(a, v));
  for (Valuation v : lasso.cycle_letters) w.cycle.push_back(letter_of(a, v));
  return w;
}

bool accepts(const Buchi& a, const logic::LassoWord& w) {
  if (w.cycle.empty()) throw std::invalid_argument("accepts: the word's cycle is empty");
  // Position i of u v^ω for i < n = |u| + |v| represents every later position with the same
  // letter and future; the successor of n-1 is |u|.
  const std::size_t n = w.prefix.size() + w.cycle.size();
  std::vector<Valuation> letter(n);
  for (std::size_t i = 0; i < n; ++i) letter[i] = valuation_of(a, w.at(i));
  auto next = [&](std::size_t i) { return i + 1 < n ? i + 1 : w.prefix.size(); };

  // A run of `a` on w is a path of the product in (state, position); it is accepting iff it
  // visits accepting states infinitely often, so w ∈ L(a) iff the product is non-empty.
  std::vector<std::uint64_t> initial;
  for (StateId s : a.initial_states()) initial.push_back(std::uint64_t{s.value()} * n);
  const Buchi product = explore_product(
      {}, initial, [&](std::uint64_t key) { return a.is_accepting(state_id(key / n)); },
      [&](std::uint64_t key, auto emit) {
        const std::size_t i = key % n;
        for (const Edge& e : a.out(state_id(key / n))) {
          if (!e.guard.matches(letter[i])) continue;
          emit(std::uint64_t{e.to.value()} * n + next(i), Cube::top());
        }
      });
  return find_accepting_lasso(product).has_value();
}

bool is_empty(const Tgba& a) {
  CsrGraph g;
  for (std::size_t s = 0; s < a.num_states(); ++s) {
    for (const Edge& e : a.out(state_id(s))) g.targets.push_back(e.to.value());
    g.offsets.push_back(static_cast<std::uint32_t>(g.targets.size()));
  }
  std::vector<std::uint32_t> initial;
  for (StateId s : a.initial_states()) initial.push_back(s.value());
  const std::vector<bool> reachable = reachable_from(g, initial);
  const Sccs sccs = strongly_connected_components(g);
  const std::uint64_t all =
      a.num_sets() >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << a.num_sets()) - 1;
  // An accepting run eventually stays in one SCC and takes every set's edges in it infinitely
  // often; conversely such an SCC is a cycle through one edge of each set.
  std::vector<std::uint64_t> marks_inside(sccs.count, 0);
  for (std::size_t s = 0; s < a.num_states(); ++s) {
    if (!reachable[s]) continue;
    for (const Edge& e : a.out(state_id(s))) {
      if (sccs.component[e.to.index()] == sccs.component[s]) {
        marks_inside[sccs.component[s]] |= e.marks | (std::uint64_t{1} << 63);
      }
    }
  }
  return std::none_of(marks_inside.begin(), marks_inside.end(), [&](std::uint64_t m) {
    return (m >> 63 & 1) != 0 && (m & all) == all;
  });
}

Buchi degeneralize(const Tgba& a) {
  const unsigned k = a.num_sets();
  Buchi b(a.propositions());
  b.name = a.name;
  // Key (q, i) = q * (k + 1) + i; level k is the accepting copy, whose successors start again
  // from level 0.
  std::unordered_map<std::uint64_t, std::uint32_t> id;
  std::vector<std::uint64_t> queue;
  auto state_of = [&](std::uint64_t key) {
    auto [it, fresh] = id.emplace(key, 0);
    if (fresh) {
      if (id.size() > kMaxDegeneralizedStates) {
        throw std::length_error("degeneralize: more than " +
                                std::to_string(kMaxDegeneralizedStates) + " states");
      }
      it->second = b.add_state(k == 0 || key % (k + 1) == k).value();
      queue.push_back(key);
    }
    return StateId(it->second);
  };
  for (StateId q : a.initial_states()) b.add_initial(state_of(std::uint64_t{q.value()} * (k + 1)));
  for (std::size_t next = 0; next < queue.size(); ++next) {
    const std::uint64_t key = queue[next];
    const StateId from = StateId(id.at(key));
    const std::uint64_t q = key / (k + 1);
    const unsigned level = key % (k + 1) == k ? 0 : static_cast<unsigned>(key % (k + 1));
    for (const Edge& e : a.out(state_id(q))) {
      unsigned to_level = level;
      while (to_level < k && (e.marks >> to_level & 1) != 0) ++to_level;
      if (k == 0) to_level = 0;
      b.add_edge(from, state_of(std::uint64_t{e.to.value()} * (k + 1) + to_level), e.guard);
    }
  }
  return b;
}

std::optional<logic::LassoWord> intersection_witness(const Buchi& a, const Buchi& b) {
  const std::vector<std::string> propositions = union_of_propositions(a, b);
  const Buchi a2 = with_propositions(a, propositions);
  const Buchi b2 = with_propositions(b, propositions);
  const std::uint64_t nb = b2.num_states();
  // States (p, q, copy). Copy 0 waits for an accepting state of a, copy 1 for one of b; the
  // copy switches on leaving such a state, and the accepting states are a's in copy 0, so an
  // accepting run of the product alternates forever between F_a and F_b (the standard
  // two-copy construction for the intersection of Büchi automata).
  auto key_of = [&](std::uint64_t p, std::uint64_t q, std::uint64_t copy) {
    return (p * nb + q) * 2 + copy;
  };
  auto p_of = [&](std::uint64_t key) { return state_id(key / 2 / nb); };
  auto q_of = [&](std::uint64_t key) { return state_id(key / 2 % nb); };
  std::vector<std::uint64_t> initial;
  for (StateId p : a2.initial_states()) {
    for (StateId q : b2.initial_states()) initial.push_back(key_of(p.value(), q.value(), 0));
  }
  const Buchi product = explore_product(
      propositions, initial,
      [&](std::uint64_t key) { return key % 2 == 0 && a2.is_accepting(p_of(key)); },
      [&](std::uint64_t key, auto emit) {
        const StateId p = p_of(key);
        const StateId q = q_of(key);
        std::uint64_t copy = key % 2;
        if (copy == 0 && a2.is_accepting(p)) {
          copy = 1;
        } else if (copy == 1 && b2.is_accepting(q)) {
          copy = 0;
        }
        for (const Edge& ea : a2.out(p)) {
          for (const Edge& eb : b2.out(q)) {
            const Cube guard = ea.guard & eb.guard;
            if (guard.satisfiable()) emit(key_of(ea.to.value(), eb.to.value(), copy), guard);
          }
        }
      });
  const auto lasso = find_accepting_lasso(product);
  if (!lasso) return std::nullopt;
  return word_of(product, *lasso);
}

}  // namespace tlmp::automata
