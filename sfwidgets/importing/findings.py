"""The checks behind :meth:`ImportSession.report`: what does not match, next to the drawing it concerns.

`check_sources` finds the unusable files, ignored elements, left-out curves, curve counts and
closed against open curves, the orientation notes and the anchors that are not used;
`explain_registration` puts :func:`sfwidgets.register`'s message in the panel's words;
`check_points_per_curve` checks that setting.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from ..checks import is_int
from .anchors import Anchor, anchor_issues, anchor_views
from .orientation import orientation_notes
from .report import Issue, Report, ignored_text, plural, quoted
from .sources import Source


def check_sources(sources: Sequence[Source], anchors: Sequence[Anchor], points_per_curve) -> Report:
    """Every finding about the sources and anchors, before registration is tried."""
    per = [[] for _ in sources]
    general: list[Issue] = []
    usable = [k for k, s in enumerate(sources) if s.drawing is not None]
    for k, src in enumerate(sources):
        if src.error is not None:
            per[k].append(
                Issue(
                    "error",
                    f"This file cannot be used: {src.error}. Remove it, or fix it in "
                    "your drawing program and upload it again.",
                )
            )
        if src.ignored is not None:
            per[k].append(Issue("warning", ignored_text(src.ignored)))
        if src.drawing is not None:
            left = len(src.drawing.curves) - len(src.order)
            if left:
                per[k].append(
                    Issue(
                        "note",
                        f"{plural(left, 'curve')} of this file {'is' if left == 1 else 'are'} left out (drawn grey).",
                    )
                )
    views = anchor_views(anchors, sources)
    if usable:
        rsrc = sources[usable[0]]
        rclosed = [rsrc.drawing.closed[c] for c in rsrc.order]
        anchored = {a["curve"] for a in views if a["curve"] is not None}
        for k in usable[1:]:
            src = sources[k]
            n, m = len(src.order), len(rsrc.order)
            if n != m:
                fix = (
                    "leave out the extra curves"
                    if n > m
                    else "use the left-out curves, or draw the missing ones in your drawing program"
                )
                per[k].append(
                    Issue(
                        "error",
                        f"It has {plural(n, 'curve')} in use, {quoted(rsrc.name)} has {m}. "
                        f"Every drawing needs the same curves: {fix}.",
                    )
                )
            for p, c in enumerate(src.order[:m]):
                mine = src.drawing.closed[c]
                if mine != rclosed[p]:
                    per[k].append(
                        Issue(
                            "error",
                            f"Curve {p + 1} is {'closed' if mine else 'open'} here but "
                            f"{'closed' if rclosed[p] else 'open'} in {quoted(rsrc.name)}. "
                            "Put the matching curve at this position.",
                        )
                    )
            if not any(i.level == "error" for i in per[k]):  # notes only once the curves match
                per[k].extend(orientation_notes(rsrc, src, anchored))
    if not sources:
        general.append(Issue("error", "No drawings yet: upload SVG files or pass their paths."))
    elif len(sources) == 1:
        general.append(Issue("note", "One drawing so far: a family needs at least two."))
    general.extend(anchor_issues(views, anchors, sources))
    ppc = points_per_curve
    if isinstance(ppc, list) and usable and len(ppc) != len(sources[usable[0]].order):
        general.append(
            Issue(
                "error",
                f"points_per_curve lists {len(ppc)} counts but the drawings have "
                f"{plural(len(sources[usable[0]].order), 'curve')}.",
            )
        )
    return Report([s.name for s in sources], per, general)


def explain_registration(message: str, labels: Sequence[int], names: Sequence[str]) -> str:
    """register()'s message with its 0-based drawings, curves and anchors in the panel's words.

    ``labels[a]`` is the number shown for the a-th anchor passed to register, ``names[k]`` drawing k's name.
    """

    def repl(m):
        if m.group(1) is not None:
            a = int(m.group(1))
            return f"anchor {labels[a]}" if a < len(labels) else m.group(0)
        if m.group(2) is not None:
            k = int(m.group(2))
            return quoted(names[k]) if k < len(names) else m.group(0)
        return f"curve {int(m.group(3)) + 1}"

    text = re.sub(r"anchors\[(\d+)\]|drawing (\d+)|curve (\d+)", repl, message)
    text = text[0].upper() + text[1:]
    if "too few" in text:
        return f"{text}: raise points per curve (or leave it automatic)."
    if "anchor" in text:
        return f"The anchors do not fit together. {text}: move or delete one of them."
    return f"Registration failed: {text}."


def check_points_per_curve(value):
    """``points_per_curve`` checked: None, a positive int, or a list of positive ints (one per curve)."""
    if value is None:
        return None
    if is_int(value):
        if value < 1:
            raise ValueError(f"points_per_curve must be a positive int, got {value}")
        return int(value)
    if isinstance(value, (list, tuple)):
        if not value or not all(is_int(v) and v >= 1 for v in value):
            raise ValueError(f"points_per_curve must list positive ints (one per curve), got {value!r}")
        return [int(v) for v in value]
    raise TypeError(f"points_per_curve must be None, a positive int or a list of them, got {value!r}")
