"""Round trips against the command line of the same build: the same inputs give the same plan
(cost, prefix, cycle, sizes), the same closed-loop run (counts, TRAJ.json's samples), the same
verdict and the same certificate as `tlmp plan|simulate|verify|check-controllers --json`."""
import json

import numpy as np
import pytest

import tlmp
from conftest import EXAMPLE1, EXAMPLE1_TASK, WORLDS


def steps(json_steps):
    return [(s["triangle"], s["buchi"], tuple(s["point"])) for s in json_steps]


@pytest.mark.parametrize("world,formula,cost", [
    (EXAMPLE1, EXAMPLE1_TASK, "hops"),
    (EXAMPLE1, EXAMPLE1_TASK, "length"),
    (EXAMPLE1, "G F area1 & G F area4 & G !area2", "hops"),
    (WORLDS / "office.json", None, "hops"),
])
def test_plan_matches_cli(cli, world, formula, cost):
    w = tlmp.World.load(str(world))
    if formula is None:
        formula = " & ".join(f"F {name}" for name in w.regions[:2])
    _, out = cli.json("plan", world, formula, "--cost", cost)
    p = tlmp.plan(w, formula, cost=cost)
    assert p.satisfiable == out["satisfiable"]
    assert p.cost == out["cost"] and p.prefix_cost == out["prefix_cost"] and p.cycle_cost == out["cycle_cost"]
    assert p.halts == out["halts"]
    assert p.prefix == steps(out["prefix"])
    assert p.cycle == steps(out["cycle"])
    for key in ("triangles", "fts_edges", "buchi_states", "product_states", "product_edges",
                "halting_states", "sccs", "full_product_states", "cycle_work"):
        assert p.stats[key] == out[key], key
    assert p.start == tuple(out["from"])


def test_unsatisfiable_plan_matches_cli(cli):
    status, out = cli.json("plan", EXAMPLE1, "F (area1 & area2)")
    assert status == 1
    p = tlmp.plan(tlmp.World.load(str(EXAMPLE1)), "F (area1 & area2)")
    assert not p.satisfiable and p.diagnosis == out["diagnosis"]


@pytest.mark.parametrize("formula,options", [
    ("F area1 & F area2 & F area3", {"teleports": 3, "seed": 11}),
    ("G F area1 & G F area3", {"laps": 2}),
    ("F area4 & F area2", {"sample_dt": 0.7, "teleports": 2, "seed": 5}),
])
def test_simulate_matches_cli(cli, tmp_path, formula, options):
    traj_file = tmp_path / "traj.json"
    args = []
    for key, value in options.items():
        args += ["--" + key.replace("_", "-"), value]
    _, out = cli.json("simulate", EXAMPLE1, formula, "--out", traj_file, *args)
    run = tlmp.simulate(tlmp.World.load(str(EXAMPLE1)), formula, **options)
    assert run.accepted == out["accepted"] and run.violated == out["violated"]
    assert run.stop_reason == out["stop_reason"]
    for key in ("crossings", "replans", "teleports", "divergences", "missed_transitions", "laps"):
        assert getattr(run, key) == out[key], key
    assert tlmp.word_to_string(run.observed_word) == out["observed_word"]
    assert run.simulated_time == out["simulated_time"]
    samples = np.array(json.loads(traj_file.read_text())["samples"])
    assert np.array_equal(run.trajectory.t, samples[:, 0])
    assert np.array_equal(run.trajectory.xy, samples[:, 1:])
    # TRAJ.json written by the package is the command line's, but for the timings and names.
    mine = json.loads(run.to_json())
    theirs = json.loads(traj_file.read_text())
    assert mine["samples"] == theirs["samples"]
    assert mine["transitions"] == theirs["transitions"] and mine["replans"] == theirs["replans"]
    assert mine.get("cycle_from") == theirs.get("cycle_from")


def test_verify_matches_cli(cli, tmp_path):
    traj_file = tmp_path / "traj.json"
    cli("simulate", EXAMPLE1, "F area1 & F area2", "--teleports", 2, "--seed", 1, "--out", traj_file)
    w = tlmp.World.load(str(EXAMPLE1))
    for formula in ("F area1 & F area2", "G !area3", "area1 U area2"):
        _, out = cli.json("verify", EXAMPLE1, formula, traj_file)
        v = tlmp.verify(w, formula, str(traj_file))
        assert v.satisfied == out["satisfied"] and v.formula_holds == out["formula_holds"]
        assert v.robustness == out["robustness"] and v.pieces == out["pieces"]
        assert v.leaves_free_space_at == out["leaves_free_space_at"]
        if out["failure"] is None:
            assert v.failure is None
        else:
            assert v.failure == out["failure"]


def test_check_controllers_matches_cli(cli):
    _, out = cli.json("check-controllers", EXAMPLE1, EXAMPLE1_TASK, "--interior-points", 2)
    mine = tlmp.check_controllers(tlmp.World.load(str(EXAMPLE1)), EXAMPLE1_TASK, interior_points=2)
    for key in out:
        if key in ("seconds", "world"):
            continue
        assert mine[key] == out[key], key
