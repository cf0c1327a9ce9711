"""Argument checks of the public API: one helper per rule, so that every family and operation
refuses the same bad value with the same message (naming the argument, the value and the
accepted range) instead of truncating, coercing or failing later inside numpy.

This module imports nothing from sfwidgets: it sits below the geometry layer, and every layer
(geometry, complex, authoring, ops, persistence, family, composites) may use it.

The errors are `ArgumentError` (a ValueError, `sfwidgets.ArgumentError`) for a value out of
range, `ArgumentTypeError` (also a TypeError) for a value of the wrong kind and
`ArgumentIndexError` (also an IndexError) for an index out of range, so code that catches
ValueError, as the widgets' message handlers do, catches all three.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping

import numpy as np

#: one tolerance for convex weights: each entry >= -WEIGHT_TOL and |sum - 1| <= WEIGHT_TOL
WEIGHT_TOL = 1e-9
#: largest |coordinate| of a drawing or a target point. Squared distances and the 2 x 2
#: determinants of tugging (4th powers) stay far from overflow (about 1e77) below it.
MAX_COORDINATE = 1e15
#: most rows of a morph (a 60 frames/s animation of 27 minutes)
MAX_MORPH_STEPS = 100_000
#: most weight rows `sample` returns in one call (160 MiB peak for 3 drawings)
MAX_SAMPLES = 1_000_000
#: most drawings one call renders (sample_drawings, morph_drawings, upcoming): a Drawing
#: object costs about 0.8 kB and 0.1 ms beyond its points (sample_drawings(10**6) took 5.9 GB)
MAX_DRAWINGS = 100_000
#: most points of the drawings one call renders: 160 MB of float64 coordinates
MAX_DRAWN_POINTS = 10_000_000
#: most bytes of rendered images one structure may hold (a nonlinear map's mesh vertex images)
MAX_IMAGE_BYTES = 2 * 2**30


class ArgumentError(ValueError):
    """An argument of a public function is outside its accepted range."""


class ArgumentTypeError(ArgumentError, TypeError):
    """An argument of a public function is of the wrong kind (e.g. a float where an int is meant)."""


class ArgumentIndexError(ArgumentError, IndexError):
    """An index argument is outside 0..n-1."""


def is_int(value) -> bool:
    """True for Python and numpy integers, False for bools (and everything else)."""
    return isinstance(value, numbers.Integral) and not isinstance(value, (bool, np.bool_))


def _bound(v) -> str:
    return f"{v:,}" if is_int(v) else f"{v:g}"


def _range_text(minimum, maximum, open_min: bool = False) -> str:
    parts = []
    if minimum is not None:
        parts.append(f"{'>' if open_min else '>='} {_bound(minimum)}")
    if maximum is not None:
        parts.append(f"<= {_bound(maximum)}")
    return " and ".join(parts)


def check_int(name: str, value, minimum: int | None = None, maximum: int | None = None) -> int:
    """value as an int, refusing bools, floats (even 2.0: no silent truncation) and values
    outside [minimum, maximum]."""
    if not is_int(value):
        rng = _range_text(minimum, maximum)
        raise ArgumentTypeError(f"{name} must be an integer{' ' + rng if rng else ''}, got {value!r}")
    v = int(value)
    if (minimum is not None and v < minimum) or (maximum is not None and v > maximum):
        raise ArgumentError(f"{name} must be an integer {_range_text(minimum, maximum)}, got {v:,}")
    return v


def check_index(name: str, value, n: int) -> int:
    """value as an index into n items (an int in 0..n-1); out of range is an IndexError too."""
    if not is_int(value):
        raise ArgumentTypeError(f"{name} must be an integer index in 0..{n - 1}, got {value!r}")
    v = int(value)
    if not 0 <= v < n:
        raise ArgumentIndexError(f"{name} {v} is out of range (outside 0..{n - 1})")
    return v


def check_seed(name: str, value, allow_none: bool = False):
    """A random seed: a nonnegative int (or None where a fresh random stream is meant)."""
    if value is None and allow_none:
        return None
    return check_int(name, value, minimum=0)


def check_float(
    name: str, value, minimum: float | None = None, maximum: float | None = None, *, open_min: bool = False
) -> float:
    """value as a finite float (bools and non-numbers refused) in [minimum, maximum]
    ((minimum, maximum] with open_min)."""
    rng = _range_text(minimum, maximum, open_min)
    what = f"a finite number{' ' + rng if rng else ''}"
    if not isinstance(value, numbers.Real) or isinstance(value, (bool, np.bool_)):
        raise ArgumentTypeError(f"{name} must be {what}, got {value!r}")
    v = float(value)
    if (
        not math.isfinite(v)
        or (minimum is not None and (v <= minimum if open_min else v < minimum))
        or (maximum is not None and v > maximum)
    ):
        raise ArgumentError(f"{name} must be {what}, got {v!r}")
    return v


def check_bool_label(name: str, value) -> bool:
    """A legal/illegal label: True/False, a numpy bool, or the integers 0 and 1. Anything else
    ("no", None, 2, nan, []) is refused rather than read by its truthiness."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if is_int(value) and int(value) in (0, 1):
        return bool(value)
    raise ArgumentTypeError(f"{name} must be True or False (or 1 / 0), got {value!r} of type {type(value).__name__}")


