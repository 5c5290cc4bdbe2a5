// Why a task has no plan: the formula alone, the propositions out of reach,
// the label sets that exist, or the way the regions are connected — each tested on a model
// that abstracts a little less than the previous one, so the first that fails is the cause.
#include <algorithm>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "geometry.hpp"
#include "tlmp/abstraction/fts.hpp"
#include "tlmp/automata/emptiness.hpp"
#include "tlmp/automata/product.hpp"
#include "tlmp/automata/product_search.hpp"
#include "tlmp/planning/plan.hpp"

namespace tlmp::planning {

namespace ab = tlmp::abstraction;
namespace au = tlmp::automata;

namespace {

using Names = std::set<std::string>;

std::string set_text(const Names& names) {
  std::string text = "{";
  for (const std::string& name : names) text += (text.size() > 1 ? ", " : "") + name;
  return text + "}";
}

std::string list_text(const std::vector<std::string>& items) {
  std::string text;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) text += i + 1 == items.size() ? " and " : ", ";
    text += items[i];
  }
  return text;
}

Names names_of(const au::Buchi& b, au::Valuation v) {
  const logic::Letter letter = au::letter_of(b, v);
  return Names(letter.begin(), letter.end());
}

Names label_names(const ab::Triangulation& t, std::uint32_t label) {
  Names names;
  for (std::uint32_t r : t.label_sets().at(label)) names.insert(t.region_names().at(r));
  return names;
}

/// What the triangles of x0's connected component offer.
struct Component {
  std::vector<std::uint32_t> labels;  ///< label-set indices present, ascending
  Names names;                        ///< regions present
};

Component component_of(const ab::Triangulation& t, const ab::Fts& fts, ab::TriangleId q0) {
  Component c;
  std::vector<bool> present(t.label_sets().size(), false);
  const std::uint32_t component = fts.component(q0);
  for (std::size_t q = 0; q < t.num_triangles(); ++q) {
    if (fts.component(ab::TriangleId(static_cast<std::uint32_t>(q))) == component) {
      present[t.triangles()[q].label] = true;
    }
  }
  for (std::uint32_t l = 0; l < present.size(); ++l) {
    if (!present[l]) continue;
    c.labels.push_back(l);
    const Names names = label_names(t, l);
    c.names.insert(names.begin(), names.end());
  }
  return c;
}

/// A label sequence that satisfies the specification, as a lasso.
struct Witness {
  std::vector<Names> prefix;
  std::vector<Names> cycle;
  bool halts = false;
};

std::string witness_text(const Witness& w) {
  std::string text;
  for (const Names& letter : w.prefix) text += set_text(letter) + "; ";
  text += "(";
  for (std::size_t i = 0; i < w.cycle.size(); ++i) text += (i ? "; " : "") + set_text(w.cycle[i]);
  return text + ")";
}

/// The complete system over `letters`: any letter may follow any other, itself included (Sec.
/// V's product with a workspace in which every label set touches every other). The run starts
/// with `first` when given, else with any letter. The word read by an accepting lasso of its
/// product with b, if there is one.
std::optional<Witness> complete_system_witness(const au::Buchi& b,
                                               const std::vector<au::Valuation>& letters,
                                               std::optional<std::uint32_t> first) {
  au::LetteredSystem s;
  const auto n = static_cast<std::uint32_t>(letters.size());
  s.letters = letters;
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t j = 0; j < n; ++j) s.graph.targets.push_back(j);
    s.graph.offsets.push_back(static_cast<std::uint32_t>(s.graph.targets.size()));
    s.letter.push_back(i);
    if (!first) s.initial.push_back(i);
  }
  if (first) s.initial.push_back(*first);
  const au::Product a = au::build_product(s, b);
  const au::Sccs sccs = au::strongly_connected_components(a.graph);
  const au::Policy policy = au::feedback_policy(a, s, sccs);
  const auto lasso = au::best_lasso(a, s, policy);
  if (!lasso) return std::nullopt;
  Witness w;
  for (const au::ProductStateId p : lasso->prefix) {
    const std::uint32_t q = a.system[p.index()];
    if (q != au::Product::kStart) w.prefix.push_back(names_of(b, letters[q]));
  }
  for (const au::ProductStateId p : lasso->cycle) {
    w.cycle.push_back(names_of(b, letters[a.system[p.index()]]));
  }
  w.halts = lasso->halts;
  return w;
}

