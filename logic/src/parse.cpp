#include "tlmp/logic/parse.hpp"

#include "tlmp/core/text_line.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace tlmp::logic {

namespace {

// ---- characters ----

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool is_name_start(char c) { return is_letter(c) || c == '_'; }
bool is_name_char(char c) { return is_name_start(c) || is_digit(c); }

/// The letters that Spot reads as a prefix operator when they start a word (F G X) and as a
/// binary operator when they start a word after an operand (U R V W M).
bool is_prefix_letter(char c) { return c == 'F' || c == 'G' || c == 'X'; }
bool is_binary_letter(char c) { return c == 'U' || c == 'R' || c == 'V' || c == 'W' || c == 'M'; }

Op prefix_letter_op(char c) {
  switch (c) {
    case 'F': return Op::Finally;
    case 'G': return Op::Globally;
    default: return Op::Next;
  }
}

Op binary_letter_op(char c) {
  switch (c) {
    case 'U': return Op::Until;
    case 'W': return Op::WeakUntil;
    case 'M': return Op::StrongRelease;
    default: return Op::Release;  // R, and V as LTL2BA and SPIN spell it
  }
}

std::string hex_byte(unsigned char byte) {
  constexpr std::string_view kDigits = "0123456789abcdef";
  std::string out = "0x";
  out += kDigits[byte >> 4];
  out += kDigits[byte & 0xf];
  return out;
}

std::string code_point_name(std::uint32_t cp) {
  constexpr std::string_view kDigits = "0123456789ABCDEF";
  std::string digits;
  for (; cp != 0; cp >>= 4) digits.insert(digits.begin(), kDigits[cp & 0xf]);
  while (digits.size() < 4) digits.insert(digits.begin(), '0');
  return "U+" + digits;
}

/// The UTF-8 sequence starting `text`: its code point and length, or nothing if it is not a
/// well-formed (shortest-form, non-surrogate) sequence.
std::optional<std::pair<std::uint32_t, std::size_t>> decode_utf8(std::string_view text) {
  auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  unsigned char lead = byte(0);
  std::size_t length = lead >= 0xf0 ? 4 : lead >= 0xe0 ? 3 : lead >= 0xc0 ? 2 : 0;
  if (length == 0 || length > text.size() || lead >= 0xf8) return std::nullopt;
  std::uint32_t cp = lead & (0x7f >> length);
  for (std::size_t i = 1; i < length; ++i) {
    if ((byte(i) & 0xc0) != 0x80) return std::nullopt;
    cp = (cp << 6) | (byte(i) & 0x3f);
  }
  constexpr std::array<std::uint32_t, 5> kShortest = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < kShortest[length] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) {
    return std::nullopt;
  }
  return std::pair{cp, length};
}

/// What the Unicode printer writes for an operator, so that pasting its output gets a hint.
std::string_view ascii_spelling_of(std::uint32_t cp) {
  switch (cp) {
    case 0x00ac: return "!";
    case 0x2227: return "&";
    case 0x2228: return "|";
    case 0x2192: case 0x21d2: return "->";
    case 0x2194: case 0x21d4: return "<->";
    case 0x25cb: return "X";
    case 0x25c7: return "F";
    case 0x25a1: return "G";
    case 0x22a4: return "true";
    case 0x22a5: return "false";
    default: return {};
  }
}

