// SPIN never claims (Holzmann, The SPIN Model Checker, ch. 4 "never claims"; the output of
// `spin -f` and LTL2BA): writer and reader for Büchi automata.
//
// A never claim is Promela code: each state is a label followed by a selection (`if … fi` or
// `do … od`) whose options are `:: guard -> goto label`. A run is accepting when it passes
// labels starting with `accept` infinitely often; reaching the closing brace (SPIN's
// `accept_all: skip`, or the assertion failure of `atomic { g -> assert(!g) }`) means the claim
// is matched whatever follows, which is an accepting state with a true self-loop.

#include <algorithm>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "guards.hpp"
#include "io_text.hpp"
#include "tlmp/automata/io.hpp"
#include "tlmp/logic/parse.hpp"

namespace tlmp::automata {

namespace {

using detail::ReadFailure;
using logic::Formula;

// ---------------------------------------------------------------- writer

/// A proposition as the reader (and, for identifiers, SPIN) reads it back.
std::string never_name(const std::string& p) {
  if (p.empty() || p.find('"') != std::string::npos || p.find('\n') != std::string::npos) {
    throw std::invalid_argument(
        "to_never_claim: proposition '" + p +
        "' cannot be written in a never claim (empty, or holding '\"' or a newline)");
  }
  if (detail::is_identifier(p) && p != "true" && p != "false") return p;
  return "\"" + p + "\"";
}

/// The comment must not close early.
std::string comment_text(std::string name) {
  for (std::size_t at = name.find("*/"); at != std::string::npos; at = name.find("*/", at)) {
    name.replace(at, 2, "* /");
  }
  return name;
}

bool accepts_everything(const Buchi& a, StateId s) {
  auto edges = a.out(s);
  return a.is_accepting(s) && edges.size() == 1 && edges[0].to == s && edges[0].guard.is_true();
}

std::string options_body(std::span<const Edge> edges, const std::vector<std::string>& names,
                         const std::vector<std::string>& label_of) {
  if (edges.empty()) return "\tfalse;\n";
  std::string out = "\tif\n";
  for (const Edge& e : edges) {
    out +=
        "\t:: " + detail::spin_guard(e.guard, names) + " -> goto " + label_of[e.to.index()] + "\n";
  }
  return out + "\tfi;\n";
}

// ---------------------------------------------------------------- reader

bool word_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}
bool word_start(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}

/// assertion == !guard, without building !guard (which could exceed kMaxFormulaDepth); the
/// smart constructor's normalisations of ! are !!f = f, !true = false, !false = true.
bool is_negation_of(Formula assertion, Formula guard) {
  if (guard.is(logic::Op::Not)) return assertion == guard.child(0);
  if (guard.is_tt()) return assertion.is_ff();
  if (guard.is_ff()) return assertion.is_tt();
  return assertion.is(logic::Op::Not) && assertion.child(0) == guard;
}

/// Promela keywords of never claims: not labels.
bool is_keyword(std::string_view word) {
  for (std::string_view kw : {"if", "fi", "do", "od", "goto", "skip", "atomic", "assert", "never",
                              "true", "false", "else", "break"}) {
    if (word == kw) return true;
  }
  return false;
}

struct Option {
  std::vector<Cube> cubes;
  bool sink = false;       ///< atomic { g -> assert(!g) }: into the accepting sink
  bool self_loop = false;  ///< `:: g` without a jump in `do … od`: the loop repeats
  std::string target;
  std::size_t target_offset = 0;
};

struct StateDef {
  std::vector<std::pair<std::string, std::size_t>> labels;  ///< names and offsets
  enum class Body { Options, Skip, False } body = Body::Options;
  std::vector<Option> options;

