"""Construction time and memory against dimension and depth (plain script; prints a table).

For n_d = 3..6 drawings and levels 1..max, times: building the subdivision level
(cold, then cached), computing the question order with every point of the level
unknown but the coarser ones answered, and reconstructing the complex from labels; and
the peak memory of the whole step (tracemalloc). The labels come from a smooth synthetic
rule (a ball around the centre plus one corner) so that the complex has boundary faces.

Then, for the default "adaptive" strategy with 3 drawings: the time to choose the
next question (surrogate fit plus expected-error ranking, nothing cached) after 10 to 400
answers of the same rule, the figure an artist waits for between two questions.

Last, the refined meshes of "adaptive" with 4 to 6 drawings (`authoring.refinement`): the
first AuthoringState of a size in a fresh process, and after 10 to 300 answers of the rule the
next question (mesh refinement for the candidates, surrogate, ranking; nothing cached) and
build() (the full refinement and the cut complex), with leaves and simplices.

    .venv/bin/python benchmarks/bench_construction.py [--json benchmarks/results/construction.json] [--refined-only]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
import tracemalloc
from pathlib import Path

import numpy as np

from sfwidgets.authoring.diffusion import diffuse, neighbour_operator
from sfwidgets.authoring.reconstruction import reconstruct
from sfwidgets.geometry import subdivision as sub

LEVELS = {3: 6, 4: 4, 5: 3, 6: 3}


def rule(w: np.ndarray) -> np.ndarray:
    n = w.shape[1]
    return (np.linalg.norm(w - 1.0 / n, axis=1) < 0.35) | (w[:, 0] > 0.8)


def measure(n_d: int, level: int) -> dict:
    d = n_d - 1
    sub.subdivision_level.cache_clear()
    sub._leaf_lookup.cache_clear()
    neighbour_operator.cache_clear()
    tracemalloc.start()
    t0 = time.perf_counter()
    lv = sub.subdivision_level(d, level)
    t1 = time.perf_counter()
    status = np.where(rule(lv.weights), 1.0, -1.0)
    status[lv.numerators.min(axis=1) % 2 == 1] = 0  # new points unknown
    v = diffuse(status, d, level)
    order = np.lexsort((np.arange(len(v)), np.abs(v)))
    t2 = time.perf_counter()
    cx = reconstruct(rule(lv.weights), d, level)
    t3 = time.perf_counter()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return {
        "n_d": n_d,
        "level": level,
        "points": len(lv.weights),
        "leaves": len(lv.simplices),
        "simplices": len(cx),
        "subdivide_s": t1 - t0,
        "order_s": t2 - t1,
        "reconstruct_s": t3 - t2,
        "total_s": t3 - t0,
        "peak_MiB": peak / 2**20,
        "order_len": int(len(order)),
    }


def question_times(n_d: int, counts=(10, 25, 50, 100, 200, 400), repeats: int = 3) -> list[dict]:
    """Seconds to choose the next adaptive question after `counts` answers (best of `repeats`)."""
    from sfwidgets.authoring.questions import AuthoringState

    st = AuthoringState(n_d)
    rows = []
    for count in counts:
        while len(st.answers) < count:
            q = int(st.next_ids(1)[0])
            st.answer(q, bool(rule(st.index.weights([q]))[0]))
        best = {True: np.inf, False: np.inf}
        for _ in range(repeats):
            for retune in (False, True):
                st._changed()  # drop the cached surrogate and order
                if retune:
                    st._tuned.clear()  # and the length-scale search (a session redoes it at retune counts)
                t0 = time.perf_counter()
                st.next_ids(1)
                best[retune] = min(best[retune], time.perf_counter() - t0)
        rows.append(
            {
                "n_d": n_d,
                "answers": count,
                "candidates": len(st.index.ids_of_level(st.candidate_level)),
                "next_question_s": best[False],
                "with_tuning_s": best[True],
            }
        )
    return rows


def first_state_seconds(n_d: int) -> tuple[float, float]:
    """(wall, CPU) seconds to the first AuthoringState of n_d drawings and its first question in a
    fresh process (imports excluded). CPU seconds are what the work costs on an idle core; on a
    shared machine the wall time is that times the wait for a core."""
    import subprocess
    import sys

    code = (
        "import time; from sfwidgets.authoring.questions import AuthoringState; t = time.perf_counter(); "
        f"c = time.process_time(); st = AuthoringState({n_d}); st.next_ids(1); "
        "print(time.perf_counter() - t, time.process_time() - c)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    return float(out[0]), float(out[1])


def refined_times(n_d: int, counts=(10, 50, 100, 200, 300), repeats: int = 2) -> list[dict]:
    """Next-question and build() seconds of a refined "adaptive" state (best of `repeats`)."""
    from sfwidgets.authoring.questions import AuthoringState

    st = AuthoringState(n_d)
    rows = []
    for count in counts:
        while len(st.answers) < count:
            q = int(st.next_ids(1)[0])
            st.answer(q, bool(rule(st.index.weights([q]))[0]))
        ask = build = ask_cpu = build_cpu = np.inf
        for _ in range(repeats):
            st._changed()
            c0, t0 = time.process_time(), time.perf_counter()
            st.next_ids(1)
            c1, t1 = time.process_time(), time.perf_counter()
            cx = st.build()
            c2, t2 = time.process_time(), time.perf_counter()
            ask, build = min(ask, t1 - t0), min(build, t2 - t1)
            ask_cpu, build_cpu = min(ask_cpu, c1 - c0), min(build_cpu, c2 - c1)
        rows.append(
            {
                "n_d": n_d,
                "answers": count,
                "candidates": len(st._refined_candidates()) + 1,
                "leaves": len(st.refined_mesh()[0].leaves),
                "simplices": len(cx),
                "next_question_s": ask,
                "build_s": build,
                "next_question_cpu_s": ask_cpu,
                "build_cpu_s": build_cpu,
                "load_average": os.getloadavg()[0],
            }
        )
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", default="benchmarks/results/construction.json")
    ap.add_argument("--refined-only", action="store_true", help="only the refined meshes of 4 to 6 drawings")
    args = ap.parse_args()
    if args.refined_only:
        return print_refined(args.json)
    rows = [measure(n_d, level) for n_d, top in LEVELS.items() for level in range(1, top + 1)]
    head = (
        f"{'n_d':>3} {'lvl':>3} {'points':>7} {'leaves':>7} {'cx':>6} {'subdiv s':>9} {'order s':>8} "
        f"{'recon s':>8} {'total s':>8} {'peak MiB':>9}"
    )
    print(
        f"# construction on {platform.node()} ({platform.processor() or platform.machine()}), "
        f"python {platform.python_version()}, numpy {np.__version__}"
    )
    print(head)
    for r in rows:
        print(
            f"{r['n_d']:>3} {r['level']:>3} {r['points']:>7} {r['leaves']:>7} {r['simplices']:>6} "
            f"{r['subdivide_s']:>9.3f} {r['order_s']:>8.3f} {r['reconstruct_s']:>8.3f} {r['total_s']:>8.3f} "
            f"{r['peak_MiB']:>9.1f}"
        )
    questions = [r for n_d in (3,) for r in question_times(n_d)]
    print("\n# adaptive: time to choose the next question (best of 3, surrogate refit each time;")
    print("# with tuning: also the length-scale search, run on every answer up to 30, then every 10th)")
    print(f"{'n_d':>3} {'answers':>7} {'candidates':>10} {'next question ms':>17} {'with tuning ms':>15}")
    for r in questions:
        print(
            f"{r['n_d']:>3} {r['answers']:>7} {r['candidates']:>10} {1000 * r['next_question_s']:>17.1f} "
            f"{1000 * r['with_tuning_s']:>15.1f}"
        )
    refined = print_refined(None)
    out = Path(args.json)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps({"construction": rows, "next_question": questions, "refined": refined}, indent=1))


def print_refined(json_path) -> dict:
    first = {n_d: first_state_seconds(n_d) for n_d in (4, 5, 6)}
    print("\n# adaptive, 4-6 drawings (refined meshes): first AuthoringState + first question in a fresh process")
    print("  ".join(f"n_d={n}: {t:.2f} s wall, {c:.2f} s CPU" for n, (t, c) in first.items()))
    rows = [r for n_d in (4, 5, 6) for r in refined_times(n_d)]
    print("# next question (candidate mesh, surrogate, ranking) and build() (full mesh, cut), best of 2;")
    print("# wall and CPU (the process's own seconds: the cost on an idle core), load average at the row")
    print(
        f"{'n_d':>3} {'answers':>7} {'candidates':>10} {'leaves':>7} {'simplices':>9} {'next ms':>8} "
        f"{'CPU ms':>7} {'build s':>8} {'CPU s':>6} {'load':>5}"
    )
    for r in rows:
        print(
            f"{r['n_d']:>3} {r['answers']:>7} {r['candidates']:>10} {r['leaves']:>7} {r['simplices']:>9} "
            f"{1000 * r['next_question_s']:>8.1f} {1000 * r['next_question_cpu_s']:>7.1f} {r['build_s']:>8.2f} "
            f"{r['build_cpu_s']:>6.2f} {r['load_average']:>5.1f}"
        )
    result = {"first_state_s": first, "times": rows}
    if json_path is not None:
        out = Path(json_path).with_name("construction_refined.json")
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(json.dumps(result, indent=1))
    return result


if __name__ == "__main__":
    main()
