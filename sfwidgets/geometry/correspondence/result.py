"""What :func:`correspond` returns: registered drawings, the curve map, anchors, confidence and a report."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..drawing import Drawing
from .confidence import Evidence
from .fixes import ProposalError, apply_proposals
from .unequal import Proposal

__all__ = ["Correspondence", "LOW_CONFIDENCE", "provide_matcher"]

LOW_CONFIDENCE = 0.5  # a curve below this is named in the report and marked in the widgets
_MATCHER: list = []  # correspond itself, installed by its module (which imports this one)


def provide_matcher(match) -> None:
    """Install the function that ``Correspondence.apply`` runs again (``correspond``)."""
    _MATCHER[:] = [match]


@dataclass
class Correspondence:
    """Automatic correspondence between found drawings.

    ``drawings`` are registered (same curve count and point counts, corresponding points) and
    ready for ``sf.Family``; each point lies on its input curve, in the input's coordinates.
    ``curve_map[k][j]`` is the input curve of drawing k that became curve j and
    ``reversed[k][j]`` whether it was travelled backwards. ``arranged`` are the input curves in
    that order and direction (closed curves keep their input start), and ``anchors`` the
    proposed corresponding positions on them, as :func:`sfwidgets.register` takes them:
    ``register(c.arranged, anchors=c.anchors, points_per_curve=c.counts)`` rebuilds
    (approximately: evenly between anchors) ``c.drawings``. ``confidence[j]`` in [0, 1] is the
    least confident drawing's, ``confidence_by_drawing[k][j]`` each one's: whether the curve match
    is distinct (the cheapest choice of both curves, or needed by the whole matching), whether the
    other drawings agree on it, and how well its points line up (``correspondence.confidence``; ``evidence``
    holds the terms). It speaks of which curve is which, not of the point-to-point precision.
    """

    drawings: list[Drawing]
    curve_map: list[list[int]]
    reversed: list[list[bool]]
    starts: list[list[float]]  # arc fraction of each closed curve's matched start on its arranged curve
    anchors: list[tuple[int, list[float]]]
    confidence: np.ndarray
    confidence_by_drawing: np.ndarray
    reference: int
    arranged: list[Drawing]
    proposals: list[Proposal] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    names: list[str] = field(default_factory=list)
    inputs: list[Drawing] = field(default_factory=list)  # the drawings as given to correspond
    options: dict = field(default_factory=dict)  # the options given to correspond
    evidence: Evidence | None = None  # what each pair's confidence was computed from (``correspondence.confidence``)

    def apply(self, *proposals) -> Correspondence:
        """A new correspondence of the inputs with ``proposals`` (from ``self.proposals``) carried out.

        Merges join two input curves end to end, splits cut one where the proposal says, drops
        remove a curve (the reference's own curve when the proposal names only the reference's);
        then :func:`correspond` runs again with the same options. ``c.apply(*c.proposals)``
        applies them all. ``apply_proposals(c.inputs, proposals, c.reference)`` gives the edited
        drawings without matching them. A proposal of another (or an earlier) correspondence,
        or two proposals that change the same curve, raise ``ProposalError``.
        """
        if not proposals:
            raise ProposalError("apply needs at least one proposal, e.g. c.apply(*c.proposals)")
        for p in proposals:
            if p not in self.proposals:
                listed = "; ".join(str(q) for q in self.proposals) or "none"
                raise ProposalError(
                    f"proposal {p!s:.120} is not one of this correspondence's (stale, or from another result); "
                    f"its proposals: {listed}"
                )
        if not self.inputs or not _MATCHER:
            raise ProposalError("this correspondence does not hold its input drawings; run sf.correspond again")
        edited = apply_proposals(self.inputs, proposals, self.reference)
        return _MATCHER[0](edited, names=self.names, **self.options)

    @property
    def counts(self) -> list[int]:
        """Points per output curve."""
        return self.drawings[0].counts

    @property
    def low_confidence(self) -> list[int]:
        """Output curves whose confidence is below ``LOW_CONFIDENCE``."""
        return [int(j) for j in np.nonzero(self.confidence < LOW_CONFIDENCE)[0]]

    @property
    def report(self) -> str:
        """What was matched and what the method is unsure about, in plain words."""
        n_d, n_c = len(self.drawings), len(self.curve_map[0]) if self.curve_map else 0
        lines = [
            f"Matched {n_c} curve{'s' if n_c != 1 else ''} across {n_d} drawings "
            f"(reference: {self.names[self.reference]})."
        ]
        flips = sum(sum(r) for r in self.reversed)
        if flips:
            lines.append(f"{flips} curve{'s were' if flips != 1 else ' was'} reversed to run the same way.")
        low = self.low_confidence
        if not low:
            lines.append("Every curve was matched with confidence.")
        for j in low:
            k = int(np.argmin(self.confidence_by_drawing[:, j]))
            lines.append(
                f"Unsure about curve {j} (confidence {self.confidence[j]:.2f}): in {self.names[k]} it is "
                f"input curve {self.curve_map[k][j]}; check it."
            )
        lines += [str(p) for p in self.proposals]
        lines += self.notes
        return "\n".join(lines)

    def __repr__(self) -> str:
        return (
            f"Correspondence({len(self.drawings)} drawings, {len(self.counts)} curves, "
            f"{len(self.low_confidence)} unsure, {len(self.proposals)} proposals)"
        )

    def _repr_pretty_(self, p, cycle) -> None:
        p.text(self.report)
