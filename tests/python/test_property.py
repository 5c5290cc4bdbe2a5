"""The translator against the semantics oracle, through the package: translate(f) accepts a
lasso word exactly when f.evaluate says it holds there (ltlcross's check), on random formulas
and words of the library's generators, many seeds."""
import pytest

import tlmp

APS = ["a", "b", "c"]


@pytest.mark.parametrize("seed", range(20))
def test_translate_accepts_iff_evaluate(seed):
    formulas = tlmp.random_formulas(25, seed=seed, size=12, aps=APS)
    words = tlmp.random_words(12, seed=1000 + seed, aps=APS, max_prefix=3, max_cycle=3)
    for f in formulas:
        b = tlmp.translate(f)
        for w in words:
            assert b.accepts(w) == f.evaluate(w), (str(f), tlmp.word_to_string(w))


@pytest.mark.parametrize("seed", range(5))
def test_lasso_words_satisfy_their_formula(seed):
    for f in tlmp.random_formulas(30, seed=seed, size=10, aps=APS, next=False):
        lasso = tlmp.translate(f).find_lasso()
        if lasso is None:
            assert tlmp.translate(f.nnf()).find_lasso() is None
        else:
            assert f.evaluate(lasso["word"]), str(f)
