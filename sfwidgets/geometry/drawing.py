"""Drawing: curves (polylines, open or closed) with a style per curve.

A drawing's *image vector* is all of its point coordinates concatenated; ``points``
gives them as an (N, 2) array with the curves in order.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Iterable, Sequence

import numpy as np

from ..checks import check_coordinates
from ..fileio import atomic_write

DEFAULT_STYLE = {"stroke": "currentColor", "fill": "none", "stroke-width": 2.0}

# SVG text is written by ``svg_write`` and read by ``svg_read``, which build on this module. They
# hand their functions in here when they are imported (``sfwidgets.geometry`` imports both, and
# Python runs that package before this module), so Drawing's SVG methods need no import back up.
_SVG_IO: dict[str, Callable] = {}


def provide_svg_io(**functions: Callable) -> None:
    """Install the SVG functions behind Drawing's methods: ``write`` (``to_svg``), ``png``
    (``_repr_png_``) and ``read`` (``from_svg``). Called by ``svg_write`` and ``svg_read``."""
    unknown = set(functions) - {"write", "png", "read"}
    if unknown:
        raise ValueError(f"provide_svg_io takes write, png and read, got {sorted(unknown)}")
    _SVG_IO.update(functions)


def _svg_io(name: str) -> Callable:
    try:
        return _SVG_IO[name]
    except KeyError:
        raise RuntimeError(
            f"Drawing's SVG {name!r} function is not installed: import sfwidgets.geometry (its svg_read "
            "and svg_write modules install it)"
        ) from None


class Drawing:
    """Curves with per-curve style; immutable by convention (operations return new drawings).

    Parameters
    ----------
    curves : sequence of (n_i, 2) array-likes (at least one)
        The polylines. A closed curve does not repeat its first point at the end. They are
        copied and kept read-only: a drawing cannot change under a family made from it.
        Coordinates must be finite and within +-1e15 (`checks.MAX_COORDINATE`).
    closed : sequence of bool, or a bool for every curve (default: all open)
    style : sequence of dicts (SVG presentation attributes: stroke, fill,
        stroke-width, opacity, ...), one per curve; missing entries take defaults.
    """

    __slots__ = ("curves", "closed", "style", "_points")
    _points: np.ndarray | None

    def __init__(self, curves: Sequence, closed=None, style=None):
        arrays = []
        for i, curve in enumerate(curves):
            a = check_coordinates(f"curve {i}", curve)  # a copy: finite, within +-MAX_COORDINATE
            if len(a) == 0:
                raise ValueError(f"curve {i}: is empty (a curve needs at least one point)")
            a.setflags(write=False)  # frozen: a family made from this drawing keeps what it saw
            arrays.append(a)
        n = len(arrays)
        if n == 0:
            raise ValueError("a drawing needs at least one curve, got none")
        if closed is None or isinstance(closed, (bool, np.bool_)):
            closed = [bool(closed)] * n
        closed = [bool(c) for c in closed]
        if len(closed) != n:
            raise ValueError(f"closed has {len(closed)} entries for {n} curves")
        if style is None:
            style = [{} for _ in range(n)]
        style = [check_style(s, f"curve {i}") for i, s in enumerate(style)]
        if len(style) != n:
            raise ValueError(f"style has {len(style)} entries for {n} curves")
        self.curves = arrays
        self.closed = closed
        self.style = style
        self._points = None

    # ------------------------------------------------------------------ topology
    @property
    def counts(self) -> list[int]:
        """Number of points per curve."""
        return [len(c) for c in self.curves]

    @property
    def offsets(self) -> np.ndarray:
        """Start index of every curve in ``points``, plus the total at the end."""
        return np.concatenate([[0], np.cumsum(self.counts)]).astype(np.int64)

    @property
    def n_points(self) -> int:
        """Number of points, all curves together."""
        return int(sum(self.counts))

    def same_topology(self, other: Drawing) -> bool:
        """True if ``other`` has the same point count per curve and the same closed flags (so the two can blend)."""
        return self.counts == other.counts and self.closed == other.closed

    # ------------------------------------------------------------------ geometry
    @property
    def points(self) -> np.ndarray:
        """(N, 2) array of all points, curves concatenated in order (read-only view)."""
        if self._points is None:
            pts = np.concatenate(self.curves, axis=0) if self.curves else np.zeros((0, 2))
            pts.setflags(write=False)
            self._points = pts
        return self._points

    @property
    def image_vector(self) -> np.ndarray:
        """The drawing as one flat vector (x0, y0, x1, y1, ...)."""
        return self.points.reshape(-1)

    def with_points(self, points) -> Drawing:
        """A drawing with this topology and style but new point positions ((N, 2) or flat)."""
        pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        if len(pts) != self.n_points:
            raise ValueError(f"expected {self.n_points} points for this topology, got {len(pts)}")
        off = self.offsets
        curves = [pts[off[i] : off[i + 1]] for i in range(len(self.curves))]
        return Drawing(curves, closed=self.closed, style=self.style)

    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of all points."""
        p = self.points
        return (float(p[:, 0].min()), float(p[:, 1].min()), float(p[:, 0].max()), float(p[:, 1].max()))

    # ------------------------------------------------------------------ SVG
    def to_svg(self, **kwargs) -> str:
        """Standalone SVG text with a fitted viewBox and the curves' styles."""
        return _svg_io("write")(self, **kwargs)

    def save_svg(self, path, **kwargs) -> None:
        """Write `to_svg` (with these keywords) to ``path`` as UTF-8, atomically (a crash leaves the
        old file or the new one, never half of one; links and non-regular targets are refused)."""
        atomic_write(path, self.to_svg(**kwargs).encode("utf-8"), error=OSError)

    def _repr_svg_(self) -> str:
        return self.to_svg(width=240)

    def _repr_png_(self) -> bytes:
        """The same picture as PNG, which an untrusted notebook shows (it does not show SVG)."""
        return _svg_io("png")(self._repr_svg_())

    @classmethod
    def from_svg(cls, source, **kwargs) -> Drawing:
        """Read a drawing from SVG text or a file path (see ``geometry.svg_read``)."""
        return _svg_io("read")(source, **kwargs)

    # ------------------------------------------------------------------ plain data
    def to_dict(self) -> dict:
        """Plain JSON-able curves, closed flags and styles (read back by `from_dict`)."""
        return {
            "curves": [c.tolist() for c in self.curves],
            "closed": list(self.closed),
            "style": [dict(s) for s in self.style],
        }

    @classmethod
    def from_dict(cls, data: dict) -> Drawing:
        """The drawing that `to_dict` wrote."""
        return cls(data["curves"], closed=data.get("closed"), style=data.get("style"))

    def __repr__(self) -> str:
        return f"Drawing({len(self.curves)} curves, {self.n_points} points)"

    def __eq__(self, other) -> bool:
        if not isinstance(other, Drawing):
            return NotImplemented
        return (
            self.closed == other.closed
            and self.style == other.style
            and self.counts == other.counts
            and all(np.array_equal(a, b) for a, b in zip(self.curves, other.curves))
        )

    __hash__ = None  # type: ignore[assignment]  # mutable: equal drawings may differ later


