"""Family: the one shared model behind every widget.

A Family holds the registered example drawings, the rendering map, the authoring state
(questions and answers), the simplicial complex built from them and the current drawing
(as weights). Widgets observe its traits; nothing here imports a widget library.
"""

from __future__ import annotations

import logging
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .authoring.metric import SURROGATES, surrogate_bases
from .authoring.questions import AuthoringState
from .authoring.reconstruction import reconstruct
from .checks import check_bool_label, check_drawing_budget, check_int, check_key
from .complex import SimplicialComplex
from .family_base import (
    FamilyBase,
    WeightsTrait,  # noqa: F401 (its old home: sfwidgets.family.WeightsTrait)
    check_example_drawings,
    check_kwargs,
    check_oracle,
    target_points,
)
from .geometry.drawing import Drawing
from .geometry.rendering import rendering_map
from .journal import Journal, lock_family, release_lock, resume_journal, save_family
from .persistence import FamilyFile, FamilyFileError, check_names, read_family_file

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Question:
    """A sample point to classify: its id, its weights and the drawing it renders to."""

    id: int
    weights: np.ndarray
    drawing: Drawing
    level: int

    def _repr_svg_(self) -> str:
        return self.drawing._repr_svg_()

    def _repr_png_(self) -> bytes:
        return self.drawing._repr_png_()


@dataclass(frozen=True)
class Projection:
    """The closest legal drawing to a given one (L2 in image space)."""

    weights: np.ndarray
    drawing: Drawing
    distance: float


class DegenerateSimplexWarning(UserWarning):
    """The example drawings do not span an (n_d - 1)-simplex: some are equal or blends of others."""


def _warn_if_degenerate(points: np.ndarray) -> None:
    flat = points.reshape(len(points), -1)
    centred = flat - flat.mean(axis=0)
    sv = np.linalg.svd(centred, compute_uv=False)
    rank = int(np.sum(sv > 1e-10 * max(sv.max(initial=0.0), 1e-300)))
    if rank >= len(points) - 1:
        return
    same = [(i, j) for i in range(len(flat)) for j in range(i + 1, len(flat)) if np.allclose(flat[i], flat[j])]
    why = (
        f"drawings {', '.join(f'{i} and {j}' for i, j in same)} are identical"
        if same
        else "a drawing is a blend of the others"
    )
    warnings.warn(
        f"degenerate simplex: the example drawings span only {rank} dimensions, not {len(points) - 1}: {why}; "
        "different weights can give the same drawing (projection and tugging still work)",
        DegenerateSimplexWarning,
        stacklevel=3,
    )


