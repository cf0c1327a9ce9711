"""The family file format (JSON, versioned, validated) and its answer journal.

File layout (format "sfwidgets.family", version 1)::

    {"format": "sfwidgets.family", "version": 1,
     "drawings": [{"curves": [[[x, y], ...], ...], "closed": [...], "style": [{...}, ...]}, ...],
     "names": [...], "rendering": {"name": "linear", ...},
     "strategy": "paper", "seed": 0, "max_level": 6,
     "events": [[question_id, legal], ...],  "n_events": <len(events)>,
     "current": [w0, ..., w_{n-1}] or null, "surrogate": "simplex", "fill": false}

``surrogate`` and ``fill`` (the "adaptive" surrogate's metric and the build's mesh filling its
leaf budget, `Family`) are optional: a file without them (written before they existed) loads
with "simplex" and false, as it was authored.

``events`` is the answer history in order (an id may appear more than once: a later
answer replaces an earlier one; undone answers are not stored). Beside the file,
``<file>.journal`` holds one JSON object per line for every answer ({"op": "answer",
"id", "legal"}) or undo ({"op": "undo", "id"}) given after the last save, each flushed
and fsync'd as it is written. Its first line, {"op": "base", "events_sha256": ...}, is the
hash of the answer history (``events``) of the file it continues: a save that was killed
after renaming the new file into place but before starting a new journal leaves a journal
whose events are already in the file; the file's history hash then differs, so they are
not replayed twice. (Editing other fields, such as names, keeps the journal valid.) Only
plain JSON is read: no Python objects are rebuilt and no code is run.

Validation on load refuses, with the file and the field named: another format or version,
a missing or mistyped field, drawings that are not registered (curve counts, point counts,
closed flags), non-finite or non-numeric coordinates, styles that are not flat dicts, an
unknown rendering map or strategy, a max_level out of range or with more than
MAX_SAMPLE_POINTS sample points, a negative seed, malformed events, an n_events that does
not match (a tampered count) and current weights outside the interpolation simplex.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import warnings
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from .checks import check_weights, is_int
from .fileio import atomic_write, read_regular_file
from .geometry.drawing import check_style

FORMAT = "sfwidgets.family"
VERSION = 1
MAX_FILE_BYTES = 512 * 1024 * 1024
MAX_DRAWINGS = 6  # one complex covers at most 6 drawings (authoring.questions)
MAX_LEVEL = 12
MAX_SAMPLE_POINTS = 1_000_000  # sample points up to max_level: a bound on the work a file can ask for


class FamilyFileError(ValueError):
    """A family file (or its journal) that cannot be used, with the reason and the file."""


@dataclass
class FamilyFile:
    """What a family file holds, as plain JSON-able values: the drawings, names, rendering map,
    question strategy, seed and deepest level, the answer events and the current weights."""

    drawings: list
    names: list
    rendering: dict
    strategy: str
    seed: int
    max_level: int
    events: list
    current: list | None = None
    surrogate: str = "simplex"
    fill: bool = False


def journal_path(path: Path) -> Path:
    return path.with_name(path.name + ".journal")


def write_family_file(path: Path, data: FamilyFile, lock: bool = False) -> int | None:
    """Atomic write (`fileio.atomic_write`): a kill at any moment leaves either the old file or the new
    one (and maybe a stray ``.<name>.*.tmp`` file that nothing reads). An existing file's permissions
    are kept; a symbolic link or a non-regular file (``/dev/null``) is refused, never written through.
    With ``lock=True`` returns the new file's descriptor, flock'ed before it was renamed into place.
    """
    return write_json_file(path, family_payload(data), events_digest(data.events), lock)


def family_payload(data: FamilyFile) -> dict:
    """A family file's JSON object: format, version, the `FamilyFile` fields and ``n_events``
    (also what a product file holds per part and a union per member)."""
    # fields() not asdict(): asdict deep-copies every point list (seconds for a large family)
    fields_ = {f.name: getattr(data, f.name) for f in fields(data)}
    events = data.events
    return {"format": FORMAT, "version": VERSION, **fields_, "n_events": len(events) if isinstance(events, list) else 0}


def write_json_file(path: Path, payload: dict, digest: str, lock: bool = False) -> int | None:
    """Write a family (or composite) file atomically, remembering its history hash `digest`."""
    text = json.dumps(payload, separators=(",", ":"), allow_nan=False)
    path = Path(path)
    fd = atomic_write(path, text.encode("utf-8"), error=FamilyFileError, lock=lock)
    remember_digest(path, digest)
    return fd


def _fail(path: Path, msg: str):
    raise FamilyFileError(f"{path}: {msg}")


def require_fields(path: Path, raw: dict, fields: dict) -> None:
    """FamilyFileError unless every key of `fields` is in the JSON object `raw` with the type
    it maps to (an int field takes an int, never a bool)."""
    for key, typ in fields.items():
        if key not in raw:
            _fail(path, f"missing field {key!r}")
        if not (is_int(raw[key]) if typ is int else isinstance(raw[key], typ)):
            _fail(path, f"field {key!r} should be a {typ.__name__}, got {type(raw[key]).__name__}")


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _sample_points(n_d: int, max_level: int) -> int:
    """Sample points of every level up to max_level: the grid of the finest level, C(2^L + d, d)."""
    return math.comb(2**max_level + n_d - 1, n_d - 1)


def _curve_array(path: Path, where: str, curve) -> np.ndarray:
    if not isinstance(curve, list) or not curve:
        _fail(path, f"{where}: expected a non-empty list of [x, y] points, got {type(curve).__name__}")
    shaped = all(type(pt) is list and len(pt) == 2 for pt in curve)
    # map(type, ...) runs in C; bools and numeric strings must not slip through np.asarray
    if not shaped or not set(map(type, itertools.chain.from_iterable(curve))) <= {int, float}:
        for j, pt in enumerate(curve):
            if not isinstance(pt, list) or len(pt) != 2 or not (_is_number(pt[0]) and _is_number(pt[1])):
                _fail(path, f"{where}: point {j} should be [x, y] with two numbers, got {str(pt)[:60]}")
    arr = np.asarray(curve, dtype=np.float64)
    if not np.all(np.isfinite(arr)):
        _fail(path, f"{where}: point {int(np.argwhere(~np.isfinite(arr))[0][0])} has a non-finite coordinate")
    return arr


def validate_drawings(path: Path, drawings: list, max_drawings: int = MAX_DRAWINGS) -> None:
    """Registered drawings as a file holds them (dicts of curves, closed flags, styles), or FamilyFileError."""
    if not isinstance(drawings, list) or not 2 <= len(drawings) <= max_drawings:
        _fail(
            path,
            f"a family needs 2 to {max_drawings} drawings, the file has "
            f"{len(drawings) if isinstance(drawings, list) else type(drawings).__name__}",
        )
    counts0 = closed0 = None
    for i, d in enumerate(drawings):
        if not isinstance(d, dict) or not isinstance(d.get("curves"), list) or not d["curves"]:
            _fail(path, f"drawing {i} has no list of curves")
        counts = [len(_curve_array(path, f"drawing {i} curve {c}", curve)) for c, curve in enumerate(d["curves"])]
        closed = d.get("closed", [False] * len(counts))
        if not isinstance(closed, list) or len(closed) != len(counts) or not all(isinstance(v, bool) for v in closed):
            _fail(path, f"drawing {i}: 'closed' must be a list of {len(counts)} true/false values, one per curve")
        style = d.get("style", [{}] * len(counts))
        if not isinstance(style, list) or len(style) != len(counts):
            _fail(path, f"drawing {i}: 'style' must be a list with one dict per curve ({len(counts)})")
        for c, st in enumerate(style):
            if st is None:
                _fail(path, f"drawing {i} curve {c}: style should map names to strings or numbers, got null")
            try:
                check_style(st, f"drawing {i} curve {c}")
            except ValueError as exc:
                _fail(path, str(exc))
        if counts0 is None:
            counts0, closed0 = counts, closed
        elif counts != counts0:
            _fail(path, f"drawing {i} has point counts {counts}, drawing 0 has {counts0} (not registered)")
        elif closed != closed0:
            c = next(c for c, (a, b) in enumerate(zip(closed, closed0)) if a != b)
            _fail(
                path,
                f"drawing {i} curve {c} is {'closed' if closed[c] else 'open'}, in drawing 0 it is "
                f"{'closed' if closed0[c] else 'open'} (not registered)",
            )


def _validate(path: Path, raw) -> FamilyFile:
    from .authoring.metric import SURROGATES
    from .authoring.questions import STRATEGIES
    from .geometry.rendering import MAP_NAMES as RENDERINGS

    if not isinstance(raw, dict):
        _fail(path, "not a family file (the top level is not a JSON object)")
    if raw.get("format") != FORMAT:
        _fail(path, f"not a family file (format is {str(raw.get('format'))[:60]!r}, expected {FORMAT!r})")
    if raw.get("version") != VERSION or not is_int(raw.get("version")):
        _fail(
            path,
            f"unsupported family file version {str(raw.get('version'))[:20]}; this sfwidgets reads version {VERSION}",
        )
    required = {
        "drawings": list,
        "names": list,
        "rendering": dict,
        "strategy": str,
        "seed": int,
        "max_level": int,
        "events": list,
        "n_events": int,
    }
    require_fields(path, raw, required)
    if raw["n_events"] != len(raw["events"]):
        _fail(
            path, f"n_events says {raw['n_events']} but the file holds {len(raw['events'])} events (damaged or edited)"
        )
    drawings = raw["drawings"]
    validate_drawings(path, drawings)
    n_d = len(drawings)
    try:
        check_names(raw["names"], n_d)
    except ValueError as exc:
        _fail(path, str(exc))
    if not isinstance(raw["rendering"].get("name"), str) or raw["rendering"]["name"] not in RENDERINGS:
        _fail(
            path,
            f"unknown rendering map {str(raw['rendering'].get('name'))[:40]!r}; expected one of {sorted(RENDERINGS)}",
        )
    if raw["strategy"] not in STRATEGIES:
        _fail(path, f"unknown strategy {raw['strategy'][:40]!r}; expected one of {', '.join(STRATEGIES)}")
    if raw["seed"] < 0:
        _fail(path, f"seed must be >= 0, got {raw['seed']}")
    level = raw["max_level"]
    if not 1 <= level <= MAX_LEVEL:
        _fail(path, f"max_level must be between 1 and {MAX_LEVEL}, got {level}")
    if _sample_points(n_d, level) > MAX_SAMPLE_POINTS:
        _fail(
            path,
            f"max_level {level} with {n_d} drawings means {_sample_points(n_d, level)} sample points, "
            f"more than the {MAX_SAMPLE_POINTS} allowed",
        )
    check_events(path, raw["events"])
    surrogate, fill = raw.get("surrogate", "simplex"), raw.get("fill", False)
    if surrogate not in SURROGATES:
        _fail(path, f"unknown surrogate {str(surrogate)[:40]!r}; expected one of {', '.join(SURROGATES)}")
    if not isinstance(fill, bool):
        _fail(path, f"field 'fill' should be true or false, got {str(fill)[:40]}")
    current = raw.get("current")
    if current is not None:
        if not isinstance(current, list) or len(current) != n_d or not all(_is_number(v) for v in current):
            _fail(path, f"current should be {n_d} weights, got {str(current)[:80]}")
        try:
            check_weights("current", current, n_d)
        except ValueError:
            _fail(path, f"current weights {current} are outside the interpolation simplex")
    return FamilyFile(
        drawings=drawings,
        names=raw["names"],
        rendering=raw["rendering"],
        strategy=raw["strategy"],
        seed=raw["seed"],
        max_level=raw["max_level"],
        events=[(e[0], e[1]) for e in raw["events"]],
        current=current,
        surrogate=surrogate,
        fill=fill,
    )


def check_names(names, n_d: int) -> list[str]:
    """Names of a family's drawings: n_d strings (the one rule, at construction and on load)."""
    names = list(names)
    if len(names) != n_d or not all(isinstance(n, str) for n in names):
        raise ValueError(f"names should be {n_d} strings, one per drawing, got {str(names)[:80]}")
    return names