def check_style(style, where: str = "curve") -> dict:
    """A curve's style as a flat dict of attribute names to strings or finite numbers (None: no style).

    The one rule for styles, at construction and when a family file is read: a family saves
    what it was built from and can always load it again. numpy numbers become Python numbers.
    """
    if style is None:
        return {}
    if not isinstance(style, dict):
        raise ValueError(
            f"{where}: style should map names to strings or numbers, got {type(style).__name__} {str(style)[:60]}"
        )
    out = {}
    for key, value in style.items():
        if isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_)):
            value = int(value) if isinstance(value, numbers.Integral) else float(value)
            ok = math.isfinite(value)
        else:
            ok = isinstance(value, str)
        if not isinstance(key, str) or not ok:
            raise ValueError(
                f"{where}: style should map names to strings or numbers, got {key!r}: {value!r} in {str(style)[:80]}"
            )
        out[key] = value
    return out


def stack_points(drawings: Iterable[Drawing]) -> np.ndarray:
    """(n_d, N, 2) array of registered drawings' points; raises if topologies differ."""
    drawings = list(drawings)
    if not drawings:
        raise ValueError("no drawings given")
    first = drawings[0]
    for i, d in enumerate(drawings[1:], start=1):
        if d.counts != first.counts or d.closed != first.closed:
            where = ""
            if len(d.curves) == len(first.curves):
                c = next(
                    c for c in range(len(d.curves)) if d.counts[c] != first.counts[c] or d.closed[c] != first.closed[c]
                )
                where = (
                    f"curve {c} has {d.counts[c]} points (closed {d.closed[c]}) against "
                    f"{first.counts[c]} (closed {first.closed[c]}) in drawing 0; "
                )
            raise ValueError(
                where + f"drawing {i} is not registered to drawing 0: "
                f"{len(d.curves)} curves with point counts {d.counts} (closed {d.closed}) against "
                f"{len(first.curves)} curves with point counts {first.counts} (closed {first.closed}); "
                "call sfwidgets.register(drawings) first"
            )
    return np.stack([d.points for d in drawings])
