"""ClassifyCarousel: answer the family's yes/no questions on drawings, one card at a time.

On a UnionFamily or ProductFamily the carousel authors one member (a subset or a part) at a
time: a selector in the view (trait ``member``) chooses it, the cards are that member's next
questions (ids are the composite's, so answers go through the composite: a shared answer
reaches every subset that has the point, and undo is the composite's), and the examples are
the member's drawings.

Python sends the next few questions as cards (their drawings' points as binary buffers);
the browser sends back ``{"type": "answer", "id": qid, "legal": bool}``, ``{"type": "undo"}``
and ``{"type": "build"}`` messages. Answers are checked against the cards last sent and the
answers already given, so a double click, a stale card or a second view never counts twice.
"""

from __future__ import annotations

import anywidget
import numpy as np
import traitlets

from . import _assets
from ._base import (
    FamilyLink,
    GuardsViewState,
    HandlesMessages,
    OpensWithFullState,
    ShowsMember,
    check_family,
    check_kwargs,
    checked_int,
    initial_member,
    is_composite,
    link_member,
    log,
    refuse_or_keep,
    topology,
    validated_member,
)
from .progress_words import progress_words
from .serialize import array_to_json
from .snapshot import StaticSnapshot, drawing_figure, family_summary

#: the most upcoming questions the carousel shows (each card is a drawing sent to the browser;
#: 200 hands cards are about 0.5 MB)
MAX_CARDS = 200


