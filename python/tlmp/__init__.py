"""tlmp: temporal-logic motion planning (Fainekos, Kress-Gazit, Pappas 2005) from Python.

The C++ libraries of tlmp, bound with pybind11 (docs/python.md). Example 1 of the paper::

    import tlmp
    world = tlmp.World.load("experiments/worlds/example1.json")
    plan = tlmp.plan(world, "F area1 & F area2 & F area3 & F area4")
    print(plan.cost, plan.stats["product_states"])

Formulas and automata
    parse, Formula, random_formulas, random_words, parse_word, word_to_string,
    translate, Buchi, read_automaton
Worlds and triangulations
    World (World.load, World.from_dict), Triangulation (World.triangulate)
Planning, simulation, verification
    plan -> Plan, simulate -> Run (Run.trajectory: Trajectory), verify -> Verdict,
    check_controllers -> dict
Errors (all ValueErrors)
    Error > ParseError (line, column), WorldError (field), LimitError

Long calls (translate, plan, simulate, verify, check_controllers, World.triangulate) release
the GIL, so a concurrent.futures thread pool runs them in parallel.
"""

from ._tlmp import (
    Buchi,
    Error,
    Formula,
    LimitError,
    ParseError,
    Plan,
    Run,
    Trajectory,
    Triangulation,
    Verdict,
    World,
    WorldError,
    check_controllers,
    parse,
    parse_word,
    plan,
    random_formulas,
    random_words,
    read_automaton,
    simulate,
    translate,
    verify,
    word_to_string,
)

__all__ = [
    "Buchi",
    "Error",
    "Formula",
    "LimitError",
    "ParseError",
    "Plan",
    "Run",
    "Trajectory",
    "Triangulation",
    "Verdict",
    "World",
    "WorldError",
    "check_controllers",
    "parse",
    "parse_word",
    "plan",
    "random_formulas",
    "random_words",
    "read_automaton",
    "simulate",
    "translate",
    "verify",
    "word_to_string",
]

__version__ = "0.1.0"
