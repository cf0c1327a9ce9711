"""ImageSpace: a simplicial complex of weights seen in image space (paper, "Projection").

Linear rendering: the image of weights w is ``w @ X`` with X the example image vectors
(n_d, 2N), so a simplex of weights is a simplex in image space and every dot product
between images is a quadratic form in the n_d x n_d Gram matrix ``G = X X^T`` (paper
Eq. 4): per-simplex work never touches the N points.

Nonlinear rendering (e.g. intrinsic): the paper's approximation. Each simplex is
(optionally) subdivided ``refine`` times, its vertices are rendered, and each small
simplex is treated as the simplex spanned by its vertex images. The operations then run
on that refined `mesh` (same union of weights as the complex). Dot products come from the
rendered vertex images, so per-query work is one (m, 2N) matrix-vector product.

Images are stored relative to a centre (the mean example image, or the mean vertex image)
so that squared distances computed from Gram matrices lose less to cancellation.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np

from ..checks import MAX_DRAWN_POINTS, ArgumentError, check_coordinates, check_image_budget
from ..complex import SimplicialComplex
from ..geometry.drawing import Drawing
from ..geometry.subdivision import child_scheme

__all__ = ["ImageSpace", "refine_complex"]

HANDLE_CACHE_SIZE = 32  # drawing points whose vertex positions an ImageSpace keeps (tug handles and pins)


def refine_complex(cx: SimplicialComplex, levels: int) -> tuple[SimplicialComplex, np.ndarray]:
    """Subdivide every simplex of ``cx`` ``levels`` times (edge-midpoint Freudenthal scheme).

    Returns (refined complex, parent (S',) index of the original simplex of every new one).
    Each simplex's vertices are put in increasing global index before it is split, so two
    simplices sharing a face split it the same way (the refined complex is conforming).
    """
    if levels < 0:
        raise ValueError(f"refine must be >= 0, got {levels}")
    points = np.array(cx.points)
    groups = [
        (np.sort(cx.simplex_array[cx.sizes == k, :k], axis=1), np.flatnonzero(cx.sizes == k))
        for k in np.unique(cx.sizes)
    ]
    for _ in range(levels):
        chunks, pending, offset = [points], [], len(points)
        for simp, parent in groups:
            k = simp.shape[1]
            if k == 1:  # a lone vertex stays itself; its ids already index the first chunk
                pending.append((simp, parent))
                continue
            scheme = np.array(child_scheme(k - 1), dtype=np.int64)  # (c, k, 2) parent-vertex pairs
            a, b = simp[:, scheme[..., 0]], simp[:, scheme[..., 1]]  # (s, c, k) global ids
            lo, hi = np.minimum(a, b), np.maximum(a, b)
            mids = (points[lo] + points[hi]) * 0.5  # same operands in the same order on shared faces
            n_new = mids.shape[0] * mids.shape[1] * k
            chunks.append(mids.reshape(-1, cx.n_d))
            pending.append((offset + np.arange(n_new).reshape(-1, k), np.repeat(parent, mids.shape[1])))
            offset += n_new
        points, inverse = np.unique(np.concatenate(chunks), axis=0, return_inverse=True)
        inverse = inverse.ravel()
        groups = [(np.sort(inverse[ids], axis=1), parent) for ids, parent in pending]
    simplices = [tuple(row) for ids, _ in groups for row in ids.tolist()]
    parent = np.concatenate([p for _, p in groups])
    used = np.unique(np.concatenate([ids.ravel() for ids, _ in groups]))
    remap = np.full(len(points), -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    simplices = [tuple(int(remap[v]) for v in s) for s in simplices]
    pts = points[used]
    pts = pts / pts.sum(axis=1, keepdims=True)
    return SimplicialComplex(pts, simplices), parent.astype(np.int64)


class ImageSpace:
    """The complex seen in image space; build once per complex (``Family.build()``).

    Parameters
    ----------
    complex : SimplicialComplex of weights over the n_d examples.
    rendering : a RenderingMap (``sfwidgets.geometry.rendering``): needs ``linear``,
        ``n_points``, ``n_params``, ``blend`` and ``render_batch``.
    example_params : (n_d, n_params) parameters of the example drawings.
    refine : nonlinear maps only: how many times each simplex is subdivided before its
        vertices are rendered (0 = use the complex's own vertices). Ignored for linear maps,
        where simplices map to simplices exactly.

    Attributes: ``mesh`` is the complex the operations run on (the complex itself, or its
    refinement), ``parent_simplex`` (S_mesh,) the complex simplex each mesh simplex lies in.
    """

    def __init__(self, complex: SimplicialComplex, rendering, example_params, refine: int = 0):
        if not isinstance(complex, SimplicialComplex):
            raise TypeError(f"complex must be a SimplicialComplex, got {type(complex).__name__}")
        P = np.asarray(example_params, dtype=np.float64)
        if P.ndim != 2 or P.shape[0] != complex.n_d or P.shape[1] != rendering.n_params:
            raise ValueError(
                f"example_params must have shape ({complex.n_d}, {rendering.n_params}) "
                f"(one row per example drawing), got {P.shape}"
            )
        if int(refine) != refine or refine < 0:
            raise ValueError(f"refine must be a nonnegative integer, got {refine!r}")
        if len(complex) == 0:
            raise ValueError("the complex has no simplices (no legal drawings): nothing to work in")
        self.complex = complex
        self.rendering = rendering
        self.example_params = P
        self.linear = bool(rendering.linear)
        self.refine = 0 if self.linear else int(refine)
        self.n_points = int(rendering.n_points)
        self.n_d = complex.n_d
        if self.refine:
            self.mesh, self.parent_simplex = refine_complex(complex, self.refine)
        else:
            self.mesh, self.parent_simplex = complex, np.arange(len(complex))
        self._cache: dict = {}

    def cached(self, key: str, build):
        """A derived structure kept for the life of this space (built on first use by ``build(self)``)."""
        if key not in self._cache:
            self._cache[key] = build(self)
        return self._cache[key]

    def __repr__(self) -> str:
        kind = "linear" if self.linear else f"{getattr(self.rendering, 'name', 'nonlinear')}, refine={self.refine}"
        return f"ImageSpace({kind}; mesh of {len(self.mesh)} simplices, {self.n_points} points)"

    # ------------------------------------------------------------------ images
    @cached_property
    def example_images(self) -> np.ndarray:
        """(n_d, 2N) image vectors of the examples."""
        return self.rendering.render_batch(self.example_params).reshape(self.n_d, -1)

    @cached_property
    def vertex_images(self) -> np.ndarray:
        """(m, 2N) image vectors of the mesh's vertices (linear: points @ X)."""
        W = self.mesh.points
        if self.linear:
            return W @ self.example_images
        check_image_budget(
            "projection and morphing with the intrinsic rendering map",
            len(W),
            self.n_points,
            "one per mesh vertex",
        )
        out = np.empty((len(W), 2 * self.n_points))
        step = max(1, 8 * 2**20 // (8 * out.shape[1]))  # render in ~8 MiB slices: no whole-mesh temporaries
        for a in range(0, len(W), step):
            out[a : a + step] = self.rendering.blend(W[a : a + step], self.example_params).reshape(-1, out.shape[1])
        return out

    @cached_property
    def center(self) -> np.ndarray:
        """(2N,) the point images are measured from (mean example / vertex image)."""
        src = self.example_images if self.linear else self.vertex_images
        return src.mean(axis=0)

    @cached_property
    def centred(self) -> np.ndarray:
        """The images dot products are taken of, minus `center`: examples (linear) or mesh vertices."""
        return (self.example_images if self.linear else self.vertex_images) - self.center

    @cached_property
    def gram(self) -> np.ndarray:
        """Linear maps: (n_d, n_d) Gram matrix of the centred example images (paper Eq. 4)."""
        if not self.linear:
            raise AttributeError("gram exists for linear rendering maps only")
        return self.centred @ self.centred.T

    @cached_property
    def simplex_grams(self) -> np.ndarray:
        """(S, n_max, n_max) Gram matrices of every mesh simplex's centred vertex images (0 padded)."""
        sa = self.mesh.simplex_array
        mask = sa >= 0
        if self.linear:
            C = np.where(mask[..., None], self.mesh.points[sa], 0.0)  # (S, n_max, n_d)
            return np.einsum("sia,ab,sjb->sij", C, self.gram, C, optimize=True)
        Vc = self.centred
        out = np.empty(sa.shape + (sa.shape[1],))
        step = max(1, 2_000_000 // max(1, sa.shape[1] * Vc.shape[1]))
        for start in range(0, len(sa), step):
            V = np.where(mask[start : start + step, :, None], Vc[sa[start : start + step]], 0.0)
            out[start : start + step] = V @ np.swapaxes(V, 1, 2)
        return out

    def target_vector(self, target) -> np.ndarray:
        """A Drawing, (N, 2) points or a (2N,) image vector -> (2N,) float array (checked)."""
        if isinstance(target, Drawing):
            if target.n_points != self.n_points:
                raise ValueError(
                    f"the drawing has {target.n_points} points but the family's drawings have "
                    f"{self.n_points}: project only registered drawings"
                )
            target = target.points
        K = np.asarray(target, dtype=np.float64)
        if K.shape not in ((self.n_points, 2), (2 * self.n_points,)):
            raise ValueError(
                f"expected ({self.n_points}, 2) points or a ({2 * self.n_points},) image vector, got shape {K.shape}"
            )
        return check_coordinates("the drawing to project", K.reshape(-1, 2)).reshape(-1)

    def vertex_dots(self, K: np.ndarray) -> tuple[np.ndarray, float]:
        """(m,) dot products of the centred vertex images with the centred target, and |K_c|^2."""
        Kc = K - self.center
        if self.linear:
            return self.mesh.points @ (self.centred @ Kc), float(Kc @ Kc)  # points @ (X_c K_c)
        return self.centred @ Kc, float(Kc @ Kc)

    def handle_positions(self, point_index: int) -> np.ndarray:
        """(m, 2) position of drawing point ``point_index`` in every mesh vertex's image (read-only).

        Summed over the examples one at a time (no BLAS), so js/tug_math.js gets the same bits.
        Kept for the `HANDLE_CACHE_SIZE` points asked most recently (least recently used goes
        first): a drag tugs the same point on every pointer move, and a nonlinear map would
        otherwise re-render its curve at every vertex.
        """
        p = int(point_index)
        if not 0 <= p < self.n_points:
            raise ValueError(f"point index {point_index} is out of range: the drawings have {self.n_points} points")
        kept = self.cached("handle_positions", lambda _: {})
        if p in kept:
            kept[p] = kept.pop(p)  # now the most recently used
            return kept[p]
        if len(kept) >= HANDLE_CACHE_SIZE:
            kept.pop(next(iter(kept)))  # the least recently used
        kept[p] = self._handle_positions(p)
        kept[p].flags.writeable = False
        return kept[p]

    def _handle_positions(self, p: int) -> np.ndarray:
        if not self.linear:  # that point's curve alone, rendered at every vertex (no whole images)
            m, n = len(self.mesh.points), self.rendering.curve_points(p)
            if m * n > MAX_DRAWN_POINTS:
                raise ArgumentError(
                    f"tugging point {p} with the {self.rendering.name} rendering map renders its curve "
                    f"({n:,} points) at each of the mesh's {m:,} vertices: {m * n:,} points, more than the "
                    f"{MAX_DRAWN_POINTS:,} one call renders (sfwidgets.checks.MAX_DRAWN_POINTS); use "
                    "rendering='linear', curves of fewer points, or a coarser complex"
                )
            return self.rendering.blend_point(self.mesh.points, self.example_params, p)
        X = self.example_images[:, 2 * p : 2 * p + 2]
        pts = self.mesh.points
        H = np.zeros((len(pts), 2))
        for b in range(self.n_d):
            H += pts[:, b : b + 1] * X[b]
        return H

    def render_weights(self, W) -> np.ndarray:
        """(k, N, 2) drawings' points for weights (k, n_d) (a (n_d,) row gives (1, N, 2))."""
        W = np.atleast_2d(np.asarray(W, dtype=np.float64))
        if W.ndim != 2 or W.shape[1] != self.n_d:
            raise ValueError(f"weights must have {self.n_d} columns (one per example drawing), got shape {W.shape}")
        return self.rendering.blend(W, self.example_params)

    def image_distance(self, A, B) -> np.ndarray:
        """(k,) image-space L2 distances between rows of weights A and B (linear: Gram form)."""
        A = np.atleast_2d(np.asarray(A, dtype=np.float64))
        B = np.atleast_2d(np.asarray(B, dtype=np.float64))
        if self.linear:
            D = A - B
            return np.sqrt(np.clip(np.einsum("ka,ab,kb->k", D, self.gram, D), 0.0, None))
        diff = self.render_weights(A) - self.render_weights(B)
        return np.sqrt(np.einsum("kij,kij->k", diff, diff))

    def vertex_distances(self, a, b) -> np.ndarray:
        """(E,) image-space distances between mesh vertices a[i] and b[i]."""
        a = np.asarray(a, dtype=np.int64)
        b = np.asarray(b, dtype=np.int64)
        if self.linear:
            return self.image_distance(self.mesh.points[a], self.mesh.points[b])
        V = self.vertex_images
        out = np.empty(len(a))
        step = max(1, 8 * 2**20 // (8 * V.shape[1]))  # ~8 MiB of differences at a time, not edges x 2N
        for i in range(0, len(a), step):
            d = V[a[i : i + step]] - V[b[i : i + step]]
            out[i : i + step] = np.sqrt(np.einsum("ij,ij->i", d, d))
        return out

    def tug_arrays(self) -> dict:
        """Plain arrays for js/tug_math.js ``createTugState`` (vertex image = coords @ basis).

        Linear: basis = the example images, coords = the mesh's weights. Nonlinear: no images
        at all (their size is vertices x points): ``rendering`` holds the map's name, topology
        and the example parameters, and the browser renders what it needs
        (js/intrinsic_map.js), so the payload grows with the examples, not the mesh.
        """
        mesh = self.mesh
        out = {
            "points": mesh.points.ravel(),
            "nD": self.n_d,
            "simplices": mesh.simplex_array.astype(np.int32).ravel(),
            "nMax": int(mesh.simplex_array.shape[1]),
            "nPoints": self.n_points,
        }
        if self.linear:
            out["basis"] = self.example_images.ravel()
            out["coords"] = mesh.points.ravel()
        else:
            out["basis"] = None
            out["coords"] = None
            out["rendering"] = {
                "name": self.rendering.name,
                "counts": [int(c) for c in self.rendering.counts],
                "closed": [bool(c) for c in self.rendering.closed],
                "params": self.example_params.ravel(),
            }
        return out
