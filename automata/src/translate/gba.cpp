// Stage 2 of the translation: the generalized Büchi automaton (Gastin & Oddoux, CAV 2001,
// Sec. 4), built on the fly, and its simplifications (Sec. 4.2, plus SCC-based pruning).

#include <algorithm>
#include <bit>
#include <limits>
#include <numeric>
#include <optional>
#include <unordered_map>
#include <utility>

#include "gba.hpp"

namespace tlmp::automata::translate_detail {

std::size_t Gba::num_edges() const {
  std::size_t n = 0;
  for (const auto& edges : out) n += edges.size();
  return n;
}

namespace {

/// Sets of VWAA states interned to dense ids (open addressing over a flat key arena), so that
/// a GBA state is found from its set in O(words).
class SetTable {
 public:
  explicit SetTable(std::size_t words) : words_(words), slots_(1024, kEmpty) {}

  /// The id of `key` (words_ words), and whether it was new.
  std::pair<std::uint32_t, bool> intern(const std::uint64_t* key) {
    if (2 * (count_ + 1) > slots_.size()) grow();
    std::size_t i = hash(key) & (slots_.size() - 1);
    while (slots_[i] != kEmpty) {
      if (std::equal(key, key + words_, this->key(slots_[i]))) return {slots_[i], false};
      i = (i + 1) & (slots_.size() - 1);
    }
    const auto id = static_cast<std::uint32_t>(count_++);
    slots_[i] = id;
    keys_.insert(keys_.end(), key, key + words_);
    return {id, true};
  }
  /// The id of `key` if it was interned.
  std::optional<std::uint32_t> find(const std::uint64_t* key) const {
    std::size_t i = hash(key) & (slots_.size() - 1);
    while (slots_[i] != kEmpty) {
      if (std::equal(key, key + words_, this->key(slots_[i]))) return slots_[i];
      i = (i + 1) & (slots_.size() - 1);
    }
    return std::nullopt;
  }
  const std::uint64_t* key(std::uint32_t id) const {
    return keys_.data() + std::size_t{id} * words_;
  }
  std::size_t size() const { return count_; }

 private:
  static constexpr std::uint32_t kEmpty = std::numeric_limits<std::uint32_t>::max();

  std::size_t hash(const std::uint64_t* key) const {
    std::uint64_t h = 0x9E3779B97F4A7C15ULL;
    for (std::size_t i = 0; i < words_; ++i) {
      h ^= key[i] + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
      h ^= h >> 31;
      h *= 0xBF58476D1CE4E5B9ULL;
    }
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
  void grow() {
    std::vector<std::uint32_t> slots(slots_.size() * 2, kEmpty);
    for (std::uint32_t id = 0; id < count_; ++id) {
      std::size_t i = hash(key(id)) & (slots.size() - 1);
      while (slots[i] != kEmpty) i = (i + 1) & (slots.size() - 1);
      slots[i] = id;
    }
    slots_ = std::move(slots);
  }

  std::size_t words_;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> slots_;
  std::size_t count_ = 0;
};

/// The partial products of one GBA state's transitions, kept free of dominated entries
/// ((α1, e1, m1) dominates (α2, e2, m2) when α2 ⇒ α1, e1 ⊆ e2 and m1 ⊇ m2). The marks combine
/// by union, so domination between partial products survives every further ⊗: dropping them
/// early is what keeps and-GF and r-right from enumerating the full product.
class Partials {
 public:
  Partials(std::size_t words, const Guards& guards) : words_(words), guards_(&guards) {}

  std::size_t size() const { return guard_.size(); }
  Cube guard(std::size_t i) const { return guard_[i]; }
  std::uint64_t marks(std::size_t i) const { return marks_[i]; }
  const std::uint64_t* set(std::size_t i) const { return sets_.data() + i * words_; }
  void clear() {
    guard_.clear();
    marks_.clear();
    sets_.clear();
  }

