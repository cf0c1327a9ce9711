"""Labelling efficiency: agreement against questions asked, per set, strategy and seed.

Strategies (every bundled set of `sfwidgets.examples.names()`, the glyph sets being the
shared font sets):
  paper     the paper's order: Eq. 1 diffusion, level by level, every point of a level first;
  random    random order over the same sample points, level by level (`strategy="random"`);
  svm       what a machine-learning user would do: uncertainty sampling of uniform random
            weights with an RBF support vector machine (scikit-learn SVC(C=10, gamma="scale")):
            10 random labels, then each question is the candidate with the smallest |margin|
            among 2,000 fresh random weights; judged by its own predictions (no complex);
  adaptive  this project's default (`strategy="adaptive"`: a kernel surrogate asks where an
            answer is expected to fix the most labels; the complex is built on max_level from it).
One session per (set, seed, strategy) answers with the set's oracle and, at every budget
of the grid, builds its complex (continuing the same session) and is scored by agreement
on the same 4,000 held-out uniform weights per set and seed: agreement (share of weights
where `complex.contains(w) == oracle(w)`) and balanced accuracy (the mean of the legal and
the illegal recall, `sfwidgets.scores.score_labels`), which agreement flatters where one
label dominates. Questions to a target are counted for each measure.

    .venv/bin/python benchmarks/bench_labelling.py            # full run: 5 seeds, 22 budgets 10..400 (~22 min, 2 cores)
    .venv/bin/python benchmarks/bench_labelling.py --quick    # 1 seed, 3 sets, a short grid
    .venv/bin/python benchmarks/bench_labelling.py --drawings 4 5 6   # only the sets of 4 to 6 drawings

Writes benchmarks/results/labelling.json and benchmarks/results/labelling.svg, and each
session's rows as it ends to labelling.rows.jsonl (`--rows`): a stopped run keeps them, and a
rerun with the same budgets runs only the sessions not there yet (per-set or per-seed pieces:
`--sets figure5 --seeds 2` after `--seeds 1` runs seed 1 only).
"""

from __future__ import annotations

import os

# small dense solves (the surrogate's, the SVM's): threads only contend on a shared machine
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import platform  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from concurrent.futures import ProcessPoolExecutor, as_completed  # noqa: E402
from functools import cache  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

import sfwidgets as sf  # noqa: E402
from sfwidgets.scores import score_labels  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from foreign_families import load_set, use_font_dir  # noqa: E402

STRATEGIES = ("paper", "random", "svm", "adaptive")
# one question apart where the strategies are close (up to 22), wider where they are not
BUDGETS = (10, 12, 14, 16, 18, 20, 22, 25, 30, 35, 40, 45, 50, 60, 75, 100, 125, 150, 200, 250, 300, 400)
TARGETS = (0.90, 0.95)
N_TEST = 4000
COLOURS = {"paper": "#1f77b4", "random": "#7f7f7f", "svm": "#ff7f0e", "adaptive": "#2ca02c"}