  bool accepting() const {
    return std::any_of(labels.begin(), labels.end(),
                       [](const auto& l) { return l.first.starts_with("accept"); });
  }
  bool has_label(std::string_view name) const {
    return std::any_of(labels.begin(), labels.end(),
                       [&](const auto& l) { return l.first == name; });
  }
};

/// A guard as text for logic::parse_formula: every identifier but true/false is quoted, so that
/// any Promela name is a proposition (`Fire` is not `F ire`, `X` is not next), with the offset
/// in the input of every byte, to report the parser's errors where they are.
struct GuardText {
  std::string text;
  std::vector<std::size_t> origin;                         ///< size text.size() + 1
  std::vector<std::pair<std::string, std::size_t>> names;  ///< in order of appearance
};

class NeverReader {
 public:
  explicit NeverReader(std::string_view text) : text_(text) {}

  Buchi read() {
    blanks();
    expect_keyword("never", "expected 'never' at the start of a never claim");
    blanks();
    expect("{", "expected '{' after 'never'");
    read_name();
    while (true) {
      blanks();
      if (pos_ >= text_.size())
        throw ReadFailure{pos_, "missing '}' at the end of the never claim"};
      if (text_[pos_] == '}') break;
      read_state();
    }
    const std::size_t close = pos_++;
    if (states_.empty()) throw ReadFailure{close, "a never claim needs at least one state"};
    blanks();
    if (pos_ < text_.size()) throw ReadFailure{pos_, "text after the end of the never claim"};
    return build();
  }

 private:
  // ---- lexical helpers ----

  void blanks() { pos_ = detail::skip_blanks(text_, pos_, false); }
  bool at(std::string_view s) const { return text_.substr(pos_).starts_with(s); }
  bool at_keyword(std::string_view kw) const {
    return at(kw) && (pos_ + kw.size() >= text_.size() || !word_char(text_[pos_ + kw.size()]));
  }
  void expect(std::string_view s, std::string_view message) {
    if (!at(s)) throw ReadFailure{pos_, std::string(message)};
    pos_ += s.size();
  }
  void expect_keyword(std::string_view kw, std::string_view message) {
    if (!at_keyword(kw)) throw ReadFailure{pos_, std::string(message)};
    pos_ += kw.size();
  }
  void optional_semicolon() {
    blanks();
    if (at(";")) ++pos_;
  }
  std::string_view identifier_here() const {
    if (pos_ >= text_.size() || !word_start(text_[pos_])) return {};
    std::size_t end = pos_;
    while (end < text_.size() && word_char(text_[end])) ++end;
    return text_.substr(pos_, end - pos_);
  }

