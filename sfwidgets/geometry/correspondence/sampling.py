"""Curves seen by arc length: even resampling, points at arc fractions, tangent and turning features.

Every curve of the correspondence is compared through a fixed number of samples spaced evenly
by arc length, so curves drawn with different tools (different point counts and spacing) look
alike when they have the same shape.
"""

from __future__ import annotations

import numpy as np

from ..registration import arc_table, resample_arc, reverse_closed

__all__ = ["oriented", "at_fractions", "even_fractions", "resample_even", "tangent_angles", "turning"]


def oriented(points: np.ndarray, closed: bool, flip: bool) -> np.ndarray:
    """The curve travelled backwards when ``flip`` (a closed curve keeps its start point)."""
    if not flip:
        return points
    return reverse_closed(points) if closed else points[::-1].copy()


def even_fractions(n: int, closed: bool) -> np.ndarray:
    """n arc-length fractions spaced evenly: [0, 1) for closed curves, [0, 1] for open ones."""
    return np.arange(n) / n if closed else np.linspace(0.0, 1.0, n)


def at_fractions(points: np.ndarray, closed: bool, fractions: np.ndarray) -> np.ndarray:
    """Points at arc-length fractions of the curve (taken modulo 1 on closed curves); they lie on it."""
    p, cum = arc_table(points, closed)
    f = np.mod(fractions, 1.0) if closed else np.clip(fractions, 0.0, 1.0)
    return resample_arc(p, cum, f * cum[-1])


def vertex_fractions(points: np.ndarray, closed: bool) -> np.ndarray:
    """Arc-length fraction of each vertex of the curve."""
    cum = arc_table(points, closed)[1]
    return cum[: len(points)] / cum[-1] if cum[-1] > 0 else even_fractions(len(points), closed)


def resample_even(points: np.ndarray, closed: bool, n: int) -> np.ndarray:
    """n points evenly spaced by arc length along the curve."""
    return at_fractions(points, closed, even_fractions(n, closed))


def tangent_angles(samples: np.ndarray, closed: bool) -> np.ndarray:
    """(..., n) direction of travel at each sample (central differences; one-sided at open ends)."""
    if closed:
        d = np.roll(samples, -1, axis=-2) - np.roll(samples, 1, axis=-2)
    else:
        d = np.gradient(samples, axis=-2)
    return np.arctan2(d[..., 1], d[..., 0])


def turning(samples: np.ndarray, closed: bool, smooth: float = 1.0) -> np.ndarray:
    """(..., n) turning angle at each sample (signed, radians), smoothed by a small Gaussian along the curve.

    Corners show as peaks and inflections as sign changes, whatever the curve's size.
    """
    seg = np.diff(np.concatenate([samples, samples[..., :1, :]], axis=-2) if closed else samples, axis=-2)
    ang = np.arctan2(seg[..., 1], seg[..., 0])
    if closed:
        turn = np.angle(np.exp(1j * (ang - np.roll(ang, 1, axis=-1))))
    else:
        inner = np.angle(np.exp(1j * np.diff(ang, axis=-1)))
        turn = np.concatenate([np.zeros(ang.shape[:-1] + (1,)), inner], axis=-1)
        turn = np.concatenate([turn, np.zeros(ang.shape[:-1] + (1,))], axis=-1)[..., : samples.shape[-2]]
    if smooth <= 0:
        return turn
    radius = int(np.ceil(3 * smooth))
    kernel = np.exp(-0.5 * (np.arange(-radius, radius + 1) / smooth) ** 2)
    kernel /= kernel.sum()
    n = turn.shape[-1]
    if closed:
        idx = (np.arange(n)[:, None] + np.arange(-radius, radius + 1)[None, :]) % n
    else:
        idx = np.clip(np.arange(n)[:, None] + np.arange(-radius, radius + 1)[None, :], 0, n - 1)
    return np.tensordot(turn[..., idx], kernel, axes=([-1], [0]))