  /// Adds GO's "u ∉ e'" marks and `forced` to every entry.
  void add_final_marks(std::uint64_t forced, std::uint64_t all_marks) {
    for (std::size_t i = 0; i < marks_.size(); ++i) {
      marks_[i] |= forced | (all_marks & ~sets_[i * words_]);
    }
  }

  /// Adds an entry known not to be dominated by or to dominate any other.
  void append(Cube g, const std::uint64_t* set, std::uint64_t m) {
    guard_.push_back(g);
    marks_.push_back(m);
    sets_.insert(sets_.end(), set, set + words_);
  }

  void insert(Cube g, const std::uint64_t* set, std::uint64_t m) {
    if (words_ == 1) {
      insert_impl<true>(g, set, m);
    } else {
      insert_impl<false>(g, set, m);
    }
  }

 private:
  bool subset(const std::uint64_t* a, const std::uint64_t* b) const {
    for (std::size_t k = 0; k < words_; ++k) {
      if ((a[k] & ~b[k]) != 0) return false;
    }
    return true;
  }

  template <bool kOneWord>
  void insert_impl(Cube g, const std::uint64_t* set, std::uint64_t m) {
    // Only entries comparable with the new one by successor sets can dominate it or be
    // dominated: collect them without branches first (most entries are not).
    const std::size_t n = guard_.size();
    related_.resize(n);
    std::size_t count = 0;
    if constexpr (kOneWord) {
      const std::uint64_t s = *set;
      const std::uint64_t* sets = sets_.data();
      for (std::size_t i = 0; i < n; ++i) {
        related_[count] = static_cast<std::uint32_t>(i);
        count += ((sets[i] & ~s) == 0) | ((s & ~sets[i]) == 0);
      }
    } else {
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint64_t* si = sets_.data() + i * words_;
        related_[count] = static_cast<std::uint32_t>(i);
        count += subset(si, set) || subset(set, si);
      }
    }
    // The list is an antichain, so if an entry dominates the new one, none is dominated by it
    // (transitivity): reject first, then remove.
    std::size_t removed = 0;
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t i = related_[k];
      const std::uint64_t* si = sets_.data() + i * words_;
      if ((m & ~marks_[i]) == 0 && (kOneWord ? (*si & ~*set) == 0 : subset(si, set)) &&
          guards_->implies(g, guard_[i])) {
        return;
      }
      if ((marks_[i] & ~m) == 0 && (kOneWord ? (*set & ~*si) == 0 : subset(set, si)) &&
          guards_->implies(guard_[i], g)) {
        related_[removed++] = static_cast<std::uint32_t>(i);
      }
    }
    if (removed > 0) {
      std::size_t kept = related_[0];
      for (std::size_t i = related_[0], r = 0; i < n; ++i) {
        if (r < removed && related_[r] == i) {
          ++r;
          continue;
        }
        if (kept != i) {
          guard_[kept] = guard_[i];
          marks_[kept] = marks_[i];
          std::copy(sets_.data() + i * words_, sets_.data() + (i + 1) * words_,
                    sets_.data() + kept * words_);
        }
        ++kept;
      }
      guard_.resize(kept);
      marks_.resize(kept);
      sets_.resize(kept * words_);
    }
    guard_.push_back(g);
    marks_.push_back(m);
    sets_.insert(sets_.end(), set, set + words_);
  }

  std::size_t words_;
  const Guards* guards_;
  std::vector<Cube> guard_;
  std::vector<std::uint64_t> marks_;
  std::vector<std::uint64_t> sets_;
  std::vector<std::uint32_t> related_;  // scratch of insert
};

class GbaBuilder {
 public:
  GbaBuilder(const Vwaa& vwaa, const Guards& guards, const TranslateOptions& options)
      : vwaa_(vwaa),
        guards_(guards),
        options_(options),
        edge_limit_(edge_limit(options)),
        table_(vwaa.words),
        dead_(vwaa.words),
        current_(vwaa.words, guards),
        next_(vwaa.words, guards),
        scratch_(vwaa.words, 0) {
    compute_supports();
  }