  /// SPIN and LTL2BA put the formula in a comment right after the brace.
  void read_name() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' ||
                                   text_[pos_] == '\r' || text_[pos_] == '\n')) {
      ++pos_;
    }
    if (!at("/*")) return;
    const std::size_t end = text_.find("*/", pos_ + 2);
    if (end == std::string_view::npos)
      throw ReadFailure{pos_, "unterminated comment: '/*' without '*/'"};
    std::string_view inside = text_.substr(pos_ + 2, end - pos_ - 2);
    const std::size_t first = inside.find_first_not_of(" \t\r\n");
    const std::size_t last = inside.find_last_not_of(" \t\r\n");
    if (first != std::string_view::npos)
      name_ = std::string(inside.substr(first, last - first + 1));
    pos_ = end + 2;
  }

  // ---- states ----

  void read_state() {
    StateDef state;
    while (true) {
      blanks();
      std::string_view word = identifier_here();
      if (word.empty()) break;
      const std::size_t word_offset = pos_;
      std::size_t after = detail::skip_blanks(text_, pos_ + word.size(), false);
      if (after >= text_.size() || text_[after] != ':' || text_.substr(after).starts_with("::"))
        break;
      state.labels.emplace_back(std::string(word), word_offset);
      pos_ = after + 1;
    }
    if (state.labels.empty()) throw ReadFailure{pos_, "expected a state label (NAME:) or '}'"};
    blanks();
    if (at_keyword("if") || at_keyword("do")) {
      const std::string_view close = at("if") ? "fi" : "od";
      pos_ += 2;
      read_options(state, close);
    } else if (at_keyword("skip")) {
      pos_ += 4;
      state.body = StateDef::Body::Skip;
      optional_semicolon();
    } else if (at_keyword("false") || at_keyword("0")) {
      pos_ += at("0") ? 1 : 5;
      state.body = StateDef::Body::False;
      optional_semicolon();
    } else {
      throw ReadFailure{pos_, "expected 'if', 'do', 'skip' or 'false' after the state's label"};
    }
    if (states_.size() >= kMaxReadStates) {
      throw ReadFailure{state.labels.front().second,
                        "more than " + std::to_string(kMaxReadStates) + " states"};
    }
    states_.push_back(std::move(state));
  }

  void read_options(StateDef& state, std::string_view close) {
    while (true) {
      blanks();
      if (at_keyword(close)) {
        pos_ += 2;
        optional_semicolon();
        return;
      }
      if (!at("::")) {
        throw ReadFailure{pos_, "expected '::' (an option) or '" + std::string(close) + "'"};
      }
      pos_ += 2;
      blanks();
      state.options.push_back(at_keyword("atomic") ? read_sink_option() : read_goto_option(close));
    }
  }

  /// `:: guard -> goto label`, or `:: guard` alone (SPIN writes `do :: false od` for a state
  /// without successors): in `do … od` the loop repeats, a self-loop; in `if … fi` control would
  /// fall through into the next state's code, which only a guard that is never true makes
  /// harmless.
  Option read_goto_option(std::string_view close) {
    Option option;
    const std::size_t begin = pos_;
    const GuardEnd end = scan_guard();
    option.cubes = cubes_of(parse_guard(begin, end.offset, /*register_names=*/true), begin);
    pos_ = end.offset;
    if (!end.arrow) {
      optional_semicolon();
      if (option.cubes.empty()) return option;
      if (close == "od") {
        option.self_loop = true;
        return option;
      }
      throw ReadFailure{begin,
                        "an option without '-> goto' in 'if … fi' falls through into the next "
                        "state's code; tlmp reads ':: guard -> goto label'"};
    }
    pos_ += 2;
    blanks();
    expect_keyword("goto",
                   "expected 'goto' after '->' (tlmp reads options of the form "
                   "':: guard -> goto label')");
    blanks();
    std::string_view target = identifier_here();
    if (target.empty() || is_keyword(target))
      throw ReadFailure{pos_, "expected a label after 'goto'"};
    option.target = std::string(target);
    option.target_offset = pos_;
    pos_ += target.size();
    optional_semicolon();
    return option;
  }

  /// `:: atomic { g -> assert(!g) }`: SPIN's edge into the accepting sink.
  Option read_sink_option() {
    pos_ += 6;
    blanks();
    expect("{", "expected '{' after 'atomic'");
    blanks();
    const std::size_t guard_offset = pos_;
    Formula guard = read_guard();
    blanks();
    expect_keyword("assert",
                   "expected 'assert' after '->' in an atomic option (SPIN's accepting "
                   "sink: 'atomic { g -> assert(!g) }')");
    blanks();
    expect("(", "expected '(' after 'assert'");
    const std::size_t begin = pos_;
    const std::size_t end = scan_assertion();
    Formula assertion = parse_guard(begin, end, /*register_names=*/false);
    if (!is_negation_of(assertion, guard)) {
      throw ReadFailure{begin,
                        "the assertion of an atomic option must be the negation of its "
                        "guard (SPIN's accepting sink: 'atomic { g -> assert(!g) }')"};
    }
    pos_ = end + 1;  // the ')'
    optional_semicolon();
    blanks();
    if (!at("}")) throw ReadFailure{pos_, "expected '}' to close 'atomic {'"};
    ++pos_;
    optional_semicolon();
    Option option;
    option.cubes = cubes_of(guard, guard_offset);
    option.sink = true;
    return option;
  }

  /// The guard up to `->` (consumed): parsed, and its new propositions registered.
  Formula read_guard() {
    const std::size_t begin = pos_;
    const GuardEnd end = scan_guard();
    if (!end.arrow) throw ReadFailure{end.offset, "expected '->' after the guard"};
    pos_ = end.offset + 2;
    return parse_guard(begin, end.offset, /*register_names=*/true);
  }

  struct GuardEnd {
    std::size_t offset;
    bool arrow;  ///< ends at `->`, else at `;`, `::`, `fi` or `od`
  };

  /// From pos_, the end of a guard: at parenthesis depth 0, a `->`, or the end of an option
  /// without one. Quoted names are skipped whole.
  GuardEnd scan_guard() const {
    std::size_t depth = 0;
    std::size_t i = pos_;
    while (i < text_.size()) {
      const char c = text_[i];
      if (c == '"') {
        const std::size_t close = text_.find('"', i + 1);
        if (close == std::string_view::npos) throw ReadFailure{i, "unterminated quoted name"};
        i = close + 1;
        continue;
      }
      if (depth == 0) {
        if (text_.substr(i).starts_with("->")) return {i, true};
        if (c == ';' || text_.substr(i).starts_with("::")) return {i, false};
        if (c == '{' || c == '}') throw ReadFailure{i, "expected '->' after the guard"};
        if (word_start(c) && (i == 0 || !word_char(text_[i - 1]))) {
          std::size_t j = i;
          while (j < text_.size() && word_char(text_[j])) ++j;
          const std::string_view word = text_.substr(i, j - i);
          if (word == "goto") throw ReadFailure{i, "expected '->' before 'goto'"};
          if (word == "fi" || word == "od") return {i, false};
          i = j;
          continue;
        }
      }
      if (c == '(') {
        ++depth;
      } else if (c == ')') {
        if (depth == 0) throw ReadFailure{i, "unbalanced ')' in the guard"};
        --depth;
      }
      ++i;
    }
    throw ReadFailure{i, "expected '->' after the guard"};
  }

  /// From pos_ (just inside `assert(`), the `)` that closes it. Quoted names are skipped whole.
  std::size_t scan_assertion() const {
    std::size_t depth = 0;
    std::size_t i = pos_;
    while (i < text_.size()) {
      const char c = text_[i];
      if (c == '"') {
        const std::size_t close = text_.find('"', i + 1);
        if (close == std::string_view::npos) throw ReadFailure{i, "unterminated quoted name"};
        i = close + 1;
        continue;
      }
      if (c == '(') {
        ++depth;
      } else if (c == ')') {
        if (depth == 0) return i;
        --depth;
      } else if (depth == 0 &&
                 (c == ';' || c == '{' || c == '}' || text_.substr(i).starts_with("::"))) {
        throw ReadFailure{i, "expected ')'"};
      }
      ++i;
    }
    throw ReadFailure{i, "expected ')'"};
  }

  GuardText quote_names(std::size_t begin, std::size_t end) const {
    GuardText g;
    auto copy = [&](std::size_t from, std::size_t to) {
      for (std::size_t k = from; k < to; ++k) {
        g.text += text_[k];
        g.origin.push_back(k);
      }
    };
    std::size_t i = begin;
    while (i < end) {
      const char c = text_[i];
      if (word_start(c)) {
        std::size_t j = i;
        while (j < end && word_char(text_[j])) ++j;
        std::string_view word = text_.substr(i, j - i);
        if (word == "true" || word == "false") {
          copy(i, j);
        } else {
          g.text += '"';
          g.origin.push_back(i);
          copy(i, j);
          g.text += '"';
          g.origin.push_back(j);
          g.names.emplace_back(std::string(word), i);
        }
        i = j;
      } else if (c >= '0' && c <= '9') {
        std::size_t j = i;
        while (j < end && word_char(text_[j])) ++j;  // `1`, `0`; `1a` stays one (bad) token
        copy(i, j);
        i = j;
      } else if (c == '"') {
        // scan_guard and scan_assertion skip quoted names whole, so the closing quote is before
        // `end`; if not, the parser reports the unterminated name.
        const std::size_t close = text_.find('"', i + 1);
        const std::size_t j = close == std::string_view::npos || close >= end ? end : close + 1;
        if (j == close + 1)
          g.names.emplace_back(std::string(text_.substr(i + 1, close - i - 1)), i);
        copy(i, j);
        i = j;
      } else {
        copy(i, i + 1);
        ++i;
      }
    }
    g.origin.push_back(end);
    return g;
  }

  Formula parse_guard(std::size_t begin, std::size_t end, bool register_names) {
    std::string_view raw = text_.substr(begin, end - begin);
    const std::size_t first = raw.find_first_not_of(" \t\r\n");
    if (first == std::string_view::npos) throw ReadFailure{begin, "empty guard"};
    const std::size_t last = raw.find_last_not_of(" \t\r\n");
    if (raw.substr(first, last - first + 1) == "else") {
      throw ReadFailure{begin + first, "'else' guards are not supported"};
    }
    GuardText g = quote_names(begin, end);
    logic::ParseResult parsed = logic::parse_formula(g.text);
    if (const auto* e = std::get_if<logic::ParseError>(&parsed)) {
      throw ReadFailure{g.origin[offset_in(g.text, e->line, e->column)],
                        "in a guard: " + e->message};
    }
    Formula f = std::get<Formula>(parsed);
    if (!f.is_boolean()) {
      throw ReadFailure{begin + first, "a guard must be a boolean formula (no temporal operator)"};
    }
    if (register_names) register_propositions(f, g);
    return f;
  }

  static std::size_t offset_in(std::string_view text, std::size_t line, std::size_t column) {
    std::size_t offset = 0;
    for (std::size_t l = 1; l < line; ++l) {
      const std::size_t newline = text.find('\n', offset);
      if (newline == std::string_view::npos) break;
      offset = newline + 1;
    }
    return std::min(offset + column - 1, text.size());
  }

  /// New names become propositions in order of first appearance (those the guard still uses
  /// after the formula's normalisation).
  void register_propositions(Formula f, const GuardText& g) {
    for (const auto& [name, offset] : g.names) {
      if (name.empty() || index_.contains(name)) continue;
      const auto aps = f.aps();
      if (std::find(aps.begin(), aps.end(), Formula::ap(name)) == aps.end()) continue;
      if (propositions_.size() == kMaxPropositions) {
        throw ReadFailure{offset, "more than " + std::to_string(kMaxPropositions) +
                                      " atomic propositions (tlmp's guards hold at most " +
                                      std::to_string(kMaxPropositions) + ")"};
      }
      index_.emplace(name, propositions_.size());
      propositions_.push_back(name);
    }
  }

  std::vector<Cube> cubes_of(Formula guard, std::size_t offset) {
    auto cubes =
        detail::guard_cubes(guard, [&](const std::string& name) { return index_.at(name); });
    if (!cubes) {
      throw ReadFailure{offset, "this guard needs more than " +
                                    std::to_string(detail::kMaxGuardCubes) +
                                    " cubes in disjunctive normal form (one edge each)"};
    }
    return *cubes;
  }

  // ---- the automaton ----

  Buchi build() {
    std::unordered_map<std::string, std::uint32_t> state_of;
    for (std::size_t s = 0; s < states_.size(); ++s) {
      for (const auto& [label, offset] : states_[s].labels) {
        if (!state_of.emplace(label, static_cast<std::uint32_t>(s)).second) {
          throw ReadFailure{offset, "label '" + label + "' is defined twice"};
        }
      }
    }
    Buchi b(propositions_);
    b.name = name_;
    for (const StateDef& state : states_) b.add_state(state.accepting());
    std::optional<StateId> sink;
    auto sink_state = [&] {
      if (sink) return *sink;
      // SPIN writes `accept_all: skip` for the sink its atomic options stand for.
      for (std::size_t s = 0; s < states_.size(); ++s) {
        if (states_[s].has_label("accept_all") && states_[s].body == StateDef::Body::Skip) {
          sink = StateId(static_cast<std::uint32_t>(s));
        }
      }
      if (!sink) {
        sink = b.add_state(true);
        b.add_edge(*sink, *sink, Cube::top());
      }
      return *sink;
    };
    for (std::size_t s = 0; s < states_.size(); ++s) {
      const StateId from(static_cast<std::uint32_t>(s));
      const StateDef& state = states_[s];
      if (state.body == StateDef::Body::Skip) b.add_edge(from, from, Cube::top());
      for (const Option& option : state.options) {
        if (option.cubes.empty()) continue;  // a false guard: no edge (and no sink needed)
        StateId to = from;                   // a `do` option without a jump: the loop repeats
        if (option.sink) {
          to = sink_state();
        } else if (!option.self_loop) {
          auto it = state_of.find(option.target);
          if (it == state_of.end()) {
            throw ReadFailure{option.target_offset,
                              "'goto " + option.target + "': no state has this label"};
          }
          to = StateId(it->second);
        }
        for (const Cube& c : option.cubes) b.add_edge(from, to, c);
      }
    }
    b.add_initial(StateId(0));
    return b;
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  std::string name_;
  std::vector<StateDef> states_;
  std::vector<std::string> propositions_;
  std::unordered_map<std::string, std::size_t> index_;
};

}  // namespace

