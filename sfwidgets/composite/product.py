"""ProductFamily: a drawing of several parts, each with its own family (Ngo et al.'s Cartesian
product of simplicial complexes, as cited in the paper's "Tugging").

A face's eyes and mouth can be authored separately: each part is a `Family` over that
part's curves, and a configuration of the whole drawing is one weight vector per part,
stored concatenated (`split` / `join`). The whole drawing's points come from the parts'
points: by default the parts' points concatenated, or through an explicit point map from
every whole-drawing point to the (part, point) pairs that own it. A point owned by several
parts (a shared point) is drawn at the mean of its owners' positions.

Every operation works factor by factor: sampling draws independent samples, morphing runs
one morph per factor with the same number of steps, projection projects each part's points
into its own family (exact for the whole drawing when no point is shared, since the squared
L2 distance is then a sum over the parts), and tugging a point moves only the factors that
own it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import partial

import numpy as np

from ..checks import MAX_SAMPLES, ArgumentError, check_index, check_int, check_seed, check_tug_handles, check_weights
from ..complex import DEFAULT_TOL
from ..family import Family
from ..family_base import TugFactor, check_kwargs, nearest_vertex, target_points
from ..geometry.drawing import Drawing
from .formats import build_product, product_payload
from .persist import PRODUCT_FORMAT, CompositePersistence, load_composite
from .point_map import whole_drawing
from .splitting import curve_point_map, split_drawing  # noqa: F401 (also importable from here, as before)

__all__ = ["ProductFamily", "PartQuestion", "ProductProjection", "ProductTug", "SHARED_MODES"]

SHARED_MODES = ("all", "first")


@dataclass(frozen=True)
class PartQuestion:
    """A part's question: a union-wide id, the part's weights and drawing, and which part."""

    id: int
    weights: np.ndarray
    drawing: Drawing
    level: int
    part: int
    part_id: int

    def _repr_svg_(self) -> str:
        return self.drawing._repr_svg_()

    def _repr_png_(self) -> bytes:
        return self.drawing._repr_png_()


@dataclass(frozen=True)
class ProductProjection:
    """weights (concatenated), the whole drawing, its L2 distance to the target, and each part's Projection."""

    weights: np.ndarray
    drawing: Drawing
    distance: float
    parts: tuple


@dataclass(frozen=True)
class ProductTug:
    """weights (concatenated) after the tug; moved: the parts that moved; parts: {part: TugResult}."""

    weights: np.ndarray
    moved: tuple
    parts: dict


