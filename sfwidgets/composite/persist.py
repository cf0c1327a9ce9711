"""Save and load of composites (`UnionFamily`, `ProductFamily`) with a family file's guarantees.

One JSON file (format "sfwidgets.union" or "sfwidgets.product", version 1) holds what the
composite was made from, every member's answer history and the composite's own history
(which member answers one answer given through it made: what its undo takes back)::

    union:   {"format": "sfwidgets.union", "version": 1, "drawings": [...], "names": [...],
              "subsets": [[0, 1, 2], ...], "rendering": {...}, "strategy", "seed", "max_level",
              "surrogate" (optional: "simplex" when absent), "order", "share_answers",
              "members": [{"events": [[id, legal], ...]}, ...],
              "history": [[[member, id], ...], ...], "turn", "current", "history_sha256"}
    product: {"format": "sfwidgets.product", "version": 1, "parts": [<a family file's fields,
              its answer history as "events">, ...], "point_map": [[[part, point], ...], ...],
              "template": {...}, "names", "order", "history", "turn", "current", "history_sha256"}

Every member's fields are checked by the family file's validation (`persistence.validate_family`:
drawings, styles, rendering, strategy, levels and their sample-point bound, events). The file
is written atomically, locked while the composite journals beside it, and every answer given
through the composite, or directly to one of its members, is journaled at once (`journal`):
``{"op": "answer", "group": [[member, id, legal], ...]}`` / ``{"op": "undo", "group": [[member,
id], ...]}`` for the composite's answers and undos, ``{"op": "answer"|"undo", "m": member, "id",
...}`` for a member's own. A failed journal write takes the answer back.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import traitlets

from ..checks import is_int
from ..geometry.drawing import Drawing
from ..journal import Journal, lock_family, release_lock, resume_journal, save_file
from ..persistence import (
    VERSION,
    FamilyFile,
    FamilyFileError,
    family_payload,
    parse_json_file,
    read_journal,
    require_fields,
    validate_family,
    write_json_file,
)
from .authoring import CompositeAuthoring

UNION_FORMAT = "sfwidgets.union"
PRODUCT_FORMAT = "sfwidgets.product"
MAX_MEMBERS = 64  # subsets or parts in one file: a bound on the work a file can ask for


def history_digest(member_events, history) -> str:
    """Hash of a composite's whole answer history: names the state a journal continues."""
    text = json.dumps([member_events, history], separators=(",", ":"))
    return hashlib.sha256(text.encode("ascii")).hexdigest()


def _is_composite_event(ev) -> bool:
    if not isinstance(ev, dict) or ev.get("op") not in ("answer", "undo"):
        return False
    if "group" in ev:
        width = 3 if ev["op"] == "answer" else 2
        return isinstance(ev["group"], list) and all(
            isinstance(g, list)
            and len(g) == width
            and is_int(g[0])
            and is_int(g[1])
            and (width == 2 or isinstance(g[2], bool))
            for g in ev["group"]
        )
    return is_int(ev.get("m")) and is_int(ev.get("id")) and (ev["op"] == "undo" or isinstance(ev.get("legal"), bool))


class _MemberJournal:
    """Stands in for a member family's journal: its answers go to the composite's journal."""

    def __init__(self, owner, member: int):
        self._owner = owner
        self._member = member

    @property
    def composite(self):
        """The composite whose journal this member's answers go to."""
        return self._owner

    @property
    def writable(self) -> bool:
        journal = self._owner._journal
        return journal is not None and journal.writable

    def append(self, event: dict) -> None:
        self._owner._member_event(self._member, event)

    def close(self) -> None:
        pass