def check_weights(name: str, w, n_d: int, rows: bool = False, normalise: bool = False) -> np.ndarray:
    """Convex weights over n_d drawings as a float64 array: shape (n_d,) (or (k, n_d) with
    rows), finite, every entry >= -WEIGHT_TOL, every sum within WEIGHT_TOL of 1.

    normalise: clip the (tolerated) negative entries to 0 and divide by the sum, so the result
    is exactly convex."""
    shape = f"(k, {n_d})" if rows else f"({n_d},)"
    try:
        a = np.array(w, dtype=np.float64)
    except (TypeError, ValueError):
        raise ArgumentTypeError(f"{name} must be {n_d} convex weights {shape}, got {w!r}") from None
    if not rows:
        a = a.reshape(-1) if a.size == n_d else a
    if a.ndim != (2 if rows else 1) or a.shape[-1] != n_d:
        got = f"got shape {a.shape}: {w!r}" if a.size <= 12 else f"got shape {a.shape}"
        raise ArgumentError(f"{name} must have {n_d} weights (convex, shape {shape}), {got}")
    A = a.reshape(-1, n_d)
    bad = (
        ~np.isfinite(A).all(axis=1)
        | (A.min(axis=1, initial=0.0) < -WEIGHT_TOL)
        | (np.abs(A.sum(axis=1) - 1.0) > WEIGHT_TOL)
    )
    if bad.any():
        r = int(np.argmax(bad))
        where = f" (row {r})" if rows else ""
        raise ArgumentError(
            f"{name}{where} must be convex weights (finite, >= 0, sum 1 within {WEIGHT_TOL:g}), got {A[r].tolist()}"
        )
    if normalise:
        A = np.clip(A, 0.0, None)
        A /= A.sum(axis=1, keepdims=True)
        a = A.reshape(a.shape)
    return a


def check_coordinates(name: str, points) -> np.ndarray:
    """(n, 2) float64 points that are finite and within +-MAX_COORDINATE; the message names
    the first bad point."""
    try:
        a = np.array(points, dtype=np.float64)
    except (TypeError, ValueError):
        raise ArgumentTypeError(f"{name} must be (x, y) coordinates, got {points!r}") from None
    if a.ndim != 2 or a.shape[1] != 2:
        raise ArgumentError(f"{name}: expected an (n, 2) array of points, got shape {a.shape}")
    if a.size and not np.abs(a).max() <= MAX_COORDINATE:  # one pass; NaN fails the comparison too
        finite = np.isfinite(a).all(axis=1)
        if not finite.all():
            raise ArgumentError(f"{name}: point {int(np.argmin(finite))} has a NaN or infinite coordinate")
        i = int(np.argmax(np.abs(a).max(axis=1)))
        raise ArgumentError(
            f"{name}: point {i} = {a[i].tolist()} has a coordinate beyond +-{MAX_COORDINATE:g} "
            "(the largest sfwidgets computes with exactly; rescale the drawing)"
        )
    return a


