"""The interface of the package: every name of docs/python.md, on small inputs with known
answers (Example 1 of the paper: cost 36 over 100 triangles, 16 Büchi states, 1601 product
states, as `tlmp plan` and examples/consumer report it)."""
import concurrent.futures
import pickle

import numpy as np
import pytest

import tlmp
from conftest import EXAMPLE1_TASK


def test_parse_print_and_equality():
    f = tlmp.parse("G F a & F (b U c)")
    assert tlmp.parse(str(f)) == f
    assert hash(tlmp.parse(str(f))) == hash(f)
    assert f != tlmp.parse("F a")
    assert len({f, tlmp.parse(str(f)), tlmp.parse("F a")}) == 2
    assert pickle.loads(pickle.dumps(f)) == f
    assert f.propositions() == ["a", "b", "c"]
    assert "[]" in f.to_string("spin") and "<>" in f.to_string("spin")
    assert f.to_string(syntax="unicode").count("□") == 1
    assert "\\Box" in f.to_string("latex")
    assert f.to_string("lbt").startswith("&")
    with pytest.raises(tlmp.Error):
        f.to_string("klingon")


def test_rewriting_and_classification():
    f = tlmp.parse("!(a U b)")
    assert f.nnf() == tlmp.parse("!a R !b")
    assert tlmp.parse("F F G F a").simplify() == tlmp.parse("G F a")
    c = tlmp.parse("G F a").classify()
    assert c["recurrence"] and not c["safety"] and c["hierarchy_class"] == "recurrence"
    assert c["propositions"] == ["a"] and c["stutter_invariant"]
    assert tlmp.parse("X a").uses_next and not tlmp.parse("F a").uses_next


def test_words():
    f = tlmp.parse("a U b")
    assert f.evaluate("a; a; (b)")
    assert not f.evaluate("a; {}; (b)")
    assert f.evaluate(([{"a"}, {"a"}], [{"b"}]))
    assert tlmp.parse_word("a; a b; (b; !a)") == ([{"a"}, {"a", "b"}], [{"b"}, set()])
    w = ([{"a"}], [set(), {"b"}])
    assert tlmp.parse_word(tlmp.word_to_string(w)) == w
    with pytest.raises(tlmp.Error):
        f.evaluate(([{"a"}], []))


def test_random_formulas_are_reproducible():
    a = tlmp.random_formulas(20, seed=7, size=10, aps=["p", "q"])
    assert a == tlmp.random_formulas(20, seed=7, size=10, aps=["p", "q"])
    assert a != tlmp.random_formulas(20, seed=8, size=10, aps=["p", "q"])
    assert all(set(f.propositions()) <= {"p", "q"} for f in a)
    assert not any(f.uses_next for f in tlmp.random_formulas(50, seed=1, next=False))
    assert len(tlmp.random_words(5, seed=3)) == 5


def test_translate_and_automaton_formats():
    b = tlmp.translate("G F a & G F b")
    assert b.num_states >= 2 and b.accepting and b.initial
    assert all(isinstance(g, str) for _, g, _ in b.edges())
    assert len(b.edges()) == b.num_edges
    assert b.accepts("(a; b)") and not b.accepts("(a)")
    lasso = b.find_lasso()
    assert lasso is not None and b.accepts(lasso["word"])
    assert tlmp.translate("a & !a").find_lasso() is None
    for text in (b.to_hoa(), b.to_never()):
        back = tlmp.read_automaton(text)
        assert back.num_states == b.num_states and back.num_edges == b.num_edges
        assert back.accepts("(a; b)") and not back.accepts("(a)")
    assert b.to_dot().startswith("digraph")
    # Exclusive groups: a letter with both propositions is not considered.
    assert tlmp.translate("F (a & b)", exclusive=[["a", "b"]]).find_lasso() is None


def test_world_and_triangulation(example1, tmp_path):
    assert example1.regions == ["area1", "area2", "area3", "area4"]
    assert example1.initial is not None
    again = tlmp.World.from_dict(example1.to_dict())
    assert again.to_dict() == example1.to_dict()
    t = example1.triangulate()
    assert len(t) == t.num_triangles == 100
    assert t.vertices.dtype == np.float64 and t.vertices.shape[1] == 2
    assert t.triangles.dtype == np.uint32 and t.triangles.shape == (100, 3)
    assert t.triangles.max() < len(t.vertices)
    assert t.neighbours.shape == (100, 3) and t.neighbours.min() == -1
    assert len(t.labels) == 100 and {"area1"} in [set(l) for l in t.labels]
    q = t.locate(*t.centroids[5])
    assert q == 5
    assert t.locate(-1e6, -1e6) is None
    assert abs(t.area - sum(
        0.5 * abs(np.cross(t.vertices[b] - t.vertices[a], t.vertices[c] - t.vertices[a]))
        for a, b, c in t.triangles)) < 1e-9 * t.area
    finer = example1.triangulate(max_area=t.area / 400)
    assert finer.num_triangles > t.num_triangles
    svg = t.to_svg(str(tmp_path / "w.svg"), triangle_ids=True)
    assert svg.startswith("<svg") or "<svg" in svg[:200]
    assert (tmp_path / "w.svg").read_text() == svg


