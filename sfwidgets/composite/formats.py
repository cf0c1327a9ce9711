"""The union and product file formats: what `save` writes for each composite and how `load`
builds the composite back (``persist`` gives both the checks, the journal and the atomic file).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from ..checks import is_int
from ..family import Family
from ..geometry.drawing import Drawing
from ..persistence import (
    VERSION,
    FamilyFileError,
    check_names,
    family_payload,
    require_fields,
    validate_drawings,
    validate_family,
)
from .persist import (
    PRODUCT_FORMAT,
    UNION_FORMAT,
    checked_members,
    drawings_of,
    history_digest,
    member_file,
    validate_member,
)

__all__ = ["union_payload", "build_union", "product_payload", "build_product", "MAX_UNION_DRAWINGS"]

MAX_UNION_DRAWINGS = 256


def _composite_payload(fmt: str, composite, st: dict, fields: dict) -> tuple[dict, str]:
    """A composite file's JSON object and its history hash: format and version, the composite's own
    ``fields``, then the shared history, turn, current configuration and the hash."""
    digest = history_digest(st["member_events"], st["history"])
    payload = {
        "format": fmt,
        "version": VERSION,
        **fields,
        "history": st["history"],
        "turn": st["turn"],
        "current": composite.current.tolist(),
        "history_sha256": digest,
    }
    return payload, digest


# ---------------------------------------------------------------------- union
def union_payload(u) -> tuple[dict, str]:
    st = u._state_fields()
    fam0 = u.families[0]
    return _composite_payload(
        UNION_FORMAT,
        u,
        st,
        {
            "drawings": [d.to_dict() for d in u.drawings],
            "names": list(u.names),
            "subsets": [list(s) for s in u.subsets],
            "rendering": u.rendering.to_dict(),
            "strategy": fam0.strategy,
            "seed": fam0.seed,
            "max_level": fam0.max_level,
            "surrogate": fam0.surrogate,
            "order": u.order,
            "share_answers": u.share_answers,
            "members": [{"events": e} for e in st["member_events"]],
        },
    )


def build_union(cls, oracle, path: Path, raw: dict):
    require_fields(
        path,
        raw,
        {
            "drawings": list,
            "subsets": list,
            "rendering": dict,
            "strategy": str,
            "seed": int,
            "max_level": int,
            "share_answers": bool,
            "members": list,
        },
    )
    validate_drawings(path, raw["drawings"], MAX_UNION_DRAWINGS)
    n = len(raw["drawings"])
    try:
        check_names(raw["names"], n)
    except ValueError as exc:
        raise FamilyFileError(f"{path}: {exc}") from None
    subsets = checked_members(path, raw, "subsets", None)
    members = checked_members(path, raw, "members", len(subsets))
    for s, sub in enumerate(subsets):
        if not isinstance(sub, list) or not all(is_int(i) and 0 <= i < n for i in sub):
            raise FamilyFileError(f"{path}: subset {s} should list drawings 0..{n - 1}, got {str(sub)[:60]}")
        if not isinstance(members[s], dict):
            raise FamilyFileError(f"{path}: member {s} should be an object with its events")
        validate_member(
            path,
            s,
            "subset",
            member_file(
                raw, [raw["drawings"][i] for i in sub], [raw["names"][i] for i in sub], members[s].get("events")
            ),
        )
    obj = cls(
        drawings_of(raw["drawings"]),
        subsets=subsets,
        rendering=raw["rendering"],
        strategy=raw["strategy"],
        seed=raw["seed"],
        oracle=oracle,
        max_level=raw["max_level"],
        names=raw["names"],
        order=raw["order"],
        share_answers=raw["share_answers"],
        surrogate=raw.get("surrogate", "simplex"),
    )
    return obj, [m["events"] for m in members]


# ---------------------------------------------------------------------- product
def product_payload(p) -> tuple[dict, str]:
    for i, part in enumerate(p.parts):
        if not isinstance(part, Family):
            raise TypeError(
                f"save(): part {i} is a {type(part).__name__}; a product saves parts that are Family "
                "objects (save a composite part on its own)"
            )
    st = p._state_fields()
    parts = []
    for part in p.parts:
        data = part.to_file_data()
        parts.append(family_payload(replace(data, events=[[int(a), bool(b)] for a, b in data.events])))
    return _composite_payload(
        PRODUCT_FORMAT,
        p,
        st,
        {
            "parts": parts,
            "point_map": [[list(o) for o in p.owners(i)] for i in range(p.template.n_points)],
            "template": p.template.to_dict(),
            "names": list(p.names),
            "order": p.order,
        },
    )


def build_product(cls, oracles, path: Path, raw: dict):
    require_fields(path, raw, {"parts": list, "point_map": list, "template": dict})
    parts_raw = checked_members(path, raw, "parts", None)
    if oracles is not None and len(oracles) != len(parts_raw):
        raise ValueError(f"{len(oracles)} oracles for {len(parts_raw)} parts")
    parts = []
    for i, part in enumerate(parts_raw):
        validate_member(path, i, "part", part)
        data = validate_family(path, part)
        parts.append(
            Family(
                drawings_of(data.drawings),
                rendering=data.rendering,
                strategy=data.strategy,
                seed=data.seed,
                max_level=data.max_level,
                names=data.names,
                oracle=None if oracles is None else oracles[i],
                surrogate=data.surrogate,
                fill=data.fill,
            )
        )
    validate_drawings(path, [raw["template"], raw["template"]])  # one drawing, checked as a family's are
    obj = cls(
        parts,
        point_map=raw["point_map"],
        template=Drawing.from_dict(raw["template"]),
        names=raw["names"],
        order=raw["order"],
    )
    return obj, [part["events"] for part in parts_raw]
