"""UnionFamily: a family over more than six drawings, authored as subsets (paper, "Interpolation space").

"In the event that there are more drawings but only subsets of them can be meaningfully
interpolated, we can treat each of these subsets independently and merge the results."
Each subset of 2..6 drawings is an ordinary `Family` with its own questions. `build()`
builds every subset's complex at one common subdivision level, embeds its vertices into
the weights over all n drawings (zeros outside the subset) and merges them: vertices with
equal weights become one vertex (exact integer keys: subdivision weights are dyadic), and
duplicate simplices and simplices that are faces of another one are dropped.

The merged complex is conforming: a subset's simplices meet a face shared with another
subset in faces of the Freudenthal triangulation of that face, and because subsets keep
their drawings in increasing order and are built at the same level, both subsets
triangulate the shared face identically. Sampling, morphing, projection and tugging then
run on one `ImageSpace` of the merged complex. That complex has no subdivision hierarchy of
its own, so point location goes through the subsets' grids (`UnionComplex.locate`) and
projection takes the best of the subsets' branch-and-bound projections (exact: the union
is the union of the subset complexes; `method="brute"` searches every merged simplex).

Answers given through the union are shared: a question on a face common to several
subsets (the same drawing) is answered in each of them, so it is asked once and the
subsets agree there.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial
from typing import Callable, Sequence

import numpy as np
import scipy.sparse as sparse
import traitlets

from ..authoring.questions import default_uniform_level
from ..authoring.reconstruction import reconstruct
from ..geometry.subdivision import KEY_BITS
from ..checks import (MAX_MORPH_STEPS, MAX_SAMPLES, ArgumentIndexError, ArgumentTypeError, check_bool_label,
                      check_coordinates, check_drawing_budget, check_int, check_seed, check_weights, is_int)
from ..complex import DEFAULT_TOL, SimplicialComplex
from ..family import Family, Projection, WeightsTrait
from ..geometry.drawing import Drawing, stack_points
from ..geometry.rendering import rendering_map
from ..scores import Scores, oracle_labels, score_labels
from .persist import UNION_FORMAT, CompositePersistence, build_union, load_composite, union_payload

__all__ = ["UnionFamily", "UnionQuestion", "UnionComplex", "MergedComplex", "merge_complexes", "complex_at_level",
           "ORDERS"]

ORDERS = ("least_settled", "round_robin")
_KEY_SCALE = float(1 << KEY_BITS)


# ---------------------------------------------------------------------- questions
@dataclass(frozen=True)
class UnionQuestion:
    """A subset's question: union-wide id, weights over all n drawings, and where it came from."""

    id: int
    weights: np.ndarray
    drawing: Drawing
    level: int
    subset: int
    subset_id: int
    subset_weights: np.ndarray

    def _repr_svg_(self) -> str:
        return self.drawing._repr_svg_()


# ---------------------------------------------------------------------- merging
@dataclass(frozen=True)
class MergedComplex:
    """The union complex and where its parts came from.

    complex: over all n drawings; simplex_subset (S,): the subset each simplex came from (the
    first one when several had it); vertex_subsets (m, n_subsets) bool: which subsets have each
    vertex; keys (m, n) int64: exact weight numerators over 2**KEY_BITS; dropped: duplicate or
    subsumed simplices removed.
    """

    complex: SimplicialComplex
    simplex_subset: np.ndarray
    vertex_subsets: np.ndarray
    keys: np.ndarray
    dropped: int


def _exact_keys(points: np.ndarray, which: str) -> np.ndarray:
    keys = np.rint(points * _KEY_SCALE).astype(np.int64)
    if not np.array_equal(keys / _KEY_SCALE, points):
        bad = int(np.flatnonzero(np.any(keys / _KEY_SCALE != points, axis=1))[0])
        raise ValueError(f"{which}: vertex {bad} has weights {points[bad].tolist()} that are not multiples of "
                         f"2**-{KEY_BITS}; only complexes built on the subdivision grid can be merged exactly")
    return keys


class UnionComplex(SimplicialComplex):
    """The merged complex. Point location goes through the subsets' complexes (each on its
    subdivision grid: no search over simplices) and maps the simplex found to the merged one.

    parts: the subset complexes; subsets: their drawings; vertex_maps[i] (m_i,): merged vertex
    of every vertex of part i; part_simplex[i] (S_i,): the merged simplex holding each simplex
    of part i (itself, or the simplex it is a face of).
    """

    def __init__(self, points, simplices, parts, subsets, vertex_maps, part_simplex):
        super().__init__(points, simplices)
        self.parts = list(parts)
        self.subsets = [tuple(int(v) for v in s) for s in subsets]
        self.vertex_maps = list(vertex_maps)
        self.part_simplex = list(part_simplex)

    def locate(self, weights, tol: float = DEFAULT_TOL) -> tuple[np.ndarray, np.ndarray]:
        """As `SimplicialComplex.locate` (simplex index or -1, local coordinates aligned with
        `simplex_array`), located in the first subset whose complex holds the point."""
        w = np.atleast_2d(np.asarray(weights, dtype=np.float64))
        if w.ndim != 2 or w.shape[1] != self.n_d:
            raise ValueError(f"weights must have {self.n_d} columns (one per drawing), got shape {w.shape}")
        n_max = self.simplex_array.shape[1]
        found = np.full(len(w), -1, dtype=np.int64)
        local = np.full((len(w), n_max), np.nan)
        valid = np.all(np.isfinite(w), axis=1) & (w.min(axis=1) >= -tol) \
            & (np.abs(w.sum(axis=1) - 1.0) <= max(tol, 1e-12) * self.n_d)
        if not len(self):
            return found, local
        for s, sub in enumerate(self.subsets):
            part = self.parts[s]
            if not len(part):
                continue
            outside = np.setdiff1d(np.arange(self.n_d), sub)
            rows = np.flatnonzero(valid & (found < 0) & ~np.any(w[:, outside] > tol, axis=1))
            if not len(rows):
                continue
            loc = np.clip(w[rows][:, list(sub)], 0.0, None)
            loc /= loc.sum(axis=1, keepdims=True)
            js, lam = part.locate(loc, tol)
            hit = js >= 0
            if not hit.any():
                continue
            r, j = rows[hit], js[hit]
            merged = self.part_simplex[s][j]
            pv = part.simplex_array[j]
            mv = np.where(pv >= 0, self.vertex_maps[s][np.maximum(pv, 0)], -2)
            match = self.simplex_array[merged][:, :, None] == mv[:, None, :]  # (h, n_max, n_max_part)
            coords = (match * np.nan_to_num(lam[hit])[:, None, :]).sum(axis=2)
            found[r] = merged
            local[r] = coords / coords.sum(axis=1, keepdims=True)
        return found, local


