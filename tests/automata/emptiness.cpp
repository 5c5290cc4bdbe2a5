// Emptiness and language utilities: hand-built automata with known answers; Tarjan's numbering
// and both emptiness checks against a Floyd–Warshall path-length oracle on random automata;
// `accepts` against a naive simulation of (state, position) pairs; `intersection_witness`
// against a generalized-Büchi check on the synchronous pair graph; million-state graphs for the
// iterative searches.
#include "tlmp/automata/emptiness.hpp"

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tlmp/automata/buchi.hpp"
#include "tlmp/automata/translate.hpp"
#include "tlmp/logic/formula.hpp"
#include "tlmp/logic/parse.hpp"
#include "tlmp/logic/random.hpp"
#include "tlmp/logic/semantics.hpp"

#include "support/property.hpp"

using tlmp::automata::accepts;
using tlmp::automata::Buchi;
using tlmp::automata::Cube;
using tlmp::automata::Edge;
using tlmp::automata::find_accepting_lasso;
using tlmp::automata::find_accepting_lasso_ndfs;
using tlmp::automata::intersection_witness;
using tlmp::automata::is_accepting_lasso;
using tlmp::automata::Lasso;
using tlmp::automata::StateId;
using tlmp::automata::strongly_connected_components;
using tlmp::automata::Valuation;
using tlmp::automata::word_of;
using tlmp::logic::LassoWord;
using tlmp::logic::parse_lasso_word_or_throw;

namespace {

StateId S(std::size_t i) { return StateId(static_cast<std::uint32_t>(i)); }

/// A cube over `a`'s table from proposition names.
Cube cube(const Buchi& a, std::initializer_list<const char*> pos,
          std::initializer_list<const char*> neg = {}) {
  Cube c;
  for (const char* p : pos) c.pos |= std::uint64_t{1} << *a.proposition_index(p);
  for (const char* p : neg) c.neg |= std::uint64_t{1} << *a.proposition_index(p);
  return c;
}

using tlmp::test::check_property;

// ---- random automata (drawn through RapidCheck so that failures shrink) ----

/// A uniform draw from [lo, hi). rc::gen::inRange scales its range with RapidCheck's size,
/// which starts at 0: resizing to the nominal size keeps the distributions below as stated
/// for every case, while failures still shrink towards `lo`.
template <class T>
T uniform(T lo, T hi) {
  return *rc::gen::resize(100, rc::gen::inRange<T>(lo, hi));
}

/// A random automaton over `props` with 1..max_states states: up to 4 edges per state, guards
/// with each proposition positive or negative with probability 1/4 each (one guard in eight
/// made contradictory, which add_edge drops), each
/// state accepting with probability 1/2, 1–3 initial states (none one time in sixteen).
Buchi random_buchi(const std::vector<std::string>& props, std::size_t max_states) {
  Buchi a(props);
  const auto n = uniform<std::size_t>(1, max_states + 1);
  for (std::size_t i = 0; i < n; ++i) a.add_state(uniform(0, 2) == 1);
  const auto num_edges = uniform<std::size_t>(0, 4 * n + 1);
  for (std::size_t k = 0; k < num_edges; ++k) {
    const auto from = uniform<std::size_t>(0, n);
    const auto to = uniform<std::size_t>(0, n);
    Cube guard;
    for (std::size_t i = 0; i < props.size(); ++i) {
      const int literal = uniform(0, 4);
      if (literal == 0) guard.pos |= std::uint64_t{1} << i;
      if (literal == 1) guard.neg |= std::uint64_t{1} << i;
    }
    if (uniform(0, 8) == 0) {
      const std::uint64_t bit = std::uint64_t{1} << uniform<std::size_t>(0, props.size());
      guard = guard & Cube{bit, bit};
    }
    a.add_edge(S(from), S(to), guard);
  }
  const auto num_initial =
      uniform(0, 16) == 0 ? 0 : uniform<std::size_t>(1, std::min<std::size_t>(n, 3) + 1);
  for (std::size_t k = 0; k < num_initial; ++k) a.add_initial(S(uniform<std::size_t>(0, n)));
  return a;
}

std::vector<std::string> first_propositions(std::size_t k) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < k; ++i) names.push_back(std::string(1, static_cast<char>('a' + i)));
  return names;
}