/// The message for a character that starts no token.
std::string unknown_character_message(std::string_view rest) {
  unsigned char c = static_cast<unsigned char>(rest.front());
  if (c < 0x20 || c == 0x7f) return "unknown control character " + hex_byte(c);
  if (c < 0x80) {
    std::string message = "unknown character '" + std::string(1, static_cast<char>(c)) + "'";
    switch (c) {
      case '~': return message + " (did you mean '!'?)";
      case ']': return message + " (did you mean '[]'?)";
      case '>': return message + " (did you mean '->'?)";
      case '\'': return message + " (names are quoted with '\"')";
      case '/': case '\\': return message + " (write '&' for and, '|' for or)";
      default: return message;
    }
  }
  auto decoded = decode_utf8(rest);
  if (!decoded) return "invalid byte " + hex_byte(c) + ": the input is not UTF-8";
  auto [cp, length] = *decoded;
  std::string message =
      "unknown character " + code_point_name(cp) + " '" + std::string(rest.substr(0, length)) + "'";
  if (auto ascii = ascii_spelling_of(cp); !ascii.empty()) {
    return message + " (did you mean '" + std::string(ascii) + "'?)";
  }
  return message + " (names with non-ASCII characters must be double-quoted)";
}

/// A name as shown in a message: long ones are cut (at a UTF-8 character boundary).
std::string shown(std::string_view text) {
  constexpr std::size_t kMaxShown = 40;
  if (text.size() <= kMaxShown) return std::string(text);
  std::size_t cut = kMaxShown - 3;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xc0) == 0x80) --cut;
  return std::string(text.substr(0, cut)) + "...";
}

// ---- tokens ----

enum class TokenKind : std::uint8_t {
  Constant,  // true false 1 0
  Name,      // a name or a quoted name
  Prefix,    // ! X F G <> []
  Binary,    // & | -> <-> U R V W M and their other spellings
  Open,
  Close,
  End,
};

struct Token {
  TokenKind kind = TokenKind::End;
  std::size_t offset = 0;
  /// The token as written (with the quotes of a quoted name), for messages.
  std::string_view text;
  /// The operator of Prefix and Binary tokens; True or False for constants.
  Op op = Op::True;
  /// The proposition of a Name token, without quotes.
  std::string_view name;

  std::size_t end() const { return offset + text.size(); }
};

/// A syntax error found while parsing, at a byte offset. It never leaves parse_formula, which
/// turns it into a ParseError.
struct SyntaxError {
  std::size_t offset;
  std::string message;
};

std::string too_deep_message(unsigned limit) {
  return "formula nested deeper than " + std::to_string(limit) + " levels";
}

/// Splits the input into tokens, one at a time, because Spot's lexical rule for U R V W M
/// depends on whether the parser is after an operand.
class Lexer {
 public:
  explicit Lexer(std::string_view text) : text_(text) {}

  Token next(bool after_operand) {
    while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
    if (pos_ == text_.size()) return Token{TokenKind::End, pos_, {}, Op::True, {}};
    char c = text_[pos_];
    switch (c) {
      case '(': return take(TokenKind::Open, 1);
      case ')': return take(TokenKind::Close, 1);
      case '!': return take(TokenKind::Prefix, 1, Op::Not);
      case '&': return take(TokenKind::Binary, follows("&&") ? 2 : 1, Op::And);
      case '|': return take(TokenKind::Binary, follows("||") ? 2 : 1, Op::Or);
      case '-':
        if (follows("->")) return take(TokenKind::Binary, 2, Op::Implies);
        throw unknown_operator(1, "'->'");
      case '=':
        if (follows("=>")) return take(TokenKind::Binary, 2, Op::Implies);
        throw unknown_operator(1, "'->' or '<->'");
      case '<': return angle();
      case '[':
        if (follows("[]")) return take(TokenKind::Prefix, 2, Op::Globally);
        throw unknown_operator(1, "'[]'");
      case '"': return quoted_name();
      default: break;
    }
    if (is_digit(c)) return number();
    if (is_name_start(c)) return word(after_operand);
    throw SyntaxError{pos_, unknown_character_message(text_.substr(pos_))};
  }

 private:
  bool follows(std::string_view spelling) const { return text_.substr(pos_).starts_with(spelling); }

  Token take(TokenKind kind, std::size_t length, Op op = Op::True) {
    Token t{kind, pos_, text_.substr(pos_, length), op, {}};
    pos_ += length;
    return t;
  }

