"""Which sample point to ask about next, and the bookkeeping of the answers.

Sample points get stable integer ids: level 0 (the example drawings) first, then the
new points of level 1, 2, ... each level in the order of their exact weights. Ids depend
only on the number of drawings, so a saved list of (id, legal) answers means the same
thing when loaded again.

Strategy "paper" (Kovar & Gleicher, Eq. 1): every point of level L is asked before any
point of level L+1; within a level the unknown point with the smallest |v| after a few
diffusion iterations comes first, ties broken by a seeded random order.

Strategy "adaptive" (this project's default): the same order, but from level 2 on a new
point is only asked when the coarse leaves around its parent edge disagree; where all
their vertices carry one label (answered or inferred) the point takes that label without
a question. Questions go to the boundary of the legal region and the levels go deeper
there, while the mesh stays the uniform, conforming Freudenthal level.

Strategy "random": level by level, in a seeded random order (a baseline).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .diffusion import DEFAULT_ITERATIONS, diffuse
from .reconstruction import reconstruct
from .subdivision import KEY_BITS, subdivision_level

STRATEGIES = ("adaptive", "paper", "random")
DEFAULT_STRATEGY = "adaptive"
MAX_SAMPLE_POINTS = 1_000_000


@dataclass(frozen=True)
class SamplePoint:
    id: int
    level: int
    weights: np.ndarray


class SamplePointIndex:
    """Stable ids for the sample points of levels 0..max_level of the (n-1)-simplex."""

    def __init__(self, n_d: int, max_level: int):
        self.n_d = n_d
        self.d = n_d - 1
        self.max_level = max_level
        self._level_of_id: list[int] = []
        self._key_to_id: dict[bytes, int] = {}
        self._ids_of_level: list[np.ndarray] = []  # per level: id of every point of that level's grid
        self._level_start: list[int] = []
        self._all_weights: np.ndarray | None = None
        for level in range(max_level + 1):
            self._add_level(level)

    def _add_level(self, level: int) -> None:
        lv = subdivision_level(self.d, level)
        keys = lv.keys
        ids = np.empty(len(keys), dtype=np.int64)
        self._level_start.append(len(self._level_of_id))
        for i, row in enumerate(keys):
            kb = row.tobytes()
            got = self._key_to_id.get(kb)
            if got is None:
                got = len(self._level_of_id)
                self._key_to_id[kb] = got
                self._level_of_id.append(level)
            ids[i] = got
        self._ids_of_level.append(ids)

    @property
    def n_points(self) -> int:
        return len(self._level_of_id)

    def level_of(self, pid: int) -> int:
        return self._level_of_id[pid]

    def ids_of_level(self, level: int) -> np.ndarray:
        """Ids of every point of level `level`'s grid, aligned with subdivision_level(d, level)."""
        return self._ids_of_level[level]

    def new_ids(self, level: int) -> np.ndarray:
        """Ids of the points born at `level` (not present at coarser levels)."""
        start = self._level_start[level]
        end = self._level_start[level + 1] if level + 1 < len(self._level_start) else self.n_points
        return np.arange(start, end, dtype=np.int64)

    def weights(self, pid) -> np.ndarray:
        """Weights of one id ((n_d,)) or of an array of ids ((k, n_d))."""
        if self._all_weights is None:
            out = np.empty((self.n_points, self.n_d))
            for level in range(self.max_level + 1):
                out[self._ids_of_level[level]] = subdivision_level(self.d, level).weights
            out.setflags(write=False)
            self._all_weights = out
        return self._all_weights[pid]


def default_max_level(n_d: int, strategy: str = DEFAULT_STRATEGY) -> int:
    """The deepest level offered: a few thousand sample points (more for "adaptive", which
    asks about few of them)."""
    if strategy == "adaptive":
        return {2: 10, 3: 8, 4: 5, 5: 4, 6: 3}[n_d]
    return {2: 8, 3: 6, 4: 4, 5: 3, 6: 3}[n_d]