def check_events(path: Path, events, where: str = "") -> None:
    """An answer history as a file holds it: a list of [question id, true/false]."""
    if not isinstance(events, list):
        _fail(path, f"{where}events should be a list, got {type(events).__name__}")
    for j, ev in enumerate(events):
        if not isinstance(ev, list) or len(ev) != 2 or not is_int(ev[0]) or not isinstance(ev[1], bool):
            _fail(path, f"{where}event {j} should be [question id, true/false], got {str(ev)[:60]}")


def validate_family(path: Path, raw) -> FamilyFile:
    """A family file's parsed JSON, validated (see the module docstring), or FamilyFileError."""
    return _validate(path, raw)


def parse_json_file(path: Path):
    """A file's JSON (read with the size bound; only regular files), or FamilyFileError."""
    try:
        blob = read_regular_file(path, MAX_FILE_BYTES, error=FamilyFileError)
    except FileNotFoundError:
        raise FileNotFoundError(f"no family file at {path}") from None
    return _parse_json(path, blob)


def _reject_constant(name):
    raise ValueError(f"non-standard JSON constant {name}")


def read_family_file(path) -> tuple[FamilyFile, list[dict]]:
    """Read and validate a family file; returns it and the journal events written after it."""
    path = Path(path)
    raw = parse_json_file(path)
    family = _validate(path, raw)
    digest = events_digest(raw["events"])
    remember_digest(path, digest)
    return family, read_journal(path, digest)


