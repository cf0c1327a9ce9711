"""Which sample point to ask about next, and the bookkeeping of the answers.

Sample point ids: `sample_points.py`.

Strategy "paper" (Kovar & Gleicher, Eq. 1): every point of level L is asked before any
point of level L+1; within a level the unknown point with the smallest |v| after a few
diffusion iterations comes first, ties broken by a seeded random order.

Strategy "adaptive" (this project's default): a kernel surrogate of the legal region
(`surrogate.py`: GP-style regression on the +-1 answers and the examples, length scale by
leave-one-out) picks, among the points of a fine candidate level, the unanswered one whose
answer is expected to leave the fewest points labelled wrong (expected error reduction,
among the candidates nearest the boundary in standard deviations); the complex is built on
the deepest level with every point labelled by its answer or else by sign(f). The surrogate is a
deterministic function of the ordered answers (its length scale is re-tuned at fixed
answer counts on that prefix), so saved answers give the same questions and complex.

With 4 to 6 drawings "adaptive" does not build on a uniform level (level 5 has 58,905 points
for 5 drawings and still misses the boundary layer): it bisects a coarse level where the
labels change sign (`refinement.py`, conforming) and cuts the leaves the boundary crosses along
f = 0 (`cutting.py`). Its candidates are that mesh's points, the midpoints of its boundary
leaves' next bisection edges and its leaves' centres, so questions land between grid points:
a point off the index's levels has the id EXTENDED_ID + its code (deterministic, so saved
answers mean the same points again).

Strategy "random": level by level, in a seeded random order (a baseline).
"""

from __future__ import annotations

import numpy as np

from ..checks import check_int, check_seed
from ..geometry.subdivision import expected_counts, subdivision_level
from .cutting import cut_complex
from .diffusion import DEFAULT_ITERATIONS, diffuse
from .reconstruction import reconstruct
from .refinement import RefinedMesh, refine_boundary
from .sample_points import EXTENDED_ID, SamplePointIndex
from .surrogate import Basis, Surrogate, choose_basis, embed, tune

STRATEGIES = ("adaptive", "paper", "random")
DEFAULT_STRATEGY = "adaptive"
MAX_SAMPLE_POINTS = 1_000_000


def default_max_level(n_d: int, strategy: str = DEFAULT_STRATEGY) -> int:
    """The deepest level offered: a few thousand sample points (more for "adaptive", which
    asks about few of them and builds its complex on this level)."""
    if strategy == "adaptive":
        return {2: 10, 3: 8, 4: BASE_LEVEL[4], 5: BASE_LEVEL[5], 6: BASE_LEVEL[6]}[n_d]
    return {2: 8, 3: 6, 4: 4, 5: 3, 6: 3}[n_d]


def default_uniform_level(n_d: int, strategy: str = DEFAULT_STRATEGY) -> int:
    """The deepest uniform level a complex of this many drawings is built on where a uniform
    grid is needed (the subsets of a union): `default_max_level`, except that "adaptive" with 4
    to 6 drawings builds its own complex on a refined mesh and offers only its base level."""
    if strategy == "adaptive" and n_d >= 4:
        return {4: 6, 5: 4, 6: 3}[n_d]
    return default_max_level(n_d, strategy)


