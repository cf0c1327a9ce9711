"""What every sfwidgets widget shares: the Family link, strict keyword arguments, topology traits."""

from __future__ import annotations

import difflib
import logging

import numpy as np
import traitlets

from .messages import problem_text

log = logging.getLogger("sfwidgets.widgets")

# Family traits the widgets observe (see sfwidgets.family.Family).
FAMILY_TRAITS = ("version", "answers_version", "complex_version", "current", "pending")


def check_kwargs(cls_name: str, kwargs: dict, params: tuple[str, ...], passthrough: tuple[str, ...] = ("layout",)):
    """Reject unknown keyword arguments, naming the valid ones (and the closest match)."""
    valid = tuple(params) + tuple(passthrough)
    unknown = [k for k in kwargs if k not in passthrough]
    if unknown:
        hints = []
        for k in unknown:
            close = difflib.get_close_matches(k, valid, n=1)
            hints.append(f"{k!r}" + (f" (did you mean {close[0]!r}?)" if close else ""))
        raise TypeError(
            f"{cls_name}() got unexpected keyword argument(s) {', '.join(hints)}; valid arguments: {', '.join(valid)}"
        )
    return kwargs


def check_family(cls_name: str, family):
    """The widgets need the shared model: a sfwidgets.Family (duck-typed on its traits)."""
    missing = [t for t in FAMILY_TRAITS if not (hasattr(family, "has_trait") and family.has_trait(t))]
    if missing:
        raise TypeError(
            f"{cls_name}(family) needs a sfwidgets.Family, got {type(family).__name__} "
            f"(it has no trait(s) {', '.join(missing)})"
        )
    return family


class OpensWithFullState:
    """Open the widget's comm only when ``__init__`` has set every trait, so the front end gets
    the whole first state in ``comm_open`` instead of a default state and updates after it.

    anywidget loads a model's module asynchronously, and update messages that arrive while it
    loads can be lost (seen here under load: a TugCanvas rendered its trait defaults and never
    saw its geometry; cf. manzt/anywidget#803). Put it first in the bases and end ``__init__``
    with ``self._open_comm()``."""

    _may_open_comm = False

    def open(self):
        if self._may_open_comm:
            super().open()

    def _open_comm(self) -> None:
        self._may_open_comm = True
        self.open()


def from_view(widget, name: str) -> bool:
    """Is trait ``name`` being set from the browser (a comm update) rather than from Python."""
    return name in getattr(widget, "_property_lock", {})


def refuse_or_keep(widget, name: str, value, problem: str):
    """A traitlets validator's answer to a bad ``value`` of ``name``: from Python a TraitError
    naming the problem; from the browser a warning, and the widget keeps (and sends back) the
    value it has, so a front end cannot put the kernel into a state Python would refuse."""
    if from_view(widget, name):
        log.warning("%s: ignoring %s=%r from the view: %s", type(widget).__name__, name, value, problem)
        # the value before this update (inside set_state the trait already holds the new one)
        return getattr(widget, "_before_view", {}).get(name, getattr(widget, name))
    raise traitlets.TraitError(f"{type(widget).__name__}.{name}={value!r}: {problem}")


def checked_int(value, lo: int, hi: int, what: str) -> int:
    """value as an int in lo..hi, else ValueError naming ``what`` and the accepted range."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not lo <= value <= hi:
        raise ValueError(f"{what} must be an integer from {lo} to {hi}, got {value!r}")
    return int(value)


class GuardsViewState:
    """Take from the browser only the traits a view may set (``_view_writable``; each then goes
    through its validator). Any other synced trait a front end sends is dropped with a warning
    and the kernel's value is sent back. Put it before the ipywidgets base class."""

    _view_writable: tuple[str, ...] = ()

    def set_state(self, sync_data):
        refused = sorted(k for k in sync_data if k not in self._view_writable)
        if refused:
            log.warning(
                "%s: ignoring %s set from the view (only %s may be)",
                type(self).__name__,
                ", ".join(refused),
                ", ".join(self._view_writable) or "nothing",
            )
            sync_data = {k: v for k, v in sync_data.items() if k in self._view_writable}
            self.send_state([k for k in refused if k in self.keys])
        if sync_data:
            self._before_view = {k: getattr(self, k) for k in sync_data}
            try:
                super().set_state(sync_data)
            finally:
                self._before_view = {}


