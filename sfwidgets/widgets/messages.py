"""The words a widget's status line shows when something the user asked for could not be done.

One rule for every widget: say what could not be done, why in the user's terms, and what to do
next; never an exception's class name, a traceback word or "Error:". A ``ValueError`` (bad
input, a point outside the family, a file that does not read) carries a sentence written for
the user and is shown (so do an IndexError, an OSError and a TraitError); anything else is a
fault of sfwidgets, so the status line says so and the details go to the log
(``logging.getLogger("sfwidgets")``).
"""

from __future__ import annotations

import traitlets

__all__ = ["ACTIONS", "FAILED_PREFIX", "USER_ERRORS", "problem_text"]

#: exceptions that say what was wrong with what the user asked (bad values, an index out of
#: range, a file that does not read or write): their message is shown
USER_ERRORS = (ValueError, IndexError, OSError, traitlets.TraitError)

#: every failure text starts so (the carousel's front end un-greys the cards it sent on one)
FAILED_PREFIX = "Could not "

#: what each browser message asked for, in words ("Could not <action>: ...")
ACTIONS = {
    # carousel
    "answer": "record that answer",
    "undo": "undo the last answer",
    "build": "build the family",
    "refresh": "update the questions",
    # tug canvas
    "sample": "jump to a legal sample",
    "reset": "go back to that example",
    "morph": "play that morph",
    # correspondence editor
    "add": "add that anchor",
    "move": "move that anchor",
    "delete": "delete that anchor",
    "points_per_curve": "change the points per curve",
    "family": "make the family",
    # import panel
    "match": "match the drawings",
    "remove": "remove that drawing",
    "place": "move that curve",
    "flip": "flip that curve",
    "start": "move that curve's start",
    "leave_out": "leave that curve out",
    "use": "use that curve",
}


def _written_for_people(text: str) -> bool:
    """A message that is whole sentences (a capital first, a full stop last): it says what to do."""
    return text[:1].isupper() and text.endswith((".", "!", "?"))


def problem_text(exc: BaseException, action: str | None = None) -> str:
    """The status text for ``exc`` raised while doing ``action`` (a browser message type, or
    words): ``"Could not <action>. <the message>"`` for a message written as sentences,
    ``"Could not <action>: <the message>. Nothing was changed."`` for a short one, and a
    plain "something went wrong" for any other exception (a fault, logged, not the user's)."""
    doing = ACTIONS.get(action, action) if action else "do that"
    text = " ".join(str(exc).split()) if isinstance(exc, USER_ERRORS) else ""
    if text and _written_for_people(text):
        return f"{FAILED_PREFIX}{doing}. {text}"
    if text:
        return f"{FAILED_PREFIX}{doing}: {text.rstrip('.')}. Nothing was changed."
    return (
        f"{FAILED_PREFIX}{doing}: something went wrong inside sfwidgets. Nothing was changed; try "
        'again, and if it happens again, the log (logger "sfwidgets") has the details to report.'
    )
