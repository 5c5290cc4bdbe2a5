#!/usr/bin/env python3
"""ltlcross-style check through the package: for random formulas and lasso words, does the
translated automaton accept the word exactly when the semantics oracle says the formula holds?
Prints one line per formula size and a summary; exit status 1 on any disagreement.

    PYTHONPATH=build/release/python python3 experiments/python/crosscheck.py
"""
import argparse
import sys
import time

import tlmp


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="few formulas per size")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    per_size = 20 if args.quick else 200
    aps = ["a", "b", "c"]
    words = tlmp.random_words(30, seed=args.seed + 1, aps=aps, max_prefix=4, max_cycle=3)
    total = failures = 0
    print(f"{'size':>4} {'formulas':>8} {'checks':>7} {'states':>7} {'mismatches':>10} {'seconds':>8}")
    for size in (5, 10, 15, 20):
        start = time.perf_counter()
        states = checks = mismatches = 0
        for f in tlmp.random_formulas(per_size, seed=args.seed + size, size=size, aps=aps):
            b = tlmp.translate(f)
            states += b.num_states
            for w in words:
                checks += 1
                if b.accepts(w) != f.evaluate(w):
                    mismatches += 1
                    print(f"mismatch: {f} on {tlmp.word_to_string(w)}", file=sys.stderr)
        total += checks
        failures += mismatches
        print(f"{size:>4} {per_size:>8} {checks:>7} {states:>7} {mismatches:>10} "
              f"{time.perf_counter() - start:>8.3f}")
    print(f"crosscheck: {total} checks, {failures} mismatches")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