/// A proposition table of 1–3 names out of {p, q, r}, in random order.
std::vector<std::string> random_table() {
  std::vector<std::string> names = {"p", "q", "r"};
  const auto k = uniform<std::size_t>(1, 4);
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::swap(names[i], names[uniform<std::size_t>(i, names.size())]);
  }
  names.resize(k);
  return names;
}

// ---- the path-length oracle ----

constexpr std::size_t kInf = std::numeric_limits<std::size_t>::max() / 4;

/// dist[i][j]: length of a shortest path with at least one edge from i to j (Floyd–Warshall),
/// kInf if none. dist[i][i] is the shortest cycle through i.
std::vector<std::vector<std::size_t>> path_lengths(const Buchi& a) {
  const std::size_t n = a.num_states();
  std::vector<std::vector<std::size_t>> d(n, std::vector<std::size_t>(n, kInf));
  for (std::size_t i = 0; i < n; ++i) {
    for (const Edge& e : a.out(S(i))) d[i][e.to.index()] = 1;
  }
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) d[i][j] = std::min(d[i][j], d[i][k] + d[k][j]);
    }
  }
  return d;
}

/// What a correct Tarjan-based search must find: whether an accepting cycle is reachable, the
/// length of the shortest prefix to an accepting state on a cycle, and which states qualify.
struct EmptinessOracle {
  std::vector<std::vector<std::size_t>> dist;
  bool nonempty = false;
  std::size_t shortest_prefix = kInf;
  std::vector<bool> target;  ///< reachable, accepting, on a cycle

  explicit EmptinessOracle(const Buchi& a) : dist(path_lengths(a)), target(a.num_states(), false) {
    for (std::size_t f = 0; f < a.num_states(); ++f) {
      if (!a.is_accepting(S(f)) || dist[f][f] >= kInf) continue;
      for (StateId i : a.initial_states()) {
        const std::size_t d = i.index() == f ? 0 : dist[i.index()][f];
        if (d >= kInf) continue;
        target[f] = true;
        nonempty = true;
        shortest_prefix = std::min(shortest_prefix, d);
      }
    }
  }
};

// ---- naive simulation for `accepts` ----

/// w ∈ L(a) decided by sets: the (state, position) pairs reachable from the initial pairs, then
/// for each reachable accepting pair, whether it reaches itself in one or more steps.
bool accepts_by_simulation(const Buchi& a, const LassoWord& w) {
  const std::size_t n = w.prefix.size() + w.cycle.size();
  using Pair = std::pair<std::size_t, std::size_t>;
  auto successors = [&](Pair x) {
    std::set<Pair> out;
    const auto& letter = w.at(x.second);
    const std::size_t next = x.second + 1 < n ? x.second + 1 : w.prefix.size();
    for (const Edge& e : a.out(S(x.first))) {
      bool ok = true;
      for (std::size_t i = 0; i < a.propositions().size(); ++i) {
        const bool value = letter.contains(a.propositions()[i]);
        if ((e.guard.pos >> i & 1) && !value) ok = false;
        if ((e.guard.neg >> i & 1) && value) ok = false;
      }
      if (ok) out.insert({e.to.index(), next});
    }
    return out;
  };
  auto closure = [&](std::set<Pair> frontier) {
    std::set<Pair> seen;
    while (!frontier.empty()) {
      std::set<Pair> next;
      for (Pair x : frontier) {
        if (!seen.insert(x).second) continue;
        for (Pair y : successors(x)) next.insert(y);
      }
      frontier = std::move(next);
    }
    return seen;
  };
  std::set<Pair> initial;
  for (StateId s : a.initial_states()) initial.insert({s.index(), 0});
  for (Pair x : closure(initial)) {
    if (a.is_accepting(S(x.first)) && closure(successors(x)).contains(x)) return true;
  }
  return false;
}

// ---- the pair-graph oracle for intersections ----

/// The literals of a cube by name: name -> required value.
std::map<std::string, bool> literals(const Buchi& a, Cube c) {
  std::map<std::string, bool> out;
  for (std::size_t i = 0; i < a.propositions().size(); ++i) {
    if (c.pos >> i & 1) out[a.propositions()[i]] = true;
    if (c.neg >> i & 1) out[a.propositions()[i]] = false;
  }
  return out;
}

bool compatible(const Buchi& a, Cube ca, const Buchi& b, Cube cb) {
  const auto la = literals(a, ca);
  for (const auto& [name, value] : literals(b, cb)) {
    auto it = la.find(name);
    if (it != la.end() && it->second != value) return false;
  }
  return true;
}

