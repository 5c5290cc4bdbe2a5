#!/usr/bin/env python3
"""Example 1 of the paper end to end: plan, simulate against the adversary, verify.

    PYTHONPATH=build/release/python python3 experiments/python/example1.py
"""
import pathlib

import tlmp

world = tlmp.World.load(str(pathlib.Path(__file__).parents[1] / "worlds" / "example1.json"))
task = "F area1 & F area2 & F area3 & F area4"  # visit the four areas, in any order
plan = tlmp.plan(world, task)
print(f"plan: cost {plan.cost:g} over {plan.stats['triangles']} triangles, "
      f"{plan.stats['buchi_states']} Büchi states, {plan.stats['product_states']} product states")
run = tlmp.simulate(world, task, teleports=3, seed=1)
print(f"run: {'accepted' if run.accepted else 'not accepted'}, {run.crossings} crossings, "
      f"{run.teleports} teleports, {run.replans} replans, {len(run.trajectory)} samples")
verdict = tlmp.verify(world, task, run)
print(f"verify: {'satisfied' if verdict.satisfied else 'violated'}, robustness {verdict.robustness:.3f}")