def _load_json(path: Path):
    return _parse_json(path, read_regular_file(path, MAX_FILE_BYTES, error=FamilyFileError))


def _parse_json(path: Path, blob: bytes):
    try:
        return json.loads(blob.decode("utf-8"), parse_constant=_reject_constant)
    except (UnicodeDecodeError, ValueError, RecursionError) as exc:
        raise FamilyFileError(f"{path}: not valid JSON ({str(exc)[:200]})") from None


def events_digest(events) -> str:
    """Hash of an answer history [[id, legal], ...]: names the state a journal continues."""
    text = json.dumps([[int(pid), bool(legal)] for pid, legal in events], separators=(",", ":"))
    return hashlib.sha256(text.encode("ascii")).hexdigest()


_DIGESTS: dict[str, tuple[tuple, str]] = {}  # resolved path -> (file identity, history hash)


def _identity(path: Path) -> tuple:
    st = path.stat()
    return st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns


def remember_digest(path: Path, digest: str) -> None:
    _DIGESTS[str(Path(path).resolve())] = (_identity(Path(path)), digest)


def file_digest(path: Path) -> str:
    """History hash of a family file: remembered from its last read or write, else parsed again."""
    known = _DIGESTS.get(str(path.resolve()))
    if known is not None and known[0] == _identity(path):
        return known[1]
    raw = _load_json(path)
    if isinstance(raw, dict) and isinstance(raw.get("history_sha256"), str):  # a composite's file
        return raw["history_sha256"]
    return events_digest(raw["events"]) if isinstance(raw, dict) and isinstance(raw.get("events"), list) else ""


