"""Rendering maps: configuration (parameter) vectors <-> image vectors (a drawing's points).

A family interpolates in parameter space: ``points = F(w @ P)`` with ``P[i] = F^-1(drawing_i)``.

- :class:`LinearMap`: the parameters are the point coordinates, so blending is ``w @ points``.
- :class:`IntrinsicMap`: Sederberg & Greenwood, "A physically based approach to 2-D shape
  blending" (SIGGRAPH 92): blend edge lengths and turning angles instead of positions, so a
  rotating limb keeps its length; closed curves are closed again after blending by changing
  the edge lengths as little as possible.

Everything is vectorised over the points and over a batch of parameter vectors.
"""

from __future__ import annotations

import numpy as np

from .blend_math import blend_params, rows_per_chunk, segment_cumsum, wrap_angle
from .drawing import Drawing

__all__ = ["RenderingMap", "LinearMap", "IntrinsicMap", "rendering_map", "MAP_NAMES"]


class RenderingMap:
    """Base class: a map between parameter vectors and the points of drawings of one topology.

    Parameters
    ----------
    template : Drawing
        Gives the topology (``counts`` and ``closed``) every drawing handled must share.
    """

    name: str = ""
    linear: bool = False
    n_params: int = 0

    def __init__(self, template: Drawing):
        if not isinstance(template, Drawing):
            raise TypeError(f"template must be a Drawing, got {type(template).__name__}")
        self.template = template
        self.counts = list(template.counts)
        self.closed = list(template.closed)
        self.offsets = template.offsets
        self.n_points = int(template.n_points)

    # ------------------------------------------------------------------ input checks
    def _topology_text(self) -> str:
        return f"{len(self.counts)} curves with point counts {self.counts} (closed {self.closed})"

    def _check_drawing(self, d: Drawing, which: str = "drawing") -> np.ndarray:
        if d.counts != self.counts or d.closed != self.closed:
            raise ValueError(
                f"{which} has {len(d.curves)} curves with point counts {d.counts} (closed {d.closed}) "
                f"but this {self.name} rendering map expects {self._topology_text()}"
            )
        return d.points

    def _points_batch(self, points) -> np.ndarray:
        """(k, N, 2) float array from a (k, N, 2) / (k, 2N) array or a sequence of Drawings."""
        if isinstance(points, Drawing):
            raise TypeError("params_batch takes several drawings; use params() for one")
        if isinstance(points, (list, tuple)) and points and all(isinstance(p, Drawing) for p in points):
            return np.stack([self._check_drawing(p, f"drawing {i}") for i, p in enumerate(points)])
        a = np.asarray(points, dtype=np.float64)
        if a.ndim == 2 and a.shape[1] == 2 * self.n_points:
            a = a.reshape(len(a), self.n_points, 2)
        if a.ndim != 3 or a.shape[1:] != (self.n_points, 2):
            raise ValueError(
                f"expected points of shape (k, {self.n_points}, 2) for {self._topology_text()}, got shape {a.shape}"
            )
        self._check_finite(a)
        return a

    def _check_finite(self, a: np.ndarray) -> None:
        bad = ~np.isfinite(a)
        if bad.any():
            i, j = np.argwhere(bad.any(axis=2))[0]
            which = f"drawing {i}, " if len(a) > 1 else ""
            raise ValueError(f"{which}point {j} has a NaN or infinite coordinate")

    def _points_single(self, drawing_or_points) -> np.ndarray:
        if isinstance(drawing_or_points, Drawing):
            return self._check_drawing(drawing_or_points)[None]
        a = np.asarray(drawing_or_points, dtype=np.float64)
        if a.ndim == 1 and a.size == 2 * self.n_points:
            a = a.reshape(self.n_points, 2)
        if a.shape != (self.n_points, 2):
            raise ValueError(
                f"expected points of shape ({self.n_points}, 2) for {self._topology_text()}, got shape {a.shape}"
            )
        self._check_finite(a[None])
        return a[None]

    def _params_array(self, params, batch: bool) -> np.ndarray:
        p = np.asarray(params, dtype=np.float64)
        want = 2 if batch else 1
        if p.ndim != want or p.shape[-1] != self.n_params:
            shape = f"(k, {self.n_params})" if batch else f"({self.n_params},)"
            raise ValueError(f"expected {self.name} parameters of shape {shape}, got shape {p.shape}")
        return p if batch else p[None]

    # ------------------------------------------------------------------ API
    def params(self, drawing_or_points) -> np.ndarray:
        """Parameter vector (n_params,) of one drawing (a Drawing, (N, 2) points or a flat vector)."""
        return self._params(self._points_single(drawing_or_points))[0]

    def params_batch(self, points) -> np.ndarray:
        """Parameters (k, n_params) of k drawings ((k, N, 2) points or a list of Drawings)."""
        return self._params(self._points_batch(points))

    def render(self, params) -> np.ndarray:
        """Points (N, 2) of one parameter vector."""
        return self._render(self._params_array(params, batch=False))[0]

    def render_batch(self, params) -> np.ndarray:
        """Points (k, N, 2) of k parameter vectors (k, n_params)."""
        return self._render(self._params_array(params, batch=True))

    def blend(self, weights, example_params) -> np.ndarray:
        """Render the weighted blends ``weights @ example_params``.

        weights (k, n_d) gives (k, N, 2) points; weights (n_d,) gives (N, 2). ``example_params``
        (n_d, n_params) should come from :meth:`params_batch` of the example drawings, so that
        angles are on consistent branches.
        """
        w = np.asarray(weights, dtype=np.float64)
        P = np.asarray(example_params, dtype=np.float64)
        if P.ndim != 2 or P.shape[1] != self.n_params:
            raise ValueError(f"example_params must have shape (n_d, {self.n_params}), got {P.shape}")
        if w.ndim not in (1, 2) or w.shape[-1] != P.shape[0]:
            raise ValueError(
                f"weights must have shape (n_d,) or (k, n_d) with n_d = {P.shape[0]} examples, got shape {w.shape}"
            )
        if w.ndim == 1:
            return self._render((w @ P)[None])[0]
        return self._render(w @ P)

    def blend_point(self, weights, example_params, point_index: int) -> np.ndarray:
        """(k, 2) position of one drawing point in the blends ``weights @ example_params``.

        Rendered in row chunks of bounded size, so k blends of a big drawing never hold k
        whole drawings at once.
        """
        w, P = self._blend_args(weights, example_params)
        p = int(point_index)
        if not 0 <= p < self.n_points:
            raise ValueError(f"point index {point_index} is out of range: the drawings have {self.n_points} points")
        out = np.empty((len(w), 2))
        step = rows_per_chunk(self.n_params + 2 * self.n_points)
        for a in range(0, len(w), step):
            out[a : a + step] = self._render(blend_params(w[a : a + step], P))[:, p]
        return out

    def curve_points(self, point_index: int) -> int:
        """How many points `blend_point` renders per blend for this point (all of them here)."""
        return self.n_points

    def _blend_args(self, weights, example_params) -> tuple[np.ndarray, np.ndarray]:
        """(k, n_d) weights and (n_d, n_params) example parameters, checked."""
        w = np.atleast_2d(np.asarray(weights, dtype=np.float64))
        P = np.asarray(example_params, dtype=np.float64)
        if P.ndim != 2 or P.shape[1] != self.n_params:
            raise ValueError(f"example_params must have shape (n_d, {self.n_params}), got {P.shape}")
        if w.ndim != 2 or w.shape[1] != P.shape[0]:
            raise ValueError(f"weights must have shape (k, n_d) with n_d = {P.shape[0]} examples, got {w.shape}")
        return w, P

    def drawing(self, points) -> Drawing:
        """The template's topology and style with the given (N, 2) points."""
        return self.template.with_points(points)

    # ------------------------------------------------------------------ saving
    def options(self) -> dict:
        """Constructor options beyond the template (saved by :meth:`to_dict`)."""
        return {}

    def to_dict(self) -> dict:
        """The map's name and options, JSON-able (family files store it; `rendering_map` reads it back)."""
        return {"name": self.name, **self.options()}

    @classmethod
    def from_dict(cls, d: dict, template: Drawing) -> RenderingMap:
        """Rebuild a map saved by :meth:`to_dict` for drawings of ``template``'s topology."""
        if not isinstance(d, dict) or "name" not in d:
            raise ValueError(f"a saved rendering map must be a dict with a 'name', got {d!r}")
        name = d["name"]
        if name not in _MAPS:
            raise ValueError(f"unknown rendering map {name!r}; choose one of {sorted(_MAPS)}")
        target = _MAPS[name]
        if cls is not RenderingMap and not issubclass(target, cls):
            raise ValueError(f"saved rendering map is {name!r}, not {cls.name!r}")
        opts = {k: v for k, v in d.items() if k != "name"}
        try:
            return target(template, **opts)
        except TypeError as e:
            raise ValueError(f"bad options {sorted(opts)} for the {name!r} rendering map: {e}") from None

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self._topology_text()}, {self.n_params} params)"

    # ------------------------------------------------------------------ subclass hooks
    def _params(self, pts: np.ndarray) -> np.ndarray:  # (k, N, 2) -> (k, n_params)
        raise NotImplementedError

    def _render(self, params: np.ndarray) -> np.ndarray:  # (k, n_params) -> (k, N, 2)
        raise NotImplementedError