class HandlesMessages:
    """The browser's custom messages (``{"type": ..., ...}``) for one widget, in one place.

    ``__init__`` calls ``self._listen()``; each message of a type in ``_message_types`` goes to
    ``self._dispatch(kind, content)``. A message of another shape or type is dropped with a
    warning, and one that fails puts its error in the ``status`` trait instead of breaking the
    kernel's comm. With ``_echoes_seq`` the ``seq`` trait gets the message's ``seq`` once it is
    handled (or dropped), so a view knows when Python has caught up with what it sent.
    """

    _message_types: tuple[str, ...] = ()
    _echoes_seq = False

    @property
    def _message_owner(self) -> str:
        """The widget's name in the log."""
        return type(self).__name__

    def _listen(self) -> None:
        self.on_msg(self._on_msg)

    def _message_error(self, e: Exception, kind: str | None) -> str:
        """The status text for a message of type ``kind`` that failed with ``e``: in words, what
        could not be done and why (``messages.problem_text``)."""
        return problem_text(e, kind)

    def _on_msg(self, _widget, content, buffers) -> None:
        seq = content.get("seq") if isinstance(content, dict) else None
        kind = content.get("type") if isinstance(content, dict) else None
        try:
            if not isinstance(kind, str):
                log.warning("%s: ignoring a message of unexpected shape: %r", self._message_owner, content)
            elif kind not in self._message_types:
                log.warning("%s: ignoring a message of unknown type %r", self._message_owner, kind)
            else:
                self._dispatch(kind, content)
        except Exception as e:  # noqa: BLE001 - a message must never break the kernel's comm
            log.warning("%s: message %r failed: %s", self._message_owner, content, e)
            self.status = self._message_error(e, kind)
        finally:
            if self._echoes_seq and isinstance(seq, int) and not isinstance(seq, bool):
                self.seq = max(self.seq, seq)

    def _dispatch(self, kind: str, content: dict) -> None:
        raise NotImplementedError(f"{type(self).__name__} handles no messages")


class FamilyLink:
    """Observe some of a Family's traits for one widget; `unlink` drops the observers again."""

    def __init__(self, family, handler, names):
        self.family = family
        self.handler = handler
        self.names = list(names)
        family.observe(handler, names=self.names)

    def unlink(self) -> None:
        if self.family is not None:
            try:
                self.family.unobserve(self.handler, names=self.names)
            except ValueError:
                pass
            self.family = None


def topology(drawing) -> dict:
    """The JSON topology JS renders with: point counts, closed flags and styles of the curves."""
    return {
        "counts": [int(c) for c in drawing.counts],
        "closed": [bool(c) for c in drawing.closed],
        "styles": [{k: v for k, v in s.items() if isinstance(v, (str, int, float))} for s in drawing.style],
    }


def as_weights(value, n_d: int, what: str = "weights") -> np.ndarray:
    """A finite (n_d,) float64 weight vector, or ValueError saying what is wrong."""
    w = np.asarray(value, dtype=np.float64).reshape(-1)
    if w.shape != (n_d,):
        raise ValueError(f"{what} must have {n_d} entries (one per drawing), got {w.size}")
    if not np.all(np.isfinite(w)):
        raise ValueError(f"{what} contain NaN or infinity: {w.tolist()}")
    return w


def is_composite(family) -> bool:
    """True for a UnionFamily or ProductFamily: a model whose widgets show one member at a time."""
    return callable(getattr(family, "member_labels", None)) and hasattr(family, "families")


def initial_member(family, member) -> int:
    """The member a widget starts on: ``member`` checked, or the one the composite asks next;
    0 for a plain Family, which refuses any ``member``."""
    if not is_composite(family):
        if member is not None:
            raise ValueError(
                f"member={member!r} is for a UnionFamily or ProductFamily; a {type(family).__name__} has no members"
            )
        return 0
    return default_member(family) if member is None else family.check_member(member)


def validated_member(family, m) -> int:
    """m as a member index (a traitlets validator's answer), or a TraitError saying why not."""
    if not is_composite(family):
        if m != 0:
            raise traitlets.TraitError(f"a {type(family).__name__} has no members: member must stay 0")
        return m
    try:
        return family.check_member(m)
    except (TypeError, IndexError) as e:
        raise traitlets.TraitError(str(e)) from None


def link_member(family, member: int, old_link, handler, names) -> tuple:
    """(target, link) for a widget that shows one member of a composite: the member's Family
    (or the family itself when it is not a composite) and a FamilyLink to the member's own traits,
    so that a member answered or built directly (not through the composite) shows too. The
    widget's previous member link, ``old_link``, is dropped."""
    if old_link is not None:
        old_link.unlink()
    if not is_composite(family):
        return family, None
    target = family.families[member]
    return target, FamilyLink(target, handler, names)


class ShowsMember:
    """``family`` (the shared model) and ``target`` (what the widget shows: the selected member
    of a UnionFamily or ProductFamily, else the family); the widget keeps them in ``_family`` and
    ``_target``."""

    @property
    def family(self):
        return self._family

    @property
    def target(self):
        return self._target


def default_member(family) -> int:
    """The member a composite asks its next question from (0 when it has none left)."""
    pending = getattr(family, "pending", None)
    if pending is None:
        return 0
    return int(family.member_question(pending.id)[0])
