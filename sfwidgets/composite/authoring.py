"""Authoring shared by the composites: questions, answers and undo delegated to member families.

A union's members are its subsets, a product's its parts. Question ids run over all members
(member i's question q is ``offsets[i] + q``); the next question comes from the least settled
member or from each in turn; an answer given here (and the copies it makes) is undone as one.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import partial

import numpy as np
import traitlets

from ..checks import ArgumentIndexError, ArgumentTypeError, check_bool_label, check_drawing_budget, check_int, is_int
from ..family_base import FamilyBase
from ..geometry.drawing import Drawing

__all__ = ["CompositeAuthoring", "ORDERS"]

#: which member asks next: the least settled one, or each in turn
ORDERS = ("least_settled", "round_robin")


class CompositeAuthoring(FamilyBase):
    """Questions, answers and undo delegated to member families (subsets or parts).

    Question ids are union-wide: member i's question q has id ``offsets[i] + q``. The next
    question comes from the member that is least settled (lowest level, then lowest share of
    settled points, `order="least_settled"`) or from each member in turn ("round_robin").
    """

    _member_word = "member"
    _families: list
    _offsets: np.ndarray
    _history: list[list[tuple[int, int]]]
    _turn: int

    def _init_authoring(self, families: Sequence, order: str) -> None:
        if order not in ORDERS:
            raise ValueError(f"unknown order {order!r}; choose one of {', '.join(ORDERS)}")
        self.order = order
        self._families = list(families)
        for fam in self._families:  # global question ids and the merge need every point on a uniform grid
            if getattr(fam, "refined", False):  # a part may itself be a composite (never refined)
                fam.use_uniform_levels()
        counts = [_n_questions(f) for f in self._families]
        self._offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
        self._history: list[list[tuple[int, int]]] = []
        self._turn = 0
        self._busy = False
        self._progress_cache: dict[int, tuple[int, dict]] = {}
        for i, fam in enumerate(self._families):
            fam.observe(partial(self._on_member_answers, i), names=["answers_version"])

    @property
    def n_questions(self) -> int:
        """Sample points over all members (ids run from 0 to this - 1)."""
        return int(self._offsets[-1])

    # ------------------------------------------------------------------ members (what the widgets select)
    @property
    def member_word(self) -> str:
        """What a member is called here: "subset" or "part"."""
        return self._member_word

    def member_labels(self) -> list[str]:
        """One accessible label per member, e.g. "Subset 2: drawings 2, 3, 4, 5" or "Part: mouth"."""
        raise NotImplementedError

    def check_member(self, s) -> int:
        """s as a member index, or a clear error."""
        if not is_int(s):
            raise ArgumentTypeError(f"a {self._member_word} index must be an int, got {s!r}")
        if not 0 <= int(s) < len(self._families):
            raise ArgumentIndexError(
                f"{self._member_word} {s} does not exist: there are {len(self._families)} "
                f"({self._member_word}s 0..{len(self._families) - 1})"
            )
        return int(s)

    def question_id(self, s: int, local: int) -> int:
        """The composite-wide id of member s's question `local`."""
        s = self.check_member(s)
        local = check_int("local question id", local)
        if not 0 <= local < int(self._offsets[s + 1] - self._offsets[s]):
            raise KeyError(f"{self._member_word} {s} has no question {local}")
        return int(self._offsets[s]) + local

    def member_question(self, qid) -> tuple[int, int]:
        """(member, the member's own question id) of a composite-wide question id."""
        return self._split_id(qid)

    def member_weights(self, s: int, w=None) -> np.ndarray | None:
        """Member s's weights of configuration w (default: `current`), or None if w is not in member s."""
        raise NotImplementedError

    def with_member(self, s: int, local, w=None) -> np.ndarray:
        """The configuration with member s at its weights `local` (the rest from w, default `current`)."""
        raise NotImplementedError

    @traitlets.observe("current")
    def _sync_member_current(self, change) -> None:
        """Every member's `current` follows this one (where the member has it), so a widget on
        a member shows the composite's current point. One way: set the composite's current to
        move the members."""
        for s, fam in enumerate(getattr(self, "_families", ())):
            local = self.member_weights(s, change["new"])
            if local is not None and not np.array_equal(fam.current, local):
                fam.current = local

    def _split_id(self, qid) -> tuple[int, int]:
        qid = check_int("question id", qid)
        if not 0 <= qid < self.n_questions:
            raise KeyError(f"unknown question id {qid}: ids run from 0 to {self.n_questions - 1}")
        s = int(np.searchsorted(self._offsets, qid, side="right") - 1)
        return s, qid - int(self._offsets[s])

    def _wrap(self, s: int, q):
        raise NotImplementedError

    def question(self, qid: int):
        """Any sample point of any member, as a question."""
        s, local = self._split_id(qid)
        return self._wrap(s, self._families[s].question(local))

    def _member_progress(self, s: int) -> dict:
        fam = self._families[s]
        got = self._progress_cache.get(s)
        if got is None or got[0] != fam.answers_version:
            got = (fam.answers_version, fam.progress())
            self._progress_cache[s] = got
        return got[1]

    def _next_member(self) -> int | None:
        open_ = [s for s, f in enumerate(self._families) if f.next_question() is not None]
        if not open_:
            return None
        if self.order == "round_robin":
            M = len(self._families)
            return min(open_, key=lambda s: (s - self._turn) % M)
        return min(open_, key=lambda s: (self._member_progress(s)["level"], self._member_progress(s)["settled"], s))

    def _refresh_pending(self) -> None:
        s = self._next_member()
        self.pending = None if s is None else self._wrap(s, self._families[s].next_question())

    def next_question(self):
        """The question to ask next (it names its member), or None when every member is done."""
        return self.pending

    def upcoming(self, k: int = 4) -> list:
        """About the next k questions: the pending one, then the members' next ones in turn."""
        check_drawing_budget("upcoming()", check_int("k", k, minimum=0), self.template.n_points)
        if self.pending is None:
            return []
        first = self._member_of(self.pending)
        M = len(self._families)
        lists = {s: self._families[s].upcoming(k) for s in range(M)}
        out: list = []
        depth = 0
        while len(out) < k and any(depth < len(v) for v in lists.values()):
            for s in [(first + j) % M for j in range(M)]:
                if depth < len(lists[s]) and len(out) < k:
                    out.append(self._wrap(s, lists[s][depth]))
            depth += 1
        return out

    def _member_of(self, q) -> int:
        return self._split_id(q.id)[0]

    def _answer_member(self, s: int, local: int, legal: bool) -> list[tuple[int, int]]:
        self._families[s].answer(local, legal)
        return [(s, local)]

    def answer(self, qid: int, legal: bool) -> None:
        """Classify question `qid` (a union-wide id, as in `question.id`)."""
        legal = check_bool_label("legal", legal)
        s, local = self._split_id(qid)
        self._busy = True
        try:
            touched = self._answer_member(s, local, legal)
        finally:
            self._busy = False
        self._history.append(touched)
        self._turn = (s + 1) % len(self._families)
        self._answers_changed()

    def undo(self) -> tuple[int, bool] | None:
        """Take back the last answer given here (and the copies it made); None if there is none."""
        if not self._history:
            return None
        group = self._history[-1]
        for s, local in group:
            last = self._families[s].answers
            if not last or last[-1][0] != local:
                raise RuntimeError(
                    f"{self._member_word} {s} was answered directly after the last answer given here; "
                    f"undo that first on the {self._member_word} itself (families[{s}].undo())"
                )
        self._history.pop()
        first = None
        self._busy = True
        try:
            for s, local in reversed(group):
                got = self._families[s].undo()
                first = (int(self._offsets[s]) + local, got[1])
        finally:
            self._busy = False
        self._answers_changed()
        return first

    @property
    def answers(self) -> list[tuple[int, bool]]:
        """(union-wide id, legal) of every member's answers, member by member."""
        return [(int(self._offsets[s]) + pid, legal) for s, f in enumerate(self._families) for pid, legal in f.answers]

    def _on_member_answers(self, s: int, change) -> None:
        if not self._busy:  # answered directly on the member (e.g. a carousel over one subset)
            self._answers_changed()

    def _answers_changed(self) -> None:
        self._refresh_pending()
        with self.hold_trait_notifications():
            self.answers_version += 1
            self.version += 1

    def _oracle_for(self, s: int, oracle):
        if oracle is None:
            oracle = getattr(self._families[s], "oracle", None) or getattr(self, "oracle", None)
        elif isinstance(oracle, (list, tuple)):
            oracle = oracle[s]
        if oracle is None:
            raise ValueError(
                f"classify_with() needs an oracle (a function Drawing -> bool) for {self._member_word} {s}"
            )
        return oracle

    def classify_with(
        self, oracle=None, budget: int = 200, on_progress: Callable[[int, int], None] | None = None
    ) -> int:
        """Answer up to `budget` more questions with an oracle; returns how many were asked.

        oracle: a function Drawing -> bool, a list of them (one per member), or None for each
        member's own oracle.
        """
        budget = check_int("budget", budget, minimum=0)
        asked = 0
        while asked < budget and self.pending is not None:
            q = self.pending
            got = self._oracle_for(self._member_of(q), oracle)(self._oracle_drawing(q))
            self.answer(q.id, check_bool_label(f"the oracle's answer to question {q.id}", got))
            asked += 1
            if on_progress is not None:
                on_progress(asked, budget)
        return asked

    def _oracle_drawing(self, q) -> Drawing:
        return q.drawing

    def progress(self) -> dict:
        """answered, done, level (the lowest over members) and every member's own progress."""
        members = [self._member_progress(s) for s in range(len(self._families))]
        return {
            "answered": int(sum(p["answered"] for p in members)),
            "level": int(min(p["level"] for p in members)),
            "settled": float(np.mean([p["settled"] for p in members])),
            "done": bool(all(p.get("done", False) for p in members)),
            "members": members,
        }


def _n_questions(fam) -> int:
    n = getattr(fam, "n_questions", None)
    if n is not None:
        return int(n)
    ids, _, _ = fam.sample_points(fam.max_level)  # the finest grid holds every sample point
    return int(ids.max()) + 1