/// L(a) ∩ L(b) ≠ ∅ iff in the synchronous pair graph some reachable non-trivial SCC holds a
/// pair accepting for a and a pair accepting for b (the generalized Büchi view, with no
/// two-copy construction).
bool intersection_nonempty_by_pairs(const Buchi& a, const Buchi& b) {
  const std::size_t nb = b.num_states();
  Buchi pairs;
  for (std::size_t i = 0; i < a.num_states() * nb; ++i) pairs.add_state();
  for (std::size_t p = 0; p < a.num_states(); ++p) {
    for (std::size_t q = 0; q < nb; ++q) {
      for (const Edge& ea : a.out(S(p))) {
        for (const Edge& eb : b.out(S(q))) {
          if (compatible(a, ea.guard, b, eb.guard)) {
            pairs.add_edge(S(p * nb + q), S(ea.to.index() * nb + eb.to.index()), Cube::top());
          }
        }
      }
    }
  }
  const auto d = path_lengths(pairs);
  auto reachable = [&](std::size_t x) {
    for (StateId p : a.initial_states()) {
      for (StateId q : b.initial_states()) {
        const std::size_t i = p.index() * nb + q.index();
        if (i == x || d[i][x] < kInf) return true;
      }
    }
    return false;
  };
  for (std::size_t y = 0; y < pairs.num_states(); ++y) {
    if (!a.is_accepting(S(y / nb)) || !reachable(y)) continue;
    for (std::size_t z = 0; z < pairs.num_states(); ++z) {
      if (!b.is_accepting(S(z % nb))) continue;
      const bool same_cycle = y == z ? d[y][y] < kInf : d[y][z] < kInf && d[z][y] < kInf;
      if (same_cycle) return true;
    }
  }
  return false;
}

// ---- hand-built automata ----

/// G F a over {a}: state 1 (accepting) is entered on a, state 0 on !a.
Buchi infinitely_often_a() {
  Buchi a({"a"});
  const StateId q0 = a.add_state();
  const StateId q1 = a.add_state(true);
  for (StateId from : {q0, q1}) {
    a.add_edge(from, q1, cube(a, {"a"}));
    a.add_edge(from, q0, cube(a, {}, {"a"}));
  }
  a.add_initial(q0);
  return a;
}

/// The automaton with one state looping on `guard`, accepting or not.
Buchi single_loop(std::vector<std::string> props, Cube guard, bool accepting = true) {
  Buchi a(std::move(props));
  const StateId s = a.add_state(accepting);
  a.add_edge(s, s, guard);
  a.add_initial(s);
  return a;
}

void require_empty(const Buchi& a) {
  CHECK_FALSE(find_accepting_lasso(a).has_value());
  CHECK_FALSE(find_accepting_lasso_ndfs(a).has_value());
}

Lasso require_nonempty(const Buchi& a) {
  const auto ndfs = find_accepting_lasso_ndfs(a);
  REQUIRE(ndfs.has_value());
  CHECK(is_accepting_lasso(a, *ndfs));
  const auto lasso = find_accepting_lasso(a);
  REQUIRE(lasso.has_value());
  CHECK(is_accepting_lasso(a, *lasso));
  return *lasso;
}

}  // namespace

// ---- strongly connected components ----

TEST_CASE("strongly_connected_components numbers components as Tarjan emits them") {
  // 0 -> 1 <-> 2 -> 3, and 4 -> 0 (4 is explored last, from its own root).
  Buchi a;
  for (int i = 0; i < 5; ++i) a.add_state();
  a.add_edge(S(0), S(1), Cube::top());
  a.add_edge(S(1), S(2), Cube::top());
  a.add_edge(S(2), S(1), Cube::top());
  a.add_edge(S(2), S(3), Cube::top());
  a.add_edge(S(4), S(0), Cube::top());
  const auto sccs = strongly_connected_components(a);
  CHECK(sccs.count == 4);
  CHECK(sccs.component == std::vector<std::uint32_t>{2, 1, 1, 0, 3});
}

TEST_CASE("strongly_connected_components of the empty automaton") {
  const auto sccs = strongly_connected_components(Buchi{});
  CHECK(sccs.count == 0);
  CHECK(sccs.component.empty());
}

