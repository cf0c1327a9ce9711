"""Save, load and journaled-answer times of a 3 x 30,000-point family (docs/reliability.md).

    PYTHONPATH=. .venv/bin/python benchmarks/bench_files.py [label]

Run it against two checkouts side by side (PYTHONPATH=<checkout>) to compare them; prints medians
of 5 saves, 5 loads and 5 x 20 journaled answer/undo steps.
"""

import pathlib
import sys
import tempfile
import time
import warnings

import numpy as np

import sfwidgets as sf


def main(label: str) -> None:
    t = np.linspace(0, 2 * np.pi, 30_000, endpoint=False)
    ring = np.column_stack([np.cos(t), np.sin(t)])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fam = sf.Family(
            [sf.Drawing([ring * (1 + k) + [3 * k, k]], closed=[True]) for k in range(3)], strategy="paper", max_level=3
        )
        for q in range(20):
            fam.answer(fam.pending.id, q % 3 != 0)
        folder = pathlib.Path(tempfile.mkdtemp())
        saves, loads, answers = [], [], []
        for _ in range(5):
            t0 = time.perf_counter()
            fam.save(folder / "f.json")
            saves.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            fam = sf.Family.load(folder / "f.json")  # takes the journal over from the previous object
            loads.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            for _ in range(10):
                fam.answer(fam.pending.id, True)
                fam.undo()
            answers.append((time.perf_counter() - t0) / 20)
    print(
        f"{label}: save median {np.median(saves):.3f} s, load median {np.median(loads):.3f} s, "
        f"journaled answer/undo median {1000 * np.median(answers):.2f} ms"
    )


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "this checkout")