class Family(FamilyBase):
    """A simplicial family of drawings.

    Parameters
    ----------
    drawings : registered example drawings (same curves and point counts; see `register`).
    rendering : "linear" (blend point positions) or "intrinsic" (blend edge lengths and angles).
    strategy : order of the questions: "adaptive" (default: a kernel surrogate of the legal
        region fitted to the answers asks where an answer is expected to fix the most labels,
        and labels every unasked point of the build level; see `authoring.surrogate`), "paper" (Eq. 1 diffusion,
        every point level by level) or "random".
    seed : seeds the tie-breaking of the question order (and nothing else).
    oracle : optional function Drawing -> bool, used by `classify_with()` when none is
        passed and by the widgets to show agreement.
    max_level : deepest subdivision level offered (default depends on the number of drawings).
    surrogate : the metric of "adaptive"'s surrogate on the weights: "simplex" (default: the
        regular simplex's distances), "drawings" (distances between the blended drawings, half
        the simplex's kept: `authoring.metric`), "auto" (the one of the two with the smaller
        leave-one-out error on the first 150 answers), "contacts" (the regular simplex beside the
        blend's contact features, how near its curves come to touching or crossing:
        `authoring.contacts`) or "auto+contacts" (the one of all these with the smallest
        leave-one-out error). It changes the questions asked.
    fill : 4 to 6 drawings, "adaptive": the built complex's mesh fills its leaf budget with a
        last partial round of bisections (more simplices near the boundary; same questions).
    Both are saved with the family (`benchmarks/README.md`, fifth session, has the measurements).
    """

    def __init__(
        self,
        drawings: Sequence[Drawing],
        rendering="linear",
        strategy: str = "adaptive",
        seed: int = 0,
        oracle: Callable[[Drawing], bool] | None = None,
        max_level: int | None = None,
        names: Sequence[str] | None = None,
        surrogate: str = "simplex",
        fill: bool = False,
        **kwargs,
    ):
        check_kwargs("Family", kwargs, "rendering, strategy, seed, oracle, max_level, names, surrogate, fill")
        super().__init__()
        drawings, self._points = check_example_drawings(drawings)
        self.drawings = drawings
        self.template = drawings[0]
        self.names = (
            check_names(names, len(drawings))
            if names is not None
            else [f"drawing {i + 1}" for i in range(len(drawings))]
        )
        self.rendering = rendering_map(rendering, self.template)
        self.example_params = self.rendering.params_batch(self._points)
        _warn_if_degenerate(self._points)
        self.oracle = check_oracle(oracle)
        self._state = AuthoringState(len(drawings), strategy=strategy, seed=seed, max_level=max_level)
        self._surrogate = check_key("surrogate", surrogate, SURROGATES)
        self._state.bases = surrogate_bases(surrogate, self._points, self.template.counts, self.template.closed)
        self._state.fill = check_bool_label("fill", fill)
        self.complex: SimplicialComplex | None = None
        self.space = None
        self._journal: Journal | None = None
        self.path: Path | None = None
        self.current = np.eye(self.n_d)[0]
        self._refresh_pending()

    # ------------------------------------------------------------------ basic facts
    @property
    def n_d(self) -> int:
        """Number of example drawings (weight vectors are this long)."""
        return len(self.drawings)

    @property
    def strategy(self) -> str:
        """The question strategy: "adaptive", "paper" or "random"."""
        return self._state.strategy

    @property
    def seed(self) -> int:
        """Seed of the question order (fixed when the family is made, saved with it)."""
        return self._state.seed

    @property
    def max_level(self) -> int:
        """Deepest subdivision level the authoring may reach (fixed when the family is made)."""
        return self._state.max_level

    @property
    def surrogate(self) -> str:
        """The surrogate's metric: one of `authoring.metric.SURROGATES` (fixed when the family is made)."""
        return self._surrogate

    @property
    def fill(self) -> bool:
        """True when the build's refined mesh fills its leaf budget (fixed when the family is made)."""
        return self._state.fill

    @property
    def example_points(self) -> np.ndarray:
        """(n_d, N, 2) points of the example drawings."""
        return self._points

    def __repr__(self) -> str:
        p = self.progress()
        cx = "not built" if self.complex is None else repr(self.complex)
        return (
            f"Family({self.n_d} drawings, {self.template.n_points} points each, rendering={self.rendering.name!r}, "
            f"strategy={self.strategy!r}; {p['answered']} answers, level {p['level']}; complex {cx})"
        )

    # ------------------------------------------------------------------ authoring
    def _question(self, pid: int) -> Question:
        w = np.array(self._state.index.weights(int(pid)))
        return Question(id=int(pid), weights=w, drawing=self.render(w), level=self._state.index.level_of(int(pid)))

    def _refresh_pending(self) -> None:
        ids = self._state.next_ids(1)
        self.pending = self._question(int(ids[0])) if len(ids) else None

    def next_question(self) -> Question | None:
        """The question to ask next (in the strategy's order), or None when every point is classified."""
        return self.pending

    def upcoming(self, k: int = 4) -> list[Question]:
        """The next k questions in order, the pending one first."""
        check_drawing_budget("upcoming()", check_int("k", k, minimum=0), self.template.n_points)
        return [self._question(int(pid)) for pid in self._state.next_ids(k)]

    def question(self, qid: int) -> Question:
        """Any sample point as a question (the carousel may show several)."""
        qid = check_int("question id", qid)
        if not self._state.index.is_id(qid):
            raise KeyError(f"unknown question id {qid}")
        return self._question(qid)

    def answer(self, qid: int, legal: bool) -> None:
        """Classify sample point `qid`; answering an id again replaces the earlier answer."""
        qid, legal = check_int("question id", qid), check_bool_label("legal", legal)
        self._state.answer(qid, legal)
        if self._journal is not None:
            try:
                self._journal.append({"op": "answer", "id": int(qid), "legal": bool(legal)})
            except OSError:
                self._state.undo()  # not on disk: not counted either
                raise
        self._refresh_pending()
        self._changed(answers=True)

    def undo(self) -> tuple[int, bool] | None:
        """Take the last answer back; returns it (None when there is nothing to undo)."""
        undone = self._state.undo()
        if undone is None:
            return None
        if self._journal is not None:
            try:
                self._journal.append({"op": "undo", "id": undone[0]})
            except OSError:
                self._state.answer(*undone)  # the undo did not reach the disk: keep the answer
                raise
        self._refresh_pending()
        self._changed(answers=True)
        return undone

    @property
    def answers(self) -> list[tuple[int, bool]]:
        """(question id, legal) in the order given; a re-answered id counts once."""
        return self._state.answers

    def progress(self) -> dict:
        """answered, level, settled (share of the level's unknown points with ``|v| > 0.5``), ..."""
        return self._state.progress()

    def classify_with(
        self,
        oracle: Callable[[Drawing], bool] | None = None,
        budget: int = 200,
        on_progress: Callable[[int, int], None] | None = None,
    ) -> int:
        """Answer up to `budget` more questions with an automatic oracle; returns how many were asked."""
        oracle = oracle if oracle is not None else self.oracle
        if oracle is None:
            raise ValueError("classify_with() needs an oracle (a function Drawing -> bool), and the family has none")
        if not callable(oracle):
            raise TypeError(f"oracle must be a function Drawing -> bool, got {oracle!r}")
        budget = check_int("budget", budget, minimum=0)
        asked = 0
        while asked < budget and self.pending is not None:
            q = self.pending
            self.answer(q.id, check_bool_label(f"the oracle's answer to question {q.id}", oracle(q.drawing)))
            asked += 1
            if on_progress is not None:
                on_progress(asked, budget)
        return asked

    @property
    def view_level(self) -> int:
        """The grid views of the authoring draw: the current level, or for "adaptive" a
        coarser grid of its candidate questions."""
        return self._state.view_level()

    def sample_points(self, level: int | None = None):
        """(ids, weights, status) of sample points: status +1 answered legal (and the example
        drawings), -1 answered illegal, 0 unknown.

        With a level: every point of that level's grid. Without: the points of the current
        level (for "adaptive" a coarser grid of its candidates) plus every answered point of
        any level (what a view of the authoring shows).
        """
        st = self._state
        if level is not None:
            ids = st.index.ids_of_level(check_int("level", level, minimum=0, maximum=self.max_level))
        else:
            ids = np.union1d(st.index.ids_of_level(self.view_level), st.answered_ids())
        return ids, st.index.weights(ids), st.status_of(ids)

    def diffusion_values(self, level: int | None = None) -> np.ndarray:
        """Eq. 1 values of the points of a level (aligned with `sample_points(level)`)."""
        return self._state.values(
            None if level is None else check_int("level", level, minimum=0, maximum=self.max_level)
        )

    # ------------------------------------------------------------------ the complex
    def build(self) -> SimplicialComplex:
        """Reconstruct the complex from the answers so far (unknown points take the diffusion
        sign, or for "adaptive" the surrogate's)."""
        cx = self._state.build()
        self.complex = cx
        from .ops.imagespace import ImageSpace

        self.space = ImageSpace(cx, self.rendering, self.example_params)
        self._finish_build(cx)
        return cx

    @property
    def refined(self) -> bool:
        """True when the complex is a refined mesh cut along the surrogate's zero set ("adaptive",
        4 to 6 drawings) rather than a uniform subdivision level."""
        return self._state.refined

    def use_uniform_levels(self) -> None:
        """Ask and build on uniform subdivision levels only (what a union needs to merge its subsets)."""
        self._state.use_uniform_levels()
        self._refresh_pending()

    def complex_at_level(self, level: int) -> SimplicialComplex:
        """The complex of the current answers reconstructed at uniform subdivision level `level`: the
        last build when it is at that level and up to date, else the labels rebuilt at `level` as
        `build` does."""
        cx, state = self.complex, self._state
        # a refined family's own complex has cut points off every grid: unions merge uniform levels
        if (
            cx is not None
            and not self.is_stale
            and cx.hierarchy is not None
            and cx.hierarchy.level == level
            and not state.refined
        ):
            return cx
        level = check_int("level", level)
        if not 1 <= level <= state.max_level:
            raise ValueError(f"level {level} is outside this family's levels 1..{state.max_level}")
        labels = state.extended_labels(level) if state.strategy == "adaptive" else state.labels(level)
        return reconstruct(labels, state.d, level)

    def _leaf_level(self) -> int:
        cx = self.complex
        return cx.hierarchy.level if cx.hierarchy is not None else self._state.current_level()

    # ------------------------------------------------------------------ operations
    def project(self, drawing, register: bool = False) -> Projection:
        """The closest legal drawing to `drawing` (L2 distance of the points)."""
        from .ops.projection import project

        self._require_complex()
        if isinstance(drawing, Drawing):
            if not drawing.same_topology(self.template):
                if not register:
                    raise ValueError(
                        f"project(): the drawing has {len(drawing.curves)} curves with point counts {drawing.counts} "
                        f"(closed {drawing.closed}) but the family's drawings have {len(self.template.curves)} curves "
                        f"with {self.template.counts} (closed {self.template.closed}); pass register=True to resample "
                        "it onto the family's topology first"
                    )
                from .geometry.registration import register as register_drawings

                drawing = register_drawings([self.template, drawing], points_per_curve=self.template.counts)[1]
            pts = drawing.points
        else:
            pts = target_points(drawing, self.template, "project()")
        res = project(self.space, pts)
        w = np.asarray(res.weights)
        return Projection(weights=w, drawing=self.render(w), distance=float(res.distance))

    # ------------------------------------------------------------------ save / load
    def to_file_data(self) -> FamilyFile:
        """Everything `save` writes (drawings, rendering, answers, current weights), as one record."""
        return FamilyFile(
            drawings=[d.to_dict() for d in self.drawings],
            names=list(self.names),
            rendering=self.rendering.to_dict(),
            strategy=self.strategy,
            seed=self.seed,
            max_level=self.max_level,
            events=[[pid, legal] for pid, legal, _ in self._state.events],
            current=self.current.tolist(),
            surrogate=self.surrogate,
            fill=self.fill,
        )

    def save(self, path) -> Path:
        """Write the family (drawings, styles, rendering map, every answer in order, seed) as JSON.

        The write is atomic. From now on every answer is also appended to a journal beside the
        file (`<path>.journal`, fsync'd), so a killed kernel loses none; `load` replays it. The
        family holds ``<path>.lock`` while it journals there: another process cannot write the
        file meanwhile (`FamilyLockedError`). A symbolic link or a non-regular file is refused.
        If the save fails, the family goes on journaling where it did before.
        """
        path = Path(path)
        owner = getattr(self._journal, "composite", None)
        if owner is not None and owner.path is not None:
            raise ValueError(
                f"this family is a member of a composite saved at {owner.path}, which journals its "
                "answers; save the composite instead (a file of its own would leave its journal)"
            )
        self._journal = save_family(path, self.to_file_data(), self._journal)
        self.path = path
        return path

    def close(self) -> None:
        """Stop journaling to the family's file and release its lock, so another process can write it.

        The family stays usable in memory, but answers are refused until it is saved again
        (they would not be on disk)."""
        if self._journal is not None:
            self._journal.refuse(f"{self.path}: closed with close(); save(path) to go on answering")

    @property
    def read_only(self) -> bool:
        """True when answers cannot be recorded in the family's file (loaded read-only, or taken over)."""
        return self._journal is not None and not self._journal.writable

    @classmethod
    def load(cls, path, oracle=None, read_only: bool = False) -> Family:
        """Read a family saved with `save` and replay its journal: same answers, same next question.

        The loaded family journals its answers beside the file and holds its lock (see `save`).
        With ``read_only=True`` (or where nothing can be written beside the file, with a warning)
        no lock is taken and answers are refused until the family is saved to a writable place.
        """
        path = Path(path)
        locked = lock_family(path, read_only)
        try:
            fam = cls._from_file(path, oracle)
            fam._journal = resume_journal(path, locked)
        except BaseException:
            release_lock(locked)
            raise
        fam.path = path
        return fam

    def replay(self, events, where: str = "the events", refresh: bool = True) -> None:
        """Apply recorded events ({"op": "answer", "id", "legal"} or {"op": "undo", "id"}) as a load does:
        not journaled, one refresh at the end. FamilyFileError (naming `where`) for an unknown id or
        an undo that does not match the last answer."""
        try:
            for ev in events:
                if ev["op"] == "answer":
                    self._state.answer(ev["id"], ev["legal"])
                elif ev["op"] == "undo":
                    undone = self._state.undo()
                    if undone is None or undone[0] != ev["id"]:
                        last = (
                            "there is no answer to undo"
                            if undone is None
                            else f"the last answer is to question {undone[0]}"
                        )
                        raise FamilyFileError(f"{where}: an undo of question {ev['id']} does not match: {last}")
        except (KeyError, ValueError) as exc:
            if isinstance(exc, FamilyFileError):
                raise
            raise FamilyFileError(f"{where}: an event names a question that does not exist ({exc})") from None
        finally:
            if refresh:
                self._refresh_pending()
                self._changed(answers=True)

    @classmethod
    def _from_file(cls, path: Path, oracle) -> Family:
        data, journal_events = read_family_file(path)
        try:
            drawings = [Drawing.from_dict(d) for d in data.drawings]
            fam = cls(
                drawings,
                rendering=data.rendering,
                strategy=data.strategy,
                seed=data.seed,
                max_level=data.max_level,
                oracle=oracle,
                names=data.names,
                surrogate=data.surrogate,
                fill=data.fill,
            )
        except (ValueError, TypeError) as exc:
            raise FamilyFileError(f"{path}: {exc}") from None

        fam.replay(
            [{"op": "answer", "id": pid, "legal": legal} for pid, legal in data.events], str(path), refresh=False
        )
        fam.replay(journal_events, f"{path}.journal")
        if data.current is not None:
            fam.current = data.current
        return fam
