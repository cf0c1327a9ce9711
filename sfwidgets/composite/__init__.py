"""Families beyond one complex: unions of subset families and products of part families.

- `UnionFamily`: more than six drawings authored as overlapping subsets of 2..6, merged into
  one complex (the paper's "treat each of these subsets independently and merge the results").
- `ProductFamily`: a drawing of several parts (a face's eyes and mouth), one family per part;
  configurations are points of the product of the parts' complexes (Ngo et al.).
- `propose_subsets`: groups of drawings close in image space, overlapping so the union is connected.
"""

from .grouping import image_distances, propose_subsets
from .merge import MergedComplex, UnionComplex, merge_complexes
from .product import PartQuestion, ProductFamily, ProductProjection, ProductTug
from .splitting import curve_point_map, split_drawing
from .union import UnionFamily, UnionQuestion, complex_at_level

__all__ = [
    "UnionFamily",
    "UnionQuestion",
    "MergedComplex",
    "UnionComplex",
    "merge_complexes",
    "complex_at_level",
    "ProductFamily",
    "PartQuestion",
    "ProductProjection",
    "ProductTug",
    "split_drawing",
    "curve_point_map",
    "propose_subsets",
    "image_distances",
]