class CompositePersistence(CompositeAuthoring):
    """save/load and journaling on top of the composites' shared authoring (the base of
    `UnionFamily` and `ProductFamily`, which give `_payload`, their file's fields)."""

    _journal: Journal | None = None
    _collect: list | None = None
    _discard = False
    path = None
    _format = ""

    # ------------------------------------------------------------------ journaling
    def _member_event(self, m: int, event: dict) -> None:
        if self._discard or self._journal is None:
            return
        if self._collect is not None:
            self._collect.append((m, event))
            return
        self._journal.append({**event, "m": m})

    def _write_loose(self, got) -> None:
        """Member events of an answer that failed half way, written one by one (disk = memory)."""
        assert self._journal is not None  # only answer/undo with a journal collect events
        for m, ev in got:
            self._journal.append({**ev, "m": m})

    def answer(self, qid: int, legal: bool) -> None:
        """Answer question ``qid`` (True = legal); once saved or loaded, journaled at once."""
        if self._journal is None:
            return super().answer(qid, legal)
        turn = self._turn
        self._collect = []
        try:
            super().answer(qid, legal)
        except BaseException:
            got, self._collect = self._collect, None
            self._write_loose(got)
            raise
        got, self._collect = self._collect, None
        try:
            self._journal.append({"op": "answer", "group": [[m, ev["id"], ev["legal"]] for m, ev in got]})
        except OSError:
            self._discard = True
            try:
                super().undo()
            finally:
                self._discard = False
            self._turn = turn
            raise

    def undo(self):
        """Take the last answer back (and every member answer it made); journaled like an answer."""
        if self._journal is None or not self._history:
            return super().undo()
        group = self._history[-1]
        redo = [
            (s, local, self._families[s].answers[-1][1])
            for s, local in group
            if self._families[s].answers and self._families[s].answers[-1][0] == local
        ]
        self._collect = []
        try:
            result = super().undo()
        except BaseException:
            got, self._collect = self._collect, None
            self._write_loose(got)
            raise
        got, self._collect = self._collect, None
        try:
            self._journal.append({"op": "undo", "group": [[m, ev["id"]] for m, ev in got]})
        except OSError:
            self._discard = True
            try:
                for s, local, legal in redo:
                    self._families[s].answer(local, legal)
            finally:
                self._discard = False
            self._history.append(group)
            self._answers_changed()
            raise
        return result

    def _attach(self, journal) -> None:
        self._journal = journal
        for m, fam in enumerate(self._families):
            fam._journal = _MemberJournal(self, m)

    @property
    def read_only(self) -> bool:
        """True when answers cannot be recorded in the file (loaded read-only, taken over or closed)."""
        return self._journal is not None and not self._journal.writable

    def close(self) -> None:
        """Stop journaling and release the file's lock (as `Family.close`)."""
        if self._journal is not None:
            self._journal.refuse(f"{self.path}: closed with close(); save(path) to go on answering")

    # ------------------------------------------------------------------ the file
    def _payload(self) -> tuple[dict, str]:
        """(the file's fields, their history digest): each composite writes its own format."""
        raise NotImplementedError(f"{type(self).__name__} does not say what its file holds")

    def _state_fields(self) -> dict:
        member_events = [[[int(p), bool(v)] for p, v in fam.to_file_data().events] for fam in self._families]
        history = [[[int(s), int(local)] for s, local in group] for group in self._history]
        return {"member_events": member_events, "history": history, "turn": int(self._turn)}

    def save(self, path) -> Path:
        """Write the composite (what it is made of, every answer in order) atomically and journal
        every later answer beside it (as `Family.save`; a failed save leaves the journaling as it was)."""
        path = Path(path)
        payload, digest = self._payload()  # each composite's own fields (union_payload, product_payload)
        self._attach(save_file(path, digest, lambda: write_json_file(path, payload, digest, lock=True), self._journal))
        self.path = path
        return path

    def _replay(self, path: Path, member_events, history, turn, events) -> None:
        """Member histories, then the composite's history, then the journal's events."""
        M = len(self._families)
        self._busy = True
        try:
            for m, evs in enumerate(member_events):
                self._families[m].replay(
                    [{"op": "answer", "id": p, "legal": v} for p, v in evs], f"{path}: member {m}", refresh=False
                )
            for g, group in enumerate(history):
                if (
                    not isinstance(group, list)
                    or not group
                    or not all(
                        isinstance(e, list) and len(e) == 2 and is_int(e[0]) and is_int(e[1]) and 0 <= e[0] < M
                        for e in group
                    )
                ):
                    raise FamilyFileError(
                        f"{path}: history entry {g} should be a list of [member, question id] "
                        f"with members 0..{M - 1}, got {str(group)[:80]}"
                    )
                self._history.append([(int(s), int(local)) for s, local in group])
            if not is_int(turn) or not 0 <= turn < M:
                raise FamilyFileError(f"{path}: turn should be a member index 0..{M - 1}, got {str(turn)[:20]}")
            self._turn = turn
            jp = f"{path}.journal"
            for n, ev in enumerate(events):
                where = f"{jp}: event {n + 1}"
                if any(e[0] >= M for e in ev.get("group", [])) or ev.get("m", 0) >= M:
                    raise FamilyFileError(f"{where} names a member that does not exist (there are {M})")
                if "m" in ev:
                    self._families[ev["m"]].replay([ev], where, refresh=False)
                elif ev["op"] == "answer":
                    for m, pid, legal in ev["group"]:
                        self._families[m].replay([{"op": "answer", "id": pid, "legal": legal}], where, refresh=False)
                    self._history.append([(m, pid) for m, pid, _ in ev["group"]])
                    self._turn = (ev["group"][0][0] + 1) % M if ev["group"] else self._turn
                else:
                    last = self._history.pop() if self._history else None
                    if last is None or [list(e) for e in reversed(last)] != ev["group"]:
                        raise FamilyFileError(
                            f"{where}: an undo of {ev['group']} does not match the last answer "
                            f"given through the composite ({last})"
                        )
                    for m, pid in ev["group"]:
                        self._families[m].replay([{"op": "undo", "id": pid}], where, refresh=False)
        finally:
            self._busy = False
        for fam in self._families:
            fam.replay([], refresh=True)
        self._answers_changed()


