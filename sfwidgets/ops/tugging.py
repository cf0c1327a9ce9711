"""Tugging: drag a point of the drawing and move the weights with it (Ngo et al. 2000, as
summarised in the paper's "Tugging").

State: a mesh simplex and local barycentric coordinates lam (aligned with the simplex's
columns in ``mesh.simplex_array``). The handle's image position is ``lam @ H_s`` with
``H = space.handle_positions(point)`` (exact for the linear map, the piecewise-linear
approximation of `ImageSpace` otherwise). Each iteration:

1. candidates = every mesh simplex containing the current point's support (vertices with
   lam > ZERO): the current simplex, its neighbours across the face the point is on, and
   (being maximal) nothing else;
2. per candidate, the least-squares minimum-norm change on the tangent space (sum dlam = 0)
   toward the target, ``dlam_F = A^T pinv(A A^T) c`` with ``A = J_F - mean over columns``
   and c = target - position; coordinates that are 0 and would go negative are fixed at 0
   and the solve repeated ("slide along the face");
3. walk each candidate's direction up to its first face (t <= 1); pick the candidate whose
   walk leaves the handle closest to the target (ties within TIE_RTOL go to the lowest
   simplex index); if none gets closer by more than IMPROVE_RTOL, stop with blocked=True.

The 2 x 2 pseudo-inverse is a fixed closed form (determinant by Cauchy-Binet, relative
eigenvalue cutoff PINV_RCOND) and every small sum runs in index order without BLAS, so
js/tug_math.js, which implements the same steps, produces the same numbers. The per-step
cost depends only on the simplex size and the number of candidates, not on N.

Several handles: ``point_index`` a list and ``target_xy`` (h, 2) stack their rows in J.
``pinned`` points add rows ``pin_weight * H_q`` with their start positions as targets; the
quantity that never increases is then the sum of squares over handle and pin rows, and
``distance`` reports the handles' part only.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np

from ..checks import check_float, check_index, check_int, check_tug_handles
from ..geometry.simplex import barycentric_in
from .imagespace import ImageSpace
from .tug_scalar import IMPROVE_RTOL, PINV_RCOND, TIE_RTOL, ZERO, tug_single

__all__ = ["TugResult", "tug", "tug_state"]

TOL_RTOL = 1e-9  # x scale: default distance at which the target counts as reached
MAX_PIN_WEIGHT = 1e6  # pin rows weigh at most this much more than handle rows (squares stay finite)
ENGINES = ("auto", "scalar", "numpy")


@dataclass(frozen=True)
class TugResult:
    """weights (n_d,); simplex (mesh index) and local (n_max,) coordinates of the end state;
    blocked: stopped short of the target because no direction gets closer; iterations;
    distance: the handles' final distance to their targets; distances: after every iteration."""

    weights: np.ndarray
    simplex: int
    local: np.ndarray
    blocked: bool
    iterations: int
    distance: float
    distances: tuple = ()


def tug_state(space: ImageSpace, w, simplex: int | None = None) -> tuple[int, np.ndarray]:
    """(mesh simplex, (n_max,) local coordinates) of weights w; ``simplex`` is tried first."""
    mesh = space.mesh
    w = np.asarray(w, dtype=np.float64)
    if w.shape != (mesh.n_d,):
        raise ValueError(f"weights must be a ({mesh.n_d},) vector, got shape {w.shape}")
    n_max = mesh.simplex_array.shape[1]
    if simplex is not None:
        j = int(simplex)
        if not 0 <= j < len(mesh):
            raise ValueError(f"simplex {simplex} is not a simplex of the mesh (0..{len(mesh) - 1})")
        lam, resid = barycentric_in(w[None], mesh.simplex_points(j))
        if lam.min() >= -1e-9 and resid[0] <= 1e-9:
            local = np.zeros(n_max)
            local[: len(lam[0])] = np.clip(lam[0], 0.0, None) / np.clip(lam[0], 0.0, None).sum()
            return j, local
    s, loc = mesh.locate(w[None])
    if s[0] < 0:
        raise ValueError(
            f"weights {np.round(w, 6).tolist()} are not inside the complex: tug starts from a legal drawing"
        )
    return int(s[0]), np.nan_to_num(loc[0])


#: numpy reduces a contiguous last axis of at most this many entries strictly in index order
#: (tests/test_tugging.py checks it); longer sums take the explicit loop
ORDERED_REDUCE_MAX = 7