  Gba build() {
    Gba gba;
    gba.num_sets = vwaa_.num_sets;
    for (const auto& set : vwaa_.initial) {
      if (!alive(set.data())) continue;
      const std::uint32_t id = table_.intern(set.data()).first;
      if (std::find(gba.initial.begin(), gba.initial.end(), id) == gba.initial.end()) {
        gba.initial.push_back(id);
      }
    }
    std::vector<std::uint64_t> key(vwaa_.words);
    std::size_t edges = 0;
    for (std::uint32_t id = 0; id < table_.size(); ++id) {
      std::copy(table_.key(id), table_.key(id) + vwaa_.words, key.begin());
      combine(key.data(), gba.all_marks());
      std::vector<GbaEdge> out;
      out.reserve(current_.size());
      for (std::size_t i = 0; i < current_.size(); ++i) {
        const std::uint64_t* set = current_.set(i);
        std::uint32_t to = 0;
        if (const auto known = table_.find(set)) {
          to = *known;
        } else if (dead_.find(set) || !alive(set)) {
          dead_.intern(set);
          continue;
        } else {
          to = table_.intern(set).first;
        }
        out.push_back(GbaEdge{current_.guard(i), to, current_.marks(i)});
      }
      check_limit("generalized Büchi automaton", "states", table_.size(), options_.max_states,
                  options_);
      edges += out.size();
      check_limit("generalized Büchi automaton", "edges", edges, edge_limit_, options_);
      gba.out.push_back(std::move(out));
    }
    return gba;
  }

 private:
  /// Whether the set has a transition at all: some choice of one transition per state with
  /// consistent guards. Edges to sets without one are dropped as they are found (in patterns
  /// with many G(x -> X y) constraints most successor sets are contradictory), which the later
  /// pruning would do at a far higher cost. The product is formed over guards only, keeping the
  /// weakest (a guard implied by another can be completed only if that one can).
  bool alive(const std::uint64_t* set) {
    alive_states_.clear();
    for (std::size_t w = 0; w < vwaa_.words; ++w) {
      for (std::uint64_t bits = set[w]; bits != 0; bits &= bits - 1) {
        alive_states_.push_back(
            static_cast<std::uint32_t>(w * 64 + static_cast<std::size_t>(std::countr_zero(bits))));
      }
    }
    std::sort(alive_states_.begin(), alive_states_.end(), [&](std::uint32_t a, std::uint32_t b) {
      return vwaa_.states[a].transitions.size() < vwaa_.states[b].transitions.size();
    });
    guards_now_.assign(1, Cube::top());
    for (std::uint32_t q : alive_states_) {
      guards_next_.clear();
      for (Cube g : guards_now_) {
        for (const VwaaTransition& t : vwaa_.states[q].transitions) {
          const Cube c = guards_.conj(g, t.guard);
          if (!c.satisfiable()) continue;
          bool implied = false;
          for (Cube k : guards_next_) implied = implied || guards_.implies(c, k);
          if (implied) continue;
          std::erase_if(guards_next_, [&](Cube k) { return guards_.implies(k, c); });
          guards_next_.push_back(c);
        }
      }
      if (guards_next_.empty()) return false;
      std::swap(guards_now_, guards_next_);
    }
    return true;
  }

  /// Whether combining q' into any product that contains δ(q) changes nothing: every
  /// transition t of q already entails one t' of q' (t's guard implies t''s, t's successors
  /// contain t''s), and t' is accepting if q' is an eventuality. Then t ⊗ t' = t (plus q''s
  /// mark) dominates every other t ⊗ t'', so the product is the same without q'. (R chains:
  /// in p1 R (p2 R (p3 R …)) each state absorbs all the smaller ones.) Memoised.
  bool absorbs(std::uint32_t q, std::uint32_t q2) {
    const std::uint64_t key = std::uint64_t{q} << 32 | q2;
    if (auto it = absorbs_.find(key); it != absorbs_.end()) return it->second;
    const bool eventuality = vwaa_.states[q2].acceptance != 0;
    bool all = true;
    for (const VwaaTransition& t : vwaa_.states[q].transitions) {
      bool found = false;
      for (const VwaaTransition& u : vwaa_.states[q2].transitions) {
        if ((!eventuality || u.marks != 0) && guards_.implies(t.guard, u.guard) &&
            subset(vwaa_.successors(u), vwaa_.successors(t))) {
          found = true;
          break;
        }
      }
      if (!found) {
        all = false;
        break;
      }
    }
    absorbs_.emplace(key, all);
    return all;
  }

