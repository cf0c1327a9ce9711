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

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial

import numpy as np

from ..authoring.questions import default_uniform_level
from ..checks import WEIGHT_TOL, ArgumentTypeError, check_bool_label, check_weights, is_int
from ..complex import SimplicialComplex
from ..family import Family, Projection
from ..family_base import check_example_drawings, check_kwargs, check_oracle, target_points
from ..geometry.drawing import Drawing
from ..geometry.rendering import rendering_map
from ..persistence import check_names
from .authoring import ORDERS
from .formats import build_union, union_payload
from .merge import MergedComplex, UnionComplex, exact_keys, merge_complexes
from .persist import UNION_FORMAT, CompositePersistence, load_composite

__all__ = [
    "UnionFamily",
    "UnionQuestion",
    "UnionComplex",
    "MergedComplex",
    "merge_complexes",
    "complex_at_level",
    "ORDERS",
]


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

    def _repr_png_(self) -> bytes:
        return self.drawing._repr_png_()


def complex_at_level(fam: Family, level: int) -> SimplicialComplex:
    """The complex of `fam`'s current answers reconstructed at subdivision level `level`
    (`Family.complex_at_level`): its last build when that is at `level` and up to date."""
    return fam.complex_at_level(level)


# ---------------------------------------------------------------------- the union family
class UnionFamily(CompositePersistence):
    """A family of n registered drawings authored as subsets of 2..6 drawings.

    Parameters
    ----------
    drawings : n registered drawings (any n >= 2; more than six is the point).
    subsets : index tuples (2..6 distinct drawings each); every drawing must be in one.
        Default: `grouping.propose_subsets(drawings, max_size=max_size)`.
    rendering, strategy, seed, oracle, surrogate : as for `Family` (every subset gets them).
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
    _empty_message = "the union complex is empty"

    def _payload(self):
        return union_payload(self)

    @classmethod
    def load(cls, path, oracle=None, read_only: bool = False) -> UnionFamily:
        """Read a union saved with `save` and replay its journal (as `Family.load`): same answers in every
        subset, same history for undo, same next question."""
        return load_composite(cls, path, read_only, partial(build_union, cls, oracle))

    def __init__(
        self,
        drawings: Sequence[Drawing],
        subsets=None,
        rendering="linear",
        strategy: str = "adaptive",
        seed: int = 0,
        oracle: Callable[[Drawing], bool] | None = None,
        max_level: int | None = None,
        names: Sequence[str] | None = None,
        order: str = "least_settled",
        share_answers: bool = True,
        max_size: int = 4,
        surrogate: str = "simplex",
        **kwargs,
    ):
        check_kwargs(
            "UnionFamily",
            kwargs,
            "subsets, rendering, strategy, seed, oracle, max_level, names, order, share_answers, max_size, surrogate",
        )
        super().__init__()
        drawings, self._points = check_example_drawings(drawings)
        self.drawings = drawings
        self.template = drawings[0]
        self.names = (
            check_names(names, len(drawings))
            if names is not None
            else [f"drawing {i + 1}" for i in range(len(drawings))]
        )
        if subsets is None:
            from .grouping import propose_subsets

            subsets = propose_subsets(drawings, max_size=max_size)
        self.subsets = _check_subsets(subsets, len(drawings))
        self.rendering = rendering_map(rendering, self.template)
        self.example_params = self.rendering.params_batch(self._points)
        self.oracle = check_oracle(oracle)
        self.share_answers = check_bool_label("share_answers", share_answers)
        if max_level is None:
            max_level = default_union_level(self.subsets, strategy)
        families = [
            Family(
                [drawings[i] for i in s],
                rendering=rendering,
                strategy=strategy,
                seed=seed,
                oracle=oracle,
                max_level=max_level,
                names=[self.names[i] for i in s],
                surrogate=surrogate,
            )
            for s in self.subsets
        ]
        self._check_branches(families)
        self._init_authoring(families, order)
        self.complex: SimplicialComplex | None = None
        self.merged: MergedComplex | None = None
        self.space = None
        self.level: int | None = None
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
        return (
            f"UnionFamily({self.n_d} drawings in {len(self.subsets)} subsets {self.subsets}; "
            f"{len(self.answers)} answers; complex {cx})"
        )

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
                    "or order the drawings so that every subset's angles stay within pi of drawing 0's"
                )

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
        if local.sum() < 1.0 - WEIGHT_TOL:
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
        return UnionQuestion(
            id=int(self._offsets[s]) + int(q.id),
            weights=w,
            drawing=self.render(w),
            level=int(q.level),
            subset=s,
            subset_id=int(q.id),
            subset_weights=q.weights,
        )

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
            keys = exact_keys(self.embed(s, W[keep]), f"subset {sub}")
            out[s] = {k.tobytes(): int(i) for k, i in zip(keys, ids[keep])}
        return out

    def _answer_member(self, s: int, local: int, legal: bool) -> list[tuple[int, int]]:
        fam = self._families[s]
        fam.answer(local, legal)
        touched = [(s, local)]
        if not self.share_answers:
            return touched
        w = self.embed(s, fam.question(local).weights)
        key = exact_keys(w[None], f"subset {self.subsets[s]}")[0].tobytes()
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

    # ------------------------------------------------------------------ the complex
    def build(self) -> SimplicialComplex:
        """Build every subset, lift them to one level, merge (see the module docstring)."""
        from ..ops.imagespace import ImageSpace

        for fam in self._families:
            fam.build()
        level = max(fam.max_level if fam.refined else fam.complex.hierarchy.level for fam in self._families)
        parts = [complex_at_level(fam, level) for fam in self._families]
        merged = merge_complexes(parts, self.subsets, self.n_d)
        self.merged = merged
        self.complex = merged.complex
        self.level = level
        self.space = ImageSpace(merged.complex, self.rendering, self.example_params)
        self._finish_build(merged.complex)
        return merged.complex

    def _leaf_level(self) -> int:
        if self.level is None:
            raise RuntimeError("the union has no complex yet: build() merges the subsets' complexes first")
        return self.level

    def _score_weights(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """Uniform in the subsets' simplices (n split evenly), the only places the union covers."""
        per = max(1, n // len(self.subsets))
        return np.concatenate(
            [self.embed(s, rng.dirichlet(np.ones(len(sub)), size=per)) for s, sub in enumerate(self.subsets)]
        )

    # ------------------------------------------------------------------ operations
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
        pts = target_points(drawing, self.template, "project()")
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
            assert best is not None  # the union is not empty (_require_complex): some subset's complex is not
            w = best[1]
        d = self.render(w)
        return Projection(weights=w, drawing=d, distance=float(np.linalg.norm(d.points - pts)))

    def _subset_spaces(self) -> list:
        from ..ops.imagespace import ImageSpace

        if getattr(self, "_spaces_version", None) != self.complex_version:
            cx = self.complex
            if not isinstance(cx, UnionComplex):
                raise RuntimeError("the union has no merged complex yet: build() first")
            self._spaces = [
                ImageSpace(part, fam.rendering, fam.example_params) if len(part) else None
                for part, fam in zip(cx.parts, self._families)
            ]
            self._spaces_version = self.complex_version
        return self._spaces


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


def _check_subsets(subsets, n: int) -> list[tuple[int, ...]]:
    out = []
    for i, s in enumerate(subsets):
        try:
            t = tuple(s)
        except TypeError:
            t = None
        if t is None or not all(is_int(v) for v in t):
            raise ArgumentTypeError(f"subset {i} must be a tuple of drawing indices (ints), got {s!r}")
        t = tuple(int(v) for v in t)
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
