"""Stable integer ids of the sample points of a family's authoring.

Level 0 (the example drawings) first, then the new points of level 1, 2, ... each level in
the order of their exact weights. Ids depend only on the number of drawings, so a saved list
of (id, legal) answers means the same thing when loaded again. A point off the index's levels
(a refined mesh's, 4 to 6 drawings) has the id EXTENDED_ID + its code (`refinement.point_codes`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry.subdivision import KEY_BITS, subdivision_level
from .refinement import ID_BITS, decode_points, point_codes

#: ids of points deeper than the index's levels (refined meshes): this offset plus the point's
#: code (`refinement.point_codes`); below 2**53, so ids stay exact in JSON and JavaScript
EXTENDED_ID = 1 << 52


@dataclass(frozen=True)
class SamplePoint:
    id: int
    level: int
    weights: np.ndarray


class SamplePointIndex:
    """Stable ids for the sample points of levels 0..max_level of the (n-1)-simplex."""

    def __init__(self, n_d: int, max_level: int):
        self.n_d = n_d
        self.d = n_d - 1
        self.max_level = max_level
        self._level_of_id = np.zeros(0, dtype=np.int8)
        self._sorted_keys: np.ndarray | None = None  # every key so far (one void scalar per row), sorted
        self._sorted_ids = np.zeros(0, dtype=np.int64)
        self._ids_of_level: list[np.ndarray] = []  # per level: id of every point of that level's grid
        self._level_start: list[int] = []
        self._all_weights: np.ndarray | None = None
        self._grid_code_table: tuple[np.ndarray, np.ndarray] | None = None
        for level in range(max_level + 1):
            self._add_level(level)

    def _add_level(self, level: int) -> None:
        keys = np.ascontiguousarray(subdivision_level(self.d, level).keys)
        rows = keys.view(np.dtype((np.void, keys.dtype.itemsize * keys.shape[1]))).ravel()
        start = len(self._level_of_id)
        self._level_start.append(start)
        ids = np.empty(len(rows), dtype=np.int64)
        found = np.zeros(len(rows), dtype=bool)
        if self._sorted_keys is not None and len(self._sorted_keys):
            pos = np.minimum(np.searchsorted(self._sorted_keys, rows), len(self._sorted_keys) - 1)
            found = self._sorted_keys[pos] == rows
            ids[found] = self._sorted_ids[pos[found]]
        new = ~found  # new points take the next ids in the order the level lists them
        ids[new] = start + np.arange(int(new.sum()))
        self._level_of_id = np.concatenate([self._level_of_id, np.full(int(new.sum()), level, dtype=np.int8)])
        all_rows = rows[new] if self._sorted_keys is None else np.concatenate([self._sorted_keys, rows[new]])
        all_ids = ids[new] if self._sorted_keys is None else np.concatenate([self._sorted_ids, ids[new]])
        order = np.argsort(all_rows, kind="stable")
        self._sorted_keys, self._sorted_ids = all_rows[order], all_ids[order]
        self._ids_of_level.append(ids)

    @property
    def n_points(self) -> int:
        return len(self._level_of_id)

    def level_of(self, pid: int) -> int:
        return int(self.level_of_ids([pid])[0])

    def ids_of_level(self, level: int) -> np.ndarray:
        """Ids of every point of level `level`'s grid, aligned with subdivision_level(d, level)."""
        return self._ids_of_level[level]

    def new_ids(self, level: int) -> np.ndarray:
        """Ids of the points born at `level` (not present at coarser levels)."""
        start = self._level_start[level]
        end = self._level_start[level + 1] if level + 1 < len(self._level_start) else self.n_points
        return np.arange(start, end, dtype=np.int64)

    @property
    def bits(self) -> int:
        """Numerator bits of extended ids (points of refined meshes)."""
        return ID_BITS[self.d]

    def is_id(self, pid: int) -> bool:
        """Is `pid` a sample point: one of the index's levels or an extended id of a point of the simplex."""
        pid = int(pid)
        if 0 <= pid < self.n_points:
            return True
        if not EXTENDED_ID <= pid < 2 * EXTENDED_ID or self.d < 1:
            return False
        num = decode_points(np.array([pid - EXTENDED_ID]), self.n_d, self.bits)[0]
        radix = (1 << self.bits) + 1
        return bool(num.min() >= 0 and pid - EXTENDED_ID < radix**self.d)

    def ids_of_numerators(self, num: np.ndarray) -> np.ndarray:
        """Ids of points given as (k, n_d) numerators over 2**bits: the index's id where the point
        is on one of its levels, else the extended id."""
        num = np.asarray(num, dtype=np.int64)
        shift = self.bits - self.max_level
        on_grid = ~((num & ((1 << shift) - 1)).any(axis=1)) if shift > 0 else np.ones(len(num), dtype=bool)
        ids = EXTENDED_ID + point_codes(num, self.bits)
        if on_grid.any():
            codes, grid_ids = self._grid_codes()
            ids[on_grid] = grid_ids[np.searchsorted(codes, point_codes(num[on_grid] >> shift, self.max_level))]
        return ids

    def _grid_codes(self) -> tuple[np.ndarray, np.ndarray]:
        """Sorted codes (`point_codes` at max_level) of every point of the deepest level and their ids:
        one int64 search per point instead of a search over rows of keys (cached)."""
        if self._grid_code_table is None:
            codes = point_codes(subdivision_level(self.d, self.max_level).numerators, self.max_level)
            order = np.argsort(codes)
            self._grid_code_table = (codes[order], self.ids_of_level(self.max_level)[order])
        return self._grid_code_table

    def level_of_ids(self, ids) -> np.ndarray:
        """The coarsest uniform level holding each point (extended ids included)."""
        ids = np.atleast_1d(np.asarray(ids, dtype=np.int64))
        out = np.zeros(len(ids), dtype=np.int64)
        inner = ids < EXTENDED_ID
        out[inner] = self._level_of_id[ids[inner]]
        if (~inner).any():
            num = decode_points(ids[~inner] - EXTENDED_ID, self.n_d, self.bits)
            level = np.zeros(len(num), dtype=np.int64)
            for lev in range(self.bits, 0, -1):
                level = np.where(((num >> (self.bits - lev)) & 1).any(axis=1) & (level == 0), lev, level)
            out[~inner] = level
        return out

    def weights(self, pid) -> np.ndarray:
        """Weights of one id ((n_d,)) or of an array of ids ((k, n_d)); extended ids included."""
        arr = np.asarray(pid, dtype=np.int64)
        if (arr >= EXTENDED_ID).any():
            flat = arr.reshape(-1)
            out = np.empty((len(flat), self.n_d))
            ext = flat >= EXTENDED_ID
            out[~ext] = self.weights(flat[~ext])
            out[ext] = decode_points(flat[ext] - EXTENDED_ID, self.n_d, self.bits) / float(1 << self.bits)
            return out.reshape(arr.shape + (self.n_d,))
        if self._all_weights is None:
            out = np.empty((self.n_points, self.n_d))
            for level in range(self.max_level + 1):
                out[self._ids_of_level[level]] = subdivision_level(self.d, level).weights
            out.setflags(write=False)
            self._all_weights = out
        return self._all_weights[pid]


def key_of_weights(w: np.ndarray) -> np.ndarray:
    """Exact integer keys of weights that are dyadic (multiples of 2**-KEY_BITS)."""
    return np.rint(np.asarray(w) * (1 << KEY_BITS)).astype(np.int64)