  bool subset(const std::uint64_t* a, const std::uint64_t* b) const {
    for (std::size_t w = 0; w < vwaa_.words; ++w) {
      if ((a[w] & ~b[w]) != 0) return false;
    }
    return true;
  }

  /// δ'(e) = ⊗_{q ∈ e} δ(q) (GO Sec. 4) into current_. Absorbed states are left out; the
  /// others are split into groups that share no proposition and no successor state: within a
  /// group the product is formed one state at a time, the states with fewest transitions first,
  /// dropping dominated partial products; across groups no product can dominate another (its
  /// parts would have to), so the groups' products are simply crossed. Marks are those of the
  /// eventualities' own parts, then GO's "u ∉ e'" (eventuality i is bit i of a set's first
  /// word, see Vwaa) and the marks of absorbed eventualities, neither of which can make one
  /// product dominate another.
  void combine(const std::uint64_t* set, std::uint64_t all_marks) {
    members_.clear();
    for (std::size_t w = 0; w < vwaa_.words; ++w) {
      for (std::uint64_t bits = set[w]; bits != 0; bits &= bits - 1) {
        members_.push_back(
            static_cast<std::uint32_t>(w * 64 + static_cast<std::size_t>(std::countr_zero(bits))));
      }
    }
    // Leave out q2 when some q absorbs it (ties between mutually absorbing states go to the
    // smaller index, so the relation is a strict order and its maximal states stay).
    states_.clear();
    std::uint64_t forced = 0;
    for (std::uint32_t q2 : members_) {
      bool absorbed = false;
      for (std::uint32_t q : members_) {
        if (q != q2 && absorbs(q, q2) && (q < q2 || !absorbs(q2, q))) {
          absorbed = true;
          break;
        }
      }
      if (absorbed) {
        forced |= vwaa_.states[q2].acceptance;
      } else {
        states_.push_back(q2);
      }
    }
    current_.clear();
    std::fill(scratch_.begin(), scratch_.end(), 0);
    if (states_.empty()) {
      current_.append(Cube::top(), scratch_.data(), all_marks);
      return;
    }
    // In a non-accepting SCC marks cannot matter: dropping them lets more products dominate.
    marks_matter_ = (set[0] & vwaa_.one_shot) == 0;
    const std::size_t num_groups = split_into_groups();
    if (num_groups == 1) {
      group_product(0, current_);
    } else {
      while (group_products_.size() < num_groups)
        group_products_.emplace_back(vwaa_.words, guards_);
      for (std::size_t g = 0; g < num_groups; ++g) {
        group_product(g, group_products_[g]);
        if (group_products_[g].size() == 0) return;
      }
      cross(num_groups);
    }
    if (marks_matter_) current_.add_final_marks(forced, all_marks);
  }

