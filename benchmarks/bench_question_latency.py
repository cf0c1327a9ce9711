"""Next question and build() at 300 answers, in CPU and wall seconds (issue #15, 4 to 6 drawings).

`bench_construction.rule` answers 300 questions of a fresh default-strategy state; then the
next question with nothing cached (best of 3), the same with the length-scale search every
10th question runs (its cache cleared), and build() with no mesh cached (best of 2). CPU time
(`time.process_time`) is the measure on a shared machine; wall time is printed beside it.

    PYTHONPATH=$PWD nice -n 10 .venv/bin/python benchmarks/bench_question_latency.py 5 [label]

With a set name and a surrogate (`Family(surrogate=...)`), the state is that set's, its surrogate's
embeddings, answered by its oracle: `... bench_question_latency.py figure6 [label] contacts`. A
contact-feature surrogate keeps a cache of feature rows (the same mesh points and candidates come
back after every answer); "next" keeps it, as after an answer, "next, cold features" clears it;
"build" is then one run (what the questions cached), "build, cold features" none cached.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_construction import rule  # noqa: E402
from foreign_families import load_set  # noqa: E402

from sfwidgets.authoring.contacts import ContactEmbedding  # noqa: E402
from sfwidgets.authoring.metric import surrogate_bases  # noqa: E402
from sfwidgets.authoring.questions import AuthoringState  # noqa: E402


def state_of(args: list[str]):
    """(state, its oracle on weights, label): the abstract rule's of n drawings, or a set's with a surrogate."""
    label = args[1] if len(args) > 1 else ""
    if not args or args[0].isdigit():
        return AuthoringState(int(args[0]) if args else 5), rule, label
    ex = load_set(args[0])
    d = ex.drawings[0]
    st = AuthoringState(len(ex.drawings))
    st.bases = surrogate_bases(args[2] if len(args) > 2 else "simplex", ex.points, d.counts, d.closed)
    return st, lambda w: ex.oracle_batch(ex.blend(w)), label


def main() -> None:
    st, oracle, label = state_of(sys.argv[1:])
    n_d = st.n_d
    while len(st.answers) < 300:
        q = int(st.next_ids(1)[0])
        st.answer(q, bool(oracle(st.index.weights([q]))[0]))
    res = {}
    features = {id(b.features): b.features for b in st.bases if isinstance(b, ContactEmbedding)}.values()
    # "next+tuning" recomputes every tuning (the basis choice too: a full cache is cleared), "next+retune"
    # only the length scale and ridge (the every-10th question's work once the basis is chosen)
    runs = (
        ("next", False, False),
        ("next+tuning", True, False),
        ("next+retune", "scale", False),
        ("next, cold features", False, True),
    )
    for name, retune, cold in runs:
        if (cold or retune == "scale") and not features:
            continue
        cpu = wall = float("inf")
        for _ in range(3):
            st._changed()
            if retune == "scale":
                for key in [k for k in st._tuned if k[:1] != ("basis",)]:
                    del st._tuned[key]
            elif retune:
                st._tuned.clear()
            for f in features if cold else ():
                f.clear_cache()
            c, t = time.process_time(), time.perf_counter()
            q = int(st.next_ids(1)[0])
            cpu, wall = min(cpu, time.process_time() - c), min(wall, time.perf_counter() - t)
        res[name] = f"{cpu * 1000:.1f} ms CPU / {wall * 1000:.0f} ms wall"
    # with contact features, "build" runs once (a second run would find every cut point cached): what
    # the questions cached is all it reuses, as after an answer; "cold" has nothing cached (best of 2)
    for name, cold in (("build", False), ("build, cold features", True)):
        if cold and not features:
            continue
        cpu = wall = float("inf")
        for _ in range(1 if features and not cold else 2):
            st._mesh = {}
            for f in features if cold else ():
                f.clear_cache()
            c, t = time.process_time(), time.perf_counter()
            cx = st.build()
            cpu, wall = min(cpu, time.process_time() - c), min(wall, time.perf_counter() - t)
        res[name] = f"{cpu:.2f} s CPU / {wall:.2f} s wall, {len(cx)} simplices"
    print(label, n_d, "drawings, 300 answers, question", q, res, f"load {os.getloadavg()[0]:.1f}", flush=True)


if __name__ == "__main__":
    main()