#: "adaptive" with 4 to 6 drawings: the uniform level the refined mesh starts from (the
#: index's deepest level), the leaves it may grow to, and the bisections below a base leaf
BASE_LEVEL = {4: 3, 5: 3, 6: 2}
MAX_LEAVES = {4: 40_000, 5: 50_000, 6: 40_000}
#: the candidate questions come from a coarser refinement of the same kind (its leaf budget,
#: 1/8 of the first MAX_LEAVES): a full refinement per question would take about a second
QUESTION_LEAVES = {4: 5_000, 5: 6_250, 6: 5_000}
MAX_GENERATION = {4: 12, 5: 12, 6: 10}
#: "adaptive": the level whose points are the candidate questions: 8,385 for 3 drawings (grid
#: steps of 1/128, so answers can pin the boundary finer than the view's grid), 969 for 4
#: (level 5's 6,545 lost a whole illegal region of `figure` for 200 questions in trials)
CANDIDATE_LEVEL = {2: 10, 3: 7, 4: BASE_LEVEL[4], 5: BASE_LEVEL[5], 6: BASE_LEVEL[6]}
#: "adaptive" on uniform levels only (`AuthoringState.use_uniform_levels`): the candidate level
UNIFORM_CANDIDATE_LEVEL = {2: 10, 3: 7, 4: 4, 5: 3, 6: 3}
UNIFORM_VIEW_LEVEL = {2: 8, 3: 5, 4: 4, 5: 3, 6: 3}
#: "adaptive": the coarser grid views draw of the candidates (561 points for 3 drawings, under
#: the 1,000 rings simplex_figure draws); answered points of any level are drawn as well
VIEW_LEVEL = {2: 8, 3: 5, 4: BASE_LEVEL[4], 5: BASE_LEVEL[5], 6: BASE_LEVEL[6]}
#: "adaptive": expected errors are counted over this many open candidates of smallest |f|
NEAR = 2048
#: "adaptive": the candidates are this many of those, of smallest |f|
SHORTLIST = 256
#: "adaptive": expected error reduction is computed for this many candidates of smallest |f| / s
CHOICES = 64
#: refined meshes: an answered point's value is at least this far from 0, on its answer's side
ANSWER_MARGIN = 0.05
#: "adaptive" with several embeddings in `AuthoringState.bases` (`metric.surrogate_bases`): the
#: surrogate's is chosen by leave-one-out on the first BASIS_ANSWERS answers (then fixed: no cost later)
BASIS_ANSWERS = 150
#: refined meshes: the default of `AuthoringState.fill`, the build's mesh taking a last partial round
#: to fill its leaf budget (`Family(fill=...)`; measured in benchmarks/README.md, fourth and fifth sessions)
FILL = False


def hashed_tiebreak(ids: np.ndarray, seed: int) -> np.ndarray:
    """A seeded pseudo-random number in [0, 1) per id (splitmix64), the same whenever asked."""
    with np.errstate(over="ignore"):
        z = np.asarray(ids, dtype=np.uint64) + np.uint64(seed) * np.uint64(0x9E3779B97F4A7C15)
        z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        z = z ^ (z >> np.uint64(31))
    return (z >> np.uint64(11)).astype(np.float64) / float(1 << 53)


def retune_count(n_answers: int) -> int:
    """The answer count whose prefix tunes the surrogate's length scale: every count up to
    30, then every 10th (tuning costs a few eigendecompositions)."""
    return n_answers if n_answers <= 30 else n_answers - n_answers % 10