  /// Groups states_ by shared propositions (an exclusive group counts as one) or successor
  /// states; group_[k] is the group of states_[k], states sorted by transitions within a group.
  std::size_t split_into_groups() {
    const std::size_t k = states_.size();
    parent_.resize(k);
    for (std::size_t i = 0; i < k; ++i) parent_[i] = i;
    auto find = [&](std::size_t i) {
      while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
      return i;
    };
    for (std::size_t i = 0; i < k; ++i) {
      for (std::size_t j = i + 1; j < k; ++j) {
        if (find(i) != find(j) && interacts(states_[i], states_[j])) parent_[find(i)] = find(j);
      }
    }
    groups_.clear();
    group_of_root_.assign(k, ~std::size_t{0});
    for (std::size_t i = 0; i < k; ++i) {
      const std::size_t r = find(i);
      if (group_of_root_[r] == ~std::size_t{0}) {
        group_of_root_[r] = groups_.size();
        groups_.emplace_back();
      }
      groups_[group_of_root_[r]].push_back(states_[i]);
    }
    for (auto& g : groups_) {
      std::stable_sort(g.begin(), g.end(), [&](std::uint32_t a, std::uint32_t b) {
        return vwaa_.states[a].transitions.size() < vwaa_.states[b].transitions.size();
      });
    }
    return groups_.size();
  }

  bool interacts(std::uint32_t a, std::uint32_t b) const {
    if ((support_vars_[a] & support_vars_[b]) != 0) return true;
    const std::uint64_t* x = support_sets_.data() + std::size_t{a} * vwaa_.words;
    const std::uint64_t* y = support_sets_.data() + std::size_t{b} * vwaa_.words;
    for (std::size_t w = 0; w < vwaa_.words; ++w) {
      if ((x[w] & y[w]) != 0) return true;
    }
    return false;
  }

  /// The product of group g's states into `out`, dropping dominated partial products.
  void group_product(std::size_t g, Partials& out) {
    out.clear();
    std::fill(scratch_.begin(), scratch_.end(), 0);
    out.append(Cube::top(), scratch_.data(), 0);
    for (std::uint32_t q : groups_[g]) {
      next_.clear();
      for (std::size_t i = 0; i < out.size(); ++i) {
        for (const VwaaTransition& t : vwaa_.states[q].transitions) {
          const Cube guard = guards_.conj(out.guard(i), t.guard);
          if (!guard.satisfiable()) continue;
          const std::uint64_t* a = out.set(i);
          const std::uint64_t* b = vwaa_.successors(t);
          for (std::size_t w = 0; w < vwaa_.words; ++w) scratch_[w] = a[w] | b[w];
          next_.insert(guard, scratch_.data(), marks_matter_ ? out.marks(i) | t.marks : 0);
        }
        check_limit("generalized Büchi automaton", "transitions from one state", next_.size(),
                    edge_limit_, options_);
      }
      std::swap(out, next_);
      if (out.size() == 0) return;
    }
  }

  /// current_ = the cross product of the groups' products (independent: no checks needed).
  void cross(std::size_t num_groups) {
    current_ = group_products_[0];
    for (std::size_t g = 1; g < num_groups; ++g) {
      const Partials& part = group_products_[g];
      check_limit("generalized Büchi automaton", "transitions from one state",
                  current_.size() * part.size(), edge_limit_, options_);
      next_.clear();
      for (std::size_t i = 0; i < current_.size(); ++i) {
        for (std::size_t j = 0; j < part.size(); ++j) {
          const std::uint64_t* a = current_.set(i);
          const std::uint64_t* b = part.set(j);
          for (std::size_t w = 0; w < vwaa_.words; ++w) scratch_[w] = a[w] | b[w];
          next_.append(guards_.conj(current_.guard(i), part.guard(j)), scratch_.data(),
                       current_.marks(i) | part.marks(j));
        }
      }
      std::swap(current_, next_);
    }
  }

  /// Per VWAA state: the propositions its guards mention (with their exclusive groups) and the
  /// states its transitions lead to, for split_into_groups.
  void compute_supports() {
    const std::size_t n = vwaa_.states.size();
    support_vars_.assign(n, 0);
    support_sets_.assign(n * vwaa_.words, 0);
    for (std::size_t q = 0; q < n; ++q) {
      for (const VwaaTransition& t : vwaa_.states[q].transitions) {
        support_vars_[q] |= guards_.related(t.guard.pos | t.guard.neg);
        const std::uint64_t* b = vwaa_.successors(t);
        for (std::size_t w = 0; w < vwaa_.words; ++w) support_sets_[q * vwaa_.words + w] |= b[w];
      }
    }
  }

