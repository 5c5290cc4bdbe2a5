# Type stubs of the package tlmp (docs/python.md), for editors and type checkers.
import os
from typing import Any, Iterable, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

Letter = Iterable[str]
WordPair = Tuple[Sequence[Letter], Sequence[Letter]]
Word = Union[str, WordPair]
FormulaLike = Union["Formula", str]
WorldLike = Union["World", "Triangulation"]
Point = Tuple[float, float]
Step = Tuple[int, int, Point]

class Error(ValueError): ...

class ParseError(Error):
    line: int
    column: int

class WorldError(Error):
    field: Optional[str]

class LimitError(Error): ...

class Formula:
    size: int
    depth: int
    uses_next: bool
    def to_string(self, syntax: str = "spot") -> str: ...
    def nnf(self) -> Formula: ...
    def simplify(self) -> Formula: ...
    def classify(self) -> dict[str, Any]: ...
    def propositions(self) -> list[str]: ...
    def evaluate(self, word: Word) -> bool: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...

def parse(text: str) -> Formula: ...
def parse_word(text: Word) -> Tuple[list[set[str]], list[set[str]]]: ...
def word_to_string(word: Word) -> str: ...
def random_formulas(
    n: int, *, seed: int = 0, size: int = 15, aps: Sequence[str] = ("a", "b", "c"), next: bool = True
) -> list[Formula]: ...
def random_words(
    n: int, *, seed: int = 0, aps: Sequence[str] = ("a", "b", "c"), max_prefix: int = 3, max_cycle: int = 3
) -> list[Tuple[list[set[str]], list[set[str]]]]: ...

class Buchi:
    num_states: int
    num_edges: int
    propositions: list[str]
    name: str
    accepting: list[int]
    initial: list[int]
    def edges(self) -> list[Tuple[int, str, int]]: ...
    def to_hoa(self) -> str: ...
    def to_never(self) -> str: ...
    def to_dot(self) -> str: ...
    def accepts(self, word: Word) -> bool: ...
    def find_lasso(self) -> Optional[dict[str, Any]]: ...

def translate(
    formula: FormulaLike,
    *,
    exclusive: Optional[Sequence[Sequence[str]]] = None,
    max_states: int = 1000000,
    simplify: bool = True,
    simulation: bool = True,
    translator: Optional[str] = None,
    timeout: float = 10.0,
) -> Buchi: ...
def read_automaton(text: str, source: str = "automaton") -> Buchi: ...

class World:
    name: str
    source: str
    regions: list[str]
    initial: Optional[Point]
    boundary: npt.NDArray[np.float64]
    disjoint_regions: bool
    @staticmethod
    def load(path: str) -> World: ...
    @staticmethod
    def from_dict(d: dict[str, Any], source: str = "world") -> World: ...
    def to_dict(self) -> dict[str, Any]: ...
    def to_json(self) -> str: ...
    def triangulate(
        self, *, max_area: Optional[float] = None, max_edge: Optional[float] = None, min_angle: Optional[float] = None
    ) -> Triangulation: ...

class Triangulation:
    vertices: npt.NDArray[np.float64]
    triangles: npt.NDArray[np.uint32]
    neighbours: npt.NDArray[np.int64]
    centroids: npt.NDArray[np.float64]
    labels: list[list[str]]
    num_triangles: int
    area: float
    world: World
    def locate(self, x: float, y: float) -> Optional[int]: ...
    def to_svg(
        self, path: Optional[str] = None, *, width: float = 900, triangle_ids: bool = False, region_names: bool = True
    ) -> str: ...
    def __len__(self) -> int: ...

class Plan:
    satisfiable: bool
    cost: float
    prefix_cost: float
    cycle_cost: float
    prefix: list[Step]
    cycle: list[Step]
    halts: bool
    stats: dict[str, Any]
    diagnosis: Optional[dict[str, Any]]
    warnings: list[str]
    formula: Formula
    start: Point
    automaton: Buchi
    triangulation: Triangulation
    def __bool__(self) -> bool: ...

def plan(
    world: WorldLike,
    formula: FormulaLike,
    *,
    cost: str = "hops",
    start: Optional[Point] = None,
    beta: float = 1.0,
    max_area: Optional[float] = None,
    max_edge: Optional[float] = None,
    min_angle: Optional[float] = None,
    max_product_states: int = ...,
    max_cycle_work: int = ...,
    threads: int = 0,
    exclusive: str = "auto",
    max_buchi_states: int = ...,
    translator: Optional[str] = None,
    timeout: float = 10.0,
    automaton: Optional[Buchi] = None,
) -> Plan: ...

class Trajectory:
    t: npt.NDArray[np.float64]
    xy: npt.NDArray[np.float64]
    cycle_from: Optional[float]
    transitions: list[dict[str, Any]]
    teleports: list[dict[str, Any]]
    replans: list[dict[str, Any]]
    def __len__(self) -> int: ...

class Run:
    satisfiable: bool
    diagnosis: Optional[str]
    plan: Plan
    accepted: bool
    violated: bool
    stop_reason: str
    crossings: int
    replans: int
    teleports: int
    divergences: int
    missed_transitions: int
    no_progress: bool
    laps: int
    min_speed_factor: float
    notes: list[str]
    seconds: float
    simulated_time: float
    observed_word: Tuple[list[set[str]], list[set[str]]]
    observed_word_satisfies: bool
    trajectory: Trajectory
    def to_json(self, path: Optional[str] = None) -> str: ...

def simulate(
    world: WorldLike,
    formula: FormulaLike,
    *,
    teleports: int = 0,
    seed: int = 0,
    sample_dt: Optional[float] = None,
    laps: int = 1,
    slow_down: bool = False,
    cost: str = "hops",
    start: Optional[Point] = None,
    max_replans: int = 10000,
    max_time: float = 1e5,
    script: Sequence[Tuple[float, Point]] = (),
    max_area: Optional[float] = None,
    max_edge: Optional[float] = None,
    min_angle: Optional[float] = None,
    max_cycle_work: int = ...,
    threads: int = 0,
    sampling: Optional[str] = None,
    progress_repeats: int = 50,
) -> Run: ...

class Verdict:
    satisfied: bool
    formula_holds: bool
    leaves_free_space_at: Optional[float]
    failure: Optional[dict[str, Any]]
    robustness: Optional[float]
    robustness_resolution: float
    pieces: int
    duration: float
    def __bool__(self) -> bool: ...

TrajectoryLike = Union[Run, Trajectory, str, "os.PathLike[str]", dict[str, Any], Tuple[Any, Any]]

def verify(
    world: WorldLike,
    formula: FormulaLike,
    trajectory: TrajectoryLike,
    *,
    boundaries: str = "closed",
    robustness: bool = True,
    resolution: Optional[float] = None,
) -> Verdict: ...
def check_controllers(
    world: WorldLike,
    formula: Optional[FormulaLike] = None,
    *,
    start: Optional[Point] = None,
    cost: str = "hops",
    numerical: bool = True,
    interior_points: int = 5,
    seed: int = 0,
    certificates: bool = False,
    max_area: Optional[float] = None,
    max_edge: Optional[float] = None,
    min_angle: Optional[float] = None,
) -> dict[str, Any]: ...