def check_drawing_budget(what: str, k: int, n_points: int) -> None:
    """Refuse a call that would render more than MAX_DRAWINGS drawings or MAX_DRAWN_POINTS
    points in all (k drawings of n_points)."""
    if k > MAX_DRAWINGS:
        raise ArgumentError(
            f"{what}: {k:,} drawings are more than the {MAX_DRAWINGS:,} one call renders "
            "(sfwidgets.checks.MAX_DRAWINGS); ask for fewer, or in batches"
        )
    if k * n_points > MAX_DRAWN_POINTS:
        raise ArgumentError(
            f"{what}: {k:,} drawings of {n_points:,} points are {k * n_points:,} points, more than "
            f"the {MAX_DRAWN_POINTS:,} one call renders (sfwidgets.checks.MAX_DRAWN_POINTS); "
            "ask for fewer, or in batches"
        )


class ArgumentKeyError(ArgumentError, KeyError):
    """A name argument (a glyph, an axis, a set id) is not one of those accepted."""

    def __str__(self) -> str:  # KeyError would quote the whole message
        return str(self.args[0]) if self.args else ""


def check_key(name: str, value, choices, what: str = "one of", shown: int = 12):
    """value if it is in ``choices`` (a str key; a non-str is a type error); else an
    ArgumentKeyError listing up to ``shown`` of the accepted keys."""
    if not isinstance(value, str):
        raise ArgumentTypeError(f"{name} must be a str ({what}), got {value!r} of type {type(value).__name__}")
    if value not in choices:
        listed = sorted(choices)
        more = f", ... ({len(listed):,} in all)" if len(listed) > shown else ""
        raise ArgumentKeyError(f"{name} {value!r} is not {what}: {', '.join(map(repr, listed[:shown]))}{more}")
    return value


def check_mapping_list(name: str, value, what: str = "dicts", allow_empty: bool = False) -> list:
    """value as a list of Mappings (a list or tuple of dicts). One bare Mapping is refused with
    the hint to wrap it in a list; so is an empty list unless ``allow_empty``."""
    if isinstance(value, Mapping):
        raise ArgumentTypeError(f"{name} must be a list of {what}; got one dict {dict(value)!r}: wrap it in a list")
    if isinstance(value, (str, bytes)) or not hasattr(value, "__iter__"):
        raise ArgumentTypeError(f"{name} must be a list of {what}, got {value!r} of type {type(value).__name__}")
    items = list(value)
    if not items and not allow_empty:
        raise ArgumentError(f"{name} must be a non-empty list of {what}, got an empty list")
    for i, item in enumerate(items):
        if not isinstance(item, Mapping):
            raise ArgumentTypeError(f"{name}[{i}] must be a dict, got {item!r} of type {type(item).__name__}")
    return items


def check_image_budget(what: str, k: int, n_points: int, why: str) -> None:
    """Refuse, before allocating, ``k`` rendered images of ``n_points`` points (float64) beyond
    MAX_IMAGE_BYTES; the message gives the estimate and ``why`` they are needed."""
    need = 16 * int(k) * int(n_points)
    if need > MAX_IMAGE_BYTES:
        raise ArgumentError(
            f"{what} needs {k:,} rendered drawings of {n_points:,} points ({why}): "
            f"{need / 2**30:.1f} GiB, more than the {MAX_IMAGE_BYTES / 2**30:g} GiB allowed "
            "(sfwidgets.checks.MAX_IMAGE_BYTES); use rendering='linear', fewer points per curve, "
            "or a coarser complex"
        )


def check_tug_handles(point_index, target_xy, n_points: int) -> tuple[list[int], np.ndarray]:
    """The dragged points of a tug and their targets: a point index or a list of them (each in
    0..n_points-1, at least one) and (h, 2) finite targets, one (x, y) per point ((2,) for one)."""
    if np.ndim(point_index) == 0:
        handles = [check_index("point_index", point_index, n_points)]
    else:
        handles = [check_index(f"point_index[{i}]", p, n_points) for i, p in enumerate(point_index)]
        if not handles:
            raise ValueError("point_index must name at least one point, got an empty list")
    targets = np.asarray(target_xy, dtype=np.float64)
    if targets.shape == (2,) and len(handles) == 1:
        targets = targets[None]
    if targets.shape != (len(handles), 2):
        raise ValueError(
            f"target_xy must be {'(2,)' if len(handles) == 1 else f'({len(handles)}, 2)'} finite "
            f"coordinates, one (x, y) per handle point; got {np.asarray(target_xy).tolist()}"
        )
    return handles, check_coordinates("target_xy", targets)
