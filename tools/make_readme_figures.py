"""Write the README's figures: every bundled example set as one SVG strip (docs/img/<set>.svg).

    .venv/bin/python tools/make_readme_figures.py

The documentation's gallery draws the same strips (`set_figure`) at build time, so a new set
shows there without running this script.
"""

from pathlib import Path

import numpy as np

import sfwidgets as sf
from sfwidgets.geometry.svg_write import strip_svg

OUT = Path(__file__).resolve().parent.parent / "docs" / "img"


def set_figure(name: str) -> str:
    """One SVG strip for the example set ``name``: its drawings, a legal and an illegal blend."""
    ex = sf.examples.load(name)
    fam = sf.Family(ex.drawings, rendering=ex.rendering)
    w = np.random.default_rng(0).dirichlet(np.ones(fam.n_d), size=200)
    legal = np.asarray(ex.oracle_batch(fam.render_batch(w)), dtype=bool)
    blends = [int(np.flatnonzero(legal)[0]), int(np.flatnonzero(~legal)[0])]
    drawings = list(ex.drawings) + fam.render_drawings(w[blends])
    labels = [f"example {i + 1}" for i in range(fam.n_d)] + ["a legal blend", "an illegal blend"]
    return strip_svg(drawings, cell=150, labels=labels)


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    for name in sf.examples.names():
        (OUT / f"{name}.svg").write_text(set_figure(name))
        print(OUT / f"{name}.svg")


if __name__ == "__main__":
    main()
