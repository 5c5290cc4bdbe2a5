// Shared pieces of automaton I/O: format dispatch, guards → cubes, error positions.

#include "tlmp/automata/io.hpp"

#include <algorithm>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "guards.hpp"
#include "io_text.hpp"

namespace tlmp::automata {

namespace detail {

namespace {

using logic::Formula;
using logic::Op;

struct TooManyCubes {};

/// Sorts, removes duplicates and cubes implied by another one (absorption: c | c & d = c).
/// The raw list may exceed the bound before absorption shrinks it; beyond 4× the bound the
/// quadratic absorption is not attempted.
std::vector<Cube> normalised(std::vector<Cube> cubes) {
  std::sort(cubes.begin(), cubes.end());
  cubes.erase(std::unique(cubes.begin(), cubes.end()), cubes.end());
  if (cubes.size() > 4 * kMaxGuardCubes) throw TooManyCubes{};
  std::vector<Cube> kept;
  for (const Cube& c : cubes) {
    bool absorbed = std::any_of(cubes.begin(), cubes.end(),
                                [&](const Cube& d) { return d != c && c.implies(d); });
    if (!absorbed) kept.push_back(c);
  }
  if (kept.size() > kMaxGuardCubes) throw TooManyCubes{};
  return kept;
}

std::vector<Cube> conjunction(const std::vector<Cube>& a, const std::vector<Cube>& b) {
  std::vector<Cube> out;
  for (const Cube& x : a) {
    for (const Cube& y : b) {
      Cube both = x & y;
      if (both.satisfiable()) out.push_back(both);
    }
  }
  return normalised(std::move(out));
}

std::vector<Cube> disjunction(const std::vector<Cube>& a, const std::vector<Cube>& b) {
  std::vector<Cube> out = a;
  out.insert(out.end(), b.begin(), b.end());
  return normalised(std::move(out));
}

/// DNF by pushing the polarity down (no NNF pass needed), memoised on (node, polarity) so that
/// shared subformulas — <-> visits each operand twice — cost once.
class CubeConverter {
 public:
  explicit CubeConverter(const PropositionIndexer& index_of) : index_of_(index_of) {}

  std::vector<Cube> dnf(Formula f, bool positive) {
    auto& memo = memo_[positive ? 1 : 0];
    if (auto it = memo.find(f); it != memo.end()) return it->second;
    std::vector<Cube> result = compute(f, positive);
    memo.emplace(f, result);
    return result;
  }

 private:
  std::vector<Cube> compute(Formula f, bool positive) {
    switch (f.op()) {
      case Op::True:
        return positive ? std::vector<Cube>{Cube::top()} : std::vector<Cube>{};
      case Op::False:
        return positive ? std::vector<Cube>{} : std::vector<Cube>{Cube::top()};
      case Op::Ap: {
        const std::uint64_t bit = std::uint64_t{1} << index_of_(f.ap_name());
        return {positive ? Cube{bit, 0} : Cube{0, bit}};
      }
      case Op::Not:
        return dnf(f.child(0), !positive);
      case Op::And:
      case Op::Or: {
        // And under positive polarity (Or under negative) multiplies out; the dual unites.
        const bool multiply = (f.op() == Op::And) == positive;
        std::vector<Cube> acc = multiply ? std::vector<Cube>{Cube::top()} : std::vector<Cube>{};
        for (Formula c : f.children()) {
          acc = multiply ? conjunction(acc, dnf(c, positive)) : disjunction(acc, dnf(c, positive));
        }
        return acc;
      }
      case Op::Implies:
        // a -> b = !a | b;  !(a -> b) = a & !b.
        return positive ? disjunction(dnf(f.child(0), false), dnf(f.child(1), true))
                        : conjunction(dnf(f.child(0), true), dnf(f.child(1), false));
      case Op::Equiv: {
        // a <-> b = a & b | !a & !b;  !(a <-> b) = a & !b | !a & b.
        Formula a = f.child(0);
        Formula b = f.child(1);
        return disjunction(conjunction(dnf(a, true), dnf(b, positive)),
                           conjunction(dnf(a, false), dnf(b, !positive)));
      }
      default:
        break;
    }
    // Callers check is_boolean(); a temporal operator here is a bug in the caller.
    throw std::logic_error("guard_cubes: temporal operator in a guard");
  }