  SyntaxError unknown_operator(std::size_t length, std::string_view suggestion) const {
    return SyntaxError{pos_, "unknown operator '" + std::string(text_.substr(pos_, length)) +
                                 "' (did you mean " + std::string(suggestion) + "?)"};
  }

  /// `<->`, `<=>` (equivalence) and SPIN's `<>` (eventually).
  Token angle() {
    if (follows("<->") || follows("<=>")) return take(TokenKind::Binary, 3, Op::Equiv);
    if (follows("<>")) return take(TokenKind::Prefix, 2, Op::Finally);
    if (follows("<-")) throw unknown_operator(2, "'<->'");
    if (follows("<=")) throw unknown_operator(2, "'<=>'");
    throw unknown_operator(1, "'<>' or '<->'");
  }

  Token quoted_name() {
    std::size_t close = pos_ + 1;
    while (close < text_.size() && text_[close] != '"' && text_[close] != '\n') ++close;
    if (close == text_.size()) {
      throw SyntaxError{pos_, "unterminated quoted name: missing closing '\"'"};
    }
    if (text_[close] == '\n') {
      throw SyntaxError{pos_, "newline inside a quoted name (missing closing '\"'?)"};
    }
    if (close == pos_ + 1) throw SyntaxError{pos_, "empty quoted name"};
    Token t = take(TokenKind::Name, close + 1 - pos_);
    t.name = t.text.substr(1, t.text.size() - 2);
    return t;
  }

  std::size_t word_length() const {
    std::size_t end = pos_;
    while (end < text_.size() && is_name_char(text_[end])) ++end;
    return end - pos_;
  }

  /// `0` and `1` are constants; nothing else may start with a digit.
  Token number() {
    std::size_t length = word_length();
    std::string_view text = text_.substr(pos_, length);
    if (text == "0") return take(TokenKind::Constant, 1, Op::False);
    if (text == "1") return take(TokenKind::Constant, 1, Op::True);
    throw SyntaxError{pos_, "invalid name '" + shown(text) +
                                "': a name must start with a letter or '_' (quote it: \"" +
                                shown(text) + "\")"};
  }

  /// A name, a keyword, or an operator letter, by Spot's rules: F G X start no name unless a
  /// digit follows (`GFa` is G F a, `F1` a name), and after an operand U R V W M start no name
  /// (`a Ub` is a U b). Otherwise the longest run of name characters is one name (`aUb`).
  Token word(bool after_operand) {
    char c = text_[pos_];
    bool digit_follows = pos_ + 1 < text_.size() && is_digit(text_[pos_ + 1]);
    if (is_prefix_letter(c) && !digit_follows) {
      return take(TokenKind::Prefix, 1, prefix_letter_op(c));
    }
    if (is_binary_letter(c) && after_operand) return take(TokenKind::Binary, 1, binary_letter_op(c));
    std::size_t length = word_length();
    std::string_view text = text_.substr(pos_, length);
    if (text == "true") return take(TokenKind::Constant, length, Op::True);
    if (text == "false") return take(TokenKind::Constant, length, Op::False);
    if (length == 1 && is_binary_letter(c)) return take(TokenKind::Binary, 1, binary_letter_op(c));
    Token t = take(TokenKind::Name, length);
    t.name = t.text;
    return t;
  }

  std::string_view text_;
  std::size_t pos_ = 0;
};

// ---- parser ----

/// Line (1-based), and start and end of that line, of a byte offset.
/// Binding strength of the binary operators, loosest first (parse.hpp's grammar).
enum class Level : std::uint8_t { Equiv, Implies, Or, And, Temporal };
constexpr Level kTightestLevel = Level::Temporal;

Level level_of(Op op) {
  switch (op) {
    case Op::Equiv: return Level::Equiv;
    case Op::Implies: return Level::Implies;
    case Op::Or: return Level::Or;
    case Op::And: return Level::And;
    default: return Level::Temporal;
  }
}

