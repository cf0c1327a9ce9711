"""Tests that kill the surviving mutants of geometry/subdivision.py (scripts/mutation.sh
subdivision, run with MUTATION_ISOLATION=forkserver): each names the mutant it kills; each was
seen to fail with that mutant planted."""

from __future__ import annotations

import numpy as np
import pytest

from sfwidgets.authoring.sample_points import SamplePointIndex
from sfwidgets.geometry.subdivision import subdivision_level


# levels no other test of test_subdivision.py or test_authoring.py builds: mutmut maps a test to
# the functions it calls, and a level another test built first comes from the cache
@pytest.mark.parametrize("d, level", [(1, 8), (2, 5), (6, 1), (7, 1)])
def test_level_points_are_in_lexicographic_order_of_their_numerators(d, level):
    """A level lists its points in the lexicographic order of their exact weights; sample-point
    ids follow that order, so a saved (id, legal) answer names the same point in every version.
    Kills _codes__mutmut_10 (`code / base`: the points sorted by their last weight first)."""
    num = subdivision_level(d, level).numerators
    order = np.lexsort(num.T[::-1])  # first column most significant
    np.testing.assert_array_equal(order, np.arange(len(num)))
    # the ids of 3 drawings' points: level 0's corners, then level 1's edge midpoints, each in that order
    index = SamplePointIndex(3, 1)
    np.testing.assert_array_equal(index.weights(index.new_ids(0)), [[0, 0, 1], [0, 1, 0], [1, 0, 0]])
    np.testing.assert_array_equal(index.weights(index.new_ids(1)), [[0, 0.5, 0.5], [0.5, 0, 0.5], [0.5, 0.5, 0]])


def test_a_one_drawing_level_has_an_empty_integer_edge_list():
    """One drawing (d = 0): a single point, no edges; the edge list is still an integer (0, 2)
    index array, so `weights[edges]` works as for every other dimension. Kills
    _simplex_edges__mutmut_20 (a float empty array: indexing with it raises IndexError)."""
    lv = subdivision_level(0, 2)
    edges = lv.edges()
    assert edges.shape == (0, 2) and edges.dtype.kind == "i"
    assert lv.weights[edges].shape == (0, 2, 1)
