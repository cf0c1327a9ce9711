"""How firmly a closed curve's shape pins its own turn, and the turn the dense matching lays it on at.

A closed curve turned a little and started elsewhere can lie almost on itself: a circle exactly,
an ellipse nearly, a petal or a letter ``e`` not at all. For each trial turn t, the curve's best
self-overlap over every cyclic start (points as complex numbers: one FFT autocorrelation per
curve) loses some share of its spread; the mean over the trial turns of that loss, over the loss
1 - cos t it would have if no restart could undo the turn, scaled so that ``PINNED_AT`` counts
as fully pinned, is the curve's **pinning** in [0, 1]. Open curves are pinned (their ends fix
where they start).

A barely pinned curve's own Procrustes turn (one of the assignment's 32 coarse starts) is set
by noise, and its start trades off exactly against its turn; the drawing's turn would do better,
but the assignment's drawing turn is pulled towards no turn (the upright prior) and moved by
curves that swing. So :func:`dense_turns` leads such a curve towards the turn that the pinned
curves give without the prior, in proportion to how little it is pinned and to how well the
pinned curves agree on that turn: in a rigid drawing (a glyph's masters) they agree within a
few degrees; in a figure whose torso tilts and limbs swing they scatter by tens of degrees,
and the curve keeps the turn the assignment gave it.
"""

from __future__ import annotations

import numpy as np

__all__ = ["turn_pinning", "dense_turns", "PINNED_AT", "PINNING_TURNS", "AGREEMENT_SPREAD"]

PINNING_TURNS = np.radians([10.0, 20.0, 30.0])  # trial turns (both signs): the range the assignment's turns err by
PINNED_AT = 0.15  # mean loss ratio that counts as fully pinned (a circle 0.02, a torso 0.13, a petal 0.5)
AGREEMENT_SPREAD = np.radians(10.0)  # pinned curves scattered this much about the drawing's turn agree 1/e


def turn_pinning(samples: np.ndarray, closed: np.ndarray) -> np.ndarray:
    """(n,) how firmly each curve's shape pins its turn, in [0, 1], from (n, m, 2) evenly spaced samples."""
    z = samples[..., 0] + 1j * samples[..., 1]
    z = z - z.mean(axis=1, keepdims=True)
    spectrum = np.fft.fft(z, axis=1)
    auto = np.fft.ifft(np.conj(spectrum) * spectrum, axis=1)  # auto[s] = sum_i conj(z_i) z_(i+s)
    power = np.maximum(auto[:, 0].real, 1e-300)
    turns = np.concatenate([PINNING_TURNS, -PINNING_TURNS])
    # best overlap of e^(it) z_(i+s) with z_i over starts s, as a share of the curve's spread
    overlap = (np.exp(1j * turns)[:, None, None] * auto[None]).real.max(axis=2) / power[None]
    ratio = (1.0 - overlap) / (1.0 - np.cos(turns))[:, None]
    pinning = np.clip(ratio.mean(axis=0) / PINNED_AT, 0.0, 1.0)
    return np.where(np.asarray(closed, dtype=bool), pinning, 1.0)


def _wrap(angle):
    return np.angle(np.exp(1j * np.asarray(angle)))


def dense_turns(turns: np.ndarray, pinned_turn: float, pinning: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """(r,) the whole turn (radians) at which each matched curve is laid on its partner for the dense matching.

    ``turns`` are the assignment's (the drawing's turn plus each curve's own), ``pinned_turn``
    the drawing's turn read from the pinned curves without the upright prior, ``pinning`` each
    pair's (the smaller of its two curves'), ``lengths`` the curves' shares of the drawing.
    """
    weight = lengths * pinning
    away = _wrap(turns - pinned_turn)
    spread = np.sqrt((weight * away**2).sum() / max(float(weight.sum()), 1e-300))
    agreement = np.exp(-((spread / AGREEMENT_SPREAD) ** 2))
    return turns - agreement * (1.0 - pinning) * away