/// Proposition names of b that the component's triangles do not carry, with why.
struct Missing {
  std::vector<std::string> names;
  std::vector<std::string> reasons;
};

Missing missing_propositions(const ab::Triangulation& t, const au::Buchi& b,
                             const Component& c) {
  Names anywhere;
  for (const ab::Triangle& triangle : t.triangles()) {
    const Names names = label_names(t, triangle.label);
    anywhere.insert(names.begin(), names.end());
  }
  const std::vector<std::string>& regions = t.region_names();
  Missing m;
  for (const std::string& p : b.propositions()) {
    if (c.names.contains(p)) continue;
    m.names.push_back(p);
    if (anywhere.contains(p)) {
      m.reasons.push_back(p + " lies in another connected component of the free space");
    } else if (std::ranges::find(regions, p) == regions.end()) {
      m.reasons.push_back(p + " is not a region of the world, so it holds nowhere");
    } else {
      m.reasons.push_back(p + " labels no triangle");
    }
  }
  return m;
}

/// For the Adjacency message: the propositions of b present in the component that no run of
/// the product reaches, and the label sets of the triangles at which those runs stop.
struct Blocked {
  std::vector<std::string> unreached;
  std::vector<std::string> frontier;
};

Blocked blocked_by_adjacency(const ab::Triangulation& t, const au::Buchi& b,
                             const ab::Point& x0, const Component& c) {
  const au::LetteredSystem system = planning_system(t, b, x0, CostModel::Hops);
  const au::Product a = au::build_product(system, b);
  std::vector<bool> reached(t.num_triangles(), false);
  for (std::uint32_t q : a.system) {
    if (q != au::Product::kStart) reached[q] = true;
  }
  Names reached_names;
  std::set<std::uint32_t> frontier_labels;
  for (std::size_t q = 0; q < t.num_triangles(); ++q) {
    if (!reached[q]) continue;
    const Names names = label_names(t, t.triangles()[q].label);
    reached_names.insert(names.begin(), names.end());
    for (const auto& neighbour : t.triangles()[q].neighbour) {
      if (neighbour && !reached[neighbour->index()]) {
        frontier_labels.insert(t.triangle(*neighbour).label);
      }
    }
  }
  // Only propositions some guard requires to hold can be what φ needs to reach (G !c mentions
  // c but never asks for it).
  std::uint64_t required = 0;
  for (std::size_t s = 0; s < b.num_states(); ++s) {
    for (const au::Edge& e : b.out(au::StateId(static_cast<std::uint32_t>(s)))) required |= e.guard.pos;
  }
  Blocked blocked;
  for (std::size_t i = 0; i < b.propositions().size(); ++i) {
    const std::string& p = b.propositions()[i];
    if ((required >> i & 1) && c.names.contains(p) && !reached_names.contains(p)) {
      blocked.unreached.push_back(p);
    }
  }
  for (std::uint32_t l : frontier_labels) blocked.frontier.push_back(set_text(label_names(t, l)));
  return blocked;
}

}  // namespace

namespace detail {

au::Buchi resumed_automaton(const au::Buchi& b, au::StateId s, au::Valuation letter_of_q0) {
  au::Buchi resumed(b.propositions());
  resumed.name = b.name;
  for (std::size_t i = 0; i < b.num_states(); ++i) {
    resumed.add_state(b.is_accepting(au::StateId(static_cast<std::uint32_t>(i))));
  }
  for (std::size_t i = 0; i < b.num_states(); ++i) {
    for (const au::Edge& e : b.out(au::StateId(static_cast<std::uint32_t>(i)))) {
      resumed.add_edge(e.from, e.to, e.guard);
    }
  }
  const std::size_t n = b.propositions().size();
  const std::uint64_t all = n >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << n) - 1;
  const au::StateId fresh = resumed.add_state(false);
  resumed.add_edge(fresh, s, au::Cube{letter_of_q0, all & ~letter_of_q0});
  resumed.add_initial(fresh);
  return resumed;
}