class LinearMap(RenderingMap):
    """Parameters are the point coordinates, flattened (x0, y0, x1, y1, ...)."""

    name = "linear"
    linear = True

    def __init__(self, template: Drawing):
        super().__init__(template)
        self.n_params = 2 * self.n_points

    def _params(self, pts):
        return pts.reshape(len(pts), self.n_params).copy()

    def _render(self, params):
        return params.reshape(len(params), self.n_points, 2).copy()


class IntrinsicMap(RenderingMap):
    """Edge lengths and turning angles (Sederberg & Greenwood 1992).

    A curve of n >= 2 points has m edges (m = n-1 if open; m = n if closed, the last edge
    closing back to the first point) and is described by its first point (x, y), the direction
    ``theta`` of its first edge, its m-1 turning angles between consecutive edges, each in
    (-pi, pi], and its m edge lengths. A 1-point curve has only (x, y).

    The parameter vector is laid out by kind, curves in order within each block, so that
    rendering reads slices: ``[x0, y0, x1, y1, ...]`` (``position_slice``, 2 per curve), then
    one angle per edge (``angle_slice``: for each curve ``theta, turn_1, ..., turn_{m-1}``, the
    increments whose cumulative sum is the edge directions; ``theta_index`` locates the thetas),
    then one length per edge (``length_slice``). ``n_params`` = 2 * curves + 2 * edges.

    Angle branches: :meth:`params` of one drawing gives ``theta`` in (-pi, pi]; :meth:`params_batch`
    of several drawings (by default) moves each drawing's ``theta`` by a multiple of 2 pi to within
    pi of drawing 0's, so that blends turn the short way. Zero-length edges take the direction of
    the nearest earlier (else later) non-degenerate edge of their curve, so they add no turn.

    Rendering integrates directions (cumulative sums of the angles) and then edge vectors. On
    closed curves the blended edges do not generally sum to zero; the lengths are changed to
    ``L_i' = L_i (1 + mu . u_i)``, the minimiser of ``sum (L_i' - L_i)^2 / L_i`` subject to
    ``sum L_i' u_i = 0`` (u_i the edge unit directions, mu from a 2x2 Lagrange solve), so long
    edges absorb more of the error. Large corrections can make a length negative (an edge
    reversed); the curve still closes.
    """

    name = "intrinsic"
    linear = False

    def __init__(self, template: Drawing):
        super().__init__(template)
        n = np.asarray(self.counts, dtype=np.int64)
        closed = np.asarray(self.closed, dtype=bool)
        C = len(n)
        m = np.where(n > 1, np.where(closed, n, n - 1), 0)  # edges per curve
        E = int(m.sum())
        self._n_edges = E
        self.position_slice = slice(0, 2 * C)
        self.angle_slice = slice(2 * C, 2 * C + E)
        self.length_slice = slice(2 * C + E, 2 * C + 2 * E)
        self.n_params = 2 * C + 2 * E
        self._curve_edges = m
        self._curve_edge_start = np.concatenate([[0], np.cumsum(m)])[:-1]
        self._curve_maps: dict[int, tuple[IntrinsicMap, np.ndarray]] = {}
        self._starts = self.offsets[:-1]  # first point of every curve
        self._point_curve = np.repeat(np.arange(C), n)

        has = np.flatnonzero(m > 0)
        estart = np.concatenate([[0], np.cumsum(m)])[:-1]
        ecurve = np.repeat(np.arange(C), m)
        j = np.arange(E) - estart[ecurve]  # edge index within its curve
        self._e0 = self.offsets[ecurve] + j
        self._e1 = self.offsets[ecurve] + (j + 1) % n[ecurve]
        self._first_edge = estart[has]  # segment starts among the edges
        self._last_edge = self._first_edge + m[has] - 1
        self._edge_seg = np.repeat(np.arange(len(has)), m[has])
        self.theta_index = self.angle_slice.start + self._first_edge
        self._seg_closed = closed[has]
        self._any_closed = bool(self._seg_closed.any())
        # every point is its curve's start or the end of an edge: gather from [starts, edges]
        src = np.empty(self.n_points, dtype=np.int64)
        src[self._starts] = np.arange(C)
        drawn = j < n[ecurve] - 1  # a closed curve's last edge ends on the (stored) first point
        src[self._e0[drawn] + 1] = C + np.flatnonzero(drawn)
        self._point_src = src

    # ------------------------------------------------------------------ points -> params
    def _directions(self, V: np.ndarray, L: np.ndarray) -> np.ndarray:
        """Edge directions; zero-length edges borrow a neighbouring edge's direction in the curve."""
        phi = np.arctan2(V[..., 1], V[..., 0])
        zero = L == 0
        if zero.any():
            idx = np.arange(self._n_edges)
            seg_first = self._first_edge[self._edge_seg]
            seg_last = self._last_edge[self._edge_seg]
            fwd = np.maximum.accumulate(np.where(zero, seg_first, idx), axis=1)
            src = np.where(np.take_along_axis(zero, fwd, axis=1), -1, fwd)
            bwd = np.minimum.accumulate(np.where(zero, seg_last, idx)[:, ::-1], axis=1)[:, ::-1]
            src = np.where(src < 0, bwd, src)
            phi = np.take_along_axis(phi, src, axis=1)
        return phi

    def _params(self, pts):
        k = len(pts)
        out = np.empty((k, self.n_params))
        starts = np.take(pts, self._starts, axis=1)
        out[:, self.position_slice] = starts.reshape(k, 2 * len(self.counts))
        if self._n_edges:
            V = np.take(pts, self._e1, axis=1) - np.take(pts, self._e0, axis=1)
            L = np.hypot(V[..., 0], V[..., 1])
            phi = self._directions(V, L)
            inc = out[:, self.angle_slice]
            inc[:, 1:] = wrap_angle(np.diff(phi, axis=1))
            inc[:, self._first_edge] = wrap_angle(phi[:, self._first_edge])
            out[:, self.length_slice] = L
        return out

    def params_batch(self, points, unwrap: bool = True) -> np.ndarray:
        """Parameters (k, n_params) of k drawings.

        With ``unwrap`` (default) every drawing's first-edge directions are moved by multiples
        of 2 pi to lie within pi of drawing 0's, the branch on which blends are taken.
        """
        P = self._params(self._points_batch(points))
        if unwrap and len(P) > 1 and len(self.theta_index):
            t = P[:, self.theta_index]
            P[1:, self.theta_index] = t[0] + wrap_angle(t[1:] - t[0])
        return P

    # ------------------------------------------------------------------ params -> points
    def _closing_factor(self, L, c, s):
        """Per-edge factors (1 + mu . u_i) closing every closed curve (1 on open curves).

        mu solves M mu = -g with M = sum L u u^T and g = sum L u (the gap) per curve. Thin,
        nearly collinear curves make M ill-conditioned; their rows are solved again in each
        curve's principal frame of M, where M's small eigenvalue is computed without
        cancellation. Gaps at rounding level (below 1e-12 of the curve's length), and the
        across-the-line part of the gap of a curve collinear to 1e-10, are left alone rather
        than amplified.
        """
        st, seg = self._first_edge, self._edge_seg
        Lc, Ls = L * c, L * s
        total = np.add.reduceat(np.abs(L), st, axis=1)
        # mu does not depend on a curve's scale: use moments at unit total length (no underflow)
        total = np.where(total > 0, total, 1.0)
        gx = np.add.reduceat(Lc, st, axis=1) / total
        gy = np.add.reduceat(Ls, st, axis=1) / total
        a = np.add.reduceat(Lc * c, st, axis=1) / total  # M = [[a, b], [b, d]]
        b = np.add.reduceat(Lc * s, st, axis=1) / total
        d = np.add.reduceat(Ls * s, st, axis=1) / total
        det = a * d - b * b
        keep = self._seg_closed & (np.hypot(gx, gy) > 1e-12)
        thin = keep & ~(det > 1e-6 * (a + d) ** 2)
        det = np.where(thin | ~keep, 1.0, det)
        mux = np.where(keep, -(d * gx - b * gy) / det, 0.0)
        muy = np.where(keep, -(a * gy - b * gx) / det, 0.0)
        factor = 1.0 + np.take(mux, seg, axis=1) * c + np.take(muy, seg, axis=1) * s
        rows = np.flatnonzero(thin.any(axis=1))
        if len(rows):
            x2, y2 = a[rows] - d[rows], 2.0 * b[rows]
            f = self._closing_factor_thin(L[rows], c[rows], s[rows], x2, y2, keep[rows])
            factor[rows] = np.where(np.take(thin[rows], seg, axis=1), f, factor[rows])
        return factor

    def _closing_factor_thin(self, L, c, s, x2, y2, keep):
        """Closing factors solved in the principal frame of M (2 psi = atan2(y2, x2))."""
        st, seg = self._first_edge, self._edge_seg
        psi = 0.5 * np.arctan2(y2, x2)
        ce = np.take(np.cos(psi), seg, axis=1)
        se = np.take(np.sin(psi), seg, axis=1)
        p = c * ce + s * se  # u_i in the principal frame
        q = s * ce - c * se
        total = np.add.reduceat(np.abs(L), st, axis=1)
        L = L / np.take(np.where(total > 0, total, 1.0), seg, axis=1)
        Lp, Lq = L * p, L * q
        gp = np.add.reduceat(Lp, st, axis=1)
        gq = np.add.reduceat(Lq, st, axis=1)
        A = np.add.reduceat(Lp * p, st, axis=1)
        B = np.add.reduceat(Lp * q, st, axis=1)
        D = np.add.reduceat(Lq * q, st, axis=1)
        flat = ~(D > 1e-20 * A)  # collinear up to rounding: close along the line only
        det = np.where(flat, 1.0, A * D - B * B)
        mup = np.where(flat, -gp / np.where(A > 0, A, 1.0), -(D * gp - B * gq) / det) * keep
        muq = np.where(flat, 0.0, -(A * gq - B * gp) / det) * keep
        return 1.0 + np.take(mup, seg, axis=1) * p + np.take(muq, seg, axis=1) * q

    def _edges(self, params):
        """Edge directions' cosines and sines and the rendered (closing-corrected) lengths."""
        phi = segment_cumsum(params[:, self.angle_slice].copy(), self._first_edge, self._edge_seg)
        c, s = np.cos(phi), np.sin(phi)
        L = params[:, self.length_slice]
        if self._any_closed:
            L = L * self._closing_factor(L, c, s)
        return c, s, L

    def _render(self, params):
        k = len(params)
        pos = params[:, self.position_slice].reshape(k, len(self.counts), 2)
        if not self._n_edges:
            return pos.copy()
        c, s, L = self._edges(params)
        parts = np.concatenate([pos, np.stack([L * c, L * s], axis=-1)], axis=1)
        D = np.take(parts, self._point_src, axis=1)
        return segment_cumsum(D, self._starts, self._point_curve)

    def curve_map(self, curve: int) -> tuple[IntrinsicMap, np.ndarray]:
        """The intrinsic map of one curve alone and the indices of its parameters in this map's.

        ``params[..., index]`` is that curve's parameter vector (position, angles, lengths).
        """
        ci = int(curve)
        if ci not in self._curve_maps:
            e0, m = int(self._curve_edge_start[ci]), int(self._curve_edges[ci])
            edges = np.arange(e0, e0 + m)
            index = np.concatenate(
                [[2 * ci, 2 * ci + 1], self.angle_slice.start + edges, self.length_slice.start + edges]
            ).astype(np.int64)
            alone = Drawing([self.template.curves[ci]], closed=[self.closed[ci]])
            self._curve_maps[ci] = (IntrinsicMap(alone), index)
        return self._curve_maps[ci]

    def curve_points(self, point_index: int) -> int:
        """Points of the curve holding ``point_index``: what `blend_point` renders per blend."""
        return int(self.counts[int(self._point_curve[int(point_index)])])

    def blend_point(self, weights, example_params, point_index: int) -> np.ndarray:
        """(k, 2) position of one drawing point in k blends: renders that point's curve only.

        js/intrinsic_map.js renders the same way (curve alone, same order of operations), so
        the browser's handle positions equal these to rounding.
        """
        w, P = self._blend_args(weights, example_params)
        p = int(point_index)
        if not 0 <= p < self.n_points:
            raise ValueError(f"point index {point_index} is out of range: the drawings have {self.n_points} points")
        ci = int(self._point_curve[p])
        sub, index = self.curve_map(ci)
        local = p - int(self.offsets[ci])
        Pc = P[:, index]
        out = np.empty((len(w), 2))
        step = rows_per_chunk(sub.n_params + 2 * sub.n_points)
        for a in range(0, len(w), step):
            out[a : a + step] = sub._render(blend_params(w[a : a + step], Pc))[:, local]
        return out

    def rendered_lengths(self, params) -> np.ndarray:
        """Edge lengths as rendered, i.e. after the closing correction, curves and edges in order.

        (n_edges,) for one parameter vector, (k, n_edges) for a batch.
        """
        batch = np.ndim(params) == 2
        L = self._edges(self._params_array(params, batch=batch))[2]
        return L if batch else L[0]


_MAPS = {"linear": LinearMap, "intrinsic": IntrinsicMap}
MAP_NAMES = tuple(_MAPS)


def rendering_map(spec, template: Drawing) -> RenderingMap:
    """A rendering map for ``template``'s topology from a name, a saved dict or a map instance."""
    if isinstance(spec, RenderingMap):
        if spec.counts != list(template.counts) or spec.closed != list(template.closed):
            raise ValueError(
                f"rendering map is for {spec._topology_text()} but the drawings have "
                f"{len(template.curves)} curves with point counts {template.counts} "
                f"(closed {template.closed})"
            )
        return spec
    if isinstance(spec, dict):
        return RenderingMap.from_dict(spec, template)
    if isinstance(spec, str) and spec in _MAPS:
        return _MAPS[spec](template)
    raise ValueError(f"unknown rendering map {spec!r}; choose one of {sorted(_MAPS)}")
