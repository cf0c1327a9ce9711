"""How well a complex matches an oracle: agreement and balanced accuracy on the same samples.

Agreement (the share of samples where the complex and the oracle say the same) flatters a
family where one label dominates: calling everything legal scores the legal share.
Balanced accuracy, the mean of the legal recall (legal samples inside the complex) and the
illegal recall (illegal samples outside it), scores that 0.5.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class Scores(NamedTuple):
    """Agreement, balanced accuracy and the two recalls of one comparison (NaN when undefined)."""

    agreement: float
    balanced_accuracy: float
    legal_recall: float
    illegal_recall: float
    n_legal: int
    n_illegal: int


def score_labels(inside, legal) -> Scores:
    """Scores of predicted labels ``inside`` (in the complex = legal) against the truth ``legal``.

    When only one label occurs in ``legal``, balanced accuracy is that label's recall (the mean
    over the labels that occur, as scikit-learn's ``balanced_accuracy_score``).
    """
    inside = np.asarray(inside, dtype=bool).reshape(-1)
    legal = np.asarray(legal, dtype=bool).reshape(-1)
    if inside.shape != legal.shape:
        raise ValueError(f"score_labels: {inside.size} predictions for {legal.size} true labels")
    n_legal, n_illegal = int(legal.sum()), int((~legal).sum())
    legal_recall = float(np.mean(inside[legal])) if n_legal else float("nan")
    illegal_recall = float(np.mean(~inside[~legal])) if n_illegal else float("nan")
    recalls = [r for r in (legal_recall, illegal_recall) if not np.isnan(r)]
    return Scores(
        agreement=float(np.mean(inside == legal)) if legal.size else float("nan"),
        balanced_accuracy=float(np.mean(recalls)) if recalls else float("nan"),
        legal_recall=legal_recall,
        illegal_recall=illegal_recall,
        n_legal=n_legal,
        n_illegal=n_illegal,
    )


def oracle_labels(family, w: np.ndarray, oracle=None, batch=None) -> np.ndarray:
    """(k,) oracle verdicts on the drawings of a family at weights ``w``: ``batch`` (a vectorised
    oracle) on the blended points if given, else ``oracle`` (or the family's own) per drawing."""
    if batch is not None:
        return np.asarray(batch(family.render_batch(w)), dtype=bool).reshape(-1)
    oracle = oracle if oracle is not None else family.oracle
    if oracle is None:
        raise ValueError("agreement() needs an oracle (pass oracle= or batch=, or give the family one)")
    return np.array([bool(oracle(d)) for d in family.render_drawings(w)], dtype=bool)


__all__ = ["Scores", "score_labels", "oracle_labels"]