  const Vwaa& vwaa_;
  const Guards& guards_;
  const TranslateOptions& options_;
  const std::size_t edge_limit_;
  SetTable table_;
  SetTable dead_;  // successor sets without transitions
  Partials current_;
  Partials next_;
  std::vector<std::uint64_t> scratch_;
  std::vector<std::uint32_t> members_;
  std::vector<std::uint32_t> states_;
  bool marks_matter_ = true;
  std::vector<std::size_t> parent_;
  std::vector<std::size_t> group_of_root_;
  std::vector<std::vector<std::uint32_t>> groups_;
  std::vector<Partials> group_products_;
  std::vector<std::uint64_t> support_vars_;
  std::vector<std::uint64_t> support_sets_;
  std::vector<std::uint32_t> alive_states_;
  std::vector<Cube> guards_now_;
  std::vector<Cube> guards_next_;
  std::unordered_map<std::uint64_t, bool> absorbs_;
};

// ---- simplification ----

/// Keeps the states in `keep`, renumbered in order, in place; edges to dropped states go.
void restrict_to(Gba& gba, const std::vector<bool>& keep) {
  restrict_states(gba.out, gba.initial, keep);
}

/// Removes the states that are unreachable or cannot reach an accepting SCC (a non-trivial SCC
/// whose internal edges carry every mark), then normalises marks that cannot matter: edges
/// between SCCs are taken at most once (all marks), edges inside a non-accepting SCC are never
/// taken infinitely often by an accepting run (no marks). Both help merging.
bool prune(Gba& gba) {
  const std::size_t n = gba.out.size();
  const std::vector<bool> reachable = reachable_from(gba.out, gba.initial);
  const Components scc = strongly_connected(gba.out, [](const GbaEdge& e) { return e.to; });
  std::vector<std::uint64_t> inner_marks(scc.count, 0);
  std::vector<bool> nontrivial(scc.count, false);
  for (std::size_t s = 0; s < n; ++s) {
    for (const GbaEdge& e : gba.out[s]) {
      if (scc.component[s] == scc.component[e.to]) {
        inner_marks[scc.component[s]] |= e.marks;
        nontrivial[scc.component[s]] = true;
      }
    }
  }
  std::vector<bool> accepting(scc.count, false);
  for (std::uint32_t c = 0; c < scc.count; ++c) {
    accepting[c] = nontrivial[c] && inner_marks[c] == gba.all_marks();
  }
  // Components are numbered successors first, so one ascending pass propagates usefulness.
  std::vector<std::vector<std::uint32_t>> members(scc.count);
  for (std::uint32_t s = 0; s < n; ++s) members[scc.component[s]].push_back(s);
  std::vector<bool> useful(scc.count, false);
  for (std::uint32_t c = 0; c < scc.count; ++c) {
    bool u = accepting[c];
    for (std::uint32_t s : members[c]) {
      for (const GbaEdge& e : gba.out[s]) u = u || useful[scc.component[e.to]];
    }
    useful[c] = u;
  }
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint32_t c = scc.component[s];
    for (GbaEdge& e : gba.out[s]) {
      if (scc.component[e.to] != c) {
        e.marks = gba.all_marks();
      } else if (!accepting[c]) {
        e.marks = 0;
      }
    }
  }
  std::vector<bool> keep(n);
  for (std::size_t s = 0; s < n; ++s) keep[s] = reachable[s] && useful[scc.component[s]];
  if (std::all_of(keep.begin(), keep.end(), [](bool k) { return k; })) return false;
  restrict_to(gba, keep);
  return true;
}

