"""Control rules: legality rules that are not about contact, on the bundled drawings (issue #15, sixth session).

Every bundled and foreign oracle is a contact rule (`sfwidgets/examples/oracles.py`, `CurveRule`),
so a surrogate built on contact features (`sfwidgets/authoring/contacts.py`) is tuned to the
benchmark's oracle class. These sets keep the drawings and change the rule to one contact
features cannot express, to check that such a surrogate (and `auto` choosing it) is not worse
there than the default:

  figure5_arms, figure6_arms   the figure5 / figure6 drawings; legal iff an arm is raised (its hand,
                               the stroke's last point, above its shoulder, the first point) or both
                               arms hang down (both hands below the hips, the legs' first points):
                               no half-raised pose. Every example is legal; 15-19 % of uniform
                               weights are illegal.

A set's name is a set name for the benchmarks (`foreign_families.load_set`).
"""

from __future__ import annotations

from functools import cache

import numpy as np

import sfwidgets as sf
from sfwidgets.examples.sets import ExampleSet

#: control set -> the bundled set whose drawings it uses
CONTROLS = {"figure5_arms": "figure5", "figure6_arms": "figure6"}


class ArmsRule:
    """An arm raised or both hanging down (the figure sets' curves: torso, head, arms 2-3, legs 4-5)."""

    def __init__(self, counts):
        self.offsets = np.concatenate([[0], np.cumsum(counts)])

    def check_batch(self, points) -> np.ndarray:
        b = np.asarray(points, dtype=np.float64)
        b = b[None] if b.ndim == 2 else b
        o = self.offsets
        y = b[..., 1]  # SVG: y grows downwards
        raised = (y[:, o[3] - 1] < y[:, o[2]]) | (y[:, o[4] - 1] < y[:, o[3]])
        hips = 0.5 * (y[:, o[4]] + y[:, o[5]])
        down = (y[:, o[3] - 1] > hips) & (y[:, o[4] - 1] > hips)
        return raised | down

    def check(self, drawing) -> bool:
        return bool(self.check_batch(drawing.points)[0])


@cache
def load_control(name: str) -> ExampleSet:
    """The control set `name` of `CONTROLS`: the bundled drawings with a non-contact rule."""
    base = sf.examples.load(CONTROLS[name])
    rule = ArmsRule(base.drawings[0].counts)
    return ExampleSet(
        name,
        f"{base.name}'s drawings; legal iff an arm is raised or both hang down (a control, not a contact rule)",
        base.drawings,
        rule,  # type: ignore[arg-type]  # duck-typed: check and check_batch
        base.curve_names,
        base.rendering,
        source=base.source,
    )


if __name__ == "__main__":
    for name in CONTROLS:
        ex = load_control(name)
        n = len(ex.drawings)
        w = np.random.default_rng([1000, 0]).dirichlet(np.ones(n), size=4000)
        print(
            f"{name}: examples legal {bool(ex.oracle_batch(ex.points).all())}, "
            f"illegal {1.0 - float(np.mean(ex.oracle_batch(ex.blend(w)))):.3f}"
        )
