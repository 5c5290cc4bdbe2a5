#include "tlmp/logic/semantics.hpp"

#include <cstdint>
#include <stdexcept>
#include <unordered_map>
#include <utility>

namespace tlmp::logic {

const Letter& LassoWord::at(std::size_t i) const {
  if (i < prefix.size()) return prefix[i];
  if (cycle.empty()) throw std::invalid_argument("a lasso word needs a non-empty cycle");
  return cycle[(i - prefix.size()) % cycle.size()];
}

namespace {

/// One truth value (0 or 1) per position of the lasso. Not vector<bool>: its bit proxies make
/// the Debug builds that run the tests several times slower.
using Truth = std::vector<std::uint8_t>;

/// The semantics of Sec. IV-C, read on the n = |prefix| + |cycle| positions of the lasso.
/// Position i of the infinite word and position i + |cycle| (for i >= |prefix|) start the same
/// suffix, so every formula has the same truth value at both: the infinite word folds onto n
/// positions where the successor of n-1 is |prefix|. On this finite structure each temporal
/// operator is the fixpoint of its one-step unfolding (the expansion laws), exactly as in
/// explicit-state model checking of a single path.
class Evaluator {
 public:
  explicit Evaluator(const LassoWord& w)
      : word_(w), n_(w.prefix.size() + w.cycle.size()), loop_(w.prefix.size()) {}

  /// Truth of `f` at every position, memoised on the interned node, operands first.
  const Truth& truth(Formula f) {
    if (auto it = memo_.find(f); it != memo_.end()) return it->second;
    Truth t = compute(f);
    return memo_.emplace(f, std::move(t)).first->second;
  }

 private:
  std::size_t successor(std::size_t i) const { return i + 1 < n_ ? i + 1 : loop_; }

  /// The fixpoint of v = step(i, v[successor(i)]) reached from all-`start` vectors: all false
  /// gives the least fixpoint (U, F, M: the eventuality must be fulfilled), all true the
  /// greatest (R, G, W: the obligation may hold forever). `step` is monotone, so plain
  /// iteration from the bottom (top) converges in at most n + 1 rounds.
  template <class Step>
  Truth fixpoint(bool start, Step step) const {
    Truth v(n_, start);
    for (;;) {
      Truth next(n_);
      for (std::size_t i = 0; i < n_; ++i) next[i] = step(i, v[successor(i)]);
      if (next == v) return v;
      v = std::move(next);
    }
  }

  template <class Combine>
  Truth pointwise(const Truth& a, const Truth& b, Combine combine) const {
    Truth v(n_);
    for (std::size_t i = 0; i < n_; ++i) v[i] = combine(a[i], b[i]);
    return v;
  }

  Truth compute(Formula f) {
    switch (f.op()) {
      case Op::True: return Truth(n_, true);
      case Op::False: return Truth(n_, false);
      case Op::Ap: {
        Truth v(n_);
        for (std::size_t i = 0; i < n_; ++i) v[i] = word_.at(i).contains(f.ap_name());
        return v;
      }
      case Op::Not: {
        Truth v = truth(f.child(0));
        for (auto& x : v) x = !x;
        return v;
      }
      case Op::And: case Op::Or: {
        const bool is_and = f.is(Op::And);
        Truth v(n_, is_and);
        for (Formula c : f.children()) {
          v = pointwise(v, truth(c), [&](bool x, bool y) { return is_and ? x && y : x || y; });
        }
        return v;
      }
      case Op::Implies:
        return pointwise(truth(f.child(0)), truth(f.child(1)),
                         [](bool x, bool y) { return !x || y; });
      case Op::Equiv:
        return pointwise(truth(f.child(0)), truth(f.child(1)),
                         [](bool x, bool y) { return x == y; });
      case Op::Next: {
        // X g holds at i iff g holds at the successor of i.
        const Truth& g = truth(f.child(0));
        Truth v(n_);
        for (std::size_t i = 0; i < n_; ++i) v[i] = g[successor(i)];
        return v;
      }
      case Op::Finally: {
        // F g = mu Z. g | X Z.
        const Truth& g = truth(f.child(0));
        return fixpoint(false, [&](std::size_t i, bool later) { return g[i] || later; });
      }
      case Op::Globally: {
        // G g = nu Z. g & X Z.
        const Truth& g = truth(f.child(0));
        return fixpoint(true, [&](std::size_t i, bool later) { return g[i] && later; });
      }
      case Op::Until: case Op::WeakUntil: {
        // f U g = mu Z. g | (f & X Z). f W g = (f U g) | G f is the greatest fixpoint of the
        // same unfolding: an f-path that never meets g is accepted.
        const Truth& l = truth(f.child(0));
        const Truth& r = truth(f.child(1));
        return fixpoint(f.is(Op::WeakUntil),
                        [&](std::size_t i, bool later) { return r[i] || (l[i] && later); });
      }
      case Op::Release: case Op::StrongRelease: {
        // f R g = nu Z. g & (f | X Z), the dual of U. f M g = (f R g) & F f is the least
        // fixpoint of the same unfolding: the releasing f must eventually come.
        const Truth& l = truth(f.child(0));
        const Truth& r = truth(f.child(1));
        return fixpoint(f.is(Op::Release),
                        [&](std::size_t i, bool later) { return r[i] && (l[i] || later); });
      }
    }
    throw std::logic_error("evaluate: unknown operator");
  }