def merge_complexes(complexes: Sequence[SimplicialComplex], subsets: Sequence[Sequence[int]],
                    n_d: int) -> MergedComplex:
    """Merge subset complexes into one complex over n_d drawings.

    complexes[i] lives in the weights of drawings ``subsets[i]`` (column j is drawing
    subsets[i][j]). Vertices are identified by exact keys, duplicate simplices kept once and
    simplices contained in another simplex dropped, so every simplex of the result is maximal.
    """
    if len(complexes) != len(subsets):
        raise ValueError(f"{len(complexes)} complexes for {len(subsets)} subsets")
    key_rows, simp_rows, simp_sizes, simp_subset, vert_subset = [], [], [], [], []
    offset = 0
    for i, (cx, sub) in enumerate(zip(complexes, subsets)):
        sub = [int(s) for s in sub]
        if cx.n_d != len(sub):
            raise ValueError(f"complex {i} has {cx.n_d} weights per vertex but subset {i} names {len(sub)} drawings")
        if min(sub) < 0 or max(sub) >= n_d:
            raise ValueError(f"subset {i} = {tuple(sub)} names a drawing outside 0..{n_d - 1}")
        emb = np.zeros((cx.n_vertices, n_d))
        emb[:, sub] = cx.points
        key_rows.append(_exact_keys(emb, f"complex {i} (subset {tuple(sub)})"))
        vert_subset.append(np.full(cx.n_vertices, i, dtype=np.int64))
        n_max_i = cx.simplex_array.shape[1] if len(cx) else 1
        sa_i = cx.simplex_array if len(cx) else np.zeros((0, n_max_i), dtype=np.int64)
        simp_rows.append(np.where(sa_i >= 0, sa_i + offset, -1))
        simp_sizes.append(cx.sizes if len(cx) else np.zeros(0, dtype=np.int64))
        simp_subset.append(np.full(len(cx), i, dtype=np.int64))
        offset += cx.n_vertices
    keys_all = np.concatenate(key_rows) if key_rows else np.zeros((0, n_d), dtype=np.int64)
    keys, inverse = np.unique(keys_all, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    m = len(keys)
    owner = np.concatenate(vert_subset) if vert_subset else np.zeros(0, dtype=np.int64)
    vertex_subsets = np.zeros((m, len(subsets)), dtype=bool)
    vertex_subsets[inverse, owner] = True
    points = keys / _KEY_SCALE
    counts = [cx.n_vertices for cx in complexes]
    starts = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    vertex_maps = [inverse[starts[i]:starts[i + 1]] for i in range(len(complexes))]

    n_max = max(r.shape[1] for r in simp_rows) if simp_rows else 1
    total = sum(len(r) for r in simp_rows)
    sa = np.full((total, n_max), -1, dtype=np.int64)
    row = 0
    for r in simp_rows:
        sa[row:row + len(r), :r.shape[1]] = np.where(r >= 0, inverse[np.maximum(r, 0)], -1)
        row += len(r)
    sizes = np.concatenate(simp_sizes) if simp_sizes else np.zeros(0, dtype=np.int64)
    origin = np.concatenate(simp_subset) if simp_subset else np.zeros(0, dtype=np.int64)
    big = np.iinfo(np.int64).max  # sort each simplex's vertex ids, padding last
    sa = np.where(sa >= 0, sa, big)
    sa.sort(axis=1)
    sa[sa == big] = -1

    container = _containers(sa, sizes, vertex_subsets.sum(axis=1) >= 2, m)
    keep = container < 0
    new_index = np.cumsum(keep) - 1
    rep = np.where(keep, new_index, new_index[np.maximum(container, 0)])
    simp_starts = np.concatenate([[0], np.cumsum([len(r) for r in simp_rows])]).astype(np.int64)
    part_simplex = [rep[simp_starts[i]:simp_starts[i + 1]] for i in range(len(complexes))]
    kept = np.flatnonzero(keep)
    simplices = [tuple(r[:k]) for r, k in zip(sa[kept].tolist(), sizes[kept].tolist())]
    cx = UnionComplex(points, simplices, complexes, subsets, vertex_maps, part_simplex)
    return MergedComplex(cx, origin[kept], vertex_subsets, keys, int((~keep).sum()))


def _containers(sa: np.ndarray, sizes: np.ndarray, shared_vertex: np.ndarray, m: int) -> np.ndarray:
    """(S,) for every simplex that is a proper face of another one, or a later duplicate, the
    simplex kept in its place (the largest containing one, the first among equals); -1 if kept.

    Within one subset every simplex is maximal, so only simplices made of vertices that
    several subsets have can be redundant; their containment counts come from one sparse
    product of the simplex-vertex incidence matrix.
    """
    S = len(sa)
    container = np.full(S, -1, dtype=np.int64)
    if S == 0:
        return container
    valid = sa >= 0
    rows = np.repeat(np.arange(S), valid.sum(axis=1))
    inc = sparse.csr_matrix((np.ones(len(rows)), (rows, sa[valid])), shape=(S, m))
    cand = np.flatnonzero(np.all(np.where(valid, shared_vertex[np.maximum(sa, 0)], True), axis=1))
    if len(cand) == 0:
        return container
    common = (inc[cand] @ inc.T).tocoo()
    c, t, n = cand[common.row], common.col, np.rint(common.data).astype(np.int64)
    inside = (n == sizes[c]) & (t != c) & ((sizes[t] > sizes[c]) | ((sizes[t] == sizes[c]) & (t < c)))
    c, t = c[inside], t[inside]
    order = np.lexsort((t, -sizes[t], c))  # per c: largest container first, then lowest index
    c, t = c[order], t[order]
    first = np.concatenate([[True], c[1:] != c[:-1]]) if len(c) else np.zeros(0, dtype=bool)
    container[c[first]] = t[first]
    return container


def complex_at_level(fam: Family, level: int) -> SimplicialComplex:
    """The complex of `fam`'s current answers reconstructed at subdivision level `level`.

    Uses the family's last build when it is at that level and up to date; otherwise rebuilds
    the labels at `level` the way `AuthoringState.build` does. (This reaches into
    ``Family._state`` until Family can build at a given level itself.)
    """
    cx = fam.complex
    state = fam._state
    # a refined family's own complex has cut points off every grid: unions merge uniform levels
    if cx is not None and not fam.is_stale and cx.hierarchy is not None and cx.hierarchy.level == level \
            and not state.refined:
        return cx
    if not 1 <= level <= state.max_level:
        raise ValueError(f"level {level} is outside this family's levels 1..{state.max_level}")
    labels = state.extended_labels(level) if state.strategy == "adaptive" else state.labels(level)
    return reconstruct(labels, state.d, level)


# ---------------------------------------------------------------------- shared authoring machinery
class CompositeAuthoring(traitlets.HasTraits):
    """Questions, answers and undo delegated to member families (subsets or parts).

    Question ids are union-wide: member i's question q has id ``offsets[i] + q``. The next
    question comes from the member that is least settled (lowest level, then lowest share of
    settled points, `order="least_settled"`) or from each member in turn ("round_robin").
    """

    version = traitlets.Int(0, help="bumps on every change")
    answers_version = traitlets.Int(0, help="bumps on every answer or undo, here or in a member")
    complex_version = traitlets.Int(0, help="bumps on every build")
    current = WeightsTrait(help="the current configuration (weights)")
    pending = traitlets.Any(None, allow_none=True, help="the next question, or None when done")

    _member_word = "member"

    def _init_authoring(self, families: Sequence, order: str) -> None:
        if order not in ORDERS:
            raise ValueError(f"unknown order {order!r}; choose one of {', '.join(ORDERS)}")
        self.order = order
        self._families = list(families)
        for fam in self._families:  # global question ids and the merge need every point on a uniform grid
            state = getattr(fam, "_state", None)  # a part may itself be a composite
            if state is not None and state.refined:
                state.use_uniform_levels()
                fam._refresh_pending()
        counts = [_n_questions(f) for f in self._families]
        self._offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
        self._history: list[list[tuple[int, int]]] = []
        self._turn = 0
        self._busy = False
        self._progress_cache: dict[int, tuple[int, dict]] = {}
        for i, fam in enumerate(self._families):
            fam.observe(partial(self._on_member_answers, i), names=["answers_version"])

    @property
    def n_questions(self) -> int:
        """Sample points over all members (ids run from 0 to this - 1)."""
        return int(self._offsets[-1])

    # ------------------------------------------------------------------ members (what the widgets select)
    @property
    def member_word(self) -> str:
        """What a member is called here: "subset" or "part"."""
        return self._member_word

    def member_labels(self) -> list[str]:
        """One accessible label per member, e.g. "Subset 2: drawings 2, 3, 4, 5" or "Part: mouth"."""
        raise NotImplementedError

    def check_member(self, s) -> int:
        """s as a member index, or a clear error."""
        if not is_int(s):
            raise ArgumentTypeError(f"a {self._member_word} index must be an int, got {s!r}")
        if not 0 <= int(s) < len(self._families):
            raise ArgumentIndexError(f"{self._member_word} {s} does not exist: there are {len(self._families)} "
                                     f"({self._member_word}s 0..{len(self._families) - 1})")
        return int(s)

    def question_id(self, s: int, local: int) -> int:
        """The composite-wide id of member s's question `local`."""
        s = self.check_member(s)
        local = check_int("local question id", local)
        if not 0 <= local < int(self._offsets[s + 1] - self._offsets[s]):
            raise KeyError(f"{self._member_word} {s} has no question {local}")
        return int(self._offsets[s]) + local

    def member_question(self, qid) -> tuple[int, int]:
        """(member, the member's own question id) of a composite-wide question id."""
        return self._split_id(qid)

    def member_weights(self, s: int, w=None) -> np.ndarray | None:
        """Member s's weights of configuration w (default: `current`), or None if w is not in member s."""
        raise NotImplementedError

    def with_member(self, s: int, local, w=None) -> np.ndarray:
        """The configuration with member s at its weights `local` (the rest from w, default `current`)."""
        raise NotImplementedError

    @traitlets.observe("current")
    def _sync_member_current(self, change) -> None:
        """Every member's `current` follows this one (where the member has it), so a widget on
        a member shows the composite's current point. One way: set the composite's current to
        move the members."""
        for s, fam in enumerate(getattr(self, "_families", ())):
            local = self.member_weights(s, change["new"])
            if local is not None and not np.array_equal(fam.current, local):
                fam.current = local

    def _split_id(self, qid) -> tuple[int, int]:
        qid = check_int("question id", qid)
        if not 0 <= qid < self.n_questions:
            raise KeyError(f"unknown question id {qid}: ids run from 0 to {self.n_questions - 1}")
        s = int(np.searchsorted(self._offsets, qid, side="right") - 1)
        return s, qid - int(self._offsets[s])

    def _wrap(self, s: int, q):
        raise NotImplementedError

    def question(self, qid: int):
        """Any sample point of any member, as a question."""
        s, local = self._split_id(qid)
        return self._wrap(s, self._families[s].question(local))

    def _member_progress(self, s: int) -> dict:
        fam = self._families[s]
        got = self._progress_cache.get(s)
        if got is None or got[0] != fam.answers_version:
            got = (fam.answers_version, fam.progress())
            self._progress_cache[s] = got
        return got[1]

    def _next_member(self) -> int | None:
        open_ = [s for s, f in enumerate(self._families) if f.next_question() is not None]
        if not open_:
            return None
        if self.order == "round_robin":
            M = len(self._families)
            return min(open_, key=lambda s: (s - self._turn) % M)
        return min(open_, key=lambda s: (self._member_progress(s)["level"], self._member_progress(s)["settled"], s))

    def _refresh_pending(self) -> None:
        s = self._next_member()
        self.pending = None if s is None else self._wrap(s, self._families[s].next_question())

    def next_question(self):
        """The question to ask next (it names its member), or None when every member is done."""
        return self.pending

    def upcoming(self, k: int = 4) -> list:
        """About the next k questions: the pending one, then the members' next ones in turn."""
        check_drawing_budget("upcoming()", check_int("k", k, minimum=0), self.template.n_points)
        if self.pending is None:
            return []
        first = self._member_of(self.pending)
        M = len(self._families)
        lists = {s: self._families[s].upcoming(k) for s in range(M)}
        out, depth = [], 0
        while len(out) < k and any(depth < len(v) for v in lists.values()):
            for s in [(first + j) % M for j in range(M)]:
                if depth < len(lists[s]) and len(out) < k:
                    out.append(self._wrap(s, lists[s][depth]))
            depth += 1
        return out

    def _member_of(self, q) -> int:
        return self._split_id(q.id)[0]

    def _answer_member(self, s: int, local: int, legal: bool) -> list[tuple[int, int]]:
        self._families[s].answer(local, legal)
        return [(s, local)]

    def answer(self, qid: int, legal: bool) -> None:
        """Classify question `qid` (a union-wide id, as in `question.id`)."""
        legal = check_bool_label("legal", legal)
        s, local = self._split_id(qid)
        self._busy = True
        try:
            touched = self._answer_member(s, local, legal)
        finally:
            self._busy = False
        self._history.append(touched)
        self._turn = (s + 1) % len(self._families)
        self._answers_changed()

    def undo(self) -> tuple[int, bool] | None:
        """Take back the last answer given here (and the copies it made); None if there is none."""
        if not self._history:
            return None
        group = self._history[-1]
        for s, local in group:
            last = self._families[s].answers
            if not last or last[-1][0] != local:
                raise RuntimeError(
                    f"{self._member_word} {s} was answered directly after the last answer given here; "
                    f"undo that first on the {self._member_word} itself (families[{s}].undo())")
        self._history.pop()
        first = None
        self._busy = True
        try:
            for s, local in reversed(group):
                got = self._families[s].undo()
                first = (int(self._offsets[s]) + local, got[1])
        finally:
            self._busy = False
        self._answers_changed()
        return first

    @property
    def answers(self) -> list[tuple[int, bool]]:
        """(union-wide id, legal) of every member's answers, member by member."""
        return [(int(self._offsets[s]) + pid, legal) for s, f in enumerate(self._families) for pid, legal in f.answers]

    def _on_member_answers(self, s: int, change) -> None:
        if not self._busy:  # answered directly on the member (e.g. a carousel over one subset)
            self._answers_changed()

    def _answers_changed(self) -> None:
        self._refresh_pending()
        with self.hold_trait_notifications():
            self.answers_version += 1
            self.version += 1

    def _oracle_for(self, s: int, oracle):
        if oracle is None:
            oracle = getattr(self._families[s], "oracle", None) or getattr(self, "oracle", None)
        elif isinstance(oracle, (list, tuple)):
            oracle = oracle[s]
        if oracle is None:
            raise ValueError(f"classify_with() needs an oracle (a function Drawing -> bool) for "
                             f"{self._member_word} {s}")
        return oracle

    def classify_with(self, oracle=None, budget: int = 200,
                      on_progress: Callable[[int, int], None] | None = None) -> int:
        """Answer up to `budget` more questions with an oracle; returns how many were asked.

        oracle: a function Drawing -> bool, a list of them (one per member), or None for each
        member's own oracle.
        """
        budget = check_int("budget", budget, minimum=0)
        asked = 0
        while asked < budget and self.pending is not None:
            q = self.pending
            got = self._oracle_for(self._member_of(q), oracle)(self._oracle_drawing(q))
            self.answer(q.id, check_bool_label(f"the oracle's answer to question {q.id}", got))
            asked += 1
            if on_progress is not None:
                on_progress(asked, budget)
        return asked

    def _oracle_drawing(self, q) -> Drawing:
        return q.drawing

    def progress(self) -> dict:
        """answered, done, level (the lowest over members) and every member's own progress."""
        members = [self._member_progress(s) for s in range(len(self._families))]
        return {
            "answered": int(sum(p["answered"] for p in members)),
            "level": int(min(p["level"] for p in members)),
            "settled": float(np.mean([p["settled"] for p in members])),
            "done": bool(all(p.get("done", False) for p in members)),
            "members": members,
        }


def _n_questions(fam) -> int:
    n = getattr(fam, "n_questions", None)
    if n is not None:
        return int(n)
    ids, _, _ = fam.sample_points(fam.max_level)  # the finest grid holds every sample point
    return int(ids.max()) + 1


# ---------------------------------------------------------------------- the union family
class UnionFamily(CompositePersistence, CompositeAuthoring):
    """A family of n registered drawings authored as subsets of 2..6 drawings.

    Parameters
    ----------
    drawings : n registered drawings (any n >= 2; more than six is the point).
    subsets : index tuples (2..6 distinct drawings each); every drawing must be in one.
        Default: `grouping.propose_subsets(drawings, max_size=max_size)`.
    rendering, strategy, seed, oracle : as for `Family` (every subset gets them).
    max_level : deepest level of every subset, the same for all so that they can be built at
        one level (default: `default_union_level`).
    names : names of the n drawings.
    order : "least_settled" (default) or "round_robin": which subset asks next.
    share_answers : answer a question on a face shared by several subsets in all of them.
    max_size : largest proposed subset when `subsets` is None.

    Attributes: subsets (sorted tuples), families (one Family per subset), complex (the merged
    SimplicialComplex after `build()`), merged (`MergedComplex`), space (its ImageSpace), level
    (the subdivision level of the last build).
    """

    _member_word = "subset"
    _format = UNION_FORMAT

    def _payload(self):
        return union_payload(self)

    @classmethod
    def load(cls, path, oracle=None, read_only: bool = False) -> "UnionFamily":
        """Read a union saved with `save` and replay its journal (as `Family.load`): same answers in every
        subset, same history for undo, same next question."""
        return load_composite(cls, path, read_only, partial(build_union, cls, oracle))

    def __init__(self, drawings: Sequence[Drawing], subsets=None, rendering="linear", strategy: str = "adaptive",
                 seed: int = 0, oracle: Callable[[Drawing], bool] | None = None, max_level: int | None = None,
                 names: Sequence[str] | None = None, order: str = "least_settled", share_answers: bool = True,
                 max_size: int = 4, **kwargs):
        if kwargs:
            raise TypeError(f"UnionFamily() got unexpected keyword argument(s) {', '.join(sorted(kwargs))}; accepted: "
                            "subsets, rendering, strategy, seed, oracle, max_level, names, order, share_answers, "
                            "max_size")
        super().__init__()
        drawings = list(drawings)
        if len(drawings) < 2:
            raise ValueError(f"a family needs at least 2 example drawings, got {len(drawings)}")
        for i, d in enumerate(drawings):
            if not isinstance(d, Drawing):
                raise TypeError(f"drawing {i} is a {type(d).__name__}, not a sfwidgets.Drawing")
        self._points = stack_points(drawings)
        self.drawings = drawings
        self.template = drawings[0]
        self.names = list(names) if names is not None else [f"drawing {i + 1}" for i in range(len(drawings))]
        if len(self.names) != len(drawings):
            raise ValueError(f"names has {len(self.names)} entries for {len(drawings)} drawings")
        if subsets is None:
            from .grouping import propose_subsets

            subsets = propose_subsets(drawings, max_size=max_size)
        self.subsets = _check_subsets(subsets, len(drawings))
        self.rendering = rendering_map(rendering, self.template)
        self.example_params = self.rendering.params_batch(self._points)
        self.oracle = oracle
        self.share_answers = check_bool_label("share_answers", share_answers)
        if max_level is None:
            max_level = default_union_level(self.subsets, strategy)
        families = [Family([drawings[i] for i in s], rendering=rendering, strategy=strategy, seed=seed,
                           oracle=oracle, max_level=max_level, names=[self.names[i] for i in s])
                    for s in self.subsets]
        self._check_branches(families)
        self._init_authoring(families, order)
        self.complex: SimplicialComplex | None = None
        self.merged: MergedComplex | None = None
        self.space = None
        self.level: int | None = None
        self._built_answers_version = -1
        self._shared = self._shared_points() if self.share_answers else {}
        self.current = np.eye(self.n_d)[0]
        self._refresh_pending()

    # ------------------------------------------------------------------ basic facts
    @property
    def families(self) -> list[Family]:
        """One Family per subset, in the order of ``subsets``."""
        return self._families

    @property
    def n_d(self) -> int:
        """Number of example drawings of the whole union (weights are this long)."""
        return len(self.drawings)

    @property
    def example_points(self) -> np.ndarray:
        """(n, N, 2) points of the n example drawings."""
        return self._points

    @property
    def max_level(self) -> int:
        """Deepest subdivision level of every subset (the same for all)."""
        return self._families[0].max_level

    def __repr__(self) -> str:
        cx = "not built" if self.complex is None else repr(self.complex)
        return (f"UnionFamily({self.n_d} drawings in {len(self.subsets)} subsets {self.subsets}; "
                f"{len(self.answers)} answers; complex {cx})")

    @traitlets.validate("current")
    def _validate_current(self, proposal):
        try:
            w = check_weights("current", proposal["value"], self.n_d, normalise=True)
        except ValueError as exc:
            raise traitlets.TraitError(str(exc)) from None
        w.setflags(write=False)
        return w

    @traitlets.observe("current")
    def _on_current(self, change):
        self.version += 1

    def _check_branches(self, families: list[Family]) -> None:
        """Nonlinear maps unwrap angles per family: each subset must blend on the union's branch."""
        if self.rendering.linear:
            return
        for s, fam in zip(self.subsets, families):
            mine = self.example_params[list(s)]
            if not np.allclose(mine - mine[0], fam.example_params - fam.example_params[0], atol=1e-9, rtol=0):
                raise ValueError(
                    f"subset {s}: its {self.rendering.name} parameters (turning angles) unwrap onto a different "
                    "branch than the union's, so its blends would not be the union's blends; use rendering='linear' "
                    "or order the drawings so that every subset's angles stay within pi of drawing 0's")

    def embed(self, s: int, local) -> np.ndarray:
        """Weights of subset s ((k,) or (r, k)) as weights over all n drawings."""
        local = np.asarray(local, dtype=np.float64)
        out = np.zeros(local.shape[:-1] + (self.n_d,))
        out[..., list(self.subsets[s])] = local
        return out

    def member_labels(self) -> list[str]:
        """A label per subset for the widgets' subset selector ("Subset 1: drawings 0, 1, 2")."""
        return [f"Subset {s + 1}: drawings {', '.join(str(d) for d in sub)}" for s, sub in enumerate(self.subsets)]

    def member_weights(self, s: int, w=None) -> np.ndarray | None:
        """Subset s's own weights of w (default `current`): w restricted to the subset's drawings
        when they carry all of w's weight, else None (w is not a drawing of that subset)."""
        s = self.check_member(s)
        w = self.current if w is None else check_weights("w", w, self.n_d)
        sub = list(self.subsets[s])
        local = np.asarray(w, dtype=np.float64)[sub]
        if local.sum() < 1.0 - 1e-9:
            return None
        return local / local.sum()

    def with_member(self, s: int, local, w=None) -> np.ndarray:
        """Subset s's weights `local` as weights over all n drawings (w is not needed: the
        drawing is the subset's)."""
        s = self.check_member(s)
        return self.embed(s, check_weights(f"weights of subset {s}", local, len(self.subsets[s])))

    def subsets_of(self, w) -> list[int]:
        """The subsets whose drawings carry all of w's weight."""
        w = check_weights("w", w, self.n_d)
        support = set(np.flatnonzero(w > 1e-12).tolist())
        return [i for i, s in enumerate(self.subsets) if support <= set(s)]

    # ------------------------------------------------------------------ questions
    def _wrap(self, s: int, q) -> UnionQuestion:
        w = self.embed(s, q.weights)
        return UnionQuestion(id=int(self._offsets[s]) + int(q.id), weights=w, drawing=self.render(w),
                             level=int(q.level), subset=s, subset_id=int(q.id), subset_weights=q.weights)

    def _shared_points(self) -> dict:
        """For every subset, {exact key of the embedded weights: id} of its points on a face
        that another subset also has."""
        out = {}
        for s, sub in enumerate(self.subsets):
            others = [set(t) for t in self.subsets if t != sub]
            fam = self._families[s]
            ids, W, _ = fam.sample_points(fam.max_level)
            support = W > 0
            on_shared = np.zeros(len(ids), dtype=bool)
            for t in others:
                cols = np.array([j for j, d in enumerate(sub) if d in t], dtype=np.int64)
                if len(cols) < 2:
                    continue
                outside = np.setdiff1d(np.arange(len(sub)), cols)
                on_shared |= ~support[:, outside].any(axis=1)
            keep = on_shared & (support.sum(axis=1) >= 2)
            keys = _exact_keys(self.embed(s, W[keep]), f"subset {sub}")
            out[s] = {k.tobytes(): int(i) for k, i in zip(keys, ids[keep])}
        return out

    def _answer_member(self, s: int, local: int, legal: bool) -> list[tuple[int, int]]:
        fam = self._families[s]
        fam.answer(local, legal)
        touched = [(s, local)]
        if not self.share_answers:
            return touched
        w = self.embed(s, fam.question(local).weights)
        key = _exact_keys(w[None], f"subset {self.subsets[s]}")[0].tobytes()
        if key not in self._shared.get(s, {}):
            return touched
        for t in range(len(self.subsets)):
            if t == s:
                continue
            tid = self._shared[t].get(key)
            if tid is None:
                continue
            if dict(self._families[t].answers).get(tid) != legal:
                self._families[t].answer(tid, legal)
                touched.append((t, tid))
        return touched

    # ------------------------------------------------------------------ rendering
    def render(self, weights) -> Drawing:
        """The drawing at n weights (styles of drawing 0)."""
        w = np.asarray(weights, dtype=np.float64)
        if w.shape != (self.n_d,):
            raise ValueError(f"render() needs {self.n_d} weights, got shape {w.shape}")
        return self.template.with_points(self.rendering.blend(w, self.example_params))

    def render_batch(self, weights) -> np.ndarray:
        """(k, N, 2) points of the drawings at k weight vectors (k, n)."""
        w = np.atleast_2d(np.asarray(weights, dtype=np.float64))
        if w.ndim != 2 or w.shape[1] != self.n_d:
            raise ValueError(f"render_batch() needs weights of shape (k, {self.n_d}), got {w.shape}")
        return self.rendering.blend(w, self.example_params)

    def render_drawings(self, weights) -> list[Drawing]:
        """The drawings at k weight vectors of the union."""
        return [self.template.with_points(p) for p in self.render_batch(weights)]

    # ------------------------------------------------------------------ the complex
    def build(self) -> SimplicialComplex:
        """Build every subset, lift them to one level, merge (see the module docstring)."""
        from ..ops.imagespace import ImageSpace

        for fam in self._families:
            fam.build()
        level = max(fam.max_level if fam._state.refined else fam.complex.hierarchy.level for fam in self._families)
        parts = [complex_at_level(fam, level) for fam in self._families]
        merged = merge_complexes(parts, self.subsets, self.n_d)
        self.merged = merged
        self.complex = merged.complex
        self.level = level
        self.space = ImageSpace(merged.complex, self.rendering, self.example_params)
        self._built_answers_version = self.answers_version
        cx = merged.complex
        if len(cx) and not bool(cx.contains(self.current[None])[0]):
            nearest = int(np.argmin(np.linalg.norm(cx.points - self.current, axis=1)))
            self.current = cx.points[nearest]
        with self.hold_trait_notifications():
            self.complex_version += 1
            self.version += 1
        return cx

    @property
    def is_stale(self) -> bool:
        """True when answers were given after the last build."""
        return self._built_answers_version != self.answers_version

    def _require_complex(self) -> SimplicialComplex:
        if self.complex is None:
            self.build()
        if len(self.complex) == 0:
            raise ValueError("the union complex is empty")
        return self.complex

    def contains(self, W, tol: float = DEFAULT_TOL) -> np.ndarray:
        """(k,) bool: are the weight rows (k, n) inside the union complex (up to tol)."""
        return self._require_complex().contains(np.atleast_2d(np.asarray(W, dtype=np.float64)), tol)

    def scores(self, oracle=None, n: int = 4000, seed: int = 0, batch: Callable | None = None) -> Scores:
        """Agreement and balanced accuracy against the oracle on the same random weights: uniform
        in the subsets' simplices (n split evenly), the only places the union covers."""
        n, seed = check_int("n", n, minimum=1), check_seed("seed", seed)
        cx = self._require_complex()
        rng = np.random.default_rng(seed)
        per = max(1, n // len(self.subsets))
        W = np.concatenate([self.embed(s, rng.dirichlet(np.ones(len(sub)), size=per))
                            for s, sub in enumerate(self.subsets)])
        return score_labels(cx.contains(W), oracle_labels(self, W, oracle, batch))

    def agreement(self, oracle=None, n: int = 4000, seed: int = 0, batch: Callable | None = None) -> float:
        """Share of the random weights of `scores` where the complex and the oracle agree."""
        return self.scores(oracle, n=n, seed=seed, batch=batch).agreement

    def balanced_accuracy(self, oracle=None, n: int = 4000, seed: int = 0, batch: Callable | None = None) -> float:
        """Mean of the legal and the illegal recall on the random weights of `scores`."""
        return self.scores(oracle, n=n, seed=seed, batch=batch).balanced_accuracy

    # ------------------------------------------------------------------ operations
    def sample(self, k: int, seed: int = 0, density: float = 1.0, near=None, spread: float = 0.1) -> np.ndarray:
        """(k, n) random weights inside the union (volume x density^(vertices-1) per simplex)."""
        from ..ops.sampling import sample

        k, seed = check_int("k", k, minimum=0, maximum=MAX_SAMPLES), check_seed("seed", seed, allow_none=True)
        cx = self._require_complex()
        return sample(cx, k, np.random.default_rng(seed), density=density, near=near, spread=spread)

    def sample_drawings(self, k: int, **kwargs) -> list[Drawing]:
        """``k`` drawings at weights from `sample` (the same keywords)."""
        check_drawing_budget("sample_drawings()", check_int("k", k, minimum=0), self.template.n_points)
        return self.render_drawings(self.sample(k, **kwargs))

    def morph(self, w_from, w_to, steps: int = 50, shorten: bool = True) -> np.ndarray:
        """(steps, n) weights from w_from to w_to inside the union (across subsets through shared vertices)."""
        return self.morph_result(w_from, w_to, steps=steps, shorten=shorten).weights

    def morph_result(self, w_from, w_to, steps: int = 50, shorten: bool = True):
        """Like `morph` but returns the full result (weights, the simplices passed, lengths); needs `build()` first."""
        from ..ops.morphing import morph

        a, b = check_weights("w_from", w_from, self.n_d), check_weights("w_to", w_to, self.n_d)
        self._require_complex()
        return morph(self.space, a, b, steps=steps, shorten=shorten)

    def morph_drawings(self, w_from, w_to, steps: int = 50, **kwargs) -> list[Drawing]:
        """The drawings along `morph`."""
        steps = check_int("steps", steps, minimum=2, maximum=MAX_MORPH_STEPS)
        check_drawing_budget("morph_drawings()", steps, self.template.n_points)
        return self.render_drawings(self.morph(w_from, w_to, steps=steps, **kwargs))

    def project(self, drawing, method: str = "subsets") -> Projection:
        """The closest drawing of the union to `drawing` (L2 in image space).

        method "subsets" (default): the best of the projections into every subset's complex,
        each by branch and bound over its subdivision hierarchy (exact: the union is the union
        of those complexes); "brute": every simplex of the merged complex.
        """
        from ..ops.projection import project

        self._require_complex()
        if method not in ("subsets", "brute"):
            raise ValueError(f"method must be 'subsets' or 'brute', got {method!r}")
        pts = _target_points(drawing, self.template, "project()")
        if method == "brute" or not self.rendering.linear:
            w = np.asarray(project(self.space, pts, method="brute").weights)
        else:
            best = None
            for s, space in enumerate(self._subset_spaces()):
                if space is None:  # a subset whose complex is empty
                    continue
                res = project(space, pts)
                if best is None or res.distance < best[0]:
                    best = (res.distance, self.embed(s, res.weights))
            w = best[1]
        d = self.render(w)
        return Projection(weights=w, drawing=d, distance=float(np.linalg.norm(d.points - pts)))

    def _subset_spaces(self) -> list:
        from ..ops.imagespace import ImageSpace

        if getattr(self, "_spaces_version", None) != self.complex_version:
            self._spaces = [ImageSpace(part, fam.rendering, fam.example_params) if len(part) else None
                            for part, fam in zip(self.complex.parts, self._families)]
            self._spaces_version = self.complex_version
        return self._spaces

    def tug(self, w, point_index, target_xy, **kwargs) -> np.ndarray:
        """Weights inside the union after dragging point(s) `point_index` toward `target_xy`."""
        return self.tug_result(w, point_index, target_xy, **kwargs).weights

    def tug_result(self, w, point_index, target_xy, **kwargs):
        """Like `tug` but returns the full result (weights, simplex, blocked, ...); needs `build()` first."""
        from ..ops.tugging import tug

        w = check_weights("w", w, self.n_d)
        self._require_complex()
        return tug(self.space, w, point_index, target_xy, **kwargs)


def default_union_level(subsets, strategy: str = "adaptive") -> int:
    """The deepest level of every subset of a union: at most each subset's own default, and
    low enough that all subsets together have no more leaves than the largest one alone would
    at its default (the union's operations search all of them)."""
    dims = [len(s) - 1 for s in subsets]
    defaults = [default_uniform_level(d + 1, strategy) for d in dims]
    budget = max(2 ** (lv * d) for lv, d in zip(defaults, dims))
    level = min(defaults)
    while level > 1 and sum(2 ** (level * d) for d in dims) > budget:
        level -= 1
    return level


def _target_points(drawing, template: Drawing, what: str) -> np.ndarray:
    if isinstance(drawing, Drawing):
        if not drawing.same_topology(template):
            raise ValueError(f"{what}: the drawing has point counts {drawing.counts} (closed {drawing.closed}) but the "
                             f"family's drawings have {template.counts} (closed {template.closed}); register it first")
        return drawing.points
    pts = check_coordinates(f"{what}: the points", np.asarray(drawing, dtype=np.float64).reshape(-1, 2))
    if len(pts) != template.n_points:
        raise ValueError(f"{what}: expected {template.n_points} points, got {len(pts)}")
    return pts


def _check_subsets(subsets, n: int) -> list[tuple[int, ...]]:
    out = []
    for i, s in enumerate(subsets):
        try:
            t = tuple(int(v) for v in s)
        except (TypeError, ValueError):
            raise TypeError(f"subset {i} must be a tuple of drawing indices, got {s!r}") from None
        if not 2 <= len(t) <= 6:
            raise ValueError(f"subset {i} = {t} has {len(t)} drawings; a subset needs 2 to 6")
        if len(set(t)) != len(t):
            raise ValueError(f"subset {i} = {t} names a drawing twice")
        if min(t) < 0 or max(t) >= n:
            raise ValueError(f"subset {i} = {t} names a drawing outside 0..{n - 1}")
        out.append(tuple(sorted(t)))  # increasing order: shared faces are triangulated alike
    if not out:
        raise ValueError("a union needs at least one subset")
    for i, a in enumerate(out):
        for j, b in enumerate(out):
            if i != j and set(a) <= set(b) and (len(a) < len(b) or i > j):
                raise ValueError(f"subset {i} = {a} lies inside subset {j} = {b}; drop it")
    missing = sorted(set(range(n)) - {v for s in out for v in s})
    if missing:
        raise ValueError(f"drawings {missing} are in no subset; every drawing must be in at least one")
    return out