TEST_CASE("strongly_connected_components agrees with mutual reachability on random automata") {
  check_property("same component iff mutually reachable; edges go to lower numbers", 1000, [] {
    const Buchi a = random_buchi(first_propositions(2), 8);
    const auto sccs = strongly_connected_components(a);
    const auto d = path_lengths(a);
    RC_ASSERT(sccs.component.size() == a.num_states());
    std::set<std::uint32_t> used(sccs.component.begin(), sccs.component.end());
    RC_ASSERT(used.size() == sccs.count);
    RC_ASSERT(*used.rbegin() + 1 == sccs.count);
    for (std::size_t u = 0; u < a.num_states(); ++u) {
      for (std::size_t v = 0; v < a.num_states(); ++v) {
        const bool mutual = u == v || (d[u][v] < kInf && d[v][u] < kInf);
        RC_ASSERT((sccs.component[u] == sccs.component[v]) == mutual);
      }
      for (const Edge& e : a.out(S(u))) {
        RC_ASSERT(sccs.component[u] >= sccs.component[e.to.index()]);
      }
    }
  });
}

// ---- emptiness on hand-built automata ----

TEST_CASE("emptiness: automata with an empty language") {
  SECTION("no states") { require_empty(Buchi{}); }
  SECTION("no initial state") {
    Buchi a;
    const StateId s = a.add_state(true);
    a.add_edge(s, s, Cube::top());
    require_empty(a);
  }
  SECTION("no accepting state") { require_empty(single_loop({}, Cube::top(), false)); }
  SECTION("no edges at all") {
    Buchi a;
    a.add_initial(a.add_state(true));
    require_empty(a);
  }
  SECTION("the accepting state is only in a trivial SCC") {
    // 0 -> 1 (accepting) -> 2 with a self-loop on 2, which is not accepting.
    Buchi a;
    for (bool acc : {false, true, false}) a.add_state(acc);
    a.add_edge(S(0), S(1), Cube::top());
    a.add_edge(S(1), S(2), Cube::top());
    a.add_edge(S(2), S(2), Cube::top());
    a.add_initial(S(0));
    require_empty(a);
  }
  SECTION("the accepting cycle is unreachable") {
    Buchi a;
    a.add_state(false);
    a.add_state(true);
    a.add_edge(S(0), S(0), Cube::top());
    a.add_edge(S(1), S(1), Cube::top());
    a.add_edge(S(1), S(0), Cube::top());
    a.add_initial(S(0));
    require_empty(a);
  }
  SECTION("the accepting cycle is behind an unsatisfiable guard") {
    Buchi a({"a"});
    a.add_state(false);
    a.add_state(true);
    a.add_edge(S(0), S(1), cube(a, {"a"}, {"a"}));
    a.add_edge(S(1), S(1), Cube::top());
    a.add_initial(S(0));
    REQUIRE(a.out(S(0)).empty());  // add_edge dropped it
    require_empty(a);
  }
}

TEST_CASE("emptiness: an accepting self-loop on the initial state") {
  Buchi a({"a", "b"});
  const StateId s = a.add_state(true);
  a.add_edge(s, s, cube(a, {"a"}, {"b"}));
  a.add_initial(s);
  const Lasso lasso = require_nonempty(a);
  CHECK(lasso.prefix.empty());
  CHECK(lasso.cycle == std::vector<StateId>{s});
  CHECK(lasso.cycle_letters == std::vector<Valuation>{1});  // a true, b false
  CHECK(word_of(a, lasso) == parse_lasso_word_or_throw("(a)"));
}

TEST_CASE("emptiness: the prefix starts at the nearest initial state") {
  // Initial 0: 0 -> 1 -> 2; initial 3: 3 -> 2; 2 accepting with a self-loop.
  Buchi a({"x"});
  for (bool acc : {false, false, true, false}) a.add_state(acc);
  a.add_edge(S(0), S(1), Cube::top());
  a.add_edge(S(1), S(2), Cube::top());
  a.add_edge(S(3), S(2), cube(a, {"x"}));
  a.add_edge(S(2), S(2), cube(a, {}, {"x"}));
  a.add_initial(S(0));
  a.add_initial(S(3));
  const Lasso lasso = require_nonempty(a);
  CHECK(lasso.prefix == std::vector<StateId>{S(3)});
  CHECK(lasso.prefix_letters == std::vector<Valuation>{1});
  CHECK(lasso.cycle == std::vector<StateId>{S(2)});
  CHECK(lasso.cycle_letters == std::vector<Valuation>{0});
  CHECK(word_of(a, lasso) == parse_lasso_word_or_throw("x; ({})"));
}