  const LassoWord& word_;
  std::size_t n_;
  std::size_t loop_;
  std::unordered_map<Formula, Truth> memo_;
};

// ---- the lasso-word notation ----

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

bool is_delimiter(char c) { return c == ';' || c == '(' || c == ')'; }

/// [a-zA-Z_][a-zA-Z0-9_]*. Unlike in formulas, F, G and X may start a name: a word has no
/// operators.
bool is_identifier(std::string_view s) {
  auto letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (s.empty() || !letter(s.front())) return false;
  for (char c : s.substr(1)) {
    if (!letter(c) && !digit(c)) return false;
  }
  return true;
}

/// A parse failure at a byte offset, unwound to the entry point.
struct WordSyntaxError {
  std::size_t offset;
  std::string message;
};

/// Recursive descent over: word ::= (letter ';')* '(' letter (';' letter)* ')'.
class WordParser {
 public:
  explicit WordParser(std::string_view text) : text_(text) {}

  LassoWord word() {
    LassoWord w;
    for (;;) {
      skip_space();
      if (at_end()) fail(pos_, "a lasso word needs a cycle in parentheses, as in 'a; (b)'");
      if (peek() == '(') break;
      Letter l = letter().first;
      if (at_end()) fail(pos_, "a lasso word needs a cycle in parentheses, as in 'a; (b)'");
      if (peek() == '(') fail(pos_, "expected ';' before the cycle");
      if (peek() == ')') fail(pos_, "unbalanced parentheses: ')' without '('");
      w.prefix.push_back(std::move(l));
      ++pos_;  // ';'
    }
    w.cycle = cycle();
    skip_space();
    if (!at_end()) fail(pos_, "letters after the cycle: the cycle must come last");
    return w;
  }

 private:
  std::vector<Letter> cycle() {
    const std::size_t open = pos_++;
    std::vector<Letter> letters;
    for (;;) {
      auto [l, written] = letter();
      if (at_end()) fail(open, "unbalanced parentheses: this '(' is never closed");
      if (peek() == '(') fail(pos_, "nested parentheses: a word has exactly one cycle");
      if (peek() == ')' && letters.empty() && !written) {
        fail(open, "empty cycle '()': write '({})' for a cycle of one empty letter");
      }
      letters.push_back(std::move(l));
      if (text_[pos_++] == ')') return letters;
    }
  }

  /// White-space separated tokens up to a delimiter or the end; also says whether anything was
  /// written, which tells `()` (an error) from `({})`.
  std::pair<Letter, bool> letter() {
    Letter l;
    bool written = false;
    for (;;) {
      skip_space();
      if (at_end() || is_delimiter(peek())) return {l, written};
      const std::size_t start = pos_;
      while (!at_end() && !is_space(peek()) && !is_delimiter(peek())) ++pos_;
      std::string_view token = text_.substr(start, pos_ - start);
      written = true;
      if (token == "{}") continue;
      if (token.front() == '!') {
        // `!name` only documents that the name is false, which it is anyway.
        if (token.size() == 1) fail(start, "'!' needs a proposition name right after it");
        check_name(token.substr(1), start + 1);
        continue;
      }
      check_name(token, start);
      l.emplace(token);
    }
  }

  void check_name(std::string_view name, std::size_t offset) const {
    if (!is_identifier(name)) {
      fail(offset, "'" + std::string(name) +
                       "' is not a proposition name (expected [a-zA-Z_][a-zA-Z0-9_]*)");
    }
  }

  [[noreturn]] static void fail(std::size_t offset, std::string message) {
    throw WordSyntaxError{offset, std::move(message)};
  }

  bool at_end() const { return pos_ >= text_.size(); }
  char peek() const { return text_[pos_]; }
  void skip_space() {
    while (!at_end() && is_space(peek())) ++pos_;
  }

  std::string_view text_;
  std::size_t pos_ = 0;
};

std::string letter_to_string(const Letter& l) {
  if (l.empty()) return "{}";
  std::string s;
  for (const std::string& name : l) {
    if (!s.empty()) s += ' ';
    s += name;
  }
  return s;
}

}  // namespace

bool evaluate(Formula f, const LassoWord& w) {
  if (w.cycle.empty()) throw std::invalid_argument("evaluate: a lasso word needs a non-empty cycle");
  return Evaluator(w).truth(f)[0];
}

std::variant<LassoWord, ParseError> parse_lasso_word(std::string_view text) {
  try {
    return WordParser(text).word();
  } catch (const WordSyntaxError& e) {
    return parse_error_at(text, e.offset, e.message);
  }
}

LassoWord parse_lasso_word_or_throw(std::string_view text) {
  auto result = parse_lasso_word(text);
  if (auto* error = std::get_if<ParseError>(&result)) throw ParseFailure(std::move(*error));
  return std::get<LassoWord>(std::move(result));
}

// Names are printed as they are: the result parses back when they are identifiers, which is
// all the parser produces.
std::string to_string(const LassoWord& w) {
  std::string s;
  for (const Letter& l : w.prefix) s += letter_to_string(l) + "; ";
  s += '(';
  for (std::size_t i = 0; i < w.cycle.size(); ++i) {
    if (i > 0) s += "; ";
    s += letter_to_string(w.cycle[i]);
  }
  s += ')';
  return s;
}

}  // namespace tlmp::logic
