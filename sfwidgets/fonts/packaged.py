"""The glyph families packaged in ``sfwidgets/data/fonts`` (Roboto Flex masters with labels)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..checks import ArgumentKeyError
from ..geometry.drawing import Drawing
from .outlines import GLYPH_STYLE

FONT_DATA = Path(__file__).resolve().parents[1] / "data" / "fonts"


def glyph_families() -> list[str]:
    """Set ids of the packaged glyph families."""
    return sorted(p.stem for p in FONT_DATA.glob("*.json"))


def load_glyph_family(set_id: str) -> tuple[list[Drawing], dict]:
    """Drawings (one per master, as stored: font units, y up) and the JSON metadata of a packaged family."""
    path = FONT_DATA / f"{set_id}.json"
    if not path.is_file():
        raise ArgumentKeyError(f"no packaged glyph family {set_id!r}; available: {glyph_families()}")
    meta = json.loads(path.read_text(encoding="utf-8"))
    drawings = []
    for m, contours in enumerate(meta["contours"]):
        curves = []
        for c, contour in enumerate(contours):
            a = np.asarray(contour, dtype=np.float64)
            if a.ndim != 2 or a.shape[1] != 2 or len(a) < 3:
                raise ValueError(f"{path.name}: master {m} contour {c} is not a list of at least 3 [x, y] points")
            curves.append(a)
        drawings.append(Drawing(curves, closed=[True] * len(curves), style=[dict(GLYPH_STYLE) for _ in curves]))
    return drawings, meta
