"""Tests that kill the surviving mutants of authoring/sample_points.py (scripts/mutation.sh
sample_points): each names the mutant it kills; each was seen to fail with that mutant planted.

Extended ids (points of refined meshes, off the index's uniform levels) are checked against an
independent statement in Python integers: the code is the first d numerators over 2**bits in
mixed radix 2**bits + 1, and a point's level is the smallest L with every weight a multiple of
2**-L."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from sfwidgets.authoring.sample_points import EXTENDED_ID, SamplePointIndex


def code_of(numerators, bits):
    radix = (1 << bits) + 1
    code = 0
    for v in numerators[:-1]:
        code = code * radix + int(v)
    return code


def level_of(numerators, bits):
    """The smallest L with every numerator / 2**bits a multiple of 2**-L."""
    return max(Fraction(int(v), 1 << bits).denominator.bit_length() - 1 for v in numerators)


@pytest.mark.parametrize("n_d", [2, 3, 4])
def test_extended_ids_have_their_weights_and_their_level(n_d):
    """Weights and level of points between the grid points (refined meshes' questions).
    Kills weights__mutmut_30 (numerators divided by 2**(bits+1): weights summing to 1/2) and
    level_of_ids__mutmut_40 / _50 (every extended id reported at level 0, a drawing's level)."""
    index = SamplePointIndex(n_d, 2)
    bits = index.bits
    rng = np.random.default_rng(n_d)
    rows = []
    for depth in (3, 5, bits):  # finer than the index's level 2, up to the last bit
        cuts = np.sort(rng.integers(0, (1 << depth) + 1, size=(4, n_d - 1)), axis=1)
        parts = np.diff(cuts, axis=1, prepend=0, append=1 << depth)  # n_d parts summing to 2**depth
        rows += (parts << (bits - depth)).tolist()
    num = np.array(rows, dtype=np.int64)
    ids = index.ids_of_numerators(num)
    extended = ids >= EXTENDED_ID
    assert extended.sum() >= 6
    expected_ids = [EXTENDED_ID + code_of(r, bits) for r in num[extended]]
    assert ids[extended].tolist() == expected_ids
    np.testing.assert_array_equal(index.weights(ids[extended]), num[extended] / float(1 << bits))
    assert np.allclose(index.weights(ids[extended]).sum(axis=1), 1.0)
    assert index.level_of_ids(ids[extended]).tolist() == [level_of(r, bits) for r in num[extended]]
    # a mixed array: grid ids keep the index's levels and weights
    mixed = np.array([0, int(ids[extended][0]), index.n_points - 1])
    assert index.level_of_ids(mixed).tolist() == [0, level_of(num[extended][0], bits), 2]
    np.testing.assert_array_equal(index.weights(mixed)[[0, 2]], index.weights(np.array([0, index.n_points - 1])))


@pytest.mark.parametrize("n_d", [2, 3, 4, 5, 6])
def test_an_extended_code_past_the_last_point_is_not_an_id(n_d):
    """A code >= radix**d decodes (the divmod drops its high digit) to a real point's numerators,
    so only the range check refuses it: such an id in a journal must not name that other point.
    Kills is_id__mutmut_30 (radix 2**bits + 2 in the range check)."""
    index = SamplePointIndex(n_d, 1)
    radix = (1 << index.bits) + 1
    last = radix ** (n_d - 1)
    assert not index.is_id(EXTENDED_ID + last)  # decodes to (0, ..., 0, 2**bits), a drawing
    assert not index.is_id(EXTENDED_ID + last + radix ** (n_d - 2))
    top = [0] * (n_d - 2) + [1 << index.bits, 0]  # the largest real code: the last-but-one drawing
    assert index.is_id(EXTENDED_ID + code_of(top, index.bits))


class _FewBits(SamplePointIndex):
    """An index whose numerators have `extra` bits below its deepest level (the real ones have
    8 to 22 extra bits; 0 and 1 are the edge cases of the on-grid test)."""

    def __init__(self, n_d, max_level, extra):
        self._extra = extra
        super().__init__(n_d, max_level)

    @property
    def bits(self):
        return self.max_level + self._extra


@pytest.mark.parametrize("extra", [0, 1, 2])
def test_points_on_the_grid_get_grid_ids_and_others_extended_ids(extra):
    """Whatever the number of bits below the deepest level: a point of the index's grid gets its
    grid id, any other point its extended id. Kills ids_of_numerators__mutmut_20 (`shift > 1`: with
    one bit below the grid, an odd numerator was rounded down onto a grid point's id)."""
    index = _FewBits(3, 2, extra)
    bits = index.bits
    grid = [(a, b, (1 << bits) - a - b) for a in range(0, (1 << bits) + 1) for b in range(0, (1 << bits) + 1 - a)]
    num = np.array(grid, dtype=np.int64)
    ids = index.ids_of_numerators(num)
    on_grid = (num % (1 << extra) == 0).all(axis=1)
    assert (ids[on_grid] < index.n_points).all() and (ids[~on_grid] >= EXTENDED_ID).all()
    np.testing.assert_array_equal(index.weights(ids[on_grid]), num[on_grid] / float(1 << bits))
    assert ids[~on_grid].tolist() == [EXTENDED_ID + code_of(r, bits) for r in num[~on_grid]]