std::string to_never_claim(const Buchi& a) {
  std::vector<std::string> names;
  for (const std::string& p : a.propositions()) names.push_back(never_name(p));

  // Written order: the initial state (or a fresh one) first, then the others by index.
  const bool single_initial = a.initial_states().size() == 1;
  std::vector<std::optional<StateId>> order;  // nullopt: the fresh initial state
  if (single_initial) {
    order.push_back(a.initial_states().front());
  } else {
    order.push_back(std::nullopt);
  }
  for (std::size_t s = 0; s < a.num_states(); ++s) {
    const StateId id(static_cast<std::uint32_t>(s));
    if (!single_initial || id != a.initial_states().front()) order.push_back(id);
  }

  std::vector<std::string> label_of(a.num_states());
  const bool skip_last = order.size() > 1 && accepts_everything(a, *order.back());
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (!order[k]) continue;
    const StateId s = *order[k];
    std::string& label = label_of[s.index()];
    if (k == 0) {
      label = a.is_accepting(s) ? "accept_init" : "T0_init";
    } else if (k + 1 == order.size() && skip_last) {
      label = "accept_all";
    } else {
      label = (a.is_accepting(s) ? "accept_S" : "T0_S") + std::to_string(s.value());
    }
  }

  std::string out = a.name.empty() ? "never {\n" : "never { /* " + comment_text(a.name) + " */\n";
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (!order[k]) {
      std::vector<Edge> first_moves;
      for (StateId i : a.initial_states()) {
        auto edges = a.out(i);
        first_moves.insert(first_moves.end(), edges.begin(), edges.end());
      }
      out += "T0_init:\n" + options_body(first_moves, names, label_of);
      continue;
    }
    const StateId s = *order[k];
    out += label_of[s.index()] + ":\n";
    out += k + 1 == order.size() && skip_last ? std::string("\tskip\n")
                                              : options_body(a.out(s), names, label_of);
  }
  return out + "}\n";
}

ReadResult read_never_claim(std::string_view text) {
  try {
    return NeverReader(text).read();
  } catch (const ReadFailure& failure) {
    return logic::parse_error_at(text, failure.offset, failure.message);
  }
}

}  // namespace tlmp::automata
