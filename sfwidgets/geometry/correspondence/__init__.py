"""Automatic correspondence for found drawings: curve order, direction, start and points.

``correspond(drawings)`` matches curves by a similarity alignment and the Hungarian algorithm,
then points along each matched pair by dynamic programming on direction and turning, and
returns a :class:`Correspondence` whose ``drawings`` are registered and ready for ``Family``.
"""

from .correspond import CorrespondenceError, correspond
from .fixes import ProposalError, apply_proposals
from .result import LOW_CONFIDENCE, Correspondence
from .unequal import Proposal

__all__ = [
    "correspond",
    "Correspondence",
    "CorrespondenceError",
    "Proposal",
    "ProposalError",
    "apply_proposals",
    "LOW_CONFIDENCE",
]
