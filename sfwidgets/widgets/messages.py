"""The words a widget's status line shows when something the user asked for could not be done.

One rule for every widget: say what could not be done, why in the user's terms, and what to do
next; never an exception's class name, a traceback word or "Error:". A ``ValueError`` (bad
input, a point outside the family, a file that does not read) carries a sentence written for
the user and is shown; anything else is a fault of sfwidgets, so the status line says so and
the details go to the log (``logging.getLogger("sfwidgets")``).
"""

from __future__ import annotations

__all__ = ["FAILED_PREFIX", "problem_text", "ACTIONS"]

#: every failure text starts so (the carousel's front end un-greys the cards it sent on one)
FAILED_PREFIX = "Could not "

#: what each browser message asked for, in words ("Could not <action>: ...")
ACTIONS = {
    # carousel
    "answer": "record that answer", "undo": "undo the last answer", "build": "build the family",
    "refresh": "update the questions",
    # tug canvas
    "sample": "jump to a legal sample", "reset": "go back to that example", "morph": "play that morph",
    # correspondence editor
    "add": "add that anchor", "move": "move that anchor", "delete": "delete that anchor",
    "points_per_curve": "change the points per curve", "family": "make the family",
    # import panel
    "match": "match the drawings", "remove": "remove that drawing", "place": "move that curve",
    "flip": "flip that curve", "start": "move that curve's start", "leave_out": "leave that curve out",
    "use": "use that curve",
}


def _sentence(text: str) -> str:
    text = " ".join(str(text).split()).rstrip(".")
    return text[:1].lower() + text[1:] if text[:2] != text[:2].upper() else text


def problem_text(exc: BaseException, action: str | None = None) -> str:
    """The status text for ``exc`` raised while doing ``action`` (a browser message type, or
    words): ``"Could not <action>: <why>. Nothing was changed; <what next>"``."""
    doing = ACTIONS.get(action, action) if action else "do that"
    if isinstance(exc, ValueError) and str(exc).strip():
        return f"{FAILED_PREFIX}{doing}: {_sentence(exc)}. Nothing was changed; change that and try again."
    return (f"{FAILED_PREFIX}{doing}: something went wrong inside sfwidgets. Nothing was changed; try "
            "again, and if it happens again, the log (logger \"sfwidgets\") has the details to report.")