TEST_CASE("emptiness: the cycle is a shortest one through the accepting state") {
  // 0 (initial, accepting) -> 1 -> 2 -> 3 -> 0 and 0 -> 4 -> 0.
  Buchi a;
  for (int i = 0; i < 5; ++i) a.add_state(i == 0);
  for (auto [u, v] : {std::pair{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 4}, {4, 0}}) {
    a.add_edge(S(u), S(v), Cube::top());
  }
  a.add_initial(S(0));
  const Lasso lasso = require_nonempty(a);
  CHECK(lasso.prefix.empty());
  CHECK(lasso.cycle == std::vector<StateId>{S(0), S(4)});
}

TEST_CASE("emptiness: the witness goes to an accepting state that lies on a cycle") {
  // 0 -> 1 (accepting, trivial) -> 2 -> 3 (accepting) -> 2.
  Buchi a;
  for (bool acc : {false, true, false, true}) a.add_state(acc);
  for (auto [u, v] : {std::pair{0, 1}, {1, 2}, {2, 3}, {3, 2}}) a.add_edge(S(u), S(v), Cube::top());
  a.add_initial(S(0));
  const Lasso lasso = require_nonempty(a);
  CHECK(lasso.prefix == std::vector<StateId>{S(0), S(1), S(2)});
  CHECK(lasso.cycle == std::vector<StateId>{S(3), S(2)});
}

// ---- is_accepting_lasso and word_of ----

TEST_CASE("is_accepting_lasso rejects every kind of broken lasso") {
  const Buchi a = infinitely_often_a();  // 0 initial, 1 accepting
  const Lasso good{{S(0)}, {S(1)}, {1}, {1}};
  REQUIRE(is_accepting_lasso(a, good));
  CHECK(word_of(a, good) == parse_lasso_word_or_throw("a; (a)"));

  Lasso l = good;
  l.cycle.clear();
  l.cycle_letters.clear();
  CHECK_FALSE(is_accepting_lasso(a, l));  // empty cycle
  l = good;
  l.prefix_letters = {0};
  CHECK_FALSE(is_accepting_lasso(a, l));  // !a does not lead to 1
  l = good;
  l.cycle_letters = {0};
  CHECK_FALSE(is_accepting_lasso(a, l));  // the cycle's guard does not match
  l = good;
  l.prefix_letters.clear();
  CHECK_FALSE(is_accepting_lasso(a, l));  // letter count
  l = good;
  l.cycle_letters = {1, 1};
  CHECK_FALSE(is_accepting_lasso(a, l));  // letter count
  l = Lasso{{}, {S(1)}, {}, {1}};
  CHECK_FALSE(is_accepting_lasso(a, l));  // 1 is not initial
  l = Lasso{{}, {S(0)}, {}, {0}};
  CHECK_FALSE(is_accepting_lasso(a, l));  // no accepting state on the cycle
  l = Lasso{{S(0)}, {S(7)}, {1}, {1}};
  CHECK_FALSE(is_accepting_lasso(a, l));  // no such state
  l = Lasso{{S(0)}, {S(1)}, {1}, {3}};
  CHECK_FALSE(is_accepting_lasso(a, l));  // bit 1 is outside the alphabet {a}
  l = Lasso{{S(0), S(1), S(0)}, {S(1), S(0)}, {1, 0, 1}, {0, 1}};
  CHECK(is_accepting_lasso(a, l));
  CHECK(word_of(a, l) == parse_lasso_word_or_throw("a; {}; a; ({}; a)"));
}

// ---- emptiness on random automata ----

