#pragma once
/// \file
/// Reading and writing automata in the peers' formats: HOA v1 (Spot, autfilt), SPIN never
/// claims (spin -f, LTL2BA), DOT (Graphviz).

#include <cstddef>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "tlmp/automata/buchi.hpp"
#include "tlmp/logic/parse.hpp"

namespace tlmp::automata {

/// Either the automaton or the first error (line, column, message, the source line).
using ReadResult = std::variant<Buchi, logic::ParseError>;
/// Every automaton of a stream, or the first error.
using ReadStreamResult = std::variant<std::vector<Buchi>, logic::ParseError>;
/// A generalised Büchi automaton, or the first error.
using ReadTgbaResult = std::variant<Tgba, logic::ParseError>;

/// The readers refuse automata with more states than this (an error at the count, rather than
/// an allocation a mistyped `States:` could make fail).
inline constexpr std::size_t kMaxReadStates = 1'000'000;

/// HOA v1 with state-based Büchi acceptance (`acc-name: Buchi`, `Acceptance: 1 Inf(0)`),
/// explicit labels such as `[0&!1]`, one edge line per Edge, states and propositions by index
/// (so read_hoa gives back the same automaton, name included). `properties:` lists
/// `deterministic` when it holds.
std::string to_hoa(const Buchi& a);
/// Reads HOA v1 (and v1.1) as printed by Spot's `ltl2tgba` / `autfilt`, LTL3BA and Owl:
/// state- or transition-based Büchi acceptance (transition-based is converted to state-based:
/// each target of a marked edge gets an accepting copy, numbered after the original states),
/// generalised Büchi (`Acceptance: 2 Inf(0)&Inf(1)`, any conjunction of Inf, degeneralised by
/// automata::degeneralize), `Acceptance: 0 t` (all states accepting) and `f` (none), explicit
/// labels (one Edge per cube of a DNF of the label), implicit labels (the i-th unlabelled edge
/// of a state reads letter i), aliases (`Alias: @a 0&!1`), state labels, headers in any order,
/// lower-case headers ignored except `name:` (kept in Buchi::name). Other acceptance
/// conditions are refused with a message naming them (Fin, `|`, and the `acc-name:`);
/// alternation, unknown upper-case headers, undeclared states, propositions or aliases,
/// `--ABORT--` and text after `--END--` are errors.
ReadResult read_hoa(std::string_view text);
/// Every automaton of a HOA stream (`ltl2tgba -F`, `autfilt` print one after the other), each
/// read as by read_hoa; an empty text gives none.
ReadStreamResult read_hoa_stream(std::string_view text);
/// One HOA automaton with its acceptance kept generalised (for automata::is_empty on Tgba):
/// state marks become marks on the state's edges, set j of the Tgba is the j-th Inf of the
/// condition, `t` gives no set, `f` one set that no edge carries.
ReadTgbaResult read_hoa_generalized(std::string_view text);

/// A SPIN never claim (`never { /* name */`, `if :: (p && !q) -> goto X fi;`) in LTL2BA's
/// layout: the initial state first (`T0_init`, or `accept_init` when accepting), then the other
/// states by ascending index (`accept_S3`, `T0_S4`). Several (or no) initial states get a fresh
/// first state `T0_init` whose edges are the initial states' edges. A state without edges is
/// `false;`; the last state is `accept_all: skip` when it is accepting with one true self-loop
/// (only there: elsewhere SPIN would fall through into the next state's code). Propositions
/// that are not identifiers (or are `true`/`false`) are written in double quotes, which
/// read_never_claim accepts but SPIN does not. Throws std::invalid_argument for a proposition
/// that cannot be written at all (empty, or holding a double quote or a newline).
std::string to_never_claim(const Buchi& a);
/// Reads never claims as written by `spin -f` and LTL2BA (`if`/`do` bodies, stacked labels,
/// `skip`, `false`, `atomic { g -> assert(!g) }` for the accepting sink, guards that are any
/// boolean combination of names, `1`, `true`, `0`, `false`). States are numbered in order of
/// appearance, the first is the only initial one, a state is accepting when one of its labels
/// starts with `accept`. Propositions are numbered in order of first appearance in the guards
/// (every identifier in a guard is a proposition name, so `Fire` is not `F ire`). An atomic
/// sink edge goes to the state labelled `accept_all` if its body is `skip`, else to a fresh
/// accepting state with a true self-loop, added last.
ReadResult read_never_claim(std::string_view text);

/// Graphviz DOT (accepting states double circles, guards as edge labels).
std::string to_dot(const Buchi& a);

/// HOA if the text starts with `HOA:` (after white space and comments), else a never claim.
ReadResult read_automaton(std::string_view text);
/// read_hoa_stream if the text starts with `HOA:`, else the one never claim.
ReadStreamResult read_automata(std::string_view text);

}  // namespace tlmp::automata
