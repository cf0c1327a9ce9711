"""Bundled example sets: registered drawings with legality oracles.

Use::

    import sfwidgets as sf
    ex = sf.examples.load("hands")
    ex.drawings                      # registered drawings
    ex.oracle(drawing)               # is this drawing legal?
    ex.oracle_batch(ex.blend(W))     # legality of many blends at once
"""

from .oracles import CurveRule
from .sets import ExampleSet, glyph_rule, load, names

__all__ = ["names", "load", "ExampleSet", "CurveRule", "glyph_rule"]
