"""FamilyBase: what every family is, written once for `Family`, `UnionFamily` and `ProductFamily`.

The traits the widgets observe, the check of a weight vector (a *configuration*: n_d convex
weights, or for a product one convex vector per part, concatenated), rendering, snapping the
current drawing onto the complex after a build, the scores against an oracle and the
operations' wrappers (sampling, morphing, tugging, the morph's SVG forms) live here, so the
same call means the same thing, and refuses the same bad argument with the same error, on
every family. A family adds its own complex(es) and what differs: `_blend` (weights -> points),
`build`, `project`, and for a product the per-part versions of the hooks below.

The widgets ask the model rather than its type: `ready`, `outside_parts`, `nearest_inside`,
`tug_factors`, `example_configurations`, `example_labels`, `convex_configuration`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import traitlets

from .checks import (
    MAX_MORPH_STEPS,
    MAX_SAMPLES,
    ArgumentError,
    check_coordinates,
    check_drawing_budget,
    check_float,
    check_int,
    check_seed,
    check_weights,
)
from .complex import DEFAULT_TOL, SimplicialComplex
from .geometry.drawing import Drawing, stack_points
from .ops.morphing import morph
from .ops.sampling import sample
from .ops.tugging import tug
from .scores import Scores, oracle_labels, score_labels

__all__ = [
    "FamilyBase",
    "TugFactor",
    "WeightsTrait",
    "check_example_drawings",
    "check_oracle",
    "check_kwargs",
    "nearest_vertex",
    "target_points",
    "DEFAULT_DENSITY_SCALE",
]

#: `sample(density=None)` means rho = DEFAULT_DENSITY_SCALE / h, h = 2^-level the leaf size of
#: the complex's subdivision: a top-dimensional leaf outweighs an edge or an isolated point by
#: about a thousand to one (density=1.0 is the paper's unscaled formula)
DEFAULT_DENSITY_SCALE = 1000.0


class WeightsTrait(traitlets.Any):
    """The `current` trait of the families: any value goes to the validator, None included
    (a plain `Any` lets None through without calling it)."""

    allow_none = False


@dataclass(frozen=True)
class TugFactor:
    """One complex a drawing is tugged in: its ImageSpace, where its weights start in the
    configuration, and (for a product's part) the whole-drawing point of each of its points
    (None: its points are the whole drawing's)."""

    space: object
    offset: int
    whole_of: np.ndarray | None


def check_kwargs(what: str, kwargs: dict, accepted: str) -> None:
    """TypeError for keyword arguments a constructor does not take (naming the accepted ones)."""
    if kwargs:
        raise TypeError(
            f"{what}() got unexpected keyword argument(s) {', '.join(sorted(kwargs))}; accepted: {accepted}"
        )


def check_example_drawings(drawings) -> tuple[list[Drawing], np.ndarray]:
    """The example drawings of a family (at least 2 registered Drawings) and their (n, N, 2) points."""
    drawings = list(drawings)
    if len(drawings) < 2:
        raise ValueError(f"a family needs at least 2 example drawings, got {len(drawings)}")
    for i, d in enumerate(drawings):
        if not isinstance(d, Drawing):
            raise TypeError(f"drawing {i} is a {type(d).__name__}, not a sfwidgets.Drawing")
    return drawings, stack_points(drawings)  # raises naming the drawing that is not registered


def check_oracle(oracle):
    """An oracle: None or a function Drawing -> bool."""
    if oracle is not None and not callable(oracle):
        raise TypeError(f"oracle must be a function Drawing -> bool, got {oracle!r}")
    return oracle


def target_points(drawing, template: Drawing, what: str) -> np.ndarray:
    """(N, 2) points of a target: a Drawing of `template`'s topology, or N finite (x, y) points."""
    if isinstance(drawing, Drawing):
        if not drawing.same_topology(template):
            raise ValueError(
                f"{what}: the drawing has point counts {drawing.counts} (closed {drawing.closed}) but the "
                f"family's drawings have {template.counts} (closed {template.closed}); register it first"
            )
        return drawing.points
    pts = check_coordinates(f"{what}: the points", np.asarray(drawing, dtype=np.float64).reshape(-1, 2))
    if len(pts) != template.n_points:
        raise ValueError(f"{what}: expected {template.n_points} points, got {len(pts)}")
    return pts


def nearest_vertex(cx: SimplicialComplex, w: np.ndarray) -> np.ndarray:
    """w if the complex holds it (or is empty), else the complex's vertex nearest to w."""
    if len(cx) and not bool(cx.contains(w[None])[0]):
        return cx.points[int(np.argmin(np.linalg.norm(cx.points - w, axis=1)))]
    return w


class FamilyBase(traitlets.HasTraits):
    """The part every family shares. A subclass sets ``template`` (the whole drawing's topology
    and styles), ``complex``/``space`` (one complex and its ImageSpace) and implements `_blend`,
    `build` and `project`; a product overrides the per-part hooks instead."""

    version = traitlets.Int(0, help="bumps on every change of the family")
    answers_version = traitlets.Int(0, help="bumps on every answer or undo")
    complex_version = traitlets.Int(0, help="bumps on every build")
    current = WeightsTrait(help="weights of the current drawing (a configuration)")
    pending = traitlets.Any(None, allow_none=True, help="the next question, or None when done")

    #: the one complex (None before a build, and for a product, whose parts have their own) and its ImageSpace
    complex: SimplicialComplex | None = None
    space: Any = None
    # what every subclass sets in its constructor
    template: Drawing
    names: list[str]
    rendering: Any
    example_params: np.ndarray
    oracle: Callable[[Drawing], bool] | None = None
    _built_answers_version = -1
    _empty_message = "the complex is empty: every sample point is illegal"
    #: what a configuration is called in messages
    weights_word = "weights"

    # ------------------------------------------------------------------ configurations
    @property
    def n_weights(self) -> int:
        """Length of a configuration (a weight vector): n_d for a family, the parts' sum for a product."""
        return int(self.n_d)  # type: ignore[attr-defined]  # Family and UnionFamily define it

    def check_config(self, name: str, w, normalise: bool = False) -> np.ndarray:
        """w as a configuration: convex weights (within `checks.WEIGHT_TOL`), else an ArgumentError naming it."""
        return check_weights(name, w, self.n_weights, normalise=normalise)

    def pieces(self, w) -> list[np.ndarray]:
        """The convex weight vectors a configuration is made of: [w] (a product: one per part)."""
        return [np.asarray(w, dtype=np.float64)]

    def from_pieces(self, pieces) -> np.ndarray:
        """The configuration of `pieces` (the inverse of `pieces`)."""
        return np.asarray(pieces[0], dtype=np.float64)

    def piece_label(self, p: int) -> str:
        """Words for piece p in messages ("" for the one piece; " of part 0 (eyes)" for a product)."""
        return ""

    def convex_configuration(self, w, what: str = "weights") -> np.ndarray:
        """Every piece of w checked convex (within `checks.WEIGHT_TOL`) and normalised to sum 1;
        an ArgumentError naming the piece otherwise (what the tug canvas does to browser weights)."""
        out = []
        for p, piece in enumerate(self.pieces(w)):
            try:
                out.append(check_weights(what, piece, len(piece), normalise=True))
            except ArgumentError:
                raise ArgumentError(
                    f"{what}{self.piece_label(p)} are not convex (>= 0, sum 1): {piece.tolist()}"
                ) from None
        return self.from_pieces(out)

    @traitlets.validate("current")
    def _validate_current(self, proposal):
        try:
            w = self.check_config("current", proposal["value"], normalise=True)
        except ValueError as exc:
            raise traitlets.TraitError(str(exc)) from None
        w.setflags(write=False)
        return w

    @traitlets.observe("current")
    def _on_current(self, change):
        self.version += 1

    def _changed(self, answers: bool = False, built: bool = False) -> None:
        with self.hold_trait_notifications():
            if answers:
                self.answers_version += 1
            if built:
                self.complex_version += 1
            self.version += 1

    # ------------------------------------------------------------------ rendering
    def _blend(self, w: np.ndarray) -> np.ndarray:
        """Points of the drawing(s) at weights (n_weights,) or (k, n_weights), already checked in shape."""
        return self.rendering.blend(w, self.example_params)

    def render(self, weights) -> Drawing:
        """The drawing at one configuration (with the template's styles)."""
        w = np.asarray(weights, dtype=np.float64)
        if w.shape != (self.n_weights,):
            raise ValueError(f"render() needs {self.n_weights} weights, got shape {w.shape}")
        return self.template.with_points(self._blend(w))

    def render_batch(self, weights) -> np.ndarray:
        """(k, N, 2) points of the drawings at k configurations (rows of ``weights``)."""
        w = np.atleast_2d(np.asarray(weights, dtype=np.float64))
        if w.ndim != 2 or w.shape[1] != self.n_weights:
            raise ValueError(f"render_batch() needs weights of shape (k, {self.n_weights}), got {w.shape}")
        return self._blend(w)

    def render_drawings(self, weights) -> list[Drawing]:
        """The drawings at k configurations (rows of ``weights``)."""
        return [self.template.with_points(p) for p in self.render_batch(weights)]

    # ------------------------------------------------------------------ the complex
    def _finish_build(self, cx: SimplicialComplex) -> None:
        """After a build: remember the answers it used, snap `current` onto the complex, notify."""
        self._built_answers_version = self.answers_version
        self.current = nearest_vertex(cx, self.current)
        self._changed(built=True)

    @property
    def is_stale(self) -> bool:
        """True when answers were given after the last build."""
        return self._built_answers_version != self.answers_version

    @property
    def ready(self) -> bool:
        """True when there is a built, nonempty complex (every part's, for a product) to work in."""
        return self.complex is not None and self.space is not None and len(self.complex) > 0

    def build(self):
        """Build the complex(es) from the answers so far."""
        raise NotImplementedError(f"{type(self).__name__} defines build()")

    def project(self, drawing):
        """The closest legal drawing to `drawing` (L2 distance of the points)."""
        raise NotImplementedError(f"{type(self).__name__} defines project()")

    def _require_complex(self) -> Any:
        if self.complex is None:
            self.build()
        if self.complex is None or len(self.complex) == 0:
            raise ValueError(self._empty_message)
        return self.complex

    def contains(self, W, tol: float = DEFAULT_TOL) -> np.ndarray:
        """(k,) bool: are the configurations (rows of W) inside the family's complex (up to tol)."""
        return self._require_complex().contains(np.atleast_2d(np.asarray(W, dtype=np.float64)), tol)

    def outside_parts(self, w, tol: float = DEFAULT_TOL) -> list[int]:
        """The pieces of configuration w (see `pieces`) outside their complex; [] when inside or not built."""
        if not self.ready:
            return []
        inside = self._require_complex().contains(np.asarray(w, dtype=np.float64)[None], tol=tol)[0]
        return [] if bool(inside) else [0]

    def outside_words(self, outside: Sequence[int]) -> str:
        """What `outside_parts` found, in words for a message ("the complex"; a product names its parts)."""
        return "the complex"

    def nearest_inside(self, w, outside: Sequence[int] = (0,)) -> np.ndarray:
        """w with the pieces `outside` replaced by their closest legal drawings (projection)."""
        return np.asarray(self.project(self.render(np.asarray(w, dtype=np.float64))).weights, dtype=np.float64)

    # ------------------------------------------------------------------ scores
    def _score_weights(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """The configurations `scores` compares on: n uniform random weights."""
        return rng.dirichlet(np.ones(self.n_weights), size=n)

    def scores(self, oracle=None, n: int = 4000, seed: int = 0, batch: Callable | None = None) -> Scores:
        """Agreement and balanced accuracy of the complex against the oracle, on the same n random
        configurations (``batch``: a vectorised oracle over (k, N, 2) blended points)."""
        n, seed = check_int("n", n, minimum=1), check_seed("seed", seed)
        self._require_complex()
        W = self._score_weights(n, np.random.default_rng(seed))
        return score_labels(self.contains(W), oracle_labels(self, W, oracle, batch))

    def agreement(self, oracle=None, n: int = 4000, seed: int = 0, batch: Callable | None = None) -> float:
        """Share of the random configurations of `scores` where the complex and the oracle agree."""
        return self.scores(oracle, n=n, seed=seed, batch=batch).agreement

    def balanced_accuracy(self, oracle=None, n: int = 4000, seed: int = 0, batch: Callable | None = None) -> float:
        """Mean of the legal and the illegal recall on the random configurations of `scores`."""
        return self.scores(oracle, n=n, seed=seed, batch=batch).balanced_accuracy

    # ------------------------------------------------------------------ operations
    def _leaf_level(self) -> int:
        """The subdivision level of the complex's leaves (h = 2^-level), for the default density."""
        return self._require_complex().hierarchy.level

    def sample(self, k: int, seed: int = 0, density: float | None = None, near=None, spread: float = 0.1) -> np.ndarray:
        """(k, n_weights) random configurations inside the complex.

        A simplex is chosen with probability volume x density^(vertices - 1) (the paper's
        sampling density rho, so lower-dimensional simplices get a say), then a uniform point
        in it. Volumes are in weight space, where a leaf of the subdivision has edges of
        length about h = 2^-level; the default density (None) is rho = 1000 / h, so a
        top-dimensional leaf outweighs an edge or an isolated point of the reconstruction
        by about a thousand to one. Pass density=1.0 for the paper's unscaled formula.
        ``near`` (weights) with ``spread`` biases the samples toward one drawing.
        """
        k, seed = check_int("k", k, minimum=0, maximum=MAX_SAMPLES), check_seed("seed", seed, allow_none=True)
        self._require_complex()
        if density is None:
            density = DEFAULT_DENSITY_SCALE * 2.0 ** self._leaf_level()
        return sample(
            self._require_complex(), k, np.random.default_rng(seed), density=density, near=near, spread=spread
        )

    def sample_drawings(self, k: int, **kwargs) -> list[Drawing]:
        """``k`` drawings at weights from `sample` (the same keywords)."""
        check_drawing_budget("sample_drawings()", check_int("k", k, minimum=0), self.template.n_points)
        return self.render_drawings(self.sample(k, **kwargs))

    def morph_result(self, w_from, w_to, steps: int = 50, shorten: bool = True):
        """Like `morph` but returns the full result (weights, the simplices passed, lengths)."""
        a, b = self.check_config("w_from", w_from), self.check_config("w_to", w_to)
        self._require_complex()
        return morph(self.space, a, b, steps=steps, shorten=shorten)

    def morph(self, w_from, w_to, steps: int = 50, shorten: bool = True) -> np.ndarray:
        """(steps, n_weights) configurations from w_from to w_to, every row inside the complex."""
        return self.morph_result(w_from, w_to, steps=steps, shorten=shorten).weights

    def morph_drawings(self, w_from, w_to, steps: int = 50, **kwargs) -> list[Drawing]:
        """The drawings of a morph (see `morph`)."""
        steps = check_int("steps", steps, minimum=2, maximum=MAX_MORPH_STEPS)
        check_drawing_budget("morph_drawings()", steps, self.template.n_points)
        return self.render_drawings(self.morph(w_from, w_to, steps=steps, **kwargs))

    def morph_svg(self, w_from, w_to, steps: int = 50, duration: float = 2.0, bounce: bool = True, **kwargs) -> str:
        """A morph as one animated SVG (SMIL; plays on GitHub and in any browser)."""
        from .geometry.svg_write import animated_svg

        check_float("duration", duration, minimum=0.0, open_min=True)  # before the morph's work
        return animated_svg(self.morph_drawings(w_from, w_to, steps=steps, **kwargs), duration=duration, bounce=bounce)

    def morph_strip(self, w_from, w_to, frames: int = 6, cell: float = 140.0, **kwargs) -> str:
        """A morph as a strip of `frames` drawings side by side (SVG)."""
        from .geometry.svg_write import strip_svg

        check_float("cell", cell, minimum=0.0, open_min=True)  # before the morph's work
        return strip_svg(self.morph_drawings(w_from, w_to, steps=frames, **kwargs), cell=cell)

    def tug(self, w, point_index, target_xy, **kwargs) -> np.ndarray:
        """The configuration inside the complex after dragging point(s) `point_index` toward `target_xy`."""
        return self.tug_result(w, point_index, target_xy, **kwargs).weights

    def tug_result(self, w, point_index, target_xy, **kwargs):
        """Like `tug` but returns the full result (weights, simplex, local, blocked, ...)."""
        w = self.check_config("w", w)
        self._require_complex()
        return tug(self.space, w, point_index, target_xy, **kwargs)

    # ------------------------------------------------------------------ what the widgets draw
    def example_configurations(self) -> np.ndarray:
        """(k, n_weights) the configurations of the example drawings (one row per example)."""
        return np.eye(self.n_weights)

    def example_labels(self) -> list[str]:
        """A name per row of `example_configurations`."""
        return [str(n) for n in self.names]

    def tug_factors(self) -> list[TugFactor]:
        """The complexes a drag moves in: the family's one ImageSpace (a product: one per part)."""
        return [TugFactor(self.space, 0, None)]

    @property
    def factor_families(self) -> list:
        """Member families whose own builds change this family's complexes (a product's parts; else [])."""
        return []

    @property
    def building(self) -> bool:
        """True while `build` rebuilds member families (see `factor_families`)."""
        return False