TEST_CASE("both emptiness checks agree with a path-length oracle on random automata") {
  int nonempty = 0;
  int empty = 0;
  check_property("find_accepting_lasso and find_accepting_lasso_ndfs vs Floyd–Warshall", 1000,
                 [&] {
                   const auto k = uniform<std::size_t>(1, 4);
                   const Buchi a = random_buchi(first_propositions(k), 8);
                   const EmptinessOracle oracle(a);
                   const auto tarjan = find_accepting_lasso(a);
                   const auto ndfs = find_accepting_lasso_ndfs(a);
                   RC_ASSERT(tarjan.has_value() == oracle.nonempty);
                   RC_ASSERT(ndfs.has_value() == oracle.nonempty);
                   (oracle.nonempty ? nonempty : empty)++;
                   if (!oracle.nonempty) return;
                   RC_ASSERT(is_accepting_lasso(a, *tarjan));
                   RC_ASSERT(is_accepting_lasso(a, *ndfs));
                   // Tarjan's witness: a shortest prefix to a qualifying state, then a
                   // shortest cycle through it.
                   const std::size_t t = tarjan->cycle.front().index();
                   RC_ASSERT(oracle.target[t]);
                   RC_ASSERT(tarjan->prefix.size() == oracle.shortest_prefix);
                   RC_ASSERT(tarjan->cycle.size() == oracle.dist[t][t]);
                   // The word read along either lasso is accepted.
                   RC_ASSERT(accepts(a, word_of(a, *tarjan)));
                   RC_ASSERT(accepts(a, word_of(a, *ndfs)));
                 });
  // The generator must produce both answers often, or the comparison says little.
  INFO("automata: " << nonempty << " non-empty, " << empty << " empty");
  CHECK(nonempty >= 200);
  CHECK(empty >= 200);
}

// ---- million-state graphs: the searches must not recurse ----

TEST_CASE("million-state chains and cycles") {
  constexpr std::size_t n = 1'000'000;
  Buchi a;
  for (std::size_t i = 0; i < n; ++i) a.add_state(i == n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) a.add_edge(S(i), S(i + 1), Cube::top());
  a.add_initial(S(0));

  SECTION("a chain has n singleton components, the last state emitted first") {
    const auto sccs = strongly_connected_components(a);
    REQUIRE(sccs.count == n);
    bool reversed = true;
    for (std::size_t i = 0; i < n; ++i) reversed = reversed && sccs.component[i] == n - 1 - i;
    CHECK(reversed);
    require_empty(a);
  }
  SECTION("a chain ending in an accepting self-loop") {
    a.add_edge(S(n - 1), S(n - 1), Cube::top());
    const Lasso lasso = require_nonempty(a);
    CHECK(lasso.prefix.size() == n - 1);
    CHECK(lasso.cycle == std::vector<StateId>{S(n - 1)});
    const auto ndfs = find_accepting_lasso_ndfs(a);
    REQUIRE(ndfs.has_value());
    CHECK(ndfs->prefix.size() == n - 1);
  }
  SECTION("a cycle of n states is one component with an n-step accepting cycle") {
    a.add_edge(S(n - 1), S(0), Cube::top());
    const auto sccs = strongly_connected_components(a);
    CHECK(sccs.count == 1);
    const Lasso lasso = require_nonempty(a);
    CHECK(lasso.prefix.size() == n - 1);
    CHECK(lasso.cycle.size() == n);
    const auto ndfs = find_accepting_lasso_ndfs(a);
    REQUIRE(ndfs.has_value());
    CHECK(ndfs->prefix.size() + ndfs->cycle.size() == n);
  }
}

// ---- accepts ----

TEST_CASE("accepts: G F a on hand-written words") {
  const Buchi a = infinitely_often_a();
  CHECK(accepts(a, parse_lasso_word_or_throw("(a)")));
  CHECK(accepts(a, parse_lasso_word_or_throw("{}; {}; ({}; a)")));
  CHECK(accepts(a, parse_lasso_word_or_throw("(a zz)")));  // zz is not a's: ignored
  CHECK_FALSE(accepts(a, parse_lasso_word_or_throw("a; a; ({})")));
  CHECK_FALSE(accepts(a, parse_lasso_word_or_throw("(zz)")));
  CHECK_THROWS_AS(accepts(a, LassoWord{{{"a"}}, {}}), std::invalid_argument);
}

TEST_CASE("accepts: only words with an accepting run") {
  // Two initial states: one needs b forever, the other needs a then c forever.
  Buchi a({"a", "b", "c"});
  for (bool acc : {true, false, true}) a.add_state(acc);
  a.add_edge(S(0), S(0), cube(a, {"b"}));
  a.add_edge(S(1), S(2), cube(a, {"a"}));
  a.add_edge(S(2), S(2), cube(a, {"c"}, {"a"}));
  a.add_initial(S(0));
  a.add_initial(S(1));
  CHECK(accepts(a, parse_lasso_word_or_throw("(b)")));
  CHECK(accepts(a, parse_lasso_word_or_throw("a; (c)")));
  CHECK(accepts(a, parse_lasso_word_or_throw("a b; (b c)")));  // both runs
  CHECK_FALSE(accepts(a, parse_lasso_word_or_throw("a; (a c)")));
  CHECK_FALSE(accepts(a, parse_lasso_word_or_throw("b; (c)")));
  CHECK_FALSE(accepts(a, parse_lasso_word_or_throw("(a)")));
}

