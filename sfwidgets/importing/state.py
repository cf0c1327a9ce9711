"""The saved import session: a JSON sidecar ``<family file>.import.json`` and its plain data.

`state_dict` writes a session's sources (files as SVG text), arrangement and anchors as JSON-ready
data; `restore_session` rebuilds a session from it through the session's own methods, so a
saved state passes every check a user's call does, and a bad field is named. A source's curve
edits (``"edits"``, version 2) are replayed on the file as read before its arrangement is set; the
undo steps (``"undo"``, with the anchors' ids, also version 2: older readers ignore them) let an
undo after a reload give back the arrangement and anchors as they were before the edit. `write_state` and
`read_state` keep it on disk (atomic write, bounded read).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

from ..checks import is_int
from ..fileio import atomic_write, read_regular_file
from ..geometry.drawing import Drawing
from .anchors import Anchor
from .report import ImportSessionError, quoted
from .sources import Source
from .undo_steps import Step, step_json

FORMAT = "sfwidgets.import"
VERSION = 2  # 2: sources may carry "edits" (merged, split, dropped curves); files without any are written as 1
VERSIONS = (1, 2)  # the versions this sfwidgets reads
MAX_STATE_BYTES = 256 * 1024 * 1024


def import_state_path(path) -> Path:
    """The sidecar of a family file: ``<family file>.import.json`` (a sidecar path stays as it is)."""
    path = Path(path)
    return path if path.name.endswith(".import.json") else path.with_name(path.name + ".import.json")


def state_dict(
    sources: Sequence[Source],
    anchors: Sequence[Anchor],
    tolerance: float,
    points_per_curve,
    steps: Sequence[Step] = (),
    next_anchor: int = 0,
) -> dict:
    """A session's state as JSON-ready data (undecodable files are not kept: there is no text to keep).

    When there are undo ``steps`` that fit the saved drawings, the anchors' ids (``anchor_ids``,
    ``next_anchor``) are saved too, since the steps name anchors by id.
    """
    items = []
    kept = [s for s in sources if s.svg is not None or s.data is not None]
    for s in kept:
        item = {"name": s.name}
        if s.svg is not None:
            item["svg"] = s.svg
        else:
            item["drawing"] = s.data
        if s.edits:
            item["edits"] = [dict(r) for r in s.edits]
        item.update(order=list(s.order), flipped=list(s.flipped), start=list(s.start))
        if s.matched:  # [file curve, output curve, flipped, start] as Match automatically set them
            item["matched"] = [[c, j, f, st] for c, (j, f, st) in sorted(s.matched.items())]
        items.append(item)
    rows = [[list(a.at[s.uid]) if s.uid in a.at else None for s in kept] for a in anchors]
    out = {
        "format": FORMAT,
        "version": VERSION if any("edits" in item for item in items) else 1,
        "tolerance": tolerance,
        "points_per_curve": points_per_curve,
        "sources": items,
        "anchors": rows,
    }
    saved = [d for d in (step_json(st, kept) for st in steps) if d is not None]
    if saved:  # version 2 readers before undo steps ignore these keys
        out.update(anchor_ids=[a.id for a in anchors], next_anchor=int(next_anchor), undo=saved)
    return out


def restore_session(cls, data: dict, where: str):
    """A new session of class `cls` from `state_dict` data; raises ImportSessionError naming the bad field."""

    def fail(msg):
        raise ImportSessionError(f"{where}: {msg}")

    if not isinstance(data, dict):
        fail("expected a JSON object")
    if data.get("format") != FORMAT:
        fail(f"not an import state (format is {data.get('format')!r}, expected {FORMAT!r})")
    if not is_int(data.get("version")) or data.get("version") not in VERSIONS:
        fail(f"unsupported version {data.get('version')!r}; this sfwidgets reads versions {VERSIONS}")
    for key, typ in (("sources", list), ("anchors", list)):
        if not isinstance(data.get(key), typ):
            fail(f"field {key!r} should be a list")
    try:
        session = cls(tolerance=data.get("tolerance", 0.1), points_per_curve=data.get("points_per_curve"))
    except (TypeError, ValueError) as e:
        fail(str(e))
    for i, item in enumerate(data["sources"]):
        here = f"sources[{i}]"
        if not isinstance(item, dict) or not isinstance(item.get("name"), str):
            fail(f"{here} should be an object with a name")
        if isinstance(item.get("svg"), str) == isinstance(item.get("drawing"), dict):
            fail(f"{here} ({quoted(item['name'])}) needs either svg text or a drawing")
        if "svg" in item:
            k = session.add_file(item["svg"], name=item["name"])
        else:
            try:
                d = Drawing.from_dict(item["drawing"])
            except (KeyError, TypeError, ValueError) as e:
                fail(f"{here} ({quoted(item['name'])}): the drawing is not valid: {e}")
            k = session.add_drawing(d, name=item["name"])
        drawing = session.source_drawing(k)
        if drawing is None:
            continue  # the report says why; its arrangement has nothing to apply to
        try:
            if "edits" in item:
                session.restore_edits(k, item["edits"])
                drawing = session.source_drawing(k)
            _apply_arrangement(session, k, drawing, item)
        except (TypeError, ValueError, IndexError) as e:
            fail(f"{here} ({quoted(item['name'])}): {e}")
    for j, row in enumerate(data["anchors"]):
        if not isinstance(row, list) or len(row) != len(session):
            fail(f"anchors[{j}] should have one entry per source ({len(session)})")
        try:
            session.restore_anchor(row, where=f"anchors[{j}]")
        except (TypeError, ValueError, IndexError) as e:
            fail(str(e))
    if "undo" in data:
        try:
            session.restore_undo_steps(data.get("anchor_ids"), data.get("next_anchor"), data["undo"])
        except (TypeError, ValueError, IndexError) as e:
            fail(str(e))
    return session


def _apply_arrangement(session, k: int, drawing: Drawing, item: dict) -> None:
    n = len(drawing.curves)
    flipped, start = item.get("flipped", [False] * n), item.get("start", [0] * n)
    if not (isinstance(flipped, list) and len(flipped) == n and all(isinstance(f, bool) for f in flipped)):
        raise ValueError(f"flipped should be {n} true/false values, got {flipped!r}")
    if not (isinstance(start, list) and len(start) == n and all(is_int(v) for v in start)):
        raise ValueError(f"start should be {n} point indices, got {start!r}")
    for c, (f, s) in enumerate(zip(flipped, start)):
        session.flip(k, c, f)
        if s and drawing.closed[c]:
            session.set_start(k, c, s)
        elif s:
            raise ValueError(f"start[{c}] is {s} but file curve {c} is open")
    session.set_order(k, item.get("order", list(range(n))))
    matched = item.get("matched", [])
    if not isinstance(matched, list) or not all(
        isinstance(m, list)
        and len(m) == 4
        and is_int(m[0])
        and is_int(m[1])
        and isinstance(m[2], bool)
        and is_int(m[3])
        for m in matched
    ):
        raise ValueError(f"matched should list [file curve, output curve, flipped, start] entries, got {matched!r}")
    for c, j, f, s in matched:
        session.mark_matched(k, c, j, f, s)


def write_state(data: dict, path) -> Path:
    """Write `state_dict` data as ``<path>.import.json`` (atomic); returns that path."""
    target = import_state_path(path)
    text = json.dumps(data, separators=(",", ":"), allow_nan=False)
    atomic_write(target, text.encode("utf-8"), error=ImportSessionError)
    return target


def read_state(path) -> tuple[dict, Path]:
    """The JSON data of ``<path>.import.json`` (``path`` is the family file or the sidecar) and that path."""
    target = import_state_path(path)
    try:
        blob = read_regular_file(target, MAX_STATE_BYTES, error=ImportSessionError)
    except FileNotFoundError:
        raise FileNotFoundError(f"no import state at {target} (save one with save_import_state)") from None
    try:
        data = json.loads(blob.decode("utf-8"), parse_constant=_reject_constant)
    except (UnicodeDecodeError, ValueError, RecursionError) as e:
        raise ImportSessionError(f"{target}: not valid JSON ({e})") from None
    return data, target


def _reject_constant(name):
    raise ValueError(f"non-standard JSON constant {name}")
