"""Plane-geometry helpers that tools/make_examples.py draws the bundled example sets with.

Angles are in degrees, clockwise from screen-up (SVG is y-down); every function is
deterministic, so the generated SVG files are reproducible.
"""

from __future__ import annotations

import numpy as np

from sfwidgets.geometry.drawing import Drawing

DECIMALS = 2  # coordinates are rounded so that the SVG files stay readable


def drawing(curves, closed, style) -> Drawing:
    return Drawing([np.round(np.asarray(c, float), DECIMALS) + 0.0 for c in curves], closed=closed, style=style)


def unit(angle_deg) -> np.ndarray:
    """Unit vector(s) at ``angle_deg`` measured clockwise from screen-up (SVG is y-down)."""
    a = np.radians(angle_deg)
    return np.stack([np.sin(a), -np.cos(a)], axis=-1)


def rotate(pts: np.ndarray, angle_deg: float, about=(0.0, 0.0)) -> np.ndarray:
    """Rotate clockwise on screen by ``angle_deg`` about ``about``."""
    a = np.radians(angle_deg)
    m = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    about = np.asarray(about, dtype=float)
    return (np.asarray(pts, dtype=float) - about) @ m.T + about


def place(pts, angle_deg=0.0, scale=1.0, at=(0.0, 0.0), mirror=False) -> np.ndarray:
    """Mirror (x -> -x), scale, rotate and translate local points."""
    p = np.asarray(pts, dtype=float) * np.array([-1.0 if mirror else 1.0, 1.0]) * scale
    return rotate(p, angle_deg) + np.asarray(at, dtype=float)


def arc(center, radius, a0, a1, n, endpoint=True) -> np.ndarray:
    """Points on a circle, angles in degrees clockwise from screen-up."""
    return np.asarray(center, dtype=float) + radius * unit(np.linspace(a0, a1, n, endpoint=endpoint))


def stroke_path(start, headings_deg, lengths, n_per) -> np.ndarray:
    """Polyline integrating a heading that varies linearly over each piece.

    ``headings_deg`` has one more entry than ``lengths``: piece i turns from heading i
    to heading i+1 while covering lengths[i] with n_per[i] samples.
    """
    steps = []
    for i, (length, n) in enumerate(zip(lengths, n_per)):
        h = np.linspace(headings_deg[i], headings_deg[i + 1], n + 1)
        steps.append((length / n) * unit((h[:-1] + h[1:]) / 2))
    start = np.asarray(start, dtype=float)
    return np.vstack([start, start + np.cumsum(np.vstack(steps), axis=0)])