class AuthoringState:
    """Answers given so far and the order of the questions still open.

    status values: +1 legal, -1 illegal, 0 unknown. The example drawings (level 0) are
    taken as legal: the artist drew them.
    """

    def __init__(
        self,
        n_d: int,
        strategy: str = DEFAULT_STRATEGY,
        seed: int = 0,
        max_level: int | None = None,
        iterations: int = DEFAULT_ITERATIONS,
    ):
        if n_d < 2:
            raise ValueError(f"a family needs at least 2 drawings, got {n_d}")
        if n_d > 6:
            raise ValueError(
                f"one complex covers at most 6 drawings (the paper's limit), got {n_d}; "
                "author subsets of at most 6 drawings"
            )
        if strategy not in STRATEGIES:
            raise ValueError(f"unknown strategy {strategy!r}; choose one of {', '.join(STRATEGIES)}")
        self.n_d = n_d
        self.d = n_d - 1
        self.strategy = strategy
        self.seed = check_seed("seed", seed)
        self.iterations = iterations
        self.max_level = (
            default_max_level(n_d, strategy)
            if max_level is None
            else check_int("max_level", max_level, minimum=1, maximum=12)
        )
        n_points = expected_counts(self.d, self.max_level)[0]
        if n_points > MAX_SAMPLE_POINTS:
            raise ValueError(
                f"max_level {self.max_level} with {n_d} drawings means {n_points:,} sample points; "
                f"at most {MAX_SAMPLE_POINTS:,} are supported"
            )
        self.index = SamplePointIndex(n_d, self.max_level)
        self.status = np.zeros(self.index.n_points, dtype=np.int8)
        self.status[self.index.new_ids(0)] = 1
        self.events: list[tuple[int, bool, int]] = []  # (id, legal, previous status)
        self._order_cache: tuple[int, np.ndarray] | None = None
        self._tiebreak = [
            np.random.default_rng([self.seed, level]).random(len(self.index.ids_of_level(level)))
            for level in range(self.max_level + 1)
        ]
        self.candidate_level = min(CANDIDATE_LEVEL[n_d], self.max_level)
        self._surrogate: Surrogate | None = None
        self._tuned: dict[tuple, tuple | int] = {}  # answer prefix -> (length scale, ridge) or basis
        #: the surrogate's embeddings (`surrogate.embed`; None: the regular simplex's; see BASIS_ANSWERS)
        self.bases: list[Basis] = [None]
        self.fill = FILL  # refined meshes: the build's mesh fills its leaf budget (see FILL)
        #: 4 to 6 drawings, "adaptive": the complex is a refined mesh cut along the surrogate's zero set
        self.refined = strategy == "adaptive" and n_d >= 4
        self._extra_status: dict[int, int] = {}  # answers at extended ids (points of refined meshes)
        self._extra_sorted: tuple[np.ndarray, np.ndarray] | None = None  # its ids sorted, and their status
        self._mesh: dict[int, tuple[RefinedMesh, np.ndarray, np.ndarray]] = {}  # by leaf budget

    # ------------------------------------------------------------------ answers
    def answer(self, pid: int, legal: bool) -> None:
        pid = int(pid)
        if not self.index.is_id(pid):
            raise KeyError(
                f"unknown question id {pid}: sample point ids run from 0 to {self.index.n_points - 1}"
                f" (and from {EXTENDED_ID} for points of refined meshes)"
            )
        if pid < self.index.n_points and self.index.level_of(pid) == 0:
            raise ValueError(f"question id {pid} is example drawing {pid}; examples are legal by definition")
        self.events.append((pid, bool(legal), self._status_one(pid)))
        self._set_status(pid, 1 if legal else -1)
        self._changed()

    def undo(self) -> tuple[int, bool] | None:
        if not self.events:
            return None
        pid, legal, previous = self.events.pop()
        self._set_status(pid, previous)
        self._changed()
        return pid, legal

    def use_uniform_levels(self) -> None:
        """Ask and build on uniform levels only, as with 3 drawings (the subsets of a union,
        whose question ids and merged complex need every point on the index's grids)."""
        off_grid = [pid for pid, _ in self.answers if pid >= len(self.status)]
        if off_grid:
            raise ValueError(
                f"{len(off_grid)} answers are at points between grid points (e.g. question id "
                f"{off_grid[0]}), which a union or product cannot hold: add the family "
                "before answering, or answer its grid questions only"
            )
        self.refined = False
        self.candidate_level = min(UNIFORM_CANDIDATE_LEVEL[self.n_d], self.max_level)
        self._changed()

    def _status_one(self, pid: int) -> int:
        return int(self.status[pid]) if pid < len(self.status) else self._extra_status.get(pid, 0)

    def _set_status(self, pid: int, value: int) -> None:
        self._extra_sorted = None
        if pid < len(self.status):
            self.status[pid] = value
        elif value:
            self._extra_status[pid] = value
        else:
            self._extra_status.pop(pid, None)

    def status_of(self, ids) -> np.ndarray:
        """+1 / -1 / 0 of each id (extended ids included)."""
        ids = np.asarray(ids, dtype=np.int64)
        out = np.zeros(ids.shape, dtype=np.int8)
        inner = ids < len(self.status)
        out[inner] = self.status[ids[inner]]
        if self._extra_status and (~inner).any():
            if self._extra_sorted is None:
                keys = np.array(sorted(self._extra_status), dtype=np.int64)
                self._extra_sorted = (keys, np.array([self._extra_status[k] for k in keys], dtype=np.int8))
            keys, values = self._extra_sorted
            outer = ids[~inner]
            pos = np.minimum(np.searchsorted(keys, outer), len(keys) - 1)
            out[~inner] = np.where(keys[pos] == outer, values[pos], 0)
        return out

    def answered_ids(self) -> np.ndarray:
        """Every id with a status (answers and the examples), sorted."""
        return np.union1d(np.flatnonzero(self.status != 0), np.array(sorted(self._extra_status), dtype=np.int64))

    def _changed(self) -> None:
        self._order_cache = None
        self._surrogate = None
        self._mesh = {}

    @property
    def answers(self) -> list[tuple[int, bool]]:
        """Current answers in the order they were (last) given; re-answers replace."""
        latest: dict[int, bool] = {}
        for pid, legal, _ in self.events:
            latest.pop(pid, None)
            latest[pid] = legal
        # events undone are gone already; status 0 cannot happen for a present id
        return list(latest.items())

    # ------------------------------------------------------------------ the surrogate ("adaptive")
    def _tuning(self, key: tuple, make):
        """A tuning result for an answer prefix (cached: each costs a few factorisations)."""
        if key not in self._tuned:
            if len(self._tuned) > 64:
                self._tuned.clear()
            self._tuned[key] = make()
        return self._tuned[key]

    def surrogate(self) -> Surrogate:
        """The kernel surrogate fitted to the examples and the current answers (cached)."""
        if self._surrogate is None:
            st_w = self.index.weights
            answers = self.answers
            examples = self.index.new_ids(0)
            ids = np.concatenate([examples, np.array([p for p, _ in answers], dtype=np.int64)])
            legal = np.concatenate([np.ones(len(examples), dtype=bool), np.array([v for _, v in answers], dtype=bool)])
            y, n_ex, n = np.where(legal, 1.0, -1.0), len(examples), retune_count(len(answers))
            m = n_ex + min(n, BASIS_ANSWERS)  # the embedding is chosen on a bounded prefix
            basis = self.bases[
                self._tuning(("basis", *answers[: m - n_ex]), lambda: choose_basis(st_w(ids[:m]), y[:m], self.bases))
            ]
            h, r = self._tuning(tuple(answers[:n]), lambda: tune(embed(st_w(ids[: n_ex + n]), basis), y[: n_ex + n]))
            self._surrogate = Surrogate(self.index.weights(ids), legal, h, r, basis)
        return self._surrogate

    def _surrogate_order(self) -> np.ndarray:
        """Unanswered candidate ids, the question expected to fix the most first.

        Cuts keep it cheap on a grid of thousands. The NEAR open candidates of smallest |f|
        are the points whose labels can still be wrong (any other has a chance of at most
        Phi(-|f|), s <= 1); the SHORTLIST of smallest |f| among them are the candidates (far
        from every answer f is small, so the exploratory points are among them); the CHOICES
        of those with the smallest |f| / s get their expected error over the NEAR points
        (`Posterior.expected_errors`). Each cut orders its rest by the previous score; ties
        go by the seeded random order.
        """
        if self.refined:
            ids = self._refined_candidates()
            open_ = np.arange(len(ids))
            tiebreak = hashed_tiebreak(ids, self.seed)
        else:
            level = self.candidate_level
            ids = self.index.ids_of_level(level)
            open_ = np.flatnonzero(self.status[ids] == 0)
            tiebreak = self._tiebreak[level][open_]
        if not len(open_):
            return np.zeros(0, dtype=np.int64)
        sur = self.surrogate()
        weights = self.index.weights(ids[open_])
        f = np.abs(sur.mean(weights))
        by_f = np.lexsort((tiebreak, f))
        near = by_f[:NEAR]
        post = sur.posterior(weights[near])
        short = near[:SHORTLIST]  # near is ordered by |f|: these are post's first rows
        by_score = np.lexsort((tiebreak[short], f[short] / post.std[: len(short)]))
        choices = by_score[:CHOICES]
        first = choices[np.lexsort((tiebreak[near[choices]], post.expected_errors(choices)))]
        return ids[open_[np.concatenate([near[first], near[by_score[CHOICES:]], by_f[len(short) :]])]]

    def refined_mesh(self, max_leaves: int | None = None) -> tuple[RefinedMesh, np.ndarray, np.ndarray]:
        """4 to 6 drawings, "adaptive": (mesh, id of each mesh point, value of each mesh point) for
        the current answers (cached). The base level is bisected where the values' signs
        disagree (`refinement.refine_boundary`); a value is the surrogate's f, or at an answered
        point at least ANSWER_MARGIN on the answer's side. A function of the answers only."""
        budget = MAX_LEAVES[self.n_d] if max_leaves is None else int(max_leaves)
        if budget not in self._mesh:
            sur = self.surrogate()
            # a smaller budget's mesh (not filled) is a stage of this one's refinement: go on from it
            fill = budget >= MAX_LEAVES[self.n_d]  # the build's mesh fills its budget
            smaller = [b for b in self._mesh if b < min(budget, MAX_LEAVES[self.n_d])]
            if smaller:
                start, start_ids, labels = self._mesh[max(smaller)]
                mesh, ids_parts, f_parts = start.copy(), [start_ids], [labels]
            else:
                mesh, ids_parts, f_parts, labels = RefinedMesh.uniform(self.d, BASE_LEVEL[self.n_d]), [], [], None

            def label_of(idx):
                num = mesh.numerators[idx]
                ids = self.index.ids_of_numerators(num)
                f = sur.mean(num / float(1 << mesh.bits))
                st = self.status_of(ids)
                f = np.where(st != 0, st * np.maximum(np.abs(f), ANSWER_MARGIN), f)
                ids_parts.append(ids)
                f_parts.append(f)
                return f

            refine_boundary(mesh, label_of, budget, MAX_GENERATION[self.n_d], labels, fill and self.fill)
            self._mesh[budget] = (mesh, np.concatenate(ids_parts), np.concatenate(f_parts))
        return self._mesh[budget]

    def _refined_candidates(self) -> np.ndarray:
        """Unanswered candidate ids of a refined mesh: its points, and the midpoints of the
        next bisection edges of the leaves the boundary crosses (questions finer than the mesh)."""
        mesh, ids, f = self.refined_mesh(QUESTION_LEAVES[self.n_d])
        lab = f[mesh.leaves] > 0
        rows = np.flatnonzero(lab.any(axis=1) & ~lab.all(axis=1))
        s = mesh.numerators[mesh.leaves[rows, 0]] + mesh.numerators[mesh.leaves[rows, mesh.tag[rows]]]
        s = s[~(s & 1).any(axis=1)]
        # and every leaf's centre (rounded to the id grid): most mesh points lie on faces of the
        # simplex in 5-D, where few drawings are; the centres are inside
        centre = np.rint(mesh.numerators[mesh.leaves].mean(axis=1)).astype(np.int64)
        centre[:, -1] = (1 << mesh.bits) - centre[:, :-1].sum(axis=1)
        centre = centre[centre[:, -1] >= 0]
        cand = np.unique(
            np.concatenate([ids, self.index.ids_of_numerators(s >> 1), self.index.ids_of_numerators(centre)])
        )
        return cand[self.status_of(cand) == 0]

    def surrogate_labels(self, level: int) -> np.ndarray:
        """Legal flag of every point of a level: the answer where there is one, else sign(f)."""
        ids = self.index.ids_of_level(level) if level <= self.max_level else None
        weights = subdivision_level(self.d, level).weights
        legal = self.surrogate().mean(weights) > 0
        if ids is not None:
            status = self.status[ids]
            legal = np.where(status != 0, status > 0, legal)
        return legal

    # ------------------------------------------------------------------ levels and order
    @property
    def known(self) -> np.ndarray:
        """+1 / -1 / 0 for every id: the answers (and the examples, legal)."""
        known = self.status.copy()
        known.setflags(write=False)
        return known

    @property
    def inferred(self) -> np.ndarray:
        """Ids labelled without an answer: for "adaptive" the unanswered candidates (the
        surrogate labels them); none for the other strategies."""
        if self.strategy != "adaptive":
            return np.zeros(0, dtype=np.int64)
        if self.refined:
            ids = self.refined_mesh(QUESTION_LEAVES[self.n_d])[1]
            return np.sort(ids[self.status_of(ids) == 0])
        ids = self.index.ids_of_level(self.candidate_level)
        return np.sort(ids[self.status[ids] == 0])

    def view_level(self) -> int:
        """The grid a view of the authoring draws: the current level, or for "adaptive" a
        coarser grid of its candidates (VIEW_LEVEL)."""
        if self.strategy == "adaptive":
            return min((VIEW_LEVEL if self.refined else UNIFORM_VIEW_LEVEL)[self.n_d], self.candidate_level)
        return self.current_level()

    def current_level(self) -> int:
        """The coarsest level with a point still open (max_level when all are known);
        "adaptive": its candidate level."""
        if self.strategy == "adaptive":
            return self.candidate_level
        known = self.known
        for level in range(1, self.max_level + 1):
            if np.any(known[self.index.new_ids(level)] == 0):
                return level
        return self.max_level

    def level_status(self, level: int) -> np.ndarray:
        return self.known[self.index.ids_of_level(level)].astype(np.float64)

    def values(self, level: int | None = None) -> np.ndarray:
        """Uncertainty values in [-1, 1] of the points of a level's grid (default: the current
        level): Eq. 1 diffusion, or for "adaptive" the surrogate's f clipped (answers +-1)."""
        level = self.current_level() if level is None else level
        status = self.level_status(level)
        if self.strategy == "adaptive":
            f = np.clip(self.surrogate().mean(self.index.weights(self.index.ids_of_level(level))), -1.0, 1.0)
            return np.where(status != 0, status, f)
        return diffuse(status, self.d, level, self.iterations)

    def open_order(self) -> np.ndarray:
        """Ids of the unknown points, in the order they should be asked (current level first)."""
        level = self.current_level()
        if self._order_cache is not None and self._order_cache[0] == level:
            return self._order_cache[1]
        if self.strategy == "adaptive":
            result = self._surrogate_order()
        else:
            ids = self.index.ids_of_level(level)
            status = self.known[ids]
            unknown = np.flatnonzero(status == 0)
            tiebreak = self._tiebreak[level][unknown]
            if self.strategy == "paper":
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
            "done": bool(not unknown.any() and (level == self.max_level or self.strategy == "adaptive")),
        }

    # ------------------------------------------------------------------ reconstruction
    def build_level(self) -> int:
        """The level a complex is built on: the deepest level with an answered point
        ("adaptive": max_level, every point labelled by the surrogate)."""
        if self.strategy == "adaptive":
            return self.max_level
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
        """Labels of every point of level `target` for the complex ("adaptive": answers, else
        the surrogate's sign; otherwise as `labels`)."""
        if self.strategy == "adaptive":
            return self.surrogate_labels(target)
        return self.labels(target)

    def build(self):
        if self.refined:
            mesh, _, values = self.refined_mesh()
            return cut_complex(mesh, values, self.surrogate().mean)
        level = self.build_level()
        return reconstruct(self.extended_labels(level), self.d, level)