def test_plan_example1(example1):
    p = tlmp.plan(example1, EXAMPLE1_TASK)
    assert p.satisfiable and p.halts and p.cost == 36
    assert p.stats["triangles"] == 100 and p.stats["buchi_states"] == 16
    assert p.stats["product_states"] == 1601
    assert p.formula == tlmp.parse(EXAMPLE1_TASK)
    assert p.automaton.num_states == 16
    # The plan visits every area: the labels of its triangles.
    labels = p.triangulation.labels
    visited = {name for q, _, _ in p.prefix + p.cycle for name in labels[q]}
    assert visited == {"area1", "area2", "area3", "area4"}
    shared = example1.triangulate()
    assert tlmp.plan(shared, EXAMPLE1_TASK).cost == 36
    assert tlmp.plan(shared, EXAMPLE1_TASK, cost="length").cost > 0


def test_unsatisfiable_plan_is_a_value(example1):
    p = tlmp.plan(example1, "F area1 & G !area1")
    assert not p.satisfiable and not p
    assert p.diagnosis["kind"] == "formula_unsatisfiable" and p.diagnosis["message"]
    q = tlmp.plan(example1, "F (area1 & area2)")
    assert not q.satisfiable and q.diagnosis["kind"] != "formula_unsatisfiable"
    assert tlmp.plan(example1, "F nowhere").warnings


def test_simulate_and_verify(example1, tmp_path):
    run = tlmp.simulate(example1, "F area1 & F area3", teleports=2, seed=4)
    assert run.accepted and not run.violated and run.teleports == 2
    traj = run.trajectory
    assert traj.t.shape == (len(traj),) and traj.xy.shape == (len(traj), 2)
    assert np.all(np.diff(traj.t) >= 0)
    assert run.observed_word_satisfies
    assert tlmp.parse("F area1 & F area3").evaluate(run.observed_word)
    verdict = tlmp.verify(example1, "F area1 & F area3", run)
    assert verdict.satisfied and verdict and verdict.robustness > 0
    bad = tlmp.verify(example1, "G !area1", traj)
    assert not bad.satisfied and bad.failure["explanation"]
    path = tmp_path / "traj.json"
    run.to_json(str(path))
    assert tlmp.verify(example1, "F area1 & F area3", str(path)).satisfied
    assert tlmp.verify(example1, "F area1 & F area3", (traj.t, traj.xy)).satisfied
    recurrence = tlmp.simulate(example1, "G F area1 & G F area2", laps=2)
    assert recurrence.accepted and recurrence.laps == 2
    assert recurrence.trajectory.cycle_from is not None
    sampled = tlmp.simulate(example1, "F area1", sample_dt=0.5)
    assert sampled.accepted
    # Safe sampling (the default) misses no transition; the paper's plain mode does (Fig. 1).
    task = "F area1 & F area2 & F area3 & F area4"
    safe = tlmp.simulate(example1, task, sample_dt=1)
    plain = tlmp.simulate(example1, task, sample_dt=1, sampling="plain")
    assert safe.accepted and safe.missed_transitions == 0 and not safe.no_progress
    assert plain.accepted and plain.missed_transitions > 0
    with pytest.raises(tlmp.Error, match="expected safe or plain"):
        tlmp.simulate(example1, task, sample_dt=1, sampling="sloppy")
    none = tlmp.simulate(example1, "F area1 & G !area1")
    assert not none.satisfiable and not none.accepted and none.diagnosis


def test_check_controllers(example1):
    report = tlmp.check_controllers(example1, EXAMPLE1_TASK, numerical=False)
    assert report["satisfiable"] and report["certified"]
    assert report["violations"] == []
    every = tlmp.check_controllers(example1, numerical=False)
    assert every["controllers"] > report["controllers"] and every["certified"]


def test_threads_run_plans_in_parallel(example1):
    t = example1.triangulate()
    formulas = [f"F area{i} & F area{j}" for i in range(1, 5) for j in range(1, 5) if i != j]
    serial = [tlmp.plan(t, f).cost for f in formulas]
    with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
        parallel = list(pool.map(lambda f: tlmp.plan(t, f).cost, formulas))
    assert parallel == serial


def test_external_translator_and_given_automaton(example1):
    # SPIN's translator (on every machine: install-deps installs spin) as a tool template.
    f = tlmp.parse("F area1 & G !area2")
    spin = tlmp.translate(f, translator="spin -f %s >%N")
    own = tlmp.translate(f)
    for word in tlmp.random_words(30, seed=3, aps=["area1", "area2"]):
        assert spin.accepts(word) == own.accepts(word) == f.evaluate(word)
    # A plan from a given automaton is the plan tlmp makes itself from that automaton.
    task = "F area1 & F area3"
    b = tlmp.translate(task, exclusive=[["area1", "area3"]])
    assert tlmp.plan(example1, task, automaton=b).cost == tlmp.plan(example1, task).cost
    assert tlmp.plan(example1, task, translator="spin -f %s >%N").satisfiable
    with pytest.raises(tlmp.Error, match="translator"):
        tlmp.translate(f, translator="false %s")
    with pytest.raises(tlmp.Error, match="not both"):
        tlmp.plan(example1, task, automaton=b, translator="spin -f %s >%N")
