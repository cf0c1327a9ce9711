"""The single-handle tug loop in scalar Python, step for step as js/tug_math.js's tugStep.

`tugging.tug` runs here when one point is dragged and nothing is pinned (the interactive
case). Every array it touches per iteration is tiny (a few candidate simplices of at most six
vertices), so numpy's per-call overhead, about a microsecond a call and hundreds of calls an
iteration, would cost more than the arithmetic: plain floats take a tenth of the time
(benchmarks/bench_tug.py). The vectorised loop in `tugging` stays for several handles and
pins, and tests/test_tugging.py checks that the two agree.
"""

from __future__ import annotations

import math

import numpy as np

# the tolerances of the tug (tugging.py and js/tug_math.js use the same values)
ZERO = 1e-12  # a local coordinate <= ZERO is 0 (the point is on the opposite face)
PINV_RCOND = 1e-10  # relative eigenvalue cutoff of pinv(A A^T)
IMPROVE_RTOL = 1e-9  # x scale: smaller improvements count as no progress (blocked)
TIE_RTOL = 1e-12  # x scale: candidates this close to the best count as tied


def _solve2(ax: list, ay: list, c0: float, c1: float) -> tuple[float, float]:
    """pinv(A^T A) c for one candidate (rows = vertices), the closed form of tug_math.js."""
    n = len(ax)
    a = b = d = 0.0
    for i in range(n):
        a = a + ax[i] * ax[i]
    for i in range(n):
        b = b + ax[i] * ay[i]
    for i in range(n):
        d = d + ay[i] * ay[i]
    det = 0.0
    for i in range(n):
        for j in range(i + 1, n):
            cross = ax[i] * ay[j] - ax[j] * ay[i]
            det = det + cross * cross
    half = (a - d) * 0.5
    disc = math.sqrt(half * half + b * b)
    l1 = (a + d) * 0.5 + disc
    if not l1 > 0.0:
        return 0.0, 0.0
    if det / l1 > PINV_RCOND * l1:
        return (d * c0 - b * c1) / det, (a * c1 - b * c0) / det
    ux, uy = (l1 - d, b) if a >= d else (b, l1 - a)
    nu = math.sqrt(ux * ux + uy * uy)
    if not nu > 0.0:
        nu = 1.0
    ux, uy = ux / nu, uy / nu
    proj = (ux * c0 + uy * c1) / l1
    return ux * proj, uy * proj


def _direction(hx: list, hy: list, lam: list, c0: float, c1: float) -> list:
    """The tangent direction of one candidate, fixing coordinates that would leave it."""
    n = len(hx)
    fixed = [False] * n
    dlam = [0.0] * n
    for _ in range(n + 1):
        nf = fixed.count(False)
        mx = my = 0.0
        for i in range(n):
            mx = mx + (0.0 if fixed[i] else hx[i])
        for i in range(n):
            my = my + (0.0 if fixed[i] else hy[i])
        mx, my = mx / max(nf, 1), my / max(nf, 1)
        ax = [0.0 if fixed[i] else hx[i] - mx for i in range(n)]
        ay = [0.0 if fixed[i] else hy[i] - my for i in range(n)]
        wx, wy = _solve2(ax, ay, c0, c1)
        dlam = [(0.0 + ax[i] * wx + ay[i] * wy) if (not fixed[i] and nf >= 2) else 0.0 for i in range(n)]
        grew = False
        for i in range(n):
            if not fixed[i] and lam[i] <= ZERO and dlam[i] < 0.0:
                fixed[i] = True
                grew = True
        if not grew:
            break
    return dlam


def tug_single(
    simplex_rows: list,
    incidence: list,
    H: np.ndarray,
    s: int,
    lam: np.ndarray,
    target,
    scale: float,
    tol: float,
    max_iter: int,
):
    """Run the tug loop for one handle.

    simplex_rows: every mesh simplex's vertex list (no padding); incidence: per vertex, the
    simplices containing it (sorted arrays); H (m, 2) the handle's position at every mesh vertex;
    s, lam: the start simplex and its local coordinates (padded to n_max). Returns
    (simplex, local (n_max,), blocked, iterations, distances).
    """
    n_max = len(lam)
    tx, ty = float(target[0]), float(target[1])
    loc = [float(v) for v in lam[: len(simplex_rows[s])]]
    Hx, Hy = H[:, 0], H[:, 1]

    def position(rows, loc):
        hx = Hx[rows].tolist()
        hy = Hy[rows].tolist()
        px = py = 0.0
        for i in range(len(rows)):
            px = px + loc[i] * hx[i]
            py = py + loc[i] * hy[i]
        return px, py

    px, py = position(simplex_rows[s], loc)
    c0, c1 = tx - px, ty - py
    dist = math.sqrt(c0 * c0 + c1 * c1)
    history = [dist]
    blocked = False
    it = 0
    while it < max_iter and dist > tol:  # within tol (0 included) is reached, not blocked
        rows = simplex_rows[s]
        support = {v: lv for v, lv in zip(rows, loc) if lv > ZERO}
        sv = list(support)
        cand = incidence[sv[0]]
        for v in sv[1:]:
            cand = np.intersect1d(cand, incidence[v], assume_unique=True)
        best = None
        best_obj = math.inf
        results = []
        for j in cand.tolist():
            cr = simplex_rows[j]
            lamc = [support.get(v, 0.0) for v in cr]
            hx = Hx[cr].tolist()
            hy = Hy[cr].tolist()
            dlam = _direction(hx, hy, lamc, c0, c1)
            qx = qy = 0.0
            for i in range(len(cr)):
                qx = qx + dlam[i] * hx[i]
                qy = qy + dlam[i] * hy[i]
            ti = [lamc[i] / -dlam[i] if dlam[i] < 0.0 else math.inf for i in range(len(cr))]
            t = min(1.0, min(ti))
            rx, ry = c0 - t * qx, c1 - t * qy
            obj = math.sqrt(rx * rx + ry * ry)
            best_obj = min(best_obj, obj)
            results.append((j, lamc, dlam, ti, t, obj))
        for r in results:
            if r[5] <= best_obj + TIE_RTOL * scale:
                best = r
                break
        assert best is not None  # results hold the simplex of the current point, and one is within the tie
        if dist - best[5] <= IMPROVE_RTOL * scale:
            blocked = True
            break
        j, lamc, dlam, ti, t, _ = best
        step = []
        for i in range(len(lamc)):
            v = lamc[i] + t * dlam[i]
            if (dlam[i] < 0.0 and ti[i] <= t) or v <= ZERO:
                v = 0.0
            step.append(v)
        total = 0.0
        for v in step:
            total = total + v
        loc = [v / total for v in step]
        s = j
        px, py = position(simplex_rows[s], loc)
        c0, c1 = tx - px, ty - py
        dist = math.sqrt(c0 * c0 + c1 * c1)
        history.append(dist)
        it += 1
    local = np.zeros(n_max)
    local[: len(loc)] = loc
    return s, local, blocked, it, history
