"""ClassifyCarousel: answer the family's yes/no questions on drawings, one card at a time.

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
from ._base import FamilyLink, check_family, check_kwargs, log, topology
from .serialize import array_to_json


class ClassifyCarousel(anywidget.AnyWidget):
    """Cards of the family's upcoming questions with Legal / Illegal / Undo / Build.

    Parameters
    ----------
    family : sfwidgets.Family
        The shared model; answers go to ``family.answer`` and show in every other widget.
    cards : int
        How many upcoming questions to show (the pending one first).
    """

    _esm = _assets.esm("carousel.js")
    _css = _assets.css()

    topology = traitlets.Dict().tag(sync=True)
    examples = traitlets.List().tag(sync=True)
    cards = traitlets.List().tag(sync=True)
    progress = traitlets.Dict().tag(sync=True)
    n_cards = traitlets.Int(4).tag(sync=True)
    status = traitlets.Unicode("").tag(sync=True)
    #: uniform random weights used to measure agreement with the oracle after each build
    agreement_samples = 1000

    def __init__(self, family, cards: int = 4, **kwargs):
        check_kwargs("ClassifyCarousel", kwargs, ("family", "cards"))
        check_family("ClassifyCarousel", family)
        if not isinstance(cards, (int, np.integer)) or isinstance(cards, bool) or cards < 1:
            raise ValueError(f"cards must be a positive integer, got {cards!r}")
        super().__init__(**kwargs)
        self._family = family
        self._card_ids: set[int] = set()
        self._last_key = None
        self.n_cards = int(cards)
        self.topology = topology(family.drawings[0])
        self.examples = [array_to_json(d.points) for d in family.drawings]
        self._agreement: float | None = None
        self._link = FamilyLink(family, self._on_family, ("answers_version", "complex_version", "pending"))
        self.on_msg(self._on_msg)
        self._refresh()

    @property
    def family(self):
        return self._family

    # ------------------------------------------------------------------ kernel -> browser
    def _on_family(self, change) -> None:
        if change["name"] == "complex_version":
            self._agreement = None
        self._refresh()

    def _refresh(self, force: bool = False) -> None:
        fam = self._family
        pending = fam.pending
        key = (fam.answers_version, fam.complex_version, getattr(pending, "id", None), self.n_cards)
        if key == self._last_key and not force:
            return
        self._last_key = key
        qs = list(fam.upcoming(self.n_cards))
        self._card_ids = {int(q.id) for q in qs}
        self.cards = [{"id": int(q.id), "weights": [float(x) for x in q.weights],
                       "points": array_to_json(q.drawing.points)} for q in qs]
        self.progress = self._progress()
        self.status = "" if qs else "No more questions: every sample point is settled."

    def _progress(self) -> dict:
        fam = self._family
        p = {k: (v.item() if isinstance(v, np.generic) else v) for k, v in dict(fam.progress()).items()}
        p["built"] = fam.complex is not None
        p["complex_version"] = int(fam.complex_version)
        if getattr(fam, "oracle", None) is not None and fam.complex is not None:
            if self._agreement is None and len(fam.complex):
                self._agreement = self._measure_agreement()
            p["agreement"] = self._agreement
        return p

    def _measure_agreement(self) -> float | None:
        """Agreement of the complex with the family's oracle (batched when the oracle can)."""
        fam = self._family
        # A vectorised oracle when there is one: the family's, or the example set's that the
        # oracle is a method of (sf.examples ExampleSet.oracle / oracle_batch).
        batch = getattr(fam, "oracle_batch", None) or getattr(getattr(fam.oracle, "__self__", None),
                                                              "oracle_batch", None)
        try:
            return float(fam.agreement(n=self.agreement_samples, batch=batch if callable(batch) else None))
        except Exception as e:  # noqa: BLE001 - a failing oracle only loses the figure
            log.warning("ClassifyCarousel: agreement could not be measured: %s", e)
            return None

    # ------------------------------------------------------------------ browser -> kernel
    def _on_msg(self, _widget, content, buffers) -> None:
        try:
            self._dispatch(content)
        except Exception as e:  # noqa: BLE001 - a message must never break the kernel's comm
            log.warning("ClassifyCarousel: message %r failed: %s", content, e)
            self.status = f"Error: {e}"

    def _dispatch(self, content) -> None:
        if not isinstance(content, dict) or not isinstance(content.get("type"), str):
            log.warning("ClassifyCarousel: ignoring a message of unexpected shape: %r", content)
            return
        kind = content["type"]
        if kind == "answer":
            qid, legal = content.get("id"), content.get("legal")
            if isinstance(qid, bool) or not isinstance(qid, int) or not isinstance(legal, bool):
                log.warning("ClassifyCarousel: ignoring an answer message without an int id and bool legal: %r",
                            content)
                return
            self.apply_answer(qid, legal)
        elif kind == "undo":
            seen = content.get("answered")
            if seen is not None and (not isinstance(seen, int) or seen != len(self._family.answers)):
                log.info("ClassifyCarousel: ignoring a stale undo (view saw %r answers, family has %d)",
                         seen, len(self._family.answers))
                return
            if self._family.answers:
                self._family.undo()
        elif kind == "build":
            self.status = "Building..."
            self._family.build()
            self._refresh(force=True)
        elif kind == "refresh":
            self._refresh(force=True)
        else:
            log.warning("ClassifyCarousel: ignoring a message of unknown type %r", kind)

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
        if getattr(self, "_link", None) is not None:
            self._link.unlink()
        super().close()
