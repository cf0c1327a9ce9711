"""The family file format (JSON, versioned, validated) and its answer journal.

File layout (format "sfwidgets.family", version 1)::

    {"format": "sfwidgets.family", "version": 1,
     "drawings": [{"curves": [[[x, y], ...], ...], "closed": [...], "style": [{...}, ...]}, ...],
     "names": [...], "rendering": {"name": "linear", ...},
     "strategy": "paper", "seed": 0, "max_level": 6,
     "events": [[question_id, legal], ...],  "n_events": <len(events)>,
     "current": [w0, ..., w_{n-1}] or null}

``events`` is the answer history in order (an id may appear more than once: a later
answer replaces an earlier one; undone answers are not stored). Beside the file,
``<file>.journal`` holds one JSON object per line for every answer ({"op": "answer",
"id", "legal"}) or undo ({"op": "undo", "id"}) given after the last save, each flushed
and fsync'd as it is written. Nothing is ever pickled or evaluated.
"""

from __future__ import annotations

import json
import os
import tempfile
import warnings
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

FORMAT = "sfwidgets.family"
VERSION = 1
MAX_FILE_BYTES = 512 * 1024 * 1024


class FamilyFileError(ValueError):
    """A family file (or its journal) that cannot be used, with the reason and the file."""


@dataclass
class FamilyFile:
    drawings: list
    names: list
    rendering: dict
    strategy: str
    seed: int
    max_level: int
    events: list
    current: list | None = None


def journal_path(path: Path) -> Path:
    return path.with_name(path.name + ".journal")


def write_family_file(path: Path, data: FamilyFile) -> None:
    """Atomic write: a temporary file in the same folder, fsync, then rename over the target."""
    payload = {"format": FORMAT, "version": VERSION, **asdict(data), "n_events": len(data.events)}
    text = json.dumps(payload, separators=(",", ":"), allow_nan=False)
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent or ".")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _fail(path: Path, msg: str):
    raise FamilyFileError(f"{path}: {msg}")


def _validate(path: Path, raw) -> FamilyFile:
    if not isinstance(raw, dict):
        _fail(path, "not a family file (the top level is not a JSON object)")
    if raw.get("format") != FORMAT:
        _fail(path, f"not a family file (format is {raw.get('format')!r}, expected {FORMAT!r})")
    if raw.get("version") != VERSION:
        _fail(path, f"unsupported family file version {raw.get('version')!r}; this sfwidgets reads version {VERSION}")
    required = {"drawings": list, "names": list, "rendering": dict, "strategy": str, "seed": int,
                "max_level": int, "events": list, "n_events": int}
    for key, typ in required.items():
        if key not in raw:
            _fail(path, f"missing field {key!r}")
        if not isinstance(raw[key], typ) or (typ is int and isinstance(raw[key], bool)):
            _fail(path, f"field {key!r} should be a {typ.__name__}, got {type(raw[key]).__name__}")
    if raw["n_events"] != len(raw["events"]):
        _fail(path, f"n_events says {raw['n_events']} but the file holds {len(raw['events'])} events (damaged or edited)")
    drawings = raw["drawings"]
    if len(drawings) < 2:
        _fail(path, f"a family needs at least 2 drawings, the file has {len(drawings)}")
    counts0 = None
    for i, d in enumerate(drawings):
        if not isinstance(d, dict) or not isinstance(d.get("curves"), list):
            _fail(path, f"drawing {i} has no list of curves")
        counts = []
        for c, curve in enumerate(d["curves"]):
            arr = np.asarray(curve, dtype=object)
            try:
                arr = np.asarray(curve, dtype=np.float64)
            except (TypeError, ValueError):
                _fail(path, f"drawing {i} curve {c}: points are not numbers")
            if arr.ndim != 2 or arr.shape[1] != 2 or len(arr) == 0:
                _fail(path, f"drawing {i} curve {c}: expected a non-empty list of [x, y] points, got shape {arr.shape}")
            if not np.all(np.isfinite(arr)):
                _fail(path, f"drawing {i} curve {c}: has a non-finite coordinate")
            counts.append(len(arr))
        for key in ("closed", "style"):
            if key in d and (not isinstance(d[key], list) or len(d[key]) != len(counts)):
                _fail(path, f"drawing {i}: {key!r} must be a list with one entry per curve ({len(counts)})")
        if counts0 is None:
            counts0 = counts
        elif counts != counts0:
            _fail(path, f"drawing {i} has point counts {counts}, drawing 0 has {counts0} (not registered)")
    if len(raw["names"]) != len(drawings):
        _fail(path, f"names has {len(raw['names'])} entries for {len(drawings)} drawings")
    if not isinstance(raw["rendering"].get("name"), str):
        _fail(path, "rendering has no name")
    for j, ev in enumerate(raw["events"]):
        if (not isinstance(ev, list) or len(ev) != 2 or not isinstance(ev[0], int) or isinstance(ev[0], bool)
                or not isinstance(ev[1], bool)):
            _fail(path, f"event {j} should be [question id, true/false], got {ev!r}")
    current = raw.get("current")
    if current is not None:
        w = np.asarray(current, dtype=np.float64) if isinstance(current, list) else None
        if w is None or w.shape != (len(drawings),):
            _fail(path, f"current should be {len(drawings)} weights, got {current!r}")
        if np.any(~np.isfinite(w)) or np.any(w < -1e-9) or abs(w.sum() - 1.0) > 1e-6:
            _fail(path, f"current weights {w.tolist()} are outside the interpolation simplex")
    return FamilyFile(drawings=drawings, names=raw["names"], rendering=raw["rendering"], strategy=raw["strategy"],
                      seed=raw["seed"], max_level=raw["max_level"], events=[(e[0], e[1]) for e in raw["events"]],
                      current=current)


