// HOA v1 (Hanoi Omega-Automata format, adl.github.io/hoaf): writer and reader for Büchi automata.
//
// The reader follows the format's token grammar (white space and newlines are only separators,
// `/* */` comments nest) and accepts what Spot's `ltl2tgba -B`, `ltl2tgba` and `autfilt` print:
// state- or transition-based Büchi and generalised Büchi acceptance, all-accepting automata,
// explicit and implicit labels, aliases, and streams of automata one after the other.

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_set>
#include <utility>
#include <vector>

#include "guards.hpp"
#include "io_text.hpp"
#include "tlmp/automata/emptiness.hpp"
#include "tlmp/automata/io.hpp"

namespace tlmp::automata {

namespace {

using detail::ReadFailure;
using logic::Formula;

// ---------------------------------------------------------------- writer

std::string hoa_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

/// HOA's `deterministic`: at most one initial state and pairwise disjoint guards at every state.
bool is_deterministic(const Buchi& a) {
  if (a.initial_states().size() > 1) return false;
  for (std::size_t s = 0; s < a.num_states(); ++s) {
    auto edges = a.out(StateId(static_cast<std::uint32_t>(s)));
    for (std::size_t i = 0; i < edges.size(); ++i) {
      for (std::size_t j = i + 1; j < edges.size(); ++j) {
        if ((edges[i].guard & edges[j].guard).satisfiable()) return false;
      }
    }
  }
  return true;
}

// ---------------------------------------------------------------- lexer

enum class TokenKind { HeaderName, Identifier, Integer, String, AliasName, Symbol, Body, End, Eof };

struct Token {
  TokenKind kind = TokenKind::Eof;
  std::size_t begin = 0;
  std::size_t end = 0;
  /// Header name without its colon, identifier, decoded string, alias (with '@'), or symbol.
  std::string text;
  std::uint32_t value = 0;  ///< for Integer

  bool is_symbol(char c) const {
    return kind == TokenKind::Symbol && text.size() == 1 && text[0] == c;
  }
  bool is_header(std::string_view name) const {
    return kind == TokenKind::HeaderName && text == name;
  }
  /// Where a header's values stop.
  bool ends_values() const {
    return kind == TokenKind::HeaderName || kind == TokenKind::Body || kind == TokenKind::End ||
           kind == TokenKind::Eof;
  }
};

bool identifier_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

std::string describe_byte(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (u >= 0x21 && u < 0x7f) return std::string("'") + c + "'";
  static constexpr char kHex[] = "0123456789abcdef";
  return std::string("byte 0x") + kHex[u >> 4] + kHex[u & 15];
}

/// HOA's tokens (format section "Common Tokens"). `--ABORT--` is an error as soon as it is read.
class Lexer {
 public:
  Lexer(std::string_view text, std::size_t start) : text_(text), pos_(start) {}

  const Token& peek() {
    if (!peeked_) peeked_ = lex();
    return *peeked_;
  }
  Token next() {
    Token t = peek();
    peeked_.reset();
    return t;
  }
  /// The word after `HOA:`: `v1`, `v1.1` (not an IDENTIFIER because of the dot).
  Token version() {
    pos_ = detail::skip_blanks(text_, pos_, true);
    Token t{TokenKind::Identifier, pos_, pos_, {}, 0};
    while (pos_ < text_.size() && (identifier_char(text_[pos_]) || text_[pos_] == '.')) ++pos_;
    t.end = pos_;
    t.text = std::string(text_.substr(t.begin, t.end - t.begin));
    return t;
  }
  /// After `--END--`: only blanks may follow.
  std::size_t rest() { return detail::skip_blanks(text_, pos_, true); }

 private:
  Token lex() {
    pos_ = detail::skip_blanks(text_, pos_, true);
    Token t;
    t.begin = pos_;
    if (pos_ >= text_.size()) {
      t.kind = TokenKind::Eof;
      t.end = pos_;
      return t;
    }
    const char c = text_[pos_];
    if (c >= '0' && c <= '9') return integer(t);
    if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_') return word(t);
    if (c == '"') return string(t);
    if (c == '@') return alias(t);
    if (c == '-') return separator(t);
    if (std::string_view("!&|()[]{}").find(c) != std::string_view::npos) {
      t.kind = TokenKind::Symbol;
      t.text = std::string(1, c);
      t.end = ++pos_;
      return t;
    }
    throw ReadFailure{pos_, "unexpected " + describe_byte(c)};
  }