TEST_CASE("accepts agrees with a naive simulation on random automata and words") {
  int accepted = 0;
  int rejected = 0;
  check_property("accepts vs (state, position) simulation", 1000, [&] {
    const auto k = uniform<std::size_t>(1, 4);
    const auto props = first_propositions(k);
    const Buchi a = random_buchi(props, 6);
    // Words may mention a name the automaton does not know.
    auto names = props;
    names.push_back("zz");
    std::mt19937_64 rng(*rc::gen::resize(100, rc::gen::arbitrary<std::uint64_t>()));
    for (int i = 0; i < 5; ++i) {
      const LassoWord w = tlmp::logic::random_lasso_word(rng, names, 3, 3);
      const bool expected = accepts_by_simulation(a, w);
      RC_ASSERT(accepts(a, w) == expected);
      (expected ? accepted : rejected)++;
    }
  });
  INFO("words: " << accepted << " accepted, " << rejected << " rejected");
  CHECK(accepted >= 500);
  CHECK(rejected >= 500);
}

// ---- intersection_witness ----

TEST_CASE("intersection_witness on hand-built pairs") {
  const Buchi always_a = single_loop({"a"}, Cube{1, 0});
  SECTION("G a and F !a do not intersect") {
    Buchi eventually_not_a({"a"});
    eventually_not_a.add_state(false);
    eventually_not_a.add_state(true);
    eventually_not_a.add_edge(S(0), S(0), Cube::top());
    eventually_not_a.add_edge(S(0), S(1), cube(eventually_not_a, {}, {"a"}));
    eventually_not_a.add_edge(S(1), S(1), Cube::top());
    eventually_not_a.add_initial(S(0));
    CHECK_FALSE(intersection_witness(always_a, eventually_not_a).has_value());
    CHECK_FALSE(intersection_witness(eventually_not_a, always_a).has_value());
  }
  SECTION("G a and G F b over different tables meet on a word over {a, b}") {
    Buchi b({"b"});  // G F b
    b.add_state(false);
    b.add_state(true);
    for (std::size_t from : {0, 1}) {
      b.add_edge(S(from), S(1), Cube{1, 0});
      b.add_edge(S(from), S(0), Cube{0, 1});
    }
    b.add_initial(S(0));
    const auto w = intersection_witness(always_a, b);
    REQUIRE(w.has_value());
    CHECK(accepts(always_a, *w));
    CHECK(accepts(b, *w));
    for (const auto& letter : w->cycle) CHECK(letter.contains("a"));
    CHECK(std::ranges::any_of(w->cycle, [](const auto& letter) { return letter.contains("b"); }));
  }
  SECTION("both acceptance conditions must hold on the same cycle") {
    // a: G F p; b: G F !p. Only words alternating p and !p forever are in both.
    Buchi gfp({"p"});
    gfp.add_state(false);
    gfp.add_state(true);
    for (std::size_t from : {0, 1}) {
      gfp.add_edge(S(from), S(1), Cube{1, 0});
      gfp.add_edge(S(from), S(0), Cube{0, 1});
    }
    gfp.add_initial(S(0));
    Buchi gfnp({"p"});
    gfnp.add_state(false);
    gfnp.add_state(true);
    for (std::size_t from : {0, 1}) {
      gfnp.add_edge(S(from), S(1), Cube{0, 1});
      gfnp.add_edge(S(from), S(0), Cube{1, 0});
    }
    gfnp.add_initial(S(0));
    const auto w = intersection_witness(gfp, gfnp);
    REQUIRE(w.has_value());
    CHECK(accepts(gfp, *w));
    CHECK(accepts(gfnp, *w));
    // And F G p does not meet G F !p.
    Buchi fgp({"p"});
    fgp.add_state(false);
    fgp.add_state(true);
    fgp.add_edge(S(0), S(0), Cube::top());
    fgp.add_edge(S(0), S(1), Cube{1, 0});
    fgp.add_edge(S(1), S(1), Cube{1, 0});
    fgp.add_initial(S(0));
    CHECK_FALSE(intersection_witness(fgp, gfnp).has_value());
  }
}