def _reject_constant(name):
    raise ValueError(f"non-standard JSON constant {name}")


def read_family_file(path) -> tuple[FamilyFile, list[dict]]:
    """Read and validate a family file; returns it and the journal events written after it."""
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"no family file at {path}")
    size = path.stat().st_size
    if size > MAX_FILE_BYTES:
        _fail(path, f"file is {size} bytes, larger than the {MAX_FILE_BYTES} bytes allowed")
    try:
        raw = json.loads(path.read_text(encoding="utf-8"), parse_constant=_reject_constant)
    except (UnicodeDecodeError, ValueError, RecursionError) as exc:
        raise FamilyFileError(f"{path}: not valid JSON ({exc})") from None
    data = _validate(path, raw)
    return data, read_journal(path)


def read_journal(path: Path) -> list[dict]:
    """Events of `<path>.journal`; a torn last line (a kill during a write) is dropped with a warning."""
    jp = journal_path(Path(path))
    if not jp.exists():
        return []
    events = []
    lines = jp.read_bytes().split(b"\n")
    for n, line in enumerate(lines):
        if not line.strip():
            continue
        try:
            ev = json.loads(line.decode("utf-8"), parse_constant=_reject_constant)
        except (UnicodeDecodeError, ValueError):
            if n >= len(lines) - 2:
                warnings.warn(f"{jp}: dropped a torn last line (written when the kernel was killed)", stacklevel=2)
                continue
            raise FamilyFileError(f"{jp}: line {n + 1} is not valid JSON") from None
        ok = isinstance(ev, dict) and ev.get("op") in ("answer", "undo") and isinstance(ev.get("id"), int) \
            and not isinstance(ev.get("id"), bool) and (ev["op"] == "undo" or isinstance(ev.get("legal"), bool))
        if not ok:
            raise FamilyFileError(f"{jp}: line {n + 1} is not an answer or undo event: {line[:80]!r}")
        events.append(ev)
    return events


class Journal:
    """Append-only answer journal beside a family file; every line is fsync'd as written."""

    def __init__(self, path: Path, reset: bool):
        self.path = journal_path(Path(path))
        mode = "wb" if reset else "ab"
        self._fh = open(self.path, mode)
        if reset:
            os.fsync(self._fh.fileno())

    def append(self, event: dict) -> None:
        self._fh.write(json.dumps(event, separators=(",", ":")).encode("utf-8") + b"\n")
        self._fh.flush()
        os.fsync(self._fh.fileno())

    def close(self) -> None:
        if not self._fh.closed:
            self._fh.close()

    def __del__(self):
        try:
            self.close()
        except Exception:  # noqa: BLE001 - interpreter shutdown
            pass