  Token integer(Token& t) {
    while (pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9') ++pos_;
    t.kind = TokenKind::Integer;
    t.end = pos_;
    std::string_view digits = text_.substr(t.begin, t.end - t.begin);
    // INT is a non-negative integer below 2^31 (format section "Common Tokens").
    std::uint64_t v = 0;
    auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (ec != std::errc{} || ptr != digits.data() + digits.size() ||
        v >= (std::uint64_t{1} << 31)) {
      throw ReadFailure{t.begin, "integer " + detail::quoted_excerpt(digits) +
                                     " is too large (HOA integers are below 2^31)"};
    }
    t.value = static_cast<std::uint32_t>(v);
    return t;
  }

  Token word(Token& t) {
    while (pos_ < text_.size() && identifier_char(text_[pos_])) ++pos_;
    t.text = std::string(text_.substr(t.begin, pos_ - t.begin));
    // An identifier immediately followed by ':' is a HEADERNAME.
    if (pos_ < text_.size() && text_[pos_] == ':') {
      t.kind = TokenKind::HeaderName;
      ++pos_;
    } else {
      t.kind = TokenKind::Identifier;
    }
    t.end = pos_;
    return t;
  }

  Token string(Token& t) {
    ++pos_;
    while (true) {
      if (pos_ >= text_.size()) throw ReadFailure{t.begin, "unterminated string: missing '\"'"};
      const char c = text_[pos_++];
      if (c == '"') break;
      if (c == '\\') {
        if (pos_ >= text_.size()) throw ReadFailure{t.begin, "unterminated string: missing '\"'"};
        t.text += text_[pos_++];
      } else {
        t.text += c;
      }
    }
    t.kind = TokenKind::String;
    t.end = pos_;
    return t;
  }

  Token alias(Token& t) {
    ++pos_;
    while (pos_ < text_.size() && identifier_char(text_[pos_])) ++pos_;
    t.kind = TokenKind::AliasName;
    t.end = pos_;
    t.text = std::string(text_.substr(t.begin, t.end - t.begin));
    return t;
  }

  Token separator(Token& t) {
    for (std::string_view word : {"--BODY--", "--END--", "--ABORT--"}) {
      if (text_.substr(pos_).starts_with(word)) {
        pos_ += word.size();
        t.end = pos_;
        if (word == "--ABORT--") {
          throw ReadFailure{t.begin, "the automaton was aborted by its producer (--ABORT--)"};
        }
        t.kind = word == "--BODY--" ? TokenKind::Body : TokenKind::End;
        return t;
      }
    }
    throw ReadFailure{pos_, "unexpected '-' (expected --BODY--, --END-- or --ABORT--)"};
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  std::optional<Token> peeked_;
};

// ---------------------------------------------------------------- reader

/// The acceptance conditions tlmp reads: a conjunction of Inf of sets (one: Büchi, several:
/// generalised Büchi), t (all), f (none).
struct Acceptance {
  enum class Kind { All, None, Inf } kind = Kind::All;
  std::vector<std::uint32_t> sets;  ///< for Inf: the sets that must be visited, in order
  std::uint32_t num_sets = 0;       ///< the INT of `Acceptance:`

  /// Bit j of the result: the mark carries the j-th set of the condition.
  std::uint64_t conjuncts_of(std::uint32_t set) const {
    std::uint64_t bits = 0;
    for (std::size_t j = 0; j < sets.size(); ++j) {
      if (sets[j] == set) bits |= std::uint64_t{1} << j;
    }
    return bits;
  }
};

/// Generalised Büchi conditions may name at most this many sets (one bit each in Edge::marks).
constexpr std::size_t kMaxConjuncts = 64;

/// Implicit labels enumerate the 2^|AP| letters, one edge each: at most this many propositions.
constexpr std::size_t kMaxImplicitPropositions = 16;

struct RawEdge {
  std::uint32_t from;
  std::uint32_t to;
  std::vector<Cube> cubes;
  std::uint64_t marks;  ///< the condition's sets the edge carries itself (bit j: sets[j])
};

/// Deeper parentheses in a label are an error: the recursion is bounded, and so is the depth of
/// the formula built (at most three levels, | & !, per parenthesis: below kMaxFormulaDepth).
constexpr unsigned kMaxLabelDepth = 300;

std::string plural(std::size_t n, std::string_view word) {
  return std::to_string(n) + " " + std::string(word) + (n == 1 ? "" : "s");
}

class HoaReader {
 public:
  HoaReader(std::string_view text, std::size_t start) : text_(text), lex_(text, start) {}

  /// Reads one automaton from `start`; end() is then the offset after its `--END--` and blanks.
  Buchi read() {
    read_header();
    read_body();
    end_ = lex_.rest();
    return build();
  }
  std::size_t end() const { return end_; }

 private:
  // ---- header ----

  void read_header() {
    Token first = lex_.next();
    if (!first.is_header("HOA")) {
      throw ReadFailure{first.begin, "expected 'HOA:' at the start of a HOA automaton"};
    }
    Token version = lex_.version();
    if (version.text != "v1" && version.text != "v1.1") {
      throw ReadFailure{version.begin, "unsupported HOA version " +
                                           detail::quoted_excerpt(version.text) +
                                           " (tlmp reads v1 and v1.1)"};
    }
    while (true) {
      Token t = lex_.next();
      if (t.kind == TokenKind::Body) {
        body_offset_ = t.begin;
        break;
      }
      if (t.kind == TokenKind::Eof)
        throw ReadFailure{t.begin, "missing '--BODY--' after the header"};
      if (t.kind != TokenKind::HeaderName) {
        throw ReadFailure{t.begin, "expected a header item (NAME:) or '--BODY--'"};
      }
      read_header_item(t);
    }
    if (acceptance_failure_) {
      ReadFailure failure = *acceptance_failure_;
      if (!acc_name_.empty()) failure.message += " (acc-name: " + acc_name_ + ")";
      failure.message +=
          "; tlmp reads Büchi ('Acceptance: 1 Inf(0)'), generalised Büchi ('Acceptance: 2 "
          "Inf(0)&Inf(1)'), state- or transition-based, and all-accepting ('Acceptance: 0 t') "
          "automata (autfilt --gba converts others when it can)";
      throw failure;
    }
    if (!acceptance_)
      throw ReadFailure{body_offset_, "missing 'Acceptance:' header (HOA requires one)"};
    for (auto [state, offset] : starts_) check_state(state, offset);
  }

  void read_header_item(const Token& t) {
    const std::string& name = t.text;
    if (name == "States") {
      once(states_seen_, t);
      Token n = expect_integer("the number of states after 'States:'");
      if (n.value > kMaxReadStates) {
        throw ReadFailure{n.begin, "States: " + std::to_string(n.value) +
                                       " is more than tlmp reads (" +
                                       std::to_string(kMaxReadStates) + " states)"};
      }
      declared_states_ = n.value;
    } else if (name == "Start") {
      Token s = expect_integer("a state number after 'Start:'");
      if (lex_.peek().is_symbol('&')) {
        throw ReadFailure{lex_.peek().begin,
                          "'Start:' with '&' is a conjunction of initial states (an alternating "
                          "automaton); tlmp reads nondeterministic automata only"};
      }
      starts_.emplace_back(s.value, s.begin);
    } else if (name == "AP") {
      once(ap_seen_, t);
      read_propositions();
    } else if (name == "Acceptance") {
      once(acceptance_seen_, t);
      read_acceptance();
    } else if (name == "Alias") {
      read_alias();
    } else if (name == "HOA") {
      throw ReadFailure{t.begin, "'HOA:' may only appear once, at the start"};
    } else if (name == "State") {
      throw ReadFailure{t.begin, "'State:' before '--BODY--'"};
    } else if (name == "name") {
      if (lex_.peek().kind == TokenKind::String) name_ = lex_.next().text;
      skip_values();
    } else if (name == "acc-name") {
      while (!lex_.peek().ends_values()) {
        Token v = lex_.next();
        if (!acc_name_.empty()) acc_name_ += ' ';
        acc_name_ += v.kind == TokenKind::Integer ? std::to_string(v.value) : v.text;
      }
    } else if (name[0] >= 'A' && name[0] <= 'Z') {
      // HOA: header items starting with an upper-case letter change the automaton's meaning.
      throw ReadFailure{t.begin, "unsupported header '" + name +
                                     ":' (a header starting with an upper-case letter may change "
                                     "the automaton's meaning)"};
    } else {
      skip_values();  // tool:, properties:, acc-name:, and any lower-case header may be ignored
    }
  }

  void once(bool& seen, const Token& t) {
    if (seen) throw ReadFailure{t.begin, "'" + t.text + ":' appears twice"};
    seen = true;
  }

  void skip_values() {
    while (!lex_.peek().ends_values()) lex_.next();
  }

  Token expect_integer(std::string_view what) {
    Token t = lex_.next();
    if (t.kind != TokenKind::Integer) throw ReadFailure{t.begin, "expected " + std::string(what)};
    return t;
  }

  void read_propositions() {
    Token n = expect_integer("the number of atomic propositions after 'AP:'");
    if (n.value > kMaxPropositions) {
      throw ReadFailure{n.begin, "AP: declares " + std::to_string(n.value) +
                                     " atomic propositions; tlmp's guards hold at most " +
                                     std::to_string(kMaxPropositions)};
    }
    std::unordered_set<std::string> seen;
    for (std::uint32_t i = 0; i < n.value; ++i) {
      Token s = lex_.next();
      if (s.kind != TokenKind::String) {
        throw ReadFailure{s.begin, "AP: declares " + plural(n.value, "proposition") +
                                       " but lists " + std::to_string(i)};
      }
      if (!seen.insert(s.text).second) {
        throw ReadFailure{s.begin,
                          "atomic proposition \"" + s.text + "\" is listed twice in 'AP:'"};
      }
      propositions_.push_back(s.text);
    }
    if (lex_.peek().kind == TokenKind::String) {
      throw ReadFailure{lex_.peek().begin,
                        "AP: declares " + plural(n.value, "proposition") + " but lists more"};
    }
  }

  void read_acceptance() {
    Token n = expect_integer("the number of acceptance sets after 'Acceptance:'");
    std::vector<Token> cond;
    while (!lex_.peek().ends_values()) cond.push_back(lex_.next());
    if (cond.empty())
      throw ReadFailure{lex_.peek().begin, "missing acceptance condition after 'Acceptance: N'"};
    Acceptance acc;
    acc.num_sets = n.value;
    std::size_t pos = 0;
    std::optional<std::string> refused;
    if (cond.size() == 1 && cond[0].kind == TokenKind::Identifier && cond[0].text == "f") {
      acc.kind = Acceptance::Kind::None;
    } else {
      refused = conjunction_of_inf(cond, pos, acc);
      if (!refused && pos != cond.size()) refused = "'" + cond[pos].text + "' in it";
      acc.kind = acc.sets.empty() ? Acceptance::Kind::All : Acceptance::Kind::Inf;
    }
    if (refused) {
      // Deferred to the end of the header, where `acc-name:` (which may follow) names it.
      const std::size_t begin = cond.front().begin;
      const std::size_t end = cond.back().end;
      acceptance_failure_ = ReadFailure{
          begin, "unsupported acceptance condition " +
                     detail::quoted_excerpt(text_.substr(begin, end - begin)) + ": " + *refused};
      return;
    }
    for (std::size_t j = 0; j < acc.sets.size(); ++j) {
      if (acc.sets[j] >= acc.num_sets) {
        throw ReadFailure{set_offsets_[j], "acceptance set " + std::to_string(acc.sets[j]) +
                                               " is not declared (Acceptance: declares " +
                                               plural(acc.num_sets, "set") + ")"};
      }
    }
    if (acc.sets.size() > kMaxConjuncts) {
      throw ReadFailure{cond.front().begin, "the acceptance condition names more than " +
                                                std::to_string(kMaxConjuncts) + " sets"};
    }
    acceptance_ = acc;
  }

  /// conj ::= atom ('&' atom)*, atom ::= 'Inf' '(' INT ')' | 't' | '(' conj ')'. Returns why
  /// the condition is not a conjunction of Inf (Fin, '|', complemented sets), or nothing.
  std::optional<std::string> conjunction_of_inf(const std::vector<Token>& cond, std::size_t& pos,
                                                Acceptance& acc) {
    while (true) {
      if (pos >= cond.size()) return "it ends early";
      const Token& t = cond[pos];
      if (t.is_symbol('(')) {
        ++pos;
        if (auto why = conjunction_of_inf(cond, pos, acc)) return why;
        if (pos >= cond.size() || !cond[pos].is_symbol(')')) return "unbalanced parentheses";
        ++pos;
      } else if (t.kind == TokenKind::Identifier && t.text == "t") {
        ++pos;
      } else if (t.kind == TokenKind::Identifier && t.text == "Inf") {
        if (pos + 3 >= cond.size()) return "it ends early";
        if (!cond[pos + 1].is_symbol('(')) return "expected '(' after Inf";
        if (cond[pos + 2].is_symbol('!')) return "Inf(!n), a complemented set";
        if (cond[pos + 2].kind != TokenKind::Integer || !cond[pos + 3].is_symbol(')'))
          return "expected Inf(n)";
        if (std::find(acc.sets.begin(), acc.sets.end(), cond[pos + 2].value) == acc.sets.end()) {
          acc.sets.push_back(cond[pos + 2].value);
          set_offsets_.push_back(cond[pos + 2].begin);
        }
        pos += 4;
      } else if (t.kind == TokenKind::Identifier && t.text == "Fin") {
        return "Fin (co-Büchi, Rabin, Streett and parity conditions use it)";
      } else if (t.kind == TokenKind::Identifier && t.text == "f") {
        return "'f' inside a condition";
      } else {
        return "unexpected '" + t.text + "'";
      }
      if (pos < cond.size() && cond[pos].is_symbol('|')) return "a disjunction ('|')";
      if (pos < cond.size() && cond[pos].is_symbol('&')) {
        ++pos;
        continue;
      }
      return std::nullopt;
    }
  }

  /// `Alias: @name label-expr`: the name stands for the label in later labels and aliases.
  void read_alias() {
    Token name = lex_.next();
    if (name.kind != TokenKind::AliasName)
      throw ReadFailure{name.begin, "expected an alias name such as @a after 'Alias:'"};
    if (aliases_.contains(name.text))
      throw ReadFailure{name.begin, "alias " + name.text + " is defined twice"};
    aliases_.emplace(name.text, label_or(0));
  }

  // ---- body ----

  void read_body() {
    while (true) {
      const Token& t = lex_.peek();
      if (t.kind == TokenKind::End) {
        lex_.next();
        return;
      }
      if (t.is_header("State")) {
        read_state();
        continue;
      }
      if (t.kind == TokenKind::Eof)
        throw ReadFailure{t.begin, "missing '--END--' at the end of the body"};
      if (t.kind == TokenKind::Integer || t.is_symbol('[')) {
        throw ReadFailure{t.begin, "edge before the first 'State:'"};
      }
      throw ReadFailure{t.begin, "expected 'State:' or '--END--' in the body"};
    }
  }

  void read_state() {
    lex_.next();  // State:
    std::optional<std::vector<Cube>> state_label;
    if (lex_.peek().is_symbol('[')) state_label = read_label();
    Token s = expect_integer("a state number after 'State:'");
    check_state(s.value, s.begin);
    if (!defined_.insert(s.value).second) {
      throw ReadFailure{s.begin, "state " + std::to_string(s.value) + " is defined twice"};
    }
    if (lex_.peek().kind == TokenKind::String) lex_.next();  // the state's name, cosmetic
    if (lex_.peek().is_symbol('{')) {
      if (const std::uint64_t marks = read_marks()) state_marks_[s.value] = marks;
    }
    implicit_edges_ = 0;
    explicit_edges_ = 0;
    while (lex_.peek().kind == TokenKind::Integer || lex_.peek().is_symbol('[')) {
      read_edge(s.value, state_label);
    }
  }

  /// HOA's implicit labels: the i-th unlabelled edge of a state reads the letter whose
  /// proposition j is true iff bit j of i is set.
  std::vector<Cube> implicit_label(std::size_t at) {
    const std::size_t n = propositions_.size();
    if (n > kMaxImplicitPropositions) {
      throw ReadFailure{at, "implicit labels over " + plural(n, "proposition") +
                                " (tlmp enumerates at most 2^" +
                                std::to_string(kMaxImplicitPropositions) + " letters)"};
    }
    if (explicit_edges_ > 0)
      throw ReadFailure{at, "a state mixes labelled and unlabelled (implicit) edges"};
    const std::uint64_t letter = implicit_edges_++;
    if (letter >= (std::uint64_t{1} << n)) {
      throw ReadFailure{at, "more implicitly labelled edges than the " +
                                std::to_string(std::uint64_t{1} << n) + " letters of " +
                                plural(n, "proposition")};
    }
    const std::uint64_t all = (std::uint64_t{1} << n) - 1;
    return {Cube{letter, ~letter & all}};
  }

  void read_edge(std::uint32_t from, const std::optional<std::vector<Cube>>& state_label) {
    std::vector<Cube> cubes;
    if (lex_.peek().is_symbol('[')) {
      if (state_label) {
        throw ReadFailure{lex_.peek().begin,
                          "an edge has a label but its state has one too (HOA: a labelled "
                          "state's edges carry no label)"};
      }
      if (implicit_edges_ > 0) {
        throw ReadFailure{lex_.peek().begin,
                          "a state mixes labelled and unlabelled (implicit) edges"};
      }
      ++explicit_edges_;
      cubes = read_label();
    } else if (state_label) {
      cubes = *state_label;
    } else {
      cubes = implicit_label(lex_.peek().begin);
    }
    Token to = expect_integer("a destination state after the label");
    check_state(to.value, to.begin);
    if (lex_.peek().is_symbol('&')) {
      throw ReadFailure{lex_.peek().begin,
                        "universal branching ('&' between destinations) is not supported: tlmp "
                        "reads nondeterministic automata only"};
    }
    const std::uint64_t marks = lex_.peek().is_symbol('{') ? read_marks() : 0;
    edges_.push_back(RawEdge{from, to.value, std::move(cubes), marks});
  }

  /// `{ INT* }`; bit j of the result when the condition's j-th set is among the marks.
  std::uint64_t read_marks() {
    lex_.next();  // {
    std::uint64_t marks = 0;
    while (true) {
      Token t = lex_.next();
      if (t.is_symbol('}')) return marks;
      if (t.kind != TokenKind::Integer)
        throw ReadFailure{t.begin, "expected an acceptance set number or '}'"};
      if (t.value >= acceptance_->num_sets) {
        throw ReadFailure{t.begin, "acceptance set " + std::to_string(t.value) +
                                       " is not declared (Acceptance: declares " +
                                       plural(acceptance_->num_sets, "set") + ")"};
      }
      if (acceptance_->kind == Acceptance::Kind::Inf) marks |= acceptance_->conjuncts_of(t.value);
    }
  }

  void check_state(std::uint32_t s, std::size_t offset) {
    if (declared_states_ && s >= *declared_states_) {
      throw ReadFailure{offset, "state " + std::to_string(s) + " is out of range (States: " +
                                    std::to_string(*declared_states_) + ")"};
    }
    if (s >= kMaxReadStates) {
      throw ReadFailure{offset, "state " + std::to_string(s) + " is beyond the " +
                                    std::to_string(kMaxReadStates) + " states tlmp reads"};
    }
    num_mentioned_ = std::max<std::size_t>(num_mentioned_, std::size_t{s} + 1);
  }

  // ---- labels: label-expr ::= BOOLEAN | INT | "!" e | "(" e ")" | e "&" e | e "|" e ----

  std::vector<Cube> read_label() {
    Token open = lex_.next();  // [
    Formula f = label_or(0);
    Token close = lex_.next();
    if (!close.is_symbol(']'))
      throw ReadFailure{close.begin, "expected '&', '|' or ']' in the label"};
    auto cubes = detail::guard_cubes(f, [](const std::string& name) { return std::stoul(name); });
    if (!cubes) {
      throw ReadFailure{open.begin, "this label needs more than " +
                                        std::to_string(detail::kMaxGuardCubes) +
                                        " cubes in disjunctive normal form (one edge each)"};
    }
    return *cubes;
  }

  Formula label_or(unsigned depth) {
    std::vector<Formula> operands{label_and(depth)};
    while (lex_.peek().is_symbol('|')) {
      lex_.next();
      operands.push_back(label_and(depth));
    }
    return build_formula([&] { return Formula::Or(operands); });
  }

  Formula label_and(unsigned depth) {
    std::vector<Formula> operands{label_not(depth)};
    while (lex_.peek().is_symbol('&')) {
      lex_.next();
      operands.push_back(label_not(depth));
    }
    return build_formula([&] { return Formula::And(operands); });
  }

  Formula label_not(unsigned depth) {
    bool negated = false;
    while (lex_.peek().is_symbol('!')) {  // a loop, not recursion: !!!…0 costs no stack
      lex_.next();
      negated = !negated;
    }
    Formula f = label_atom(depth);
    return negated ? build_formula([&] { return Formula::Not(f); }) : f;
  }

  Formula label_atom(unsigned depth) {
    Token t = lex_.next();
    if (t.kind == TokenKind::Integer) {
      if (t.value >= propositions_.size()) {
        throw ReadFailure{t.begin, "atomic proposition " + std::to_string(t.value) +
                                       " is not declared (AP: declares " +
                                       plural(propositions_.size(), "proposition") + ")"};
      }
      return Formula::ap(std::to_string(t.value));
    }
    if (t.kind == TokenKind::Identifier && t.text == "t") return Formula::tt();
    if (t.kind == TokenKind::Identifier && t.text == "f") return Formula::ff();
    if (t.kind == TokenKind::AliasName) {
      auto it = aliases_.find(t.text);
      if (it == aliases_.end()) {
        throw ReadFailure{t.begin, "alias " + t.text + " is not defined (no 'Alias: " + t.text +
                                       " …' before it)"};
      }
      return it->second;
    }
    if (t.is_symbol('(')) {
      if (depth + 1 > kMaxLabelDepth) {
        throw ReadFailure{t.begin, "label nested more than " + std::to_string(kMaxLabelDepth) +
                                       " parentheses deep"};
      }
      Formula f = label_or(depth + 1);
      Token close = lex_.next();
      if (!close.is_symbol(')'))
        throw ReadFailure{close.begin, "expected '&', '|' or ')' in the label"};
      return f;
    }
    throw ReadFailure{t.begin, "expected a proposition number, 't', 'f', '!' or '(' in the label"};
  }

  template <class Build>
  Formula build_formula(Build build) {
    try {
      return build();
    } catch (const logic::FormulaTooDeep&) {
      throw ReadFailure{lex_.peek().begin, "label nested too deeply"};
    }
  }

  // ---- the automaton ----

  Buchi build() {
    const std::size_t n = declared_states_ ? *declared_states_ : num_mentioned_;
    if (acceptance_->sets.size() > 1) return degeneralize(generalized(n));
    Buchi b(propositions_);
    b.name = name_;
    for (std::size_t s = 0; s < n; ++s) b.add_state(false);
    const bool has_edge_marks =
        acceptance_->kind == Acceptance::Kind::Inf &&
        std::any_of(edges_.begin(), edges_.end(), [](const RawEdge& e) { return e.marks != 0; });
    if (has_edge_marks) {
      add_split_edges(b, n);
    } else {
      for (const RawEdge& e : edges_) add_edges(b, e.from, e.to, e.cubes);
      for (std::size_t s = 0; s < n; ++s) {
        const auto id = static_cast<std::uint32_t>(s);
        const bool accepting =
            acceptance_->kind == Acceptance::Kind::All ||
            (acceptance_->kind == Acceptance::Kind::Inf && state_marks_.contains(id));
        b.set_accepting(StateId(id), accepting);
      }
    }
    for (auto [state, offset] : starts_) b.add_initial(StateId(state));
    return b;
  }

  /// Transition-based Büchi → state-based: every state s keeps its number as the copy entered
  /// by unmarked edges, and each target of a marked edge gets an accepting copy s' entered by
  /// the marked edges (with the same outgoing edges as s). A run takes marked edges infinitely
  /// often iff it visits the accepting copies infinitely often. A state's mark (`State: s {0}`)
  /// is HOA's sugar for marking all its outgoing edges.
  void add_split_edges(Buchi& b, std::size_t n) {
    auto accepting_edge = [&](const RawEdge& e) {
      return e.marks != 0 || state_marks_.contains(e.from);
    };
    std::vector<std::optional<std::uint32_t>> copy(n);
    std::vector<bool> needs_copy(n, false);
    for (const RawEdge& e : edges_) {
      if (accepting_edge(e) && !e.cubes.empty()) needs_copy[e.to] = true;  // `[f]` is no edge
    }
    for (std::size_t s = 0; s < n; ++s) {
      if (needs_copy[s]) copy[s] = b.add_state(true).value();
    }
    for (const RawEdge& e : edges_) {
      const std::uint32_t to = accepting_edge(e) ? *copy[e.to] : e.to;
      add_edges(b, e.from, to, e.cubes);
      if (copy[e.from]) add_edges(b, *copy[e.from], to, e.cubes);
    }
  }

  /// The generalised automaton as read: a state's marks are HOA's sugar for marking all its
  /// outgoing edges; `f` is one set that no edge carries.
  Tgba generalized(std::size_t n) const {
    const bool none = acceptance_->kind == Acceptance::Kind::None;
    Tgba g(propositions_, none ? 1u : static_cast<unsigned>(acceptance_->sets.size()));
    g.name = name_;
    for (std::size_t s = 0; s < n; ++s) g.add_state();
    for (const RawEdge& e : edges_) {
      auto it = state_marks_.find(e.from);
      const std::uint64_t marks = none ? 0 : e.marks | (it == state_marks_.end() ? 0 : it->second);
      for (const Cube& c : e.cubes) g.add_edge(StateId(e.from), StateId(e.to), c, marks);
    }
    for (auto [state, offset] : starts_) g.add_initial(StateId(state));
    return g;
  }

 public:
  /// After read_header and read_body: the automaton with its generalised acceptance.
  Tgba read_generalized() {
    read_header();
    read_body();
    end_ = lex_.rest();
    return generalized(declared_states_ ? *declared_states_ : num_mentioned_);
  }

 private:
  static void add_edges(Buchi& b, std::uint32_t from, std::uint32_t to,
                        const std::vector<Cube>& cubes) {
    for (const Cube& c : cubes) b.add_edge(StateId(from), StateId(to), c);
  }

  std::string_view text_;
  Lexer lex_;
  std::size_t body_offset_ = 0;
  bool states_seen_ = false;
  bool ap_seen_ = false;
  bool acceptance_seen_ = false;
  std::optional<std::uint32_t> declared_states_;
  std::vector<std::pair<std::uint32_t, std::size_t>> starts_;
  std::vector<std::string> propositions_;
  std::optional<Acceptance> acceptance_;
  std::string name_;
  std::vector<RawEdge> edges_;
  std::unordered_set<std::uint32_t> defined_;
  std::map<std::uint32_t, std::uint64_t> state_marks_;
  std::map<std::string, Formula> aliases_;
  std::optional<ReadFailure> acceptance_failure_;
  std::vector<std::size_t> set_offsets_;
  std::string acc_name_;
  std::uint64_t implicit_edges_ = 0;
  std::size_t explicit_edges_ = 0;
  std::size_t num_mentioned_ = 0;
  std::size_t end_ = 0;
};

}  // namespace

std::string to_hoa(const Buchi& a) {
  std::string out = "HOA: v1\n";
  if (!a.name.empty()) out += "name: " + hoa_string(a.name) + "\n";
  out += "States: " + std::to_string(a.num_states()) + "\n";
  for (StateId s : a.initial_states()) out += "Start: " + std::to_string(s.value()) + "\n";
  out += "AP: " + std::to_string(a.propositions().size());
  for (const std::string& p : a.propositions()) out += " " + hoa_string(p);
  out += "\nacc-name: Buchi\nAcceptance: 1 Inf(0)\n";
  out += "properties: trans-labels explicit-labels state-acc";
  if (is_deterministic(a)) out += " deterministic";
  out += "\n--BODY--\n";
  for (std::size_t s = 0; s < a.num_states(); ++s) {
    const StateId id(static_cast<std::uint32_t>(s));
    out += "State: " + std::to_string(s) + (a.is_accepting(id) ? " {0}\n" : "\n");
    for (const Edge& e : a.out(id)) {
      out += "[" + detail::hoa_label(e.guard) + "] " + std::to_string(e.to.value()) + "\n";
    }
  }
  out += "--END--\n";
  return out;
}

ReadResult read_hoa(std::string_view text) {
  try {
    HoaReader reader(text, 0);
    Buchi b = reader.read();
    if (reader.end() < text.size()) {
      throw ReadFailure{reader.end(),
                        "text after '--END--' (read_hoa reads a single automaton; "
                        "read_hoa_stream reads several)"};
    }
    return b;
  } catch (const ReadFailure& failure) {
    return logic::parse_error_at(text, failure.offset, failure.message);
  } catch (const std::length_error& e) {
    return logic::parse_error_at(text, 0, e.what());
  }
}

ReadStreamResult read_hoa_stream(std::string_view text) {
  std::vector<Buchi> automata;
  try {
    std::size_t at = detail::skip_blanks(text, 0, true);
    while (at < text.size()) {
      HoaReader reader(text, at);
      automata.push_back(reader.read());
      at = reader.end();
    }
    return automata;
  } catch (const ReadFailure& failure) {
    return logic::parse_error_at(text, failure.offset, failure.message);
  } catch (const std::length_error& e) {
    return logic::parse_error_at(text, 0, e.what());
  }
}

ReadTgbaResult read_hoa_generalized(std::string_view text) {
  try {
    HoaReader reader(text, 0);
    Tgba g = reader.read_generalized();
    if (reader.end() < text.size()) {
      throw ReadFailure{reader.end(), "text after '--END--' (one automaton expected)"};
    }
    return g;
  } catch (const ReadFailure& failure) {
    return logic::parse_error_at(text, failure.offset, failure.message);
  }
}

}  // namespace tlmp::automata