def _seq_sum(x: np.ndarray, axis: int = -1) -> np.ndarray:
    """Sum over one axis in index order (no pairwise/BLAS reordering), as js/tug_math.js does."""
    if axis not in (-1, x.ndim - 1):
        x = np.ascontiguousarray(np.moveaxis(x, axis, -1))
    n = x.shape[-1]
    if 0 < n <= ORDERED_REDUCE_MAX:
        return np.add.reduce(np.ascontiguousarray(x), axis=-1)
    acc = np.zeros(x.shape[:-1])
    for i in range(n):
        acc = acc + x[..., i]
    return acc


@cache
def _pairs(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Index pairs (i, j), i < j, in the order i = 0, 1, ...; j = i + 1, ..."""
    i, j = np.triu_indices(n, k=1)
    return i, j


def _solve(A: np.ndarray, c: np.ndarray) -> np.ndarray:
    """pinv(A^T A) c for every candidate: A (C, n, r) rows = vertices, c (r,) -> (C, r)."""
    C, n, r = A.shape
    if r != 2:
        M = np.einsum("cia,cib->cab", A, A)
        return np.einsum("cab,b->ca", np.linalg.pinv(M, rcond=PINV_RCOND, hermitian=True), c)
    ax, ay = A[..., 0], A[..., 1]
    a, b, d = _seq_sum(ax * ax), _seq_sum(ax * ay), _seq_sum(ay * ay)
    pi, pj = _pairs(n)
    cross = ax[:, pi] * ay[:, pj] - ax[:, pj] * ay[:, pi]
    det = _seq_sum(cross * cross) if len(pi) else np.zeros(C)
    half = (a - d) * 0.5
    disc = np.sqrt(half * half + b * b)
    l1 = (a + d) * 0.5 + disc
    pos = l1 > 0.0
    safe_l1 = np.where(pos, l1, 1.0)
    l2 = det / safe_l1
    full = pos & (l2 > PINV_RCOND * l1)
    safe_det = np.where(full, det, 1.0)
    wx_full = (d * c[0] - b * c[1]) / safe_det
    wy_full = (a * c[1] - b * c[0]) / safe_det
    use_a = a >= d
    ux = np.where(use_a, l1 - d, b)
    uy = np.where(use_a, b, l1 - a)
    nu = np.sqrt(ux * ux + uy * uy)
    nu = np.where(nu > 0.0, nu, 1.0)
    ux, uy = ux / nu, uy / nu
    proj = (ux * c[0] + uy * c[1]) / safe_l1
    wx = np.where(full, wx_full, np.where(pos, ux * proj, 0.0))
    wy = np.where(full, wy_full, np.where(pos, uy * proj, 0.0))
    return np.stack([wx, wy], axis=1)


def _directions(Hc: np.ndarray, lam: np.ndarray, c: np.ndarray, valid: np.ndarray) -> np.ndarray:
    """Tangent directions (C, n) of every candidate, fixing coordinates that would leave it."""
    C, n, r = Hc.shape
    fixed = ~valid
    dlam = np.zeros((C, n))
    for _ in range(n + 1):
        free = ~fixed
        nf = free.sum(axis=1)
        mean = _seq_sum(np.where(free[..., None], Hc, 0.0), axis=1) / np.maximum(nf, 1)[:, None]
        A = np.where(free[..., None], Hc - mean[:, None, :], 0.0)
        wv = _solve(A, c)
        dlam = _seq_sum(A * wv[:, None, :])
        dlam = np.where(free & (nf >= 2)[:, None], dlam, 0.0)
        new_fix = free & (lam <= ZERO) & (dlam < 0.0)
        if not new_fix.any():
            break
        fixed = fixed | new_fix
    return dlam


def _position(Hs: np.ndarray, lam: np.ndarray) -> np.ndarray:
    """lam @ Hs in index order: Hs (..., n, r), lam (..., n) -> (..., r)."""
    return _seq_sum(lam[..., None] * Hs, axis=-2)


def _norm(v: np.ndarray) -> np.ndarray:
    return np.sqrt(_seq_sum(v * v))


def tug(
    space: ImageSpace,
    w,
    point_index,
    target_xy,
    pinned=None,
    max_iter: int = 64,
    simplex: int | None = None,
    tol: float | None = None,
    pin_weight: float = 1.0,
    engine: str = "auto",
) -> TugResult:
    """Move weights w so that drawing point(s) ``point_index`` go toward ``target_xy``.

    point_index: an int (target_xy (2,)) or a list of h ints (target_xy (h, 2)). pinned: point
    indices to hold where they are. simplex: a mesh simplex containing w (skips point location).
    tol: stop when the handles are this close or closer, not blocked (default 1e-9 x the handles'
    extent over the mesh; 0 stops only at the exact target).
    engine: "scalar" (one handle, no pins: plain-float loop of `tug_scalar`, the fast path),
    "numpy" (the vectorised loop, any handles and pins) or "auto" (scalar where it applies).
    """
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {', '.join(map(repr, ENGINES))}, got {engine!r}")
    mesh = space.mesh
    n = space.n_points
    handles, T = check_tug_handles(point_index, target_xy, n)
    pins = [] if pinned is None else [check_index("pinned point", q, n) for q in np.atleast_1d(pinned).tolist()]
    if set(pins) & set(handles):
        raise ValueError(f"points {sorted(set(pins) & set(handles))} are both dragged and pinned")
    max_iter = check_int("max_iter", max_iter, minimum=0)
    pin_weight = check_float("pin_weight", pin_weight, minimum=0.0, maximum=MAX_PIN_WEIGHT)
    if tol is not None:
        tol = check_float("tol", tol, minimum=0.0)
    s, lam = tug_state(space, w, simplex)
    Hh = np.concatenate([space.handle_positions(p) for p in handles], axis=1)  # (m, 2h)
    scale = float(np.ptp(Hh, axis=0).max()) or 1.0
    sa = mesh.simplex_array
    targets = T.reshape(-1)
    if pins:
        Hp = pin_weight * np.concatenate([space.handle_positions(q) for q in pins], axis=1)
        H = np.concatenate([Hh, Hp], axis=1)
        verts = sa[s]
        start = _position(np.where((verts >= 0)[:, None], Hp[verts], 0.0), lam)
        targets = np.concatenate([targets, start])
    else:
        H = Hh
    n_h = Hh.shape[1]
    tol = TOL_RTOL * scale if tol is None else float(tol)
    incidence = mesh.vertex_simplices
    if engine == "scalar" and (pins or len(handles) != 1):
        raise ValueError("engine='scalar' drags one point with nothing pinned; use engine='numpy' or 'auto'")
    if engine != "numpy" and not pins and len(handles) == 1:
        rows = space.cached("simplex_rows", lambda sp: [list(t) for t in sp.mesh.simplices])
        s, lam, blocked, it, history = tug_single(rows, incidence, Hh, s, lam, T[0], scale, tol, int(max_iter))
        return _result(mesh, s, lam, blocked, it, history)

    def state(s, lam):
        verts = sa[s]
        p = _position(np.where((verts >= 0)[:, None], H[verts], 0.0), lam)
        c = targets - p
        return c, float(_norm(c)), float(_norm(c[:n_h]))

    c, obj, dist = state(s, lam)
    history = [dist]
    blocked = False
    it = 0
    while it < max_iter and dist > tol:  # within tol (0 included) is reached, not blocked
        verts = sa[s]
        support = verts[(lam > ZERO) & (verts >= 0)]
        cand = incidence[support[0]]
        for v in support[1:]:
            cand = np.intersect1d(cand, incidence[v], assume_unique=True)
        cv = sa[cand]  # (C, n)
        valid = cv >= 0
        lamc = np.zeros(cv.shape)
        for v, lv in zip(support.tolist(), lam[(lam > ZERO) & (verts >= 0)].tolist()):
            lamc[cv == v] = lv
        Hc = np.where(valid[..., None], H[cv], 0.0)
        dlam = _directions(Hc, lamc, c, valid)
        q = _position(Hc, dlam)
        neg = dlam < 0.0
        ti = np.where(neg, lamc / np.where(neg, -dlam, 1.0), np.inf)
        t = np.minimum(1.0, ti.min(axis=1))
        new_obj = _norm(c[None, :] - t[:, None] * q)
        choice = int(np.flatnonzero(new_obj <= new_obj.min() + TIE_RTOL * scale)[0])
        if obj - new_obj[choice] <= IMPROVE_RTOL * scale:
            blocked = True
            break
        step = lamc[choice] + t[choice] * dlam[choice]
        step[neg[choice] & (ti[choice] <= t[choice])] = 0.0
        step[step <= ZERO] = 0.0
        lam = step / _seq_sum(step)
        s = int(cand[choice])
        c, obj, dist = state(s, lam)
        history.append(dist)
        it += 1
    return _result(mesh, s, lam, blocked, it, history)


def _result(mesh, s: int, lam: np.ndarray, blocked: bool, it: int, history) -> TugResult:
    verts = mesh.simplex_array[s]
    weights = _position(np.where((verts >= 0)[:, None], mesh.points[verts], 0.0), lam)
    return TugResult(
        weights=weights,
        simplex=s,
        local=lam,
        blocked=blocked,
        iterations=it,
        distance=history[-1],
        distances=tuple(history),
    )