class AuthoringState:
    """Answers given so far and the order of the questions still open.

    status values: +1 legal, -1 illegal, 0 unknown. The example drawings (level 0) are
    taken as legal: the artist drew them.
    """

    def __init__(self, n_d: int, strategy: str = DEFAULT_STRATEGY, seed: int = 0, max_level: int | None = None,
                 iterations: int = DEFAULT_ITERATIONS):
        if n_d < 2:
            raise ValueError(f"a family needs at least 2 drawings, got {n_d}")
        if n_d > 6:
            raise ValueError(f"one complex covers at most 6 drawings (the paper's limit), got {n_d}; "
                             "author subsets of at most 6 drawings")
        if strategy not in STRATEGIES:
            raise ValueError(f"unknown strategy {strategy!r}; choose one of {', '.join(STRATEGIES)}")
        self.n_d = n_d
        self.d = n_d - 1
        self.strategy = strategy
        self.seed = int(seed)
        self.iterations = iterations
        self.max_level = default_max_level(n_d, strategy) if max_level is None else int(max_level)
        if not 1 <= self.max_level <= 12:
            raise ValueError(f"max_level must be between 1 and 12, got {self.max_level}")
        from .subdivision import expected_counts

        n_points = expected_counts(self.d, self.max_level)[0]
        if n_points > MAX_SAMPLE_POINTS:
            raise ValueError(f"max_level {self.max_level} with {n_d} drawings means {n_points:,} sample points; "
                             f"at most {MAX_SAMPLE_POINTS:,} are supported")
        self.index = SamplePointIndex(n_d, self.max_level)
        self.status = np.zeros(self.index.n_points, dtype=np.int8)
        self.status[self.index.new_ids(0)] = 1
        self.events: list[tuple[int, bool, int]] = []  # (id, legal, previous status)
        self._order_cache: tuple[int, np.ndarray] | None = None
        self._known_cache: np.ndarray | None = None
        self._diamonds = {}
        self.lookahead = 1  # adaptive: build this many levels below the one being asked
        self._tiebreak = [np.random.default_rng([self.seed, level]).random(len(self.index.ids_of_level(level)))
                          for level in range(self.max_level + 1)]

    # ------------------------------------------------------------------ answers
    def answer(self, pid: int, legal: bool) -> None:
        pid = int(pid)
        if not 0 <= pid < self.index.n_points:
            raise KeyError(f"unknown question id {pid}: sample point ids run from 0 to {self.index.n_points - 1}")
        if self.index.level_of(pid) == 0:
            raise ValueError(f"question id {pid} is example drawing {pid}; examples are legal by definition")
        self.events.append((pid, bool(legal), int(self.status[pid])))
        self.status[pid] = 1 if legal else -1
        self._order_cache = None
        self._known_cache = None

    def undo(self) -> tuple[int, bool] | None:
        if not self.events:
            return None
        pid, legal, previous = self.events.pop()
        self.status[pid] = previous
        self._order_cache = None
        self._known_cache = None
        return pid, legal

    @property
    def answers(self) -> list[tuple[int, bool]]:
        """Current answers in the order they were (last) given; re-answers replace."""
        latest: dict[int, bool] = {}
        for pid, legal, _ in self.events:
            latest.pop(pid, None)
            latest[pid] = legal
        # events undone are gone already; status 0 cannot happen for a present id
        return list(latest.items())

    # ------------------------------------------------------------------ levels and order
    def _diamond(self, level: int) -> tuple[np.ndarray, np.ndarray]:
        """Global ids of the points born at `level` and of their coarse diamonds (-1 padded)."""
        if level not in self._diamonds:
            from .subdivision import midpoint_diamonds

            new_local, dia_local = midpoint_diamonds(self.d, level)
            ids = self.index.ids_of_level(level)[new_local]
            coarse_ids = self.index.ids_of_level(level - 1)
            dia = np.where(dia_local >= 0, coarse_ids[np.maximum(dia_local, 0)], -1)
            self._diamonds[level] = (ids, dia)
        return self._diamonds[level]

    @property
    def known(self) -> np.ndarray:
        """+1 / -1 / 0 for every id: the answers, plus (adaptive) the labels inferred from
        uniform coarse diamonds."""
        if self._known_cache is not None:
            return self._known_cache
        known = self.status.copy()
        if self.strategy == "adaptive":
            for level in range(2, self.max_level + 1):
                ids, dia = self._diamond(level)
                open_ = known[ids] == 0
                vals = np.where(dia >= 0, known[np.maximum(dia, 0)], known[dia[:, :1]])
                uniform = np.all(vals == vals[:, :1], axis=1) & (vals[:, 0] != 0)
                infer = open_ & uniform
                known[ids[infer]] = vals[infer, 0]
        known.setflags(write=False)
        self._known_cache = known
        return known

    @property
    def inferred(self) -> np.ndarray:
        """Ids labelled by inference, not by an answer."""
        return np.flatnonzero((self.status == 0) & (self.known != 0))

    def current_level(self) -> int:
        """The coarsest level with a point still open (max_level when all are known)."""
        known = self.known
        for level in range(1, self.max_level + 1):
            if np.any(known[self.index.new_ids(level)] == 0):
                return level
        return self.max_level

    def level_status(self, level: int) -> np.ndarray:
        return self.known[self.index.ids_of_level(level)].astype(np.float64)

    def values(self, level: int | None = None) -> np.ndarray:
        """Diffusion values of the points of a level's grid (default: the current level)."""
        level = self.current_level() if level is None else level
        return diffuse(self.level_status(level), self.d, level, self.iterations)

    def open_order(self) -> np.ndarray:
        """Ids of the unknown points, in the order they should be asked (current level first)."""
        level = self.current_level()
        if self._order_cache is not None and self._order_cache[0] == level:
            return self._order_cache[1]
        ids = self.index.ids_of_level(level)
        status = self.known[ids]
        unknown = np.flatnonzero(status == 0)
        tiebreak = self._tiebreak[level][unknown]
        if self.strategy in ("paper", "adaptive"):
            v = np.abs(self.values(level)[unknown])
            order = unknown[np.lexsort((tiebreak, v))]
        else:  # random order over the level's points, level by level
            order = unknown[np.argsort(tiebreak)]
        result = ids[order]
        self._order_cache = (level, result)
        return result

    def next_ids(self, k: int = 1) -> np.ndarray:
        return self.open_order()[:k]

    def progress(self) -> dict:
        level = self.current_level()
        ids = self.index.ids_of_level(level)
        status = self.known[ids]
        unknown = status == 0
        v = self.values(level)
        settled = float(np.mean(np.abs(v[unknown]) > 0.5)) if unknown.any() else 1.0
        return {
            "answered": len(self.answers),
            "inferred": int(len(self.inferred)),
            "strategy": self.strategy,
            "level": level,
            "max_level": self.max_level,
            "unknown_in_level": int(unknown.sum()),
            "points_in_level": int(len(ids)),
            "settled": settled,
            "done": bool(not unknown.any() and level == self.max_level),
        }

    # ------------------------------------------------------------------ reconstruction
    def build_level(self) -> int:
        """The level a complex is built on: the deepest level with an answered point
        ("adaptive": the level being asked, whose open points take the diffusion sign)."""
        if self.strategy == "adaptive":
            return min(self.current_level() + self.lookahead, self.max_level)
        answered = [pid for pid, _ in self.answers]
        if not answered:
            return 1
        return max(self.index.level_of(p) for p in answered)

    def labels(self, level: int) -> np.ndarray:
        """Legal flag of every point of a level: answers, else the sign of the diffusion value."""
        status = self.level_status(level)
        v = diffuse(status, self.d, level, self.iterations)
        return np.where(status != 0, status > 0, v > 0)

    def extended_labels(self, target: int) -> np.ndarray:
        """Labels of every point of level `target`, filled level by level: open points take
        the sign of their diffusion value, then the next level's points whose diamond is
        uniform take its label (answers always win)."""
        known = self.known.astype(np.float64)
        for level in range(1, target + 1):
            ids = self.index.ids_of_level(level)
            vals = known[ids]
            if np.any(vals == 0):
                v = diffuse(vals, self.d, level, self.iterations)
                known[ids] = np.where(vals != 0, vals, np.where(v > 0, 1.0, -1.0))
            if level < target:
                new, dia = self._diamond(level + 1)
                open_ = known[new] == 0
                dv = np.where(dia >= 0, known[np.maximum(dia, 0)], known[dia[:, :1]])
                uniform = np.all(dv == dv[:, :1], axis=1)
                known[new[open_ & uniform]] = dv[open_ & uniform, 0]
        return known[self.index.ids_of_level(target)] > 0

    def build(self):
        level = self.build_level()
        if self.strategy == "adaptive":
            return reconstruct(self.extended_labels(level), self.d, level)
        return reconstruct(self.labels(level), self.d, level)


def key_of_weights(w: np.ndarray) -> np.ndarray:
    """Exact integer keys of weights that are dyadic (multiples of 2**-KEY_BITS)."""
    return np.rint(np.asarray(w) * (1 << KEY_BITS)).astype(np.int64)