def check_composite(path: Path, raw, fmt: str) -> None:
    """The top level of a composite file: format, version, and the fields every composite has."""
    if not isinstance(raw, dict):
        raise FamilyFileError(f"{path}: not a composite family file (the top level is not a JSON object)")
    if raw.get("format") != fmt:
        raise FamilyFileError(f"{path}: not a {fmt} file (format is {str(raw.get('format'))[:60]!r})")
    if raw.get("version") != VERSION or not is_int(raw.get("version")):
        raise FamilyFileError(
            f"{path}: unsupported {fmt} file version {str(raw.get('version'))[:20]}; this sfwidgets "
            f"reads version {VERSION}"
        )
    require_fields(path, raw, {"names": list, "order": str, "history": list, "turn": int, "history_sha256": str})


def member_file(raw: dict, drawings, names, events) -> dict:
    """One member as a family file's fields (validated by `validate_family`)."""
    return family_payload(
        FamilyFile(
            drawings=drawings,
            names=names,
            rendering=raw["rendering"],
            strategy=raw["strategy"],
            seed=raw["seed"],
            max_level=raw["max_level"],
            events=events,
            current=None,
            surrogate=raw.get("surrogate", "simplex"),
        )
    )


def load_composite(cls, path, read_only: bool, build):
    """Lock, read, validate and rebuild a composite with `build(path, raw) -> (composite, member_events)`,
    replay its history and journal, and attach the journal."""
    path = Path(path)
    locked = lock_family(path, read_only)
    try:
        raw = parse_json_file(path)
        check_composite(path, raw, cls._format)
        try:
            obj, member_events = build(path, raw)
        except (ValueError, TypeError, traitlets.TraitError) as exc:
            if isinstance(exc, FamilyFileError):
                raise
            raise FamilyFileError(f"{path}: {exc}") from None
        events = read_journal(path, raw["history_sha256"], check=_is_composite_event)
        obj._replay(path, member_events, raw["history"], raw["turn"], events)  # precise errors first
        if history_digest(member_events, raw["history"]) != raw["history_sha256"]:
            raise FamilyFileError(f"{path}: history_sha256 does not match the answers in the file (damaged or edited)")
        if raw.get("current") is not None:
            try:
                obj.current = np.asarray(raw["current"], dtype=np.float64)
            except (ValueError, TypeError, traitlets.TraitError) as exc:
                raise FamilyFileError(f"{path}: current: {exc}") from None
        obj._attach(resume_journal(path, locked))
    except BaseException:
        release_lock(locked)
        raise
    obj.path = path
    return obj


def checked_members(path: Path, raw: dict, key: str, count: int | None) -> list:
    value = raw.get(key)
    if not isinstance(value, list) or not 1 <= len(value) <= MAX_MEMBERS:
        raise FamilyFileError(f"{path}: {key} should be a list of 1 to {MAX_MEMBERS} entries, got {str(value)[:60]}")
    if count is not None and len(value) != count:
        raise FamilyFileError(f"{path}: {key} has {len(value)} entries for {count} members")
    return value


def validate_member(path: Path, m: int, word: str, fields: dict) -> None:
    try:
        validate_family(path, fields)
    except FamilyFileError as exc:
        raise FamilyFileError(str(exc).replace(f"{path}: ", f"{path}: {word} {m}: ", 1)) from None


def drawings_of(raw_drawings) -> list[Drawing]:
    return [Drawing.from_dict(d) for d in raw_drawings]
