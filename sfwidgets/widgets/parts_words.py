"""The parts of a legal region in words: which examples lie in which part, stray points, and
why a morph between parts cannot be made (the widgets' wording; the counting is
``SimplicialComplex.component_of`` / ``parts_of``)."""

from __future__ import annotations

import numpy as np

STRAY_WHY = (
    "drawings you answered legal whose neighbours the question picker judged illegal: "
    "each stays legal on its own, and no morph leaves it"
)


def _join(names: list[str], word: str = "and") -> str:
    if len(names) <= 1:
        return "".join(names)
    return ", ".join(names[:-1]) + f" {word} " + names[-1]


class Parts:
    """The parts of ``cx`` and the part of each example (``example_weights`` rows, named ``names``)."""

    def __init__(self, cx, example_weights, names):
        self.cx = cx
        sizes = cx.part_sizes() if cx is not None and len(cx) else np.zeros((0, 2), dtype=np.int64)
        self.stray = sizes[:, 1] == 0 if len(sizes) else np.zeros(0, dtype=bool)
        self.n_regions = int((~self.stray).sum())
        self.n_stray = int(self.stray.sum())
        self.names = [str(n) for n in names]
        W = np.atleast_2d(np.asarray(example_weights, dtype=np.float64))
        self.of_example = cx.parts_of(W, tol=1e-7) if cx is not None and len(cx) else np.full(len(W), -1)

    def label(self, part: int) -> str:
        """'part 2' or 'a stray point' (parts are numbered from 1 for people)."""
        if part < 0:
            return "outside the legal region"
        return "a stray point" if self.stray[part] else f"part {part + 1}"

    def members(self, part: int) -> list[str]:
        """Names of the examples that lie in ``part``."""
        return [n for n, p in zip(self.names, self.of_example) if p == part]

    def summary(self) -> str:
        """'The legal region has 2 parts: part 1 holds hands 1 and hands 3, part 2 holds hands 2;
        plus 2 stray points (...)', or '' for one part and no strays."""
        if self.n_regions <= 1 and self.n_stray == 0:
            return ""
        bits = []
        for p in np.flatnonzero(~self.stray):
            who = self.members(int(p))
            bits.append(f"part {p + 1} holds {_join(who)}" if who else f"part {p + 1} holds no example")
        text = (
            f"The legal region has {self.n_regions} separate parts: " + "; ".join(bits) + "."
            if self.n_regions > 1
            else "The legal region is one part."
        )
        if self.n_stray:
            text += f" Plus {self.n_stray} stray point{'s' if self.n_stray != 1 else ''}: {STRAY_WHY}."
        outside = [n for n, p in zip(self.names, self.of_example) if p < 0]
        if outside:
            text += f" Outside the region: {_join(outside)}."
        if self.n_regions > 1:
            text += " No legal morph joins two parts."
        return text

    def no_morph(self, part_from: int, part_to: int, target: str) -> str:
        """Why no legal morph goes from the current drawing to ``target``, and what to do instead."""
        here = [n for n in self.members(part_from) if n != target]
        instead = (
            f"Morph to {_join(here + ['a sample'], 'or')} instead"
            if here and not self.stray[part_from]
            else "Morph to a sample instead"
            if not self.stray[part_from]
            else "Reset to an example first"
        )
        return (
            f"No legal morph reaches {target}: the current drawing is in {self.label(part_from)}, "
            f"{target} in {self.label(part_to)}, and no legal drawings join them. "
            f"{instead}, or Reset to {target} to start there."
        )