@cache
def held_out(name: str, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """The 4,000 uniform test weights of a set and seed, and the oracle's verdict on each."""
    ex = load_set(name)
    n = len(ex.drawings)
    w = np.random.default_rng([1000, seed]).dirichlet(np.ones(n), size=N_TEST)
    return w, np.asarray(ex.oracle_batch(ex.blend(w)), dtype=bool)


def complex_session(name: str, strategy: str, seed: int, budgets) -> list[dict]:
    """One Family session, built and scored at every budget."""
    ex = load_set(name)
    w, truth = held_out(name, seed)
    fam = sf.Family(ex.drawings, rendering=ex.rendering, strategy=strategy, seed=seed)
    rows, asked, t_ask = [], 0, 0.0
    for budget in budgets:
        t0 = time.perf_counter()
        asked += fam.classify_with(ex.oracle, budget=budget - asked)
        t1 = time.perf_counter()
        t_ask += t1 - t0
        cx = fam.build()
        inside = cx.contains(w)
        t2 = time.perf_counter()
        rows.append(
            _row(
                name,
                strategy,
                seed,
                budget,
                asked,
                inside,
                truth,
                t_ask,
                t2 - t1,
                level=cx.hierarchy.level if cx.hierarchy else None,
                simplices=len(cx),
                valid=_valid(cx),
            )
        )
    return rows


def _valid(cx) -> bool:
    """A valid complex: maximal simplices only, each once, vertices in the simplex."""
    sets = [frozenset(s) for s in cx.simplices]
    if len(set(sets)) != len(sets) or any(len(s) != len(t) for s, t in zip(sets, cx.simplices)):
        return False
    by_size = sorted(sets, key=len)
    # spot-check maximality on the smaller simplices (the full check is quadratic)
    small = [s for s in by_size if len(s) < cx.n_d][:200]
    big = by_size[len(by_size) - 2000 :]
    if any(s < t for s in small for t in big):
        return False
    return bool(np.all(cx.points >= -1e-12) and np.allclose(cx.points.sum(axis=1), 1.0))


def svm_session(name: str, seed: int, budgets, n_seed: int = 10, pool: int = 2000) -> list[dict]:
    """Baseline (c): active uncertainty sampling with an RBF SVM, judged by its own predictions."""
    from sklearn.svm import SVC

    ex = load_set(name)
    n = len(ex.drawings)
    w, truth = held_out(name, seed)
    rng = np.random.default_rng([2000, seed])
    x = rng.dirichlet(np.ones(n), size=n_seed)
    y = np.asarray(ex.oracle_batch(ex.blend(x)), dtype=bool)
    fit = lambda: SVC(C=10.0, kernel="rbf", gamma="scale").fit(x, y) if 0 < y.sum() < len(y) else None  # noqa: E731
    rows, t_ask = [], 0.0
    for budget in budgets:
        t0 = time.perf_counter()
        while len(x) < budget:
            model = fit()
            cand = rng.dirichlet(np.ones(n), size=pool)
            pick = cand[np.argmin(np.abs(model.decision_function(cand)))] if model is not None else cand[0]
            x = np.vstack([x, pick])
            y = np.append(y, bool(ex.oracle_batch(ex.blend(pick))[0]))
        model = fit()
        t1 = time.perf_counter()
        t_ask += t1 - t0
        predicted = model.predict(w) if model is not None else np.full(len(w), bool(y[0]))
        rows.append(_row(name, "svm", seed, budget, len(x), predicted, truth, t_ask, time.perf_counter() - t1))
    return rows


def _row(name, strategy, seed, budget, asked, inside, truth, t_ask, t_build, **extra) -> dict:
    inside = np.asarray(inside, dtype=bool)
    scores = score_labels(inside, truth)
    return {
        "set": name,
        "strategy": strategy,
        "seed": seed,
        "budget": budget,
        "asked": int(asked),
        "agreement": scores.agreement,
        "balanced_accuracy": scores.balanced_accuracy,
        # share of the held-out weights the model calls legal that are illegal (and legal ones it misses)
        "false_legal": float(np.mean(inside & ~truth)),
        "missed_legal": float(np.mean(~inside & truth)),
        "ask_seconds": round(t_ask, 3),
        "build_seconds": round(t_build, 3),
        **extra,
    }


def run_task(task) -> list[dict]:
    name, strategy, seed, budgets = task
    if strategy == "svm":
        return svm_session(name, seed, budgets)
    return complex_session(name, strategy, seed, budgets)


# ---------------------------------------------------------------------- summaries
MEASURES = ("agreement", "balanced_accuracy")


def questions_to(rows: list[dict], target: float, measure: str = "agreement") -> float:
    """The first budget of the grid whose `measure` reaches `target` (inf if none does)."""
    for r in sorted(rows, key=lambda r: r["budget"]):
        if r[measure] >= target:
            return float(r["asked"])
    return math.inf


def curve_row(label: str, variant: str, width: int, curve, need) -> str:
    """One printed row of a questions-to-target table: the median curve over the budgets, the
    median questions to the target and each seed's (">300" where a seed never reaches it)."""
    q = median(need)
    return (
        f"{label:<22} {variant:<{width}}"
        + "".join(f"{a:>7.3f}" for a in curve)
        + f"  {'>300' if not np.isfinite(q) else int(q):>7}  "
        + " ".join(">300" if not np.isfinite(x) else str(int(x)) for x in need)
    )


def median(values) -> float:
    """Median where inf (never reached) sorts last: the median is inf when half or more never reach."""
    v = sorted(values)
    if not v:
        return math.nan
    mid = len(v) // 2
    return v[mid] if len(v) % 2 else (v[mid - 1] + v[mid]) / 2 if math.isfinite(v[mid]) else math.inf


def summarise_measure(rows: list[dict], sets, strategies, seeds, budgets, measure: str) -> dict:
    """Questions to each target and median curves over seeds, for one measure."""
    need = {}
    for name in sets:
        for strategy in strategies:
            for seed in seeds:
                sel = [r for r in rows if r["set"] == name and r["strategy"] == strategy and r["seed"] == seed]
                need[(name, strategy, seed)] = {t: questions_to(sel, t, measure) for t in TARGETS}
    per_set = {
        name: {s: {str(t): median([need[(name, s, seed)][t] for seed in seeds]) for t in TARGETS} for s in strategies}
        for name in sets
    }
    overall = {
        s: {str(t): median([need[(name, s, seed)][t] for name in sets for seed in seeds]) for t in TARGETS}
        for s in strategies
    }
    curves = {
        name: {
            s: [
                float(
                    np.median(
                        [r[measure] for r in rows if r["set"] == name and r["strategy"] == s and r["budget"] == b]
                    )
                )
                for b in budgets
            ]
            for s in strategies
        }
        for name in sets
    }
    return {
        "questions_needed": {f"{k[0]}|{k[1]}|{k[2]}": v for k, v in need.items()},
        "median_per_set": per_set,
        "median_overall": overall,
        "median_curves": curves,
    }


def summarise(rows: list[dict], sets, strategies, seeds, budgets) -> dict:
    """Agreement's summary at the top level (as before), balanced accuracy's under "balanced"."""
    summary = summarise_measure(rows, sets, strategies, seeds, budgets, "agreement")
    summary["balanced"] = summarise_measure(rows, sets, strategies, seeds, budgets, "balanced_accuracy")
    per_set, overall = summary["median_per_set"], summary["median_overall"]
    verdict = {}
    if {"adaptive", "paper"} <= set(strategies):
        a, p = overall["adaptive"]["0.95"], overall["paper"]["0.95"]
        verdict["half_of_paper_at_0.95"] = bool(math.isfinite(a) and a <= p / 2)
        verdict["paper_censored"] = not math.isfinite(p)
    for rival in ("random", "svm"):
        if {"adaptive", rival} <= set(strategies):
            for t, suffix in (("0.95", ""), ("0.9", "_at_0.90")):
                verdict[f"fewer_than_{rival}_every_set{suffix}"] = all(
                    math.isfinite(per_set[n]["adaptive"][t]) and per_set[n]["adaptive"][t] < per_set[n][rival][t]
                    for n in sets
                )
    if "adaptive" in strategies and 300 in budgets:
        i = sorted(budgets).index(300)
        for key, part in (("agreement", summary), ("balanced_accuracy", summary["balanced"])):
            verdict[f"adaptive_{key}_at_300_ge_0.95_every_set"] = all(
                part["median_curves"][n]["adaptive"][i] >= 0.95 for n in sets
            )
    verdict["adaptive_complex_always_valid"] = all(r.get("valid", True) for r in rows if r["strategy"] == "adaptive")
    summary["verdict"] = verdict
    return summary


def fmt(q: float, cap: int) -> str:
    return f">{cap}" if not math.isfinite(q) else f"{q:.0f}"


def print_tables(summary: dict, sets, strategies, budgets) -> None:
    cap = max(budgets)
    for title, part in (("agreement", summary), ("balanced accuracy", summary.get("balanced"))):
        if part is None:  # a results file from before balanced accuracy was recorded
            continue
        print(f"\nMedian {title} over seeds (rows: set / strategy, columns: questions asked)")
        print(f"{'set':<22} {'strategy':<9}" + "".join(f"{b:>7}" for b in budgets))
        for name in sets:
            for s in strategies:
                print(f"{name:<22} {s:<9}" + "".join(f"{a:>7.3f}" for a in part["median_curves"][name][s]))
        for t in TARGETS:
            print(f"\nQuestions to reach {t:.2f} {title} (median over seeds; >{cap}: not within {cap})")
            print(f"{'set':<22}" + "".join(f"{s:>10}" for s in strategies))
            for name in sets:
                print(
                    f"{name:<22}"
                    + "".join(f"{fmt(part['median_per_set'][name][s][str(t)], cap):>10}" for s in strategies)
                )
            print(
                f"{'median (sets x seeds)':<22}"
                + "".join(f"{fmt(part['median_overall'][s][str(t)], cap):>10}" for s in strategies)
            )
    print("\nTarget:", json.dumps(summary["verdict"]))


# ---------------------------------------------------------------------- plot
def write_svg(path: Path, summary: dict, sets, strategies, budgets) -> None:
    """Small multiples: median agreement (solid) and balanced accuracy (dashed) against questions,
    one panel per set, 0.90 / 0.95 as grey dashed lines."""
    cols, pw, ph, m = 4, 260, 190, 38
    rows_ = math.ceil(len(sets) / cols)
    width, height = cols * pw, rows_ * ph + 40
    lo, hi, xmax = 0.5, 1.0, max(budgets)
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
        f'viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="10">',
        f'<rect width="{width}" height="{height}" fill="white"/>',
    ]
    for i, name in enumerate(sets):
        ox, oy = (i % cols) * pw, (i // cols) * ph

        def xy(b, a):
            x = ox + m + (pw - m - 10) * b / xmax
            y = oy + 20 + (ph - m - 20) * (hi - min(max(a, lo), hi)) / (hi - lo)
            return x, y

        x0, y0 = xy(0, lo)
        x1, y1 = xy(xmax, hi)
        out.append(
            f'<rect x="{x0:.1f}" y="{y1:.1f}" width="{x1 - x0:.1f}" height="{y0 - y1:.1f}" fill="none" stroke="#999"/>'
        )
        out.append(f'<text x="{ox + m}" y="{oy + 14}" font-size="12">{name}</text>')
        for t in TARGETS:
            _, yt = xy(0, t)
            out.append(
                f'<line x1="{x0:.1f}" y1="{yt:.1f}" x2="{x1:.1f}" y2="{yt:.1f}" stroke="#bbb" stroke-dasharray="3 3"/>'
            )
            out.append(f'<text x="{x0 - 3:.1f}" y="{yt + 3:.1f}" text-anchor="end">{t:.2f}</text>')
        _, yl = xy(0, lo)
        out.append(f'<text x="{x0 - 3:.1f}" y="{yl:.1f}" text-anchor="end">{lo:.2f}</text>')
        for b in (0, 100, 200, 300, 400):
            if b <= xmax:
                xb, _ = xy(b, lo)
                out.append(f'<text x="{xb:.1f}" y="{y0 + 12:.1f}" text-anchor="middle">{b}</text>')
        for s in strategies:
            pts = " ".join(
                "{:.1f},{:.1f}".format(*xy(b, a)) for b, a in zip(budgets, summary["median_curves"][name][s])
            )
            out.append(f'<polyline points="{pts}" fill="none" stroke="{COLOURS.get(s, "#000")}" stroke-width="1.6"/>')
            if "balanced" in summary:  # balanced accuracy: the same colour, dashed
                pts = " ".join(
                    "{:.1f},{:.1f}".format(*xy(b, a))
                    for b, a in zip(budgets, summary["balanced"]["median_curves"][name][s])
                )
                out.append(
                    f'<polyline points="{pts}" fill="none" stroke="{COLOURS.get(s, "#000")}" '
                    'stroke-width="1" stroke-dasharray="4 2"/>'
                )
    lx = 10
    for s in strategies:
        out.append(
            f'<line x1="{lx}" y1="{height - 15}" x2="{lx + 20}" y2="{height - 15}" '
            f'stroke="{COLOURS.get(s, "#000")}" stroke-width="2"/>'
        )
        out.append(f'<text x="{lx + 24}" y="{height - 11}">{s}</text>')
        lx += 90
    out.append(
        f'<text x="{lx + 10}" y="{height - 11}">median agreement (solid) and balanced accuracy (dashed) '
        "over seeds against questions asked (4,000 held-out uniform weights)</text>"
    )
    out.append("</svg>")
    path.write_text("\n".join(out) + "\n")


def _finite(v):
    """JSON has no infinity: "never reached" becomes null."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {str(k): _finite(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_finite(x) for x in v]
    return v


def machine() -> dict:
    cpu = ""
    try:
        cpu = next(
            (line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")), ""
        )
    except OSError:
        pass
    import sklearn

    return {
        "nproc": os.cpu_count(),
        "cpu": cpu,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "sklearn": sklearn.__version__,
    }


def tables_of(path: Path, budgets=None) -> None:
    """Re-summarise a results file, e.g. a fine-grid run on the coarser default grid (sessions
    continue across budgets, so a subset of a run's budgets is what a run on that subset gives)."""
    payload = json.loads(path.read_text())
    cfg = payload["config"]
    budgets = sorted(budgets or cfg["budgets"])
    missing = sorted(set(budgets) - set(cfg["budgets"]))
    if missing:
        raise SystemExit(f"{path}: budgets {missing} were not run (it has {cfg['budgets']})")
    rows = [r for r in payload["rows"] if r["budget"] in budgets]
    if not all("balanced_accuracy" in r for r in rows):
        raise SystemExit(f"{path}: rows without balanced accuracy (a run from before it was recorded); run again")
    summary = summarise(rows, cfg["sets"], cfg["strategies"], cfg["seeds"], budgets)
    print_tables(summary, cfg["sets"], cfg["strategies"], budgets)


def rows_done(path: Path, *keys: str) -> set:
    """The (keys...) of every row already in the rows file at `path` (empty when there is none)."""
    if not path.exists():
        return set()
    return {tuple(r[k] for k in keys) for r in map(json.loads, path.read_text().splitlines()) if r}


def append_rows(path: Path, rows) -> None:
    """Append one session's rows to the rows file at `path`, one JSON object a line (a stopped run keeps them)."""
    with path.open("a") as log:
        for r in rows:
            log.write(json.dumps(r) + "\n")


def read_rows(path: Path, budgets) -> list[dict]:
    """Rows of earlier sessions in a rows file (one JSON row a line), of the sessions that were
    scored at every one of `budgets` (their rows at those budgets only)."""
    if not path.exists():
        return []
    rows = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
    by_session: dict[tuple, dict] = {}
    for r in rows:
        by_session.setdefault((r["set"], r["strategy"], r["seed"]), {})[r["budget"]] = r
    return [b[x] for b in by_session.values() if set(budgets) <= set(b) for x in sorted(budgets)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="1 seed, 3 sets, budgets 10..100")
    ap.add_argument("--seeds", type=int, default=5, help="number of seeds (0..n-1)")
    ap.add_argument("--sets", nargs="+", default=None)
    ap.add_argument(
        "--drawings",
        type=int,
        nargs="+",
        default=None,
        help="only the bundled sets with these numbers of drawings (e.g. 4 5 6)",
    )
    ap.add_argument(
        "--font-dir",
        default=None,
        help="directory of the unpacked npm font packages, for the families of foreign_families.py in --sets",
    )
    ap.add_argument("--strategies", nargs="+", default=list(STRATEGIES), choices=STRATEGIES)
    ap.add_argument("--budgets", type=int, nargs="+", default=None)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--out", default="benchmarks/results/labelling.json")
    ap.add_argument(
        "--rows",
        metavar="JSONL",
        default=None,
        help="append each session's rows to this file as the session finishes (default: OUT with "
        "suffix .rows.jsonl), so a stopped run keeps what it measured; sessions already there are skipped",
    )
    ap.add_argument(
        "--tables-of",
        metavar="JSON",
        default=None,
        help="print the tables of an earlier run's rows (restricted to --budgets) without running",
    )
    args = ap.parse_args()
    if args.tables_of:
        tables_of(Path(args.tables_of), args.budgets)
        return
    use_font_dir(args.font_dir)
    sets = args.sets or (["hands", "figure", "glyph_y"] if args.quick else sf.examples.names())
    if args.drawings:
        sets = [n for n in sets if len(load_set(n).drawings) in args.drawings]
    seeds = list(range(1 if args.quick and args.seeds == 5 else args.seeds))
    budgets = sorted(args.budgets or ((10, 20, 30, 50, 75, 100) if args.quick else BUDGETS))
    # the costly sessions (4 drawings, complexes on fine levels) first, so the pool ends evenly
    tasks = [(n, s, seed, budgets) for n in sets for s in args.strategies for seed in seeds]
    tasks.sort(key=lambda t: (-len(load_set(t[0]).drawings), t[1] != "adaptive"))
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    rows_path = Path(args.rows) if args.rows else out.with_suffix(".rows.jsonl")
    done = read_rows(rows_path, budgets)
    rows = [r for r in done if (r["set"], r["strategy"], r["seed"]) in {t[:3] for t in tasks}]
    todo = [t for t in tasks if t[:3] not in {(r["set"], r["strategy"], r["seed"]) for r in rows}]
    if len(todo) < len(tasks):
        print(f"{len(tasks) - len(todo)} sessions read from {rows_path}; {len(todo)} to run")
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool, rows_path.open("a") as log:
        for future in as_completed([pool.submit(run_task, t) for t in todo]):
            got = future.result()
            rows += got
            for r in got:  # each session's rows as it ends: a stopped run keeps them
                log.write(json.dumps(_finite(r)) + "\n")
            log.flush()
    wall = time.perf_counter() - t0
    summary = summarise(rows, sets, args.strategies, seeds, budgets)
    print_tables(summary, sets, args.strategies, budgets)
    print(f"\n{len(todo)} sessions in {wall:.0f} s wall on {args.jobs} processes")
    payload = {
        "machine": machine(),
        "wall_seconds": round(wall, 1),
        "jobs": args.jobs,
        "config": {
            "sets": sets,
            "strategies": args.strategies,
            "seeds": seeds,
            "budgets": budgets,
            "n_test": N_TEST,
            "targets": TARGETS,
            "quick": args.quick,
        },
        "summary": summary,
        "rows": rows,
    }
    out.write_text(json.dumps(_finite(payload), indent=1))
    svg = out.with_suffix(".svg")
    write_svg(svg, summary, sets, args.strategies, budgets)
    print(f"wrote {out} and {svg}")


if __name__ == "__main__":
    main()
