"""Where the figures put things: the triangle and tetrahedron of weights, views and frames.

The corners of the interpolation triangle (3 drawings) and of the regular tetrahedron (4),
orthographic views (azimuth, elevation) of the tetrahedron, and `Frame`, which maps unit
figure coordinates to pixels. The 3-D widget uses `corner_positions` and `view_direction`
too, so the interactive and the static figures show one orientation.
"""

from __future__ import annotations

import numpy as np

# Corners of the interpolation triangle in figure units (circumradius 1, y down): drawing 1 on
# top, 2 bottom left, 3 bottom right.
TRIANGLE = np.array([[0.0, -1.0], [-np.sqrt(3) / 2, 0.5], [np.sqrt(3) / 2, 0.5]])
# A regular tetrahedron with circumradius 1 standing on a face (z up): drawing 1 on top.
TETRA = np.vstack(
    [
        [0.0, 0.0, 1.0],
        np.column_stack(
            [
                np.sqrt(8 / 9) * np.cos(np.radians([-90.0, 30.0, 150.0])),
                np.sqrt(8 / 9) * np.sin(np.radians([-90.0, 30.0, 150.0])),
                np.full(3, -1.0 / 3),
            ]
        ),
    ]
)

#: the (azimuth, elevation) in degrees complex_figure draws a tetrahedron from by default
DEFAULT_VIEW = (24.0, 16.0)


def corner_positions(n_d: int) -> np.ndarray:
    """(n_d, 3) where the figures put the corner of drawing i, for 3 or 4 drawings, scaled to
    edge length 1: x right, y up; the triangle lies in z = 0 with drawing 1 on top, the
    tetrahedron stands on a face (z up) with drawing 1 on top. The 3-D view uses the same
    positions, so the interactive and the static figures show one orientation."""
    if n_d == 3:
        U = np.column_stack([TRIANGLE[:, 0], -TRIANGLE[:, 1], np.zeros(3)])  # figures' y points down
    elif n_d == 4:
        U = TETRA
    else:
        raise ValueError(f"corner_positions is for 3 or 4 drawings, got {n_d}")
    return U / np.linalg.norm(U[0] - U[1])


def view_direction(view=DEFAULT_VIEW) -> np.ndarray:
    """The unit vector from the centre toward the viewer for a view (azimuth, elevation) in degrees."""
    return view_basis(view)[2]


def view_basis(view) -> np.ndarray:
    """(3, 3) rows: screen right, screen up and the direction toward the viewer, for a view
    (azimuth, elevation) in degrees (orthographic; world z is up)."""
    try:
        az, el = (float(v) for v in view)
    except (TypeError, ValueError):
        raise ValueError(f"view must be (azimuth, elevation) in degrees, got {view!r}") from None
    a, e = np.radians(az), np.radians(el)
    right = np.array([-np.sin(a), np.cos(a), 0.0])
    toward = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
    up = np.cross(toward, right)
    return np.stack([right, up, toward])


def project3(X: np.ndarray, basis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """3-D points -> ((k, 2) screen x/y with y down, (k,) depth: larger is nearer)."""
    S = X @ basis.T
    return np.column_stack([S[:, 0], -S[:, 1]]), S[:, 2]


class Frame:
    """Maps unit figure coordinates to pixels: centre (cx, cy), scale r."""

    def __init__(self, cx: float, cy: float, r: float):
        self.c = np.array([cx, cy])
        self.r = r

    def __call__(self, U) -> np.ndarray:
        return self.c + self.r * np.asarray(U, dtype=np.float64)

    @classmethod
    def fit(cls, U, x: float, y: float, w: float, h: float) -> Frame:
        """The frame that fits unit points U (k, 2) centred into the box (x, y, w, h)."""
        U = np.asarray(U, dtype=np.float64)
        lo, hi = U.min(axis=0), U.max(axis=0)
        r = min(w / max(hi[0] - lo[0], 1e-9), h / max(hi[1] - lo[1], 1e-9))
        mid = (lo + hi) / 2
        return cls(x + w / 2 - r * mid[0], y + h / 2 - r * mid[1], r)


def weights_xy(W, n_d: int, basis=None) -> tuple[np.ndarray, np.ndarray]:
    """Weights (k, n_d) -> unit figure coordinates (k, 2) and depth (k,) (0 for the triangle)."""
    W = np.atleast_2d(np.asarray(W, dtype=np.float64))
    if W.shape[1] != n_d:
        raise ValueError(f"weights must have {n_d} columns (one per drawing), got shape {W.shape}")
    if n_d == 3:
        return W @ TRIANGLE, np.zeros(len(W))
    if n_d == 4:
        return project3(W @ TETRA, basis)
    raise ValueError(f"figures show 3 or 4 drawings (a triangle or a tetrahedron), got {n_d}")