TEST_CASE("intersection_witness agrees with the pair-graph oracle on random pairs") {
  int nonempty = 0;
  int empty = 0;
  check_property("intersection_witness vs generalized Büchi check on pairs", 1000, [&] {
    const Buchi a = random_buchi(random_table(), 4);
    const Buchi b = random_buchi(random_table(), 4);
    const bool expected = intersection_nonempty_by_pairs(a, b);
    const auto w = intersection_witness(a, b);
    RC_ASSERT(w.has_value() == expected);
    (expected ? nonempty : empty)++;
    if (!w) return;
    RC_ASSERT(accepts(a, *w));
    RC_ASSERT(accepts(b, *w));
    for (const auto* part : {&w->prefix, &w->cycle}) {
      for (const auto& letter : *part) {
        for (const auto& name : letter) {
          RC_ASSERT(a.proposition_index(name).has_value() || b.proposition_index(name).has_value());
        }
      }
    }
  });
  INFO("intersections: " << nonempty << " non-empty, " << empty << " empty");
  CHECK(nonempty >= 150);
  CHECK(empty >= 150);
}

// ---- on translated automata ----

TEST_CASE("translated formulas: witnesses satisfy f, accepts = evaluate, f and !f never meet") {
  using tlmp::automata::translate;
  using tlmp::logic::Formula;
  const char* formulas[] = {"F a",           "G a",           "G F a",
                            "F G a",         "a U b",         "a R b",
                            "G (a -> F b)",  "F a & F b & G !c", "G F a & G F b",
                            "!(a U b) & F b", "a W (b & X c)", "(G F a) <-> (G F b)"};
  std::mt19937_64 rng(7);
  for (const char* text : formulas) {
    const Formula f = tlmp::logic::parse_formula_or_throw(text);
    for (const Formula g : {f, Formula::Not(f)}) {
      INFO(text << (g == f ? "" : " (negated)"));
      const Buchi a = translate(g);
      const auto lasso = find_accepting_lasso(a);
      REQUIRE(lasso.has_value());  // every formula above and its negation are satisfiable
      CHECK(is_accepting_lasso(a, *lasso));
      CHECK(tlmp::logic::evaluate(g, word_of(a, *lasso)));
      const auto ndfs = find_accepting_lasso_ndfs(a);
      REQUIRE(ndfs.has_value());
      CHECK(tlmp::logic::evaluate(g, word_of(a, *ndfs)));
      std::vector<std::string> names;
      for (const Formula p : g.aps()) names.push_back(p.ap_name());
      for (int i = 0; i < 20; ++i) {
        const LassoWord w = tlmp::logic::random_lasso_word(rng, names, 3, 3);
        CHECK(accepts(a, w) == tlmp::logic::evaluate(g, w));
      }
    }
    CHECK_FALSE(intersection_witness(translate(f), translate(Formula::Not(f))).has_value());
  }
  CHECK_FALSE(find_accepting_lasso(translate(Formula::ff())).has_value());
  CHECK(find_accepting_lasso(translate(Formula::tt())).has_value());
}

TEST_CASE("intersection_witness of translated formulas over different propositions") {
  using tlmp::automata::translate;
  using tlmp::logic::parse_formula_or_throw;
  struct Pair {
    const char* f;
    const char* g;
    bool meet;
  };
  const Pair pairs[] = {{"F a", "G !a", false},         {"G F a", "G F b", true},
                        {"G (a -> F b)", "F G (a & !b)", false}, {"a U b", "G !b", false},
                        {"F (a & c)", "G (a -> !b) & F b", true}, {"G F a", "F G !a", false}};
  for (const auto& [f_text, g_text, meet] : pairs) {
    INFO(f_text << "  and  " << g_text);
    const auto f = parse_formula_or_throw(f_text);
    const auto g = parse_formula_or_throw(g_text);
    const auto w = intersection_witness(translate(f), translate(g));
    REQUIRE(w.has_value() == meet);
    if (!w) continue;
    CHECK(tlmp::logic::evaluate(f, *w));
    CHECK(tlmp::logic::evaluate(g, *w));
  }
}