class ProductFamily(CompositePersistence):
    """The product of part families: a drawing made of parts that vary independently.

    Parameters
    ----------
    parts : the part families (`Family`, or anything with the same methods, e.g. a UnionFamily).
    point_map : None (the whole drawing's points are the parts' points concatenated), or one
        entry per whole-drawing point: a (part, point) pair, or a list of them for a point
        shared by several parts. Every part point must be used exactly once.
    template : the whole drawing's topology and styles (required with a point map; default:
        the parts' first drawings' curves one after another).
    names : names of the parts.
    order : which part asks next ("least_settled" or "round_robin").
    """

    _member_word = "part"
    _format = PRODUCT_FORMAT
    weights_word = "weights (the parts' concatenated)"

    def _payload(self):
        return product_payload(self)

    @classmethod
    def load(cls, path, oracles=None, read_only: bool = False) -> ProductFamily:
        """Read a product saved with `save` (parts that are Family objects) and replay its journal (as
        `Family.load`). oracles: None or one function (part Drawing -> bool) per part."""
        return load_composite(cls, path, read_only, partial(build_product, cls, oracles))

    def __init__(
        self,
        parts: Sequence,
        point_map=None,
        template: Drawing | None = None,
        names: Sequence[str] | None = None,
        order: str = "least_settled",
        **kwargs,
    ):
        check_kwargs("ProductFamily", kwargs, "parts, point_map, template, names, order")
        super().__init__()
        self._building = False
        parts = list(parts)
        if not parts:
            raise ValueError("a product needs at least one part family")
        for i, f in enumerate(parts):
            for attr in ("render_batch", "sample", "project", "morph", "tug", "build", "template", "n_d"):
                if not hasattr(f, attr):
                    raise TypeError(f"part {i} is a {type(f).__name__}, not a family (it has no {attr!r})")
        self.names = list(names) if names is not None else [f"part {i + 1}" for i in range(len(parts))]
        if len(self.names) != len(parts):
            raise ValueError(f"names has {len(self.names)} entries for {len(parts)} parts")
        self.sizes = [int(f.n_d) for f in parts]
        self._slices = []
        start = 0
        for k in self.sizes:
            self._slices.append(slice(start, start + k))
            start += k
        self.template, self._owners, self._whole_of = whole_drawing(parts, point_map, template)
        self._n_owners = np.array([len(o) for o in self._owners], dtype=np.float64)
        self.has_shared_points = bool(np.any(self._n_owners > 1))
        self.oracle = None
        self._init_authoring(parts, order)
        self.current = np.concatenate([np.eye(k)[0] for k in self.sizes])
        self._refresh_pending()

    @classmethod
    def from_drawings(
        cls,
        drawings: Sequence[Drawing],
        curve_groups,
        oracles=None,
        names=None,
        order: str = "least_settled",
        **family_kwargs,
    ) -> ProductFamily:
        """Split registered whole drawings into parts by curve groups; one Family per part.

        oracles: None or one function (part Drawing -> bool) per part. family_kwargs go to
        every part's Family (rendering, strategy, seed, max_level).
        """
        drawings = list(drawings)
        if not drawings:
            raise ValueError("no drawings given")
        split = [split_drawing(d, curve_groups) for d in drawings]
        n_parts = len(split[0])
        if oracles is not None and len(oracles) != n_parts:
            raise ValueError(f"{len(oracles)} oracles for {n_parts} parts")
        parts = [
            Family([s[p] for s in split], oracle=None if oracles is None else oracles[p], **family_kwargs)
            for p in range(n_parts)
        ]
        return cls(
            parts, point_map=curve_point_map(drawings[0], curve_groups), template=drawings[0], names=names, order=order
        )

    # ------------------------------------------------------------------ configuration
    @property
    def parts(self) -> list:
        """The parts' families, in order (also ``families``, the name composites share)."""
        return self._families

    families = parts

    @property
    def n_weights(self) -> int:
        """Length of a product weight vector: the parts' drawing counts added up."""
        return int(sum(self.sizes))

    def __repr__(self) -> str:
        return (
            f"ProductFamily({len(self.sizes)} parts {self.names} with {self.sizes} drawings; "
            f"{self.template.n_points} points{', some shared' if self.has_shared_points else ''})"
        )

    def split(self, w) -> list[np.ndarray]:
        """The per-part weights of a concatenated configuration ((n_weights,) or (k, n_weights))."""
        w = np.asarray(w, dtype=np.float64)
        if w.shape[-1] != self.n_weights:
            raise ValueError(
                f"a configuration has {self.n_weights} weights ({' + '.join(map(str, self.sizes))} "
                f"for the parts), got shape {w.shape}"
            )
        return [w[..., sl] for sl in self._slices]

    def join(self, pieces) -> np.ndarray:
        """Concatenate per-part weights into one configuration."""
        pieces = [np.asarray(p, dtype=np.float64) for p in pieces]
        if len(pieces) != len(self.sizes):
            raise ValueError(f"need {len(self.sizes)} weight vectors (one per part), got {len(pieces)}")
        for i, (p, k) in enumerate(zip(pieces, self.sizes)):
            if p.shape[-1] != k:
                raise ValueError(f"part {i} has {k} drawings, got weights of shape {p.shape}")
        return np.concatenate(pieces, axis=-1)

    def member_labels(self) -> list[str]:
        """A label per part for the widgets' part selector ("Part: eyes", ...)."""
        return [f"Part: {n}" for n in self.names]

    def member_weights(self, s: int, w=None) -> np.ndarray:
        """Part s's weights of configuration w (default `current`)."""
        s = self.check_member(s)
        w = self.current if w is None else self.check_config("w", w)
        return np.array(self.split(w)[s])

    def with_member(self, s: int, local, w=None) -> np.ndarray:
        """Configuration w (default `current`) with part s's weights replaced by `local`."""
        s = self.check_member(s)
        pieces = list(self.split(self.current if w is None else self.check_config("w", w)))
        pieces[s] = check_weights(f"weights of part {s} ({self.names[s]})", local, self.sizes[s])
        return self.join(pieces)

    def example_configurations(self) -> np.ndarray:
        """(k, n_weights), k = the most drawings of any part: row i puts every part at its example
        i (or its last one), so for `from_drawings` the rows are the whole example drawings."""
        k = max(self.sizes)
        return np.stack([self.join([np.eye(n)[min(i, n - 1)] for n in self.sizes]) for i in range(k)])

    def part_point_indices(self, s: int) -> np.ndarray:
        """(n_s,) the whole-drawing point of each of part s's points."""
        return self._whole_of[self.check_member(s)].copy()

    @property
    def owner_counts(self) -> np.ndarray:
        """(N,) how many parts own each whole-drawing point (a shared point is drawn at their mean)."""
        return self._n_owners.astype(np.int64)

    def owners(self, point: int) -> list[tuple[int, int]]:
        """The (part, part point) pairs that own whole-drawing point `point`."""
        return list(self._owners[check_index("point", point, self.template.n_points)])

    def check_config(self, name: str, w, normalise: bool = False) -> np.ndarray:
        """w as a configuration: one convex weight vector per part (within `checks.WEIGHT_TOL`),
        concatenated; an ArgumentError naming the part otherwise."""
        try:
            a = np.array(w, dtype=np.float64).reshape(-1)
        except (TypeError, ValueError):
            a = None
        if a is None or a.shape != (self.n_weights,):
            raise ArgumentError(
                f"{name} must be a configuration of {self.n_weights} weights "
                f"({' + '.join(map(str, self.sizes))} for the parts), got {w!r}"
            )
        return self.join(
            [
                check_weights(f"{name} (part {i})", p, k, normalise=normalise)
                for i, (p, k) in enumerate(zip(self.split(a), self.sizes))
            ]
        )

    def pieces(self, w) -> list[np.ndarray]:
        """The parts' weight vectors of a configuration (`split`)."""
        return self.split(w)

    def from_pieces(self, pieces) -> np.ndarray:
        """The configuration of the parts' weight vectors (`join`)."""
        return self.join(pieces)

    def piece_label(self, p: int) -> str:
        """ " of part p (its name)", for messages about part p's weights."""
        return f" of part {p} ({self.names[p]})"

    def example_labels(self) -> list[str]:
        """A name per row of `example_configurations` ("example 1", ...)."""
        return [f"example {i + 1}" for i in range(max(self.sizes))]

    # ------------------------------------------------------------------ questions
    def _wrap(self, p: int, q) -> PartQuestion:
        return PartQuestion(
            id=int(self._offsets[p]) + int(q.id),
            weights=q.weights,
            drawing=q.drawing,
            level=int(q.level),
            part=p,
            part_id=int(q.id),
        )

    # ------------------------------------------------------------------ rendering
    def _blend(self, W: np.ndarray) -> np.ndarray:
        """Whole-drawing points of configurations (n_weights,) or (k, n_weights): every part
        rendered in place, a shared point at its owners' mean."""
        one = W.ndim == 1
        W = np.atleast_2d(W)
        out = np.zeros((len(W), self.template.n_points, 2))
        for fam, sl, idx in zip(self._families, self._slices, self._whole_of):
            out[:, idx] += fam.render_batch(W[:, sl])
        if self.has_shared_points:
            out /= self._n_owners[None, :, None]
        return out[0] if one else out

    def part_points(self, drawing) -> list[np.ndarray]:
        """Each part's points taken from a whole drawing ((N, 2) arrays, shared points copied to every owner)."""
        K = target_points(drawing, self.template, "part_points()")
        return [K[idx] for idx in self._whole_of]

    # ------------------------------------------------------------------ the complexes
    @property
    def building(self) -> bool:
        """True while `build` rebuilds the parts: a widget that follows the parts' own builds
        can wait for the product's one complex_version change instead."""
        return self._building

    def build(self) -> list:
        """Build every part's complex; returns them."""
        self._building = True
        try:
            complexes = [fam.build() for fam in self._families]
        finally:
            self._building = False
        self.current = self.join([nearest_vertex(cx, piece) for cx, piece in zip(complexes, self.split(self.current))])
        self._changed(built=True)
        return complexes

    @property
    def is_stale(self) -> bool:
        """True when a part was answered after its last build."""
        return any(fam.is_stale for fam in self._families)

    @property
    def ready(self) -> bool:
        """True when every part has a built, nonempty complex."""
        return all(fam.ready for fam in self._families)

    @property
    def factor_families(self) -> list:
        """The parts: a part built on its own changes the product's geometry."""
        return self._families

    @property
    def complexes(self) -> list:
        """One complex per part (None for a part not built yet)."""
        return [fam.complex for fam in self._families]

    def _require_complex(self) -> None:
        if any(fam.complex is None for fam in self._families):
            self.build()
        for i, fam in enumerate(self._families):
            if len(fam.complex) == 0:
                raise ValueError(f"part {i} ({self.names[i]}) has an empty complex")

    def contains(self, W, tol: float = DEFAULT_TOL) -> np.ndarray:
        """(k,) bool: is every part's weight vector inside that part's complex (up to tol)."""
        return np.all(self.contains_parts(W, tol), axis=1)

    def contains_parts(self, W, tol: float = DEFAULT_TOL) -> np.ndarray:
        """(k, n_parts) bool: is part p's weight vector of each row inside part p's complex."""
        self._require_complex()
        W = np.atleast_2d(np.asarray(W, dtype=np.float64))
        return np.stack([fam.complex.contains(piece, tol) for fam, piece in zip(self._families, self.split(W))], axis=1)

    def outside_parts(self, w, tol: float = DEFAULT_TOL) -> list[int]:
        """The parts whose complex does not hold their weights of w; [] when inside or not built."""
        if not self.ready:
            return []
        return np.flatnonzero(~self.contains_parts(np.asarray(w, dtype=np.float64)[None], tol)[0]).tolist()

    def outside_words(self, outside) -> str:
        """The parts `outside_parts` found, by name ("part(s) ['mouth']")."""
        return f"part(s) {[self.names[p] for p in outside]}"

    def nearest_inside(self, w, outside=None) -> np.ndarray:
        """w with the parts `outside` (default: every part) at their closest legal drawings."""
        pieces = list(self.split(np.asarray(w, dtype=np.float64)))
        for p in range(len(pieces)) if outside is None else outside:
            part = self._families[p]
            pieces[p] = np.asarray(part.project(part.render(pieces[p])).weights, dtype=np.float64)
        return self.join(pieces)

    def tug_factors(self) -> list[TugFactor]:
        """One factor per part: its ImageSpace, its offset in the configuration, its points' whole points."""
        return [
            TugFactor(fam.space, sl.start, self.part_point_indices(p))
            for p, (fam, sl) in enumerate(zip(self._families, self._slices))
        ]

    # ------------------------------------------------------------------ operations
    def _score_weights(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """n configurations: every part's weights uniform random."""
        return self.join([rng.dirichlet(np.ones(k), size=n) for k in self.sizes])

    def sample(self, k: int, seed: int = 0, density: float | None = None, near=None, spread: float = 0.1) -> np.ndarray:
        """(k, n_weights) configurations: independent samples of every factor, each with
        `density` as its own `sample` means it (None: each part's default)."""
        k, seed = check_int("k", k, minimum=0, maximum=MAX_SAMPLES), check_seed("seed", seed, allow_none=True)
        self._require_complex()
        seeds = [int(c.generate_state(1)[0]) for c in np.random.SeedSequence(seed).spawn(len(self._families))]
        nears = [None] * len(self._families) if near is None else self.split(self.check_config("near", near))
        return self.join(
            [
                fam.sample(k, seed=s, density=density, near=n, spread=spread)
                for fam, s, n in zip(self._families, seeds, nears)
            ]
        )

    def morph(self, w_from, w_to, steps: int = 50, shorten: bool = True) -> np.ndarray:
        """(steps, n_weights): one morph per factor, all with `steps` rows."""
        a = self.split(self.check_config("w_from", w_from))
        b = self.split(self.check_config("w_to", w_to))
        self._require_complex()
        return self.join([fam.morph(x, y, steps=steps, shorten=shorten) for fam, x, y in zip(self._families, a, b)])

    def morph_result(self, w_from, w_to, steps: int = 50, shorten: bool = True):
        """Not one result: a product morphs factor by factor (`morph`, or each part's `morph_result`)."""
        raise NotImplementedError(
            "a ProductFamily morphs factor by factor: use morph(), or parts[i].morph_result() "
            "on the parts' weights (split())"
        )

    def project(self, drawing) -> ProductProjection:
        """Each part's points projected into its family; exact for the whole when no point is shared."""
        self._require_complex()
        K = target_points(drawing, self.template, "project()")
        parts = tuple(fam.project(K[idx]) for fam, idx in zip(self._families, self._whole_of))
        w = self.join([p.weights for p in parts])
        pts = self.render_batch(w[None])[0]
        return ProductProjection(
            weights=w, drawing=self.template.with_points(pts), distance=float(np.linalg.norm(pts - K)), parts=parts
        )

    def tug_result(self, w, point_index, target_xy, shared: str = "all", pinned=None, **kwargs) -> ProductTug:
        """Like `tug`, with every moved part's TugResult.

        shared: for a point owned by several parts, "all" moves every owner's factor so that its
        copy goes to the target, "first" only the first owner's. pinned: whole-drawing points to
        hold (within the parts that move). Other keywords go to each part's tug.
        """
        if shared not in SHARED_MODES:
            raise ValueError(f"shared must be one of {', '.join(SHARED_MODES)}, got {shared!r}")
        w = self.check_config("w", w)
        self._require_complex()
        n = self.template.n_points
        handles, T = check_tug_handles(point_index, target_xy, n)
        per_part: dict[int, list[tuple[int, np.ndarray]]] = {}
        for h, t in zip(handles, T):
            owners = self._owners[h] if shared == "all" else self._owners[h][:1]
            for part, j in owners:
                per_part.setdefault(part, []).append((j, t))
        pins: dict[int, list[int]] = {}
        for q in [] if pinned is None else np.atleast_1d(pinned).tolist():
            for part, j in self._owners[check_index("pinned point", q, n)]:
                pins.setdefault(part, []).append(j)
        pieces = list(self.split(w))
        results = {}
        for part in sorted(per_part):
            js = [j for j, _ in per_part[part]]
            targets = np.array([t for _, t in per_part[part]])
            kw = dict(kwargs)
            if part in pins:
                kw["pinned"] = pins[part]
            fam = self._families[part]
            if len(js) == 1:
                res = fam.tug_result(pieces[part], js[0], targets[0], **kw)
            else:
                res = fam.tug_result(pieces[part], js, targets, **kw)
            results[part] = res
            pieces[part] = np.asarray(res.weights)
        return ProductTug(weights=self.join(pieces), moved=tuple(sorted(per_part)), parts=results)
