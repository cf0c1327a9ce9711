"""Every status and error text the widgets show is words a person understands (issue #16).

The texts are listed from the sources (each assignment to a widget's status, in Python and in
the front ends) and from problem_text, the one helper every widget's failure path goes
through: none starts with "Error", names a Python exception class or shows an array's repr.
"""

from __future__ import annotations

import builtins
import re
from pathlib import Path

import pytest
import traitlets

from sfwidgets.importing import ImportSessionError
from sfwidgets.widgets.messages import ACTIONS, FAILED_PREFIX, problem_text

ROOT = Path(__file__).resolve().parents[1]
EXCEPTION_NAMES = sorted(n for n in dir(builtins) if n.endswith(("Error", "Exception")))
# an assignment of a literal to a status line: Python traits/HTML, and the front ends' elements
PY_STATUS = re.compile(r"\bstatus(?:\.value)?\s*=\s*\(?\s*f?(\"[^\"]*\"|'[^']*')")
JS_STATUS = re.compile(r"\b(?:status|notice|box)\.textContent\s*=\s*(\"[^\"]*\"|`[^`]*`)")


def status_literals() -> list[tuple[str, str]]:
    found = []
    for path in sorted((ROOT / "sfwidgets" / "widgets").glob("*.py")):
        found += [(path.name, m.group(1)[1:-1]) for m in PY_STATUS.finditer(path.read_text(encoding="utf-8"))]
    for path in sorted((ROOT / "js").glob("*.js")):
        found += [(path.name, m.group(1)[1:-1]) for m in JS_STATUS.finditer(path.read_text(encoding="utf-8"))]
    return found


def assert_words(text: str) -> None:
    plain = re.sub(r"<[^>]+>", "", text).strip()
    assert not plain.lower().startswith("error"), text
    assert "Traceback" not in plain and "array(" not in plain, text
    for name in EXCEPTION_NAMES:
        assert name not in plain, f"{text!r} names the exception class {name}"


def test_the_status_texts_in_the_sources_are_words():
    texts = status_literals()
    assert len(texts) >= 20, texts  # the scan finds the widgets' status lines
    for where, text in texts:
        if text:
            assert_words(text)
            assert "{e}" not in text and "${err}" not in text, f"{where}: {text!r} shows a raw exception"
    for path in sorted((ROOT / "sfwidgets" / "widgets").glob("*.py")):
        assert "Error: {" not in path.read_text(encoding="utf-8"), path.name


@pytest.mark.parametrize(
    "exc",
    [
        ValueError("No legal morph reaches hands 3: it is in part 2. Morph to hands 1 instead."),
        ValueError("w must have 3 entries (one per drawing), got 2"),
        ImportSessionError("an anchor's points must be on the same curve, one in every drawing"),
        IndexError("face-b.svg: file curve 9 is out of range (the file has 3)"),
        traitlets.TraitError("size must be an integer from 120 to 2000, got 5"),
        OSError("could not write the HTML export to /x.html: Permission denied"),
        KeyError("cards"),
        RuntimeError("boom"),
        AttributeError("'NoneType' object has no attribute 'points'"),
        ZeroDivisionError("float division by zero"),
        TypeError("unsupported operand type(s) for +: 'int' and 'str'"),
    ],
)
@pytest.mark.parametrize("action", [None, "morph", "build", "place", "add"])
def test_failures_say_what_could_not_be_done_and_what_next(exc, action):
    text = problem_text(exc, action)
    assert text.startswith(FAILED_PREFIX + (ACTIONS[action] if action else "do that")), text
    assert_words(text)
    assert text.endswith("."), text
    if isinstance(exc, (ValueError, IndexError, OSError, traitlets.TraitError)):
        assert " ".join(str(exc).split()).rstrip(".") in text  # the user's problem, as written
    else:  # a fault inside sfwidgets: no internals, what to do next instead
        assert str(exc).strip("'") not in text and "try again" in text and "log" in text


def test_a_widget_status_from_the_browser_is_words():
    import sfwidgets as sf
    from sfwidgets.widgets import TugCanvas

    ex = sf.examples.load("hands")
    t = TugCanvas(sf.Family(ex.drawings))
    for msg in ({"type": "sample"}, {"type": "morph", "to": 1}):
        t._handle_custom_msg(msg, [])  # nothing built yet: the canvas says what to do first
        assert_words(t.status)
        assert "Build the family" in t.status