/// The smart constructor of a prefix operator (Formula::make without its operand vector).
Formula apply_prefix(Op op, Formula f) {
  switch (op) {
    case Op::Not: return Formula::Not(f);
    case Op::Next: return Formula::X(f);
    case Op::Finally: return Formula::F(f);
    default: return Formula::G(f);
  }
}

/// The smart constructor of a binary operator other than & and |.
Formula apply_binary(Op op, Formula f, Formula g) {
  switch (op) {
    case Op::Implies: return Formula::Implies(f, g);
    case Op::Equiv: return Formula::Equiv(f, g);
    case Op::Until: return Formula::U(f, g);
    case Op::Release: return Formula::R(f, g);
    case Op::WeakUntil: return Formula::W(f, g);
    default: return Formula::M(f, g);
  }
}

Level tighter(Level level) { return static_cast<Level>(static_cast<std::uint8_t>(level) + 1); }

/// One parenthesised group (or the whole input) read so far: a flat alternation of operands and
/// binary operators, plus the prefix operators waiting for the next operand. The tree is built
/// when the group closes, so that `&` and `|` chains become one n-ary call.
struct Group {
  std::optional<Token> open;  // the '(' that opened it; none for the whole input
  std::vector<Formula> operands;
  std::vector<Token> operators;  // operators[i] stands between operands[i] and operands[i + 1]
  std::vector<Token> prefixes;
};

/// A shift-reduce parser with an explicit stack of groups: nesting costs heap, not call stack,
/// so any input is safe; depth is limited by `ParseOptions::max_depth` with a positioned error.
class Parser {
 public:
  Parser(std::string_view text, const ParseOptions& options)
      : text_(text), lexer_(text), max_depth_(options.max_depth) {}

  Formula parse() {
    groups_.emplace_back();
    for (;;) {
      Token t = lexer_.next(after_operand_);
      if (t.kind == TokenKind::End) {
        if (after_operand_ && groups_.size() == 1) return reduce(groups_.back());
        throw end_of_input_error();
      }
      if (after_operand_) {
        at_operator_position(t);
      } else {
        at_operand_position(t);
      }
      previous_ = t;
    }
  }

 private:
  Group& group() { return groups_.back(); }

  void at_operand_position(const Token& t) {
    switch (t.kind) {
      case TokenKind::Constant: complete_operand(Formula::constant(t.op == Op::True)); return;
      case TokenKind::Name: complete_operand(Formula::ap(t.name)); return;
      case TokenKind::Prefix: group().prefixes.push_back(t); return;
      case TokenKind::Open:
        if (groups_.size() > max_depth_) throw SyntaxError{t.offset, too_deep_message(max_depth_)};
        groups_.emplace_back().open = t;
        return;
      case TokenKind::Close: throw close_without_operand(t);
      case TokenKind::Binary: throw binary_without_left_operand(t);
      case TokenKind::End: break;
    }
  }

  void at_operator_position(const Token& t) {
    switch (t.kind) {
      case TokenKind::Binary:
        group().operators.push_back(t);
        after_operand_ = false;
        return;
      case TokenKind::Close: {
        if (groups_.size() == 1) throw SyntaxError{t.offset, "unexpected ')' with no matching '('"};
        Formula inner = reduce(group());
        groups_.pop_back();
        complete_operand(inner);
        return;
      }
      case TokenKind::Constant: throw missing_operator(t, "constant '" + std::string(t.text) + "'");
      case TokenKind::Name:
        throw missing_operator(t, t.text.front() == '"' ? "name " + shown(t.text)
                                                        : "name '" + shown(t.text) + "'");
      case TokenKind::Prefix:
        throw missing_operator(t, "prefix operator '" + std::string(t.text) + "'");
      case TokenKind::Open: throw missing_operator(t, "'('");
      case TokenKind::End: break;
    }
  }