  const PropositionIndexer& index_of_;
  std::unordered_map<Formula, std::vector<Cube>> memo_[2];
};

void append_literals(std::string& out, Cube c, const std::vector<std::string>* names,
                     std::string_view separator, std::string_view negation) {
  bool first = true;
  for (std::size_t i = 0; i < kMaxPropositions; ++i) {
    const std::uint64_t bit = std::uint64_t{1} << i;
    if (((c.pos | c.neg) & bit) == 0) continue;
    if (!first) out += separator;
    first = false;
    if (c.neg & bit) out += negation;
    out += names != nullptr ? (*names)[i] : std::to_string(i);
  }
}

}  // namespace

std::optional<std::vector<Cube>> guard_cubes(Formula guard, const PropositionIndexer& index_of) {
  try {
    CubeConverter converter(index_of);
    return converter.dnf(guard, true);
  } catch (const TooManyCubes&) {
    return std::nullopt;
  }
}

std::string hoa_label(Cube c) {
  if (c.is_true()) return "t";
  std::string out;
  append_literals(out, c, nullptr, "&", "!");
  return out;
}

std::string spin_guard(Cube c, const std::vector<std::string>& names) {
  if (c.is_true()) return "(1)";
  std::string out = "(";
  append_literals(out, c, &names, " && ", "!");
  return out + ")";
}

std::string spot_guard(Cube c, const std::vector<std::string>& names) {
  if (c.is_true()) return "true";
  std::string out;
  append_literals(out, c, &names, " & ", "!");
  return out;
}

bool is_identifier(std::string_view name) {
  auto letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (name.empty() || !letter(name[0])) return false;
  return std::all_of(name.begin(), name.end(), [&](char c) { return letter(c) || digit(c); });
}

std::size_t skip_blanks(std::string_view text, std::size_t pos, bool nested) {
  while (pos < text.size()) {
    const char c = text[pos];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v') {
      ++pos;
      continue;
    }
    if (!text.substr(pos).starts_with("/*")) break;
    const std::size_t start = pos;
    std::size_t depth = 0;
    do {
      if (pos >= text.size()) throw ReadFailure{start, "unterminated comment: '/*' without '*/'"};
      if (text.substr(pos).starts_with("/*") && (depth == 0 || nested)) {
        ++depth;
        pos += 2;
      } else if (text.substr(pos).starts_with("*/")) {
        --depth;
        pos += 2;
      } else {
        ++pos;
      }
    } while (depth > 0);
  }
  return pos;
}

std::string quoted_excerpt(std::string_view text) {
  constexpr std::size_t kMax = 40;
  if (text.size() <= kMax) return "'" + std::string(text) + "'";
  return "'" + std::string(text.substr(0, kMax)) + "…'";
}

}  // namespace detail

ReadResult read_automaton(std::string_view text) {
  std::size_t start = 0;
  try {
    start = detail::skip_blanks(text, 0, true);
  } catch (const detail::ReadFailure&) {
    // Not a HOA start either way; the never-claim reader reports the comment itself.
  }
  if (text.substr(start).starts_with("HOA:")) return read_hoa(text);
  return read_never_claim(text);
}

ReadStreamResult read_automata(std::string_view text) {
  std::size_t start = 0;
  try {
    start = detail::skip_blanks(text, 0, true);
  } catch (const detail::ReadFailure&) {
  }
  if (text.substr(start).starts_with("HOA:")) return read_hoa_stream(text);
  ReadResult one = read_never_claim(text);
  if (auto* error = std::get_if<logic::ParseError>(&one)) return *error;
  return std::vector<Buchi>{std::move(std::get<Buchi>(one))};
}

}  // namespace tlmp::automata
