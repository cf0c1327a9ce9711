"""The one message mixin of the widgets (sfwidgets/widgets/_base.HandlesMessages): dispatch by
type, bad shapes and unknown types dropped with a warning, failures to the status line, and the
``seq`` echo; then every anywidget shell uses it (no widget keeps its own comm handler)."""

from __future__ import annotations

import logging

import pytest
import traitlets

from sfwidgets.widgets import _base
from sfwidgets.widgets._base import HandlesMessages


class Echoing(HandlesMessages, traitlets.HasTraits):
    _message_types = ("ok", "boom")
    _echoes_seq = True
    status = traitlets.Unicode("")
    seq = traitlets.Int(0)

    def __init__(self):
        super().__init__()
        self.handled = []
        self.callbacks = []
        self._listen()

    def on_msg(self, callback):  # the comm's registration (ipywidgets.Widget.on_msg)
        self.callbacks.append(callback)

    def deliver(self, content):
        for cb in self.callbacks:
            cb(self, content, [])

    def _dispatch(self, kind, content):
        if kind == "boom":
            raise ValueError("that point is outside the family")
        self.handled.append(content)


def test_messages_go_to_dispatch_by_type_and_seq_is_echoed():
    w = Echoing()
    w.deliver({"type": "ok", "seq": 3, "x": 1})
    assert w.handled == [{"type": "ok", "seq": 3, "x": 1}] and w.seq == 3 and w.status == ""
    w.deliver({"type": "ok", "seq": 2})  # a late one never moves the echo back
    assert w.seq == 3 and len(w.handled) == 2


def test_bad_messages_are_dropped_with_a_warning_and_still_echoed(caplog):
    w = Echoing()
    with caplog.at_level(logging.WARNING, logger=_base.log.name):
        w.deliver(["not", "a", "dict"])
        w.deliver({"type": 7, "seq": 4})
        w.deliver({"type": "nope", "seq": 5})
        w.deliver({"type": "ok", "seq": True})  # a bool is not a seq
    assert w.handled == [{"type": "ok", "seq": True}]
    assert w.seq == 5  # the view learns that Python saw its message, handled or not
    text = caplog.text
    assert "Echoing: ignoring a message of unexpected shape: ['not', 'a', 'dict']" in text
    assert "Echoing: ignoring a message of unknown type 'nope'" in text


def test_a_failing_message_goes_to_the_status_line_not_the_comm(caplog):
    w = Echoing()
    with caplog.at_level(logging.WARNING, logger=_base.log.name):
        w.deliver({"type": "boom", "seq": 9})
    assert w.status == "Could not boom: that point is outside the family. Nothing was changed."
    assert w.seq == 9
    assert "Echoing: message {'type': 'boom', 'seq': 9} failed" in caplog.text


def test_without_echo_there_is_no_seq_trait_to_touch():
    class Quiet(Echoing):
        _echoes_seq = False

    w = Quiet()
    w.deliver({"type": "ok", "seq": 5})
    assert w.seq == 0 and len(w.handled) == 1


@pytest.mark.parametrize(
    "path, cls",
    [
        ("carousel", "ClassifyCarousel"),
        ("tug_canvas", "TugCanvas"),
        ("importer", "_ImportView"),
        ("correspondence", "CorrespondenceEditor"),
    ],
)
def test_every_anywidget_shell_takes_its_messages_through_the_mixin(path, cls):
    import importlib

    widget = getattr(importlib.import_module(f"sfwidgets.widgets.{path}"), cls)
    assert issubclass(widget, HandlesMessages)
    assert "_on_msg" not in vars(widget)  # no second copy of the comm handler
    assert widget._message_types