  /// An operand is complete: the pending prefix operators apply to it, innermost first, in a
  /// loop (a long run of `!` or `X` costs no stack).
  void complete_operand(Formula f) {
    Group& g = group();
    for (auto it = g.prefixes.rbegin(); it != g.prefixes.rend(); ++it) {
      f = build(it->offset, [&] { return apply_prefix(it->op, f); });
    }
    g.prefixes.clear();
    g.operands.push_back(f);
    after_operand_ = true;
  }

  /// Calls a smart constructor; a result deeper than the limit is an error at `offset`, the
  /// operator that crossed it.
  template <typename Construct>
  Formula build(std::size_t offset, Construct construct) const {
    unsigned limit = std::min(max_depth_, kMaxFormulaDepth);
    try {
      Formula f = construct();
      if (f.depth() > limit) throw SyntaxError{offset, too_deep_message(limit)};
      return f;
    } catch (const FormulaTooDeep&) {
      throw SyntaxError{offset, too_deep_message(limit)};
    }
  }

  Formula reduce(const Group& g) { return reduce(g, Level::Equiv, 0, g.operands.size()); }

  /// Builds operands [first, last) of `g` (and the operators between them), splitting at the
  /// operators of `level` and handing the pieces to the next tighter level. Recursion is over
  /// the five levels only.
  Formula reduce(const Group& g, Level level, std::size_t first, std::size_t last) {
    if (level == kTightestLevel) return fold_right(g, first, last);
    std::vector<std::size_t> splits;  // indices into g.operators
    for (std::size_t i = first; i + 1 < last; ++i) {
      if (level_of(g.operators[i].op) == level) splits.push_back(i);
    }
    if (splits.empty()) return reduce(g, tighter(level), first, last);
    std::vector<Formula> pieces;
    pieces.reserve(splits.size() + 1);
    std::size_t begin = first;
    for (std::size_t i : splits) {
      pieces.push_back(reduce(g, tighter(level), begin, i + 1));
      begin = i + 1;
    }
    pieces.push_back(reduce(g, tighter(level), begin, last));
    if (level == Level::Or || level == Level::And) return build_nary(g, level, splits, pieces);
    // `->` and `<->` are right-associative.
    Formula f = pieces.back();
    for (std::size_t k = splits.size(); k-- > 0;) {
      const Token& op = g.operators[splits[k]];
      f = build(op.offset, [&] { return apply_binary(op.op, pieces[k], f); });
    }
    return f;
  }

  /// One And/Or call for a whole chain; if it is too deep, the error points at the operator
  /// next to the deepest operand.
  Formula build_nary(const Group& g, Level level, const std::vector<std::size_t>& splits,
                     std::vector<Formula>& pieces) const {
    auto deepest = std::ranges::max_element(pieces, {}, [](Formula f) { return f.depth(); });
    std::size_t k = static_cast<std::size_t>(deepest - pieces.begin());
    std::size_t offset = g.operators[splits[k == 0 ? 0 : k - 1]].offset;
    return build(offset, [&] {
      return level == Level::And ? Formula::And(std::move(pieces)) : Formula::Or(std::move(pieces));
    });
  }

  /// U R W M share one level and associate to the right: `a U b R c` is `a U (b R c)`.
  Formula fold_right(const Group& g, std::size_t first, std::size_t last) const {
    Formula f = g.operands[last - 1];
    for (std::size_t i = last - 1; i-- > first;) {
      const Token& op = g.operators[i];
      f = build(op.offset, [&] { return apply_binary(op.op, g.operands[i], f); });
    }
    return f;
  }

  // ---- messages ----

  static std::string quoted(const Token& t) { return "'" + std::string(t.text) + "'"; }

