"""Next question and build() at 300 answers, in CPU and wall seconds (issue #15, 4 to 6 drawings).

`bench_construction.rule` answers 300 questions of a fresh default-strategy state; then the
next question with nothing cached (best of 3), the same with the length-scale search every
10th question runs (its cache cleared), and build() with no mesh cached (best of 2). CPU time
(`time.process_time`) is the measure on a shared machine; wall time is printed beside it.

    PYTHONPATH=$PWD nice -n 10 .venv/bin/python benchmarks/bench_question_latency.py 5 [label]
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

from sfwidgets.authoring.questions import AuthoringState  # noqa: E402


def main() -> None:
    n_d = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    label = sys.argv[2] if len(sys.argv) > 2 else ""
    st = AuthoringState(n_d)
    while len(st.answers) < 300:
        q = int(st.next_ids(1)[0])
        st.answer(q, bool(rule(st.index.weights([q]))[0]))
    res = {}
    for name, retune in (("next", False), ("next+tuning", True)):
        cpu = wall = float("inf")
        for _ in range(3):
            st._changed()
            if retune:
                st._tuned.clear()
            c, t = time.process_time(), time.perf_counter()
            q = int(st.next_ids(1)[0])
            cpu, wall = min(cpu, time.process_time() - c), min(wall, time.perf_counter() - t)
        res[name] = f"{cpu * 1000:.1f} ms CPU / {wall * 1000:.0f} ms wall"
    cpu = wall = float("inf")
    for _ in range(2):
        st._mesh = {}
        c, t = time.process_time(), time.perf_counter()
        cx = st.build()
        cpu, wall = min(cpu, time.process_time() - c), min(wall, time.perf_counter() - t)
    res["build"] = f"{cpu:.2f} s CPU / {wall:.2f} s wall, {len(cx)} simplices"
    print(label, n_d, "drawings, 300 answers, question", q, res, f"load {os.getloadavg()[0]:.1f}", flush=True)


if __name__ == "__main__":
    main()
