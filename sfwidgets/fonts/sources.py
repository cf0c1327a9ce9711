"""Opening a font from any source, once per process.

``open_font`` accepts a path (str or ``os.PathLike``), an open fontTools ``TTFont``, the font
file's bytes, or a binary file-like object; TTF, OTF, WOFF and WOFF2 alike (fontTools reads the
flavour from the data; WOFF2 needs brotli). Opening a large variable font costs seconds (Material
Symbols: a 4 MB WOFF2 of 6,646 glyphs), so an opened font is kept in a small per-process cache
keyed by the SHA-256 of its bytes: a second call with the same font, under any path or as bytes,
reuses it. An open ``TTFont`` is used as given (and remembered by identity, so that what is
derived from it, such as its substitution tables, is also computed once).
"""

from __future__ import annotations

import hashlib
import io
import os
import threading
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path

from ..checks import ArgumentError, ArgumentTypeError

_FONTS_HINT = "install the fonts extra: pip install sfwidgets[fonts]"
#: how many opened fonts the cache keeps (least recently used ones are dropped)
CACHE_SIZE = 8

_cache: OrderedDict[object, LoadedFont] = OrderedDict()
_lock = threading.Lock()


def fonttools():
    """The fontTools pieces sfwidgets uses: (TTFont, DecomposingRecordingPointPen)."""
    try:
        from fontTools.pens.recordingPen import DecomposingRecordingPointPen
        from fontTools.ttLib import TTFont
    except ImportError as exc:
        raise ImportError(f"sfwidgets.fonts needs fontTools ({_FONTS_HINT})") from exc
    return TTFont, DecomposingRecordingPointPen


@dataclass(eq=False)
class LoadedFont:
    """An opened font and what is derived from it once (filled in lazily by the other modules)."""

    ttfont: object
    key: object
    derived: dict = field(default_factory=dict)

    def memo(self, name: str, make):
        """``make()`` computed once per font under ``name``."""
        if name not in self.derived:
            self.derived[name] = make()
        return self.derived[name]


def _read_bytes(source, name: str) -> bytes:
    if isinstance(source, (bytes, bytearray, memoryview)):
        return bytes(source)
    if isinstance(source, (str, os.PathLike)):
        path = Path(source)
        if not path.is_file():
            raise FileNotFoundError(f"{name}: no font file at {str(path)!r}")
        return path.read_bytes()
    if hasattr(source, "read"):
        data = source.read()
        if not isinstance(data, (bytes, bytearray)):
            raise ArgumentTypeError(f"{name}: the file-like object must be opened in binary mode ('rb')")
        return bytes(data)
    raise ArgumentTypeError(
        f"{name} must be a font path, an open fontTools TTFont, the font's bytes or a binary file-like "
        f"object, got {type(source).__name__}"
    )


def open_font(source, name: str = "font") -> LoadedFont:
    """The ``LoadedFont`` of ``source`` (see the module docstring), from the cache when it was
    opened before in this process."""
    TTFont, _ = fonttools()
    if isinstance(source, LoadedFont):
        return source
    if isinstance(source, TTFont):
        key: object = ("ttfont", id(source))
        with _lock:
            hit = _cache.get(key)
            if hit is not None and hit.ttfont is source:
                _cache.move_to_end(key)
                return hit
        loaded = LoadedFont(source, key)
    else:
        data = _read_bytes(source, name)
        key = hashlib.sha256(data).hexdigest()
        with _lock:
            hit = _cache.get(key)
            if hit is not None:
                _cache.move_to_end(key)
                return hit
        try:
            ttfont = TTFont(io.BytesIO(data), lazy=None)
        except Exception as exc:  # fontTools raises TTLibError, struct.error, ... on non-fonts
            raise ArgumentError(f"{name}: could not read a font from it ({type(exc).__name__}: {exc})") from exc
        loaded = LoadedFont(ttfont, key)
    with _lock:
        _cache[key] = loaded
        while len(_cache) > CACHE_SIZE:
            _cache.popitem(last=False)
    return loaded


def clear_font_cache() -> None:
    """Forget every opened font (the next call opens it again)."""
    with _lock:
        _cache.clear()
