#!/usr/bin/env python3
"""Plans every shipped world (experiments/worlds) against a list of specifications over its
first regions, on one triangulation per world and a thread pool (the package releases the
GIL), and writes sweep.csv and sweep.png (plan cost and planning time per task).

    PYTHONPATH=build/release/python python3 experiments/python/sweep.py --out build/sweep
"""
import argparse
import concurrent.futures
import csv
import os
import pathlib
import re
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import tlmp  # noqa: E402

WORLDS = pathlib.Path(__file__).resolve().parents[1] / "worlds"
# Specifications over the regions r0, r1, r2 of a world (reach, sequence, cover, avoid, patrol).
SPECS = ["F r0", "F r0 & F r1", "F (r0 & F r1)", "!r1 U r0", "F r0 & G !r2",
         "G F r0 & G F r1", "G F r0 & G F r1 & G F r2"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="build/sweep", help="directory for sweep.csv and sweep.png")
    parser.add_argument("--quick", action="store_true", help="three specifications only")
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    specs = SPECS[:3] if args.quick else SPECS

    tasks = []
    for path in sorted(WORLDS.glob("*.json")):
        world = tlmp.World.load(str(path))
        triangulation = world.triangulate()  # shared by every task on this world
        for spec in specs:
            formula = re.sub(r"\br([0-2])\b", lambda m: world.regions[int(m.group(1))], spec)
            tasks.append((path.stem, triangulation, formula))

    def plan(task):
        name, triangulation, formula = task
        start = time.perf_counter()
        p = tlmp.plan(triangulation, formula, cost="length")
        return name, formula, p, time.perf_counter() - start

    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        rows = list(pool.map(plan, tasks))

    with open(out / "sweep.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["world", "formula", "satisfiable", "cost", "triangles", "buchi_states",
                    "product_states", "seconds"])
        for name, formula, p, seconds in rows:
            s = p.stats
            w.writerow([name, formula, p.satisfiable, p.cost if p.satisfiable else "",
                        s["triangles"], s["buchi_states"], s["product_states"], f"{seconds:.6f}"])

    labels = [f"{name}: {formula}" for name, formula, _, _ in rows]
    fig, (cost_ax, time_ax) = plt.subplots(1, 2, figsize=(12, 0.35 * len(rows) + 1.5), sharey=True)
    cost_ax.barh(labels, [p.cost if p.satisfiable else 0 for _, _, p, _ in rows])
    cost_ax.set_xlabel("plan cost (length)")
    time_ax.barh(labels, [1e3 * seconds for *_, seconds in rows], color="tab:orange")
    time_ax.set_xlabel(f"planning time (ms, wall clock, load {os.getloadavg()[0]:.1f})")
    cost_ax.invert_yaxis()
    fig.tight_layout()
    fig.savefig(out / "sweep.png", dpi=100)
    print(f"sweep: {len(rows)} tasks, {sum(p.satisfiable for _, _, p, _ in rows)} satisfiable; "
          f"wrote {out / 'sweep.csv'} and {out / 'sweep.png'}")


if __name__ == "__main__":
    main()