class ClassifyCarousel(
    OpensWithFullState, GuardsViewState, HandlesMessages, StaticSnapshot, ShowsMember, anywidget.AnyWidget
):
    """Cards of the family's upcoming questions with Legal / Illegal / Undo / Build.

    Parameters
    ----------
    family : sfwidgets.Family, UnionFamily or ProductFamily
        The shared model; answers go to ``family.answer`` and show in every other widget.
    cards : int
        How many upcoming questions to show (the pending one first).
    member : int or None
        Composites only: the subset or part to author first (default: the one the composite
        would ask next). Change it later through ``.member`` or the selector in the view.
    """

    _esm = _assets.esm("carousel.js")
    _css = _assets.css()
    _view_writable = ("member", "n_cards")
    _message_types = ("answer", "undo", "build", "refresh")

    topology = traitlets.Dict().tag(sync=True)
    examples = traitlets.List().tag(sync=True)
    #: the drawings' names, for the question's words ("a blend of 33 % hands 1, ...")
    names = traitlets.List().tag(sync=True)
    cards = traitlets.List().tag(sync=True)
    progress = traitlets.Dict().tag(sync=True)
    n_cards = traitlets.Int(4).tag(sync=True)
    status = traitlets.Unicode("").tag(sync=True)
    #: composites: the member (subset or part) authored, its word and every member's label
    member = traitlets.Int(0).tag(sync=True)
    member_word = traitlets.Unicode("").tag(sync=True)
    member_labels = traitlets.List().tag(sync=True)
    #: uniform random weights used to measure agreement with the oracle after each build
    agreement_samples = 1000

    def __init__(self, family, cards: int = 4, member: int | None = None, **kwargs):
        check_kwargs("ClassifyCarousel", kwargs, ("family", "cards", "member"))
        check_family("ClassifyCarousel", family)
        checked_int(cards, 1, MAX_CARDS, "cards")
        composite = is_composite(family)
        m = initial_member(family, member)
        super().__init__(**kwargs)
        self._family = family
        self._composite = composite
        self._ready = False
        self._card_ids: set[int] = set()
        self._last_key = None
        self._agreement = None  # Scores of the last build, measured on first use
        self._target_link = None
        self.n_cards = int(cards)
        if composite:
            self.member_word = family.member_word.capitalize()
            self.member_labels = list(family.member_labels())
        self._member_ok = m
        self.member = m
        self._retarget(m)
        self._link = FamilyLink(family, self._on_family, ("answers_version", "complex_version", "pending"))
        self._listen()
        self._ready = True
        self._refresh()
        self._open_comm()

    def _summary(self) -> str:
        target = "" if self._target is self._family else f"; showing {self.member_labels[self.member]}"
        return family_summary(self._family) + target

    def _snapshot(self):
        q = self._target.pending
        return None if q is None else drawing_figure(q.drawing, f"question {q.id}: legal or illegal?")

    # ------------------------------------------------------------------ the member
    def _retarget(self, m: int) -> None:
        self._target, self._target_link = link_member(
            self._family, m, self._target_link, self._on_family, ("complex_version",)
        )
        self._agreement = None
        self._last_key = None
        self.topology = topology(self._target.drawings[0])
        self.examples = [array_to_json(d.points) for d in self._target.drawings]
        names = getattr(self._target, "names", None)
        self.names = [str(n) for n in names] if names is not None else []

    @traitlets.validate("member")
    def _validate_member(self, proposal):
        m = proposal["value"]
        try:
            return validated_member(self._family, m)
        except traitlets.TraitError as e:
            if "member" in getattr(self, "_property_lock", {}):  # from the browser: keep ours, resend it
                log.warning("ClassifyCarousel: ignoring member %r from the view: %s", m, e)
                return self._member_ok
            raise

    @traitlets.validate("n_cards")
    def _validate_n_cards(self, proposal):
        n = proposal["value"]
        try:
            return checked_int(n, 1, MAX_CARDS, "n_cards (how many questions to show)")
        except ValueError as e:
            return refuse_or_keep(self, "n_cards", n, str(e))

    @traitlets.observe("member")
    def _on_member(self, change) -> None:
        self._member_ok = change["new"]
        if not getattr(self, "_ready", False):
            return
        with self.hold_sync():  # topology, examples and cards reach the view in one message
            self._retarget(change["new"])
            self._refresh(force=True)

    # ------------------------------------------------------------------ kernel -> browser
    def _on_family(self, change) -> None:
        if change["name"] == "complex_version":
            self._agreement = None
        self._refresh()

    def _refresh(self, force: bool = False) -> None:
        if not getattr(self, "_ready", False):
            return
        fam, tgt = self._family, self._target
        pending = fam.pending
        key = (
            fam.answers_version,
            fam.complex_version,
            tgt.complex_version,
            getattr(pending, "id", None),
            self.n_cards,
            self.member,
        )
        if key == self._last_key and not force:
            return
        self._last_key = key
        qs = list(tgt.upcoming(self.n_cards))
        ids = [fam.question_id(self.member, q.id) if self._composite else int(q.id) for q in qs]
        self._card_ids = set(ids)
        self.cards = [
            {"id": qid, "weights": [float(x) for x in q.weights], "points": array_to_json(q.drawing.points)}
            for qid, q in zip(ids, qs)
        ]
        self.progress = self._progress()
        self.status = "" if qs else self._done_text()

    def _done_text(self) -> str:
        if not self._composite:
            return "No more questions: every sample point is settled."
        fam = self._family
        word = fam.member_word
        left = [lab for f, lab in zip(fam.families, fam.member_labels()) if f.next_question() is not None]
        if not left:
            return f"No more questions in any {word}: every sample point is settled."
        return f"No more questions in this {word}. Still open: {'; '.join(left)}."

    def _progress(self) -> dict:
        fam, tgt = self._family, self._target
        p = {
            k: (v.item() if isinstance(v, np.generic) else v)
            for k, v in dict(tgt.progress()).items()
            if isinstance(v, (bool, int, float, str, np.generic)) or v is None
        }
        p["built"] = tgt.complex is not None
        p["complex_version"] = int(fam.complex_version)
        if self._composite:
            # undo is the composite's: the view names the answers_version it saw (see _dispatch)
            p["answers_version"] = int(fam.answers_version)
            p["member"] = int(self.member)
        if getattr(tgt, "oracle", None) is not None and tgt.complex is not None:
            if self._agreement is None and len(tgt.complex):
                self._agreement = self._measure_agreement()
            if self._agreement is not None:
                p["agreement"] = self._agreement.agreement
                p["balanced_accuracy"] = self._agreement.balanced_accuracy
        p["words"] = progress_words(
            p, samples=self.agreement_samples, has_oracle=getattr(tgt, "oracle", None) is not None
        )
        return p

    def _measure_agreement(self):
        """Scores (agreement, balanced accuracy) of the complex against the family's oracle, batched
        when the oracle can be; None when the oracle fails."""
        fam = self._target
        # A vectorised oracle when there is one: the family's, or the example set's that the
        # oracle is a method of (sf.examples ExampleSet.oracle / oracle_batch).
        batch = getattr(fam, "oracle_batch", None) or getattr(
            getattr(fam.oracle, "__self__", None), "oracle_batch", None
        )
        try:
            return fam.scores(n=self.agreement_samples, batch=batch if callable(batch) else None)
        except Exception as e:  # noqa: BLE001 - a failing oracle only loses the figure
            log.warning("ClassifyCarousel: agreement could not be measured: %s", e)
            return None

    # ------------------------------------------------------------------ browser -> kernel
    def _dispatch(self, kind: str, content: dict) -> None:
        if kind == "answer":
            qid, legal = content.get("id"), content.get("legal")
            if isinstance(qid, bool) or not isinstance(qid, int) or not isinstance(legal, bool):
                log.warning(
                    "ClassifyCarousel: ignoring an answer message without an int id and bool legal: %r", content
                )
                return
            self.apply_answer(qid, legal)
        elif kind == "undo":
            if "version" in content:  # composites: one answer or undo bumps answers_version once
                seen, now, what = content.get("version"), int(self._family.answers_version), "answers_version"
            else:
                seen, now, what = content.get("answered"), len(self._family.answers), "answers"
            if seen is not None and (isinstance(seen, bool) or not isinstance(seen, int) or seen != now):
                log.info("ClassifyCarousel: ignoring a stale undo (view saw %s %r, family has %d)", what, seen, now)
                return
            if self._family.answers:
                self._family.undo()
        elif kind == "build":
            self.status = "Building..."
            self._family.build()
            self._refresh(force=True)
        elif kind == "refresh":
            self._refresh(force=True)

    def apply_answer(self, qid: int, legal: bool) -> bool:
        """Apply an answer from a view if its card is current and not answered yet; True if applied."""
        if qid not in self._card_ids:
            log.info("ClassifyCarousel: ignoring an answer to question %d, not among the cards last sent", qid)
            return False
        if any(int(a) == qid for a, _ in self._family.answers):
            log.info("ClassifyCarousel: ignoring a second answer to question %d", qid)
            return False
        self._card_ids.discard(qid)
        self._family.answer(qid, bool(legal))
        self._refresh()
        return True

    def close(self) -> None:
        """Close the widget and stop following its family."""
        for name in ("_link", "_target_link"):
            if getattr(self, name, None) is not None:
                getattr(self, name).unlink()
        super().close()