Diagnosis diagnose(const ab::Triangulation& t, const au::Buchi& b, const ab::Point& x0,
                   std::optional<au::StateId> resumed) {
  const ab::TriangleId q0 = locate_or_throw(t, x0);
  const std::string context =
      resumed ? "with the automaton in state " + std::to_string(resumed->value()) + " at " +
                    point_text(x0) + ": "
              : "";
  Diagnosis d;
  if (!au::find_accepting_lasso(b)) {
    d.kind = Diagnosis::Kind::FormulaUnsatisfiable;
    d.message = resumed ? context + "what is left of the specification accepts no word: it is "
                                    "already violated"
                        : "the specification is unsatisfiable: its Büchi automaton (" +
                              std::to_string(b.num_states()) + (b.num_states() == 1 ? " state" : " states") + ") accepts no word";
    return d;
  }
  const ab::Fts fts(t, x0);
  const Component component = component_of(t, fts, q0);
  std::vector<au::Valuation> letters;
  std::vector<std::string> label_texts;
  for (std::uint32_t l : component.labels) {
    label_texts.push_back(set_text(label_names(t, l)));
    au::Valuation v = 0;
    for (std::uint32_t r : t.label_sets()[l]) {
      if (const auto i = b.proposition_index(t.region_names()[r])) v |= au::Valuation{1} << *i;
    }
    if (std::ranges::find(letters, v) == letters.end()) letters.push_back(v);
  }
  std::ranges::sort(label_texts, [](const std::string& x, const std::string& y) {
    return x.size() == 2 || y.size() == 2 ? x.size() < y.size() : x < y;  // {} first
  });
  const au::Valuation first = valuation_of_triangle(t, b, q0);
  const auto first_index =
      static_cast<std::uint32_t>(std::ranges::find(letters, first) - letters.begin());
  const auto witness = complete_system_witness(b, letters, first_index);
  const std::string start_label = set_text(label_names(t, t.triangle(q0).label));
  const std::string sets = list_text(label_texts);
  if (!witness) {
    const Missing missing = missing_propositions(t, b, component);
    const bool other_start = complete_system_witness(b, letters, std::nullopt).has_value();
    std::string why = other_start
                          ? "no sequence of the label sets present there (" + sets +
                                ") that starts with the start triangle's " + start_label +
                                " satisfies it (sequences starting with another label set "
                                "would)"
                          : "no sequence of the label sets present there (" + sets +
                                ") satisfies it";
    if (!missing.names.empty()) {
      d.kind = Diagnosis::Kind::UnreachablePropositions;
      d.unreachable_propositions = missing.names;
      d.message = context + list_text(missing.names) +
                  (missing.names.size() == 1 ? " labels" : " label") +
                  " no triangle reachable from the start point " + point_text(x0) + " (" +
                  list_text(missing.reasons) + "), and without " +
                  (missing.names.size() == 1 ? "it" : "them") + " " + why;
      return d;
    }
    d.kind = Diagnosis::Kind::NoLabelSequence;
    d.message = context + "the specification cannot be met by the label sets present in the "
                          "start point's connected component: " + why;
    std::vector<std::string> regions_used;
    for (const std::string& p : b.propositions()) {
      if (std::ranges::find(t.region_names(), p) != t.region_names().end()) regions_used.push_back(p);
    }
    if (!other_start && t.disjoint_regions() && regions_used.size() >= 2) {
      d.message += " (the regions are pairwise disjoint, so no triangle has two of " +
                   list_text(regions_used) + " at once)";
    }
    return d;
  }
  d.kind = Diagnosis::Kind::Adjacency;
  d.message = context + "the label sets the specification needs exist in the start point's "
                        "connected component (the label sequence " + witness_text(*witness) +
              " satisfies it), but the adjacency of the regions rules it out: every path of "
              "adjacent triangles from the start point " + point_text(x0) + " violates it";
  const Blocked blocked = blocked_by_adjacency(t, b, x0, component);
  if (!blocked.unreached.empty()) {
    d.message += "; the paths it allows never reach a triangle labelled " +
                 list_text(blocked.unreached);
    if (!blocked.frontier.empty()) {
      d.message += ", being stopped at the triangles labelled " + list_text(blocked.frontier);
    }
  }
  return d;
}

}  // namespace detail

Diagnosis diagnose(const ab::Triangulation& t, const au::Buchi& b, ab::Point x0) {
  return detail::diagnose(t, b, x0, std::nullopt);
}

}  // namespace tlmp::planning