  SyntaxError end_of_input_error() const {
    if (!previous_) return SyntaxError{0, "empty formula"};
    std::size_t at = previous_->end();
    if (!after_operand_) {
      return SyntaxError{at, "unexpected end of formula: expected an operand after " +
                                 quoted(*previous_)};
    }
    return SyntaxError{at, "unexpected end of formula: expected ')' to close the '(' at " +
                               where(groups_.back().open->offset, at)};
  }

  /// "column N", or "line L, column N" when `offset` is on another line than `from`.
  std::string where(std::size_t offset, std::size_t from) const {
    const core::TextLine target = core::line_at(text_, offset);
    std::string column = "column " + std::to_string(offset - target.begin + 1);
    if (target.line == core::line_at(text_, from).line) return column;
    return "line " + std::to_string(target.line) + ", " + column;
  }

  SyntaxError close_without_operand(const Token& t) const {
    if (groups_.size() == 1) return SyntaxError{t.offset, "unexpected ')' with no matching '('"};
    if (previous_ && previous_->kind == TokenKind::Open) {
      return SyntaxError{t.offset, "empty parentheses: expected a formula between '(' and ')'"};
    }
    return SyntaxError{t.offset, "unexpected ')': expected an operand after " + quoted(*previous_)};
  }

  SyntaxError binary_without_left_operand(const Token& t) const {
    if (previous_ && (previous_->kind == TokenKind::Binary || previous_->kind == TokenKind::Prefix)) {
      return SyntaxError{t.offset,
                         "missing operand between " + quoted(*previous_) + " and " + quoted(t)};
    }
    return SyntaxError{t.offset, quoted(t) + " needs a left operand"};
  }

  static SyntaxError missing_operator(const Token& t, const std::string& what) {
    return SyntaxError{t.offset,
                       "unexpected " + what + " after a complete formula: missing operator?"};
  }

  std::string_view text_;
  Lexer lexer_;
  unsigned max_depth_;
  std::vector<Group> groups_;
  std::optional<Token> previous_;
  bool after_operand_ = false;
};

}  // namespace

ParseError parse_error_at(std::string_view text, std::size_t offset, std::string message) {
  const core::TextLine l = core::line_at(text, offset);
  std::string_view source_line = text.substr(l.begin, l.end - l.begin);
  if (source_line.ends_with('\r')) source_line.remove_suffix(1);  // CRLF input
  return ParseError{l.line, std::min(offset, text.size()) - l.begin + 1, std::move(message),
                    std::string(source_line)};
}

std::string ParseError::caret_lines() const {
  std::string out = source_line;
  out += '\n';
  // Tabs are kept and UTF-8 continuation bytes skipped so that the caret lines up on screen.
  for (std::size_t i = 0; i + 1 < column; ++i) {
    if (i >= source_line.size()) {
      out += ' ';
    } else if (source_line[i] == '\t') {
      out += '\t';
    } else if ((static_cast<unsigned char>(source_line[i]) & 0xc0) != 0x80) {
      out += ' ';
    }
  }
  out += '^';
  return out;
}

std::string ParseError::to_string(std::string_view source) const {
  return std::string(source) + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
         message + "\n" + caret_lines();
}

ParseResult parse_formula(std::string_view text, const ParseOptions& options) {
  try {
    return Parser(text, options).parse();
  } catch (const SyntaxError& e) {
    return parse_error_at(text, e.offset, e.message);
  }
}

ParseFailure::ParseFailure(ParseError error)
    : std::runtime_error(error.to_string("formula")), error_(std::move(error)) {}

Formula parse_formula_or_throw(std::string_view text, const ParseOptions& options) {
  ParseResult result = parse_formula(text, options);
  if (auto* error = std::get_if<ParseError>(&result)) throw ParseFailure(std::move(*error));
  return std::get<Formula>(result);
}

Formula operator""_ltl(const char* text, std::size_t length) {
  return parse_formula_or_throw(std::string_view(text, length));
}

}  // namespace tlmp::logic