/// Drops edges made redundant by another edge to the same state (weaker or equal guard,
/// superset of marks); exact duplicates keep one copy.
void remove_dominated(std::vector<GbaEdge>& edges, const Guards& guards) {
  if (edges.size() < 2) return;
  std::sort(edges.begin(), edges.end(), [](const GbaEdge& a, const GbaEdge& b) {
    return std::tie(a.to, a.guard, a.marks) < std::tie(b.to, b.guard, b.marks);
  });
  auto dominates = [&](const GbaEdge& a, const GbaEdge& b) {
    return guards.implies(b.guard, a.guard) && (b.marks & ~a.marks) == 0;
  };
  // In place: the kept edges are a prefix edges[0, kept); those to the current target start
  // at `group` (sorting put the edges to one target together).
  std::size_t kept = 0;
  std::size_t group = 0;
  std::uint32_t target = edges[0].to;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const GbaEdge e = edges[i];
    if (e.to != target) {
      group = kept;
      target = e.to;
    }
    bool redundant = false;
    for (std::size_t k = group; k < kept && !redundant; ++k) redundant = dominates(edges[k], e);
    if (redundant) continue;
    std::size_t w = group;
    for (std::size_t k = group; k < kept; ++k) {
      if (!dominates(e, edges[k])) edges[w++] = edges[k];
    }
    edges[w] = e;
    kept = w + 1;
  }
  edges.resize(kept);
}

/// Merges states with the same future (GO Sec. 4.2, "states with equal transitions", iterated
/// to the coarsest such partition, i.e. bisimulation over (guard, marks, class of target)).
/// Returns whether anything was merged.
bool merge_equivalent(Gba& gba, const Guards& guards, Signatures& sigs) {
  const std::size_t n = gba.out.size();
  std::vector<std::uint32_t> cls(n, 0);
  std::size_t num_classes = 1;
  std::vector<GbaEdge> sig_edges;
  std::vector<std::uint32_t> next;
  for (;;) {
    sigs.clear();
    sigs.reserve(n, n + 4 * gba.num_edges());
    for (std::size_t s = 0; s < n; ++s) {
      sig_edges = gba.out[s];
      for (GbaEdge& e : sig_edges) e.to = cls[e.to];
      remove_dominated(sig_edges, guards);
      sigs.begin();
      sigs.add(cls[s]);
      for (const GbaEdge& e : sig_edges) {
        sigs.add(e.to);
        sigs.add(e.guard.pos);
        sigs.add(e.guard.neg);
        sigs.add(e.marks);
      }
    }
    const std::size_t count = sigs.classify(next);
    const bool stable = count == num_classes;
    std::swap(cls, next);
    num_classes = count;
    if (stable) break;
  }
  if (num_classes == n) return false;
  std::vector<std::vector<GbaEdge>> out(num_classes);
  std::vector<bool> done(num_classes, false);
  for (std::size_t s = 0; s < n; ++s) {
    if (done[cls[s]]) continue;
    done[cls[s]] = true;
    std::vector<GbaEdge> edges = std::move(gba.out[s]);
    for (GbaEdge& e : edges) e.to = cls[e.to];
    remove_dominated(edges, guards);
    out[cls[s]] = std::move(edges);
  }
  std::vector<std::uint32_t> initial;
  for (std::uint32_t s : gba.initial) {
    if (std::find(initial.begin(), initial.end(), cls[s]) == initial.end())
      initial.push_back(cls[s]);
  }
  gba.out = std::move(out);
  gba.initial = std::move(initial);
  return true;
}

}  // namespace

Gba build_gba(const Vwaa& vwaa, const Guards& guards, const TranslateOptions& options) {
  return GbaBuilder(vwaa, guards, options).build();
}

void simplify_gba(Gba& gba, const Guards& guards) {
  // Each step can only enable the others by removing or merging states (pruning's mark
  // normalisation is idempotent).
  Signatures sigs;  // reused: its arena is large for large automata
  for (bool changed = true; changed;) {
    changed = prune(gba);
    for (auto& out : gba.out) remove_dominated(out, guards);
    changed = merge_equivalent(gba, guards, sigs) || changed;
  }
}

}  // namespace tlmp::automata::translate_detail