def base_digest(line: bytes) -> str | None:
    """The history hash of a journal's base line, or None when the line is not one."""
    try:
        ev = json.loads(line.decode("utf-8"))
    except (UnicodeDecodeError, ValueError, RecursionError):
        return None
    if isinstance(ev, dict) and ev.get("op") == "base" and isinstance(ev.get("events_sha256"), str):
        return ev["events_sha256"]
    return None


def journal_lines(jp: Path) -> tuple[list[bytes], int, int]:
    """(complete lines, the bytes they span, the file's size): a torn last line is left out."""
    blob = read_regular_file(jp, MAX_FILE_BYTES, error=FamilyFileError)
    end = blob.rfind(b"\n") + 1
    return blob[:end].split(b"\n")[:-1], end, len(blob)


def _is_family_event(ev) -> bool:
    return (
        isinstance(ev, dict)
        and ev.get("op") in ("answer", "undo")
        and is_int(ev.get("id"))
        and (ev["op"] == "undo" or isinstance(ev.get("legal"), bool))
    )


def read_journal(path: Path, file_digest: str | None = None, check=_is_family_event) -> list[dict]:
    """Events of `<path>.journal` that continue the family file whose history hash is `file_digest`.

    A torn last line (a write cut short by a crash; it has no newline) is dropped with a
    warning. A journal whose base hash is not the file's holds events the file already has
    (a save killed between its rename and the new journal), so it is skipped with a warning.
    """
    jp = journal_path(Path(path))
    if not jp.exists():
        return []
    lines, end, size = journal_lines(jp)
    if end < size:
        warnings.warn(f"{jp}: dropped a torn last line (written when the kernel was killed)", stacklevel=5)
    events = []
    for n, line in enumerate(lines):
        if not line.strip():
            continue
        try:
            ev = json.loads(line.decode("utf-8"), parse_constant=_reject_constant)
        except (UnicodeDecodeError, ValueError, RecursionError):
            raise FamilyFileError(
                f"{jp}: line {n + 1} is not valid JSON; the journal is damaged (move it away "
                "to load the family as last saved)"
            ) from None
        if n == 0 and isinstance(ev, dict) and ev.get("op") == "base":
            base = base_digest(line)
            if base is None:
                raise FamilyFileError(f"{jp}: line 1 is a base line without an events_sha256 hash")
            if file_digest is not None and base != file_digest:
                warnings.warn(
                    f"{jp}: continues an earlier version of {Path(path).name} (a save was interrupted); "
                    "its answers are already in the file, so it is not replayed",
                    stacklevel=5,
                )
                return []
            continue
        if not check(ev):
            raise FamilyFileError(f"{jp}: line {n + 1} is not an answer or undo event: {line[:80]!r}")
        events.append(ev)
    return events
