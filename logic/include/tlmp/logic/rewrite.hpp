#pragma once
/// \file
/// Equivalence-preserving rewriting: negation normal form and simplification.

#include "tlmp/logic/formula.hpp"

namespace tlmp::logic {

/// Negation normal form: negations pushed down to the propositions, `->` and `<->` expanded,
/// with R, W and M as the duals of U, M and W (!(f U g) = !f R !g, !(f W g) = !f M !g,
/// !F f = G !f, !X f = X !f). X, F, G, U, R, W, M are kept (no expansion into U/R only).
Formula to_nnf(Formula f);

/// The negation of `f` in negation normal form (to_nnf(!f), without building !f).
Formula negate_nnf(Formula f);

struct SimplifyOptions {
  /// Put the result in negation normal form first (the translator's input form).
  bool nnf = true;
};

/// Simplification with standard equivalence-preserving rules, applied bottom-up to a fixpoint:
/// boolean absorption and constant propagation, the idempotence laws of the temporal hierarchy
/// (G F G f = F G f, F G F f = G F f, F e = e and G u = u for pure eventualities and purely
/// universal formulas), f U (f U g) = f U g and its duals, distribution of F over | and of G
/// over & where it shrinks the formula, and the rest listed in docs/rewriting.md. Every rule is
/// checked against `evaluate` by property tests.
Formula simplify(Formula f, const SimplifyOptions& options = {});

/// A sound, incomplete check that f implies g at every position of every word (G(f -> g) is
/// valid): the syntactic implication the simplifier decides with (docs/rewriting.md). Both in
/// negation normal form. False means "not shown", not "does not imply".
bool implies(Formula f, Formula g);

}  // namespace tlmp::logic
