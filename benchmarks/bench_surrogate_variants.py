"""Surrogate variants side by side: each asks its own questions (issue #15, fourth session).

A variant changes the surrogate, so it changes the questions too: every (set, variant, seed)
is its own default-strategy session, answered by the set's oracle and scored at every budget
on `bench_labelling.held_out`'s 4,000 weights (the complex, and the surrogate's own sign).

  simplex     the regular-simplex embedding only (the third session's default);
  drawings    distances between the blended drawings only (`authoring/metric.py`, mix 0);
  drawings25  the same with a quarter of the regular simplex's metric kept (mix 0.25);
  loo         the two of simplex and drawings, chosen by leave-one-out on the first
              BASIS_ANSWERS answers (`AuthoringState.use_drawing_metric`);
  loo3        the same among simplex, drawings and drawings25;
  hybrid      questions by `simplex`; the complex (and the sign) by a second state given the
              same answers with `loo`'s embeddings (the questions' surrogate and the
              complex's differ);
  drawings50  the drawings' metric with half the regular simplex's kept (mix 0.5);
  hybrid50    questions by `simplex`, the complex by `drawings50`;
  loo50       simplex and drawings50, chosen by leave-one-out as `loo`;
  auto50      loo50 with the choice made only from 50 answers on (the regular simplex's before:
              the same first 50 questions as `simplex`; fifth session, a screening);
  (hinge, squared-hinge refits of the mean, was measured with commit 5bec305's
  `surrogate.HINGE_STEPS` 5 and removed);
  fill, drawings50fill, hybrid50fill
              `simplex`, `drawings50` and `hybrid50` with the build's mesh filling its leaf budget
              (`AuthoringState.fill`, a last partial round; the same questions).

Each session's rows are appended to the rows file as it ends (a rerun skips sessions there).
`--tables` prints medians over seeds beside the SVM rows of a bench_labelling rows file.

    PYTHONPATH=$PWD nice -n 10 .venv/bin/python benchmarks/bench_surrogate_variants.py \\
        --variants simplex drawings --sets figure5 figure6 --seeds 0 1 2 3 4 --jobs 2
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from concurrent.futures import ProcessPoolExecutor, as_completed  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_labelling import append_rows, curve_row, held_out, questions_to, rows_done  # noqa: E402
from foreign_families import load_set, use_font_dir  # noqa: E402

import sfwidgets as sf  # noqa: E402
from sfwidgets.authoring import questions  # noqa: E402
from sfwidgets.authoring.contacts import ContactEmbedding, ContactFeatures  # noqa: E402
from sfwidgets.authoring.metric import drawing_embedding  # noqa: E402
from sfwidgets.authoring.questions import AuthoringState  # noqa: E402
from sfwidgets.scores import score_labels  # noqa: E402

BUDGETS = (25, 50, 100, 150, 200, 300)
#: variant -> the surrogate's embeddings: None the regular simplex, a number the drawings' metric with that mix
VARIANTS = {
    "simplex": (None,),
    "drawings": (0.0,),
    "drawings25": (0.25,),
    "loo": (None, 0.0),
    "loo3": (None, 0.0, 0.25),
    "hybrid": (None,),
    "drawings50": (0.5,),
    "loo50": (None, 0.5),
    "hybrid50": (None,),
    "fill": (None,),
    "drawings50fill": (0.5,),
    "hybrid50fill": (None,),
    "auto50": (None, 0.5),
    "contacts": ("c2", "c4", "c8", "c16"),
    "auto+contacts": (None, 0.5, "c2", "c4", "c8", "c16"),
}
#: variants whose basis choice waits for this many answers (the regular simplex's until then)
CHOICE_AFTER = {"auto50": 50}
#: variants whose complex is built by a second state with these embeddings, from the same answers
BUILT_BY = {"hybrid": "loo", "hybrid50": "drawings50", "hybrid50fill": "drawings50"}
#: variants whose build's mesh fills its leaf budget (`AuthoringState.fill`; the others as the third session)
FILLED = {"fill", "drawings50fill", "hybrid50fill"}


def bases_of(fam, variant: str) -> list:
    """The variant's embeddings for a family: None, a drawings' metric mix, or "c<a>" the contact
    features at amplitude a (`authoring/contacts.py`; one feature object shared by the amplitudes)."""
    points, features, out = fam.example_points, None, []
    for m in VARIANTS[variant]:
        if isinstance(m, str):
            if features is None:
                features = ContactFeatures(points, fam.template.counts, fam.template.closed)
            out.append(ContactEmbedding(features, float(m[1:])))
        else:
            out.append(None if m is None else drawing_embedding(points, m))
    return out


def use_variant(fam, variant: str) -> None:
    """Give the family's authoring the variant's embeddings (before any answer)."""
    st = fam._state
    st.bases = bases_of(fam, variant)
    st.fill = variant in FILLED
    st._tuned.clear()
    st._changed()
    fam._refresh_pending()


def session(task) -> list[dict]:
    name, variant, seed, budgets = task
    if variant not in CHOICE_AFTER:
        return _session(name, variant, seed, budgets)
    wait, choose = CHOICE_AFTER[variant], questions.choose_basis

    def late(weights, y, bases):  # y holds the examples' labels first (one per drawing)
        return 0 if len(y) < weights.shape[1] + wait else choose(weights, y, bases)

    questions.choose_basis = late  # in this worker only, for this session
    try:
        return _session(name, variant, seed, budgets)
    finally:
        questions.choose_basis = choose


def _session(name: str, variant: str, seed: int, budgets) -> list[dict]:
    ex = load_set(name)
    w, truth = held_out(name, seed)
    t0 = time.process_time()
    fam = sf.Family(ex.drawings, rendering=ex.rendering, seed=seed)
    use_variant(fam, variant)
    rows, asked, t_ask = [], 0, 0.0
    for budget in budgets:
        c = time.process_time()
        asked += fam.classify_with(ex.oracle, budget=budget - asked)
        t_ask += time.process_time() - c
        c = time.process_time()
        builder = fam._state
        if variant in BUILT_BY:
            builder = AuthoringState(fam.n_d, seed=seed)
            builder.bases = bases_of(fam, BUILT_BY[variant])
            builder.fill = variant in FILLED
            for pid, legal in fam.answers:
                builder.answer(pid, legal)
        cx = builder.build()
        t_build = time.process_time() - c
        s = score_labels(np.asarray(cx.contains(w), dtype=bool), truth)
        # the other build of the same questions: with the mesh filled if this one was not, or not
        builder.fill = not builder.fill
        builder._mesh = {}
        other = builder.build()
        builder.fill = not builder.fill
        builder._mesh = {}
        o = score_labels(np.asarray(other.contains(w), dtype=bool), truth)
        sign = score_labels(builder.surrogate().mean(w) > 0, truth)
        rows.append(
            {
                "set": name,
                "variant": variant,
                "seed": seed,
                "budget": budget,
                "asked": asked,
                "agreement": s.agreement,
                "balanced_accuracy": s.balanced_accuracy,
                "sign_agreement": sign.agreement,
                "sign_balanced_accuracy": sign.balanced_accuracy,
                "simplices": len(cx),
                "filled": builder.fill,
                "other_agreement": o.agreement,
                "other_balanced_accuracy": o.balanced_accuracy,
                "other_simplices": len(other),
                "length_scale": builder.surrogate().length_scale,
                "basis": next(i for i, b in enumerate(builder.bases) if b is builder.surrogate().basis),
                "ask_cpu_s": round(t_ask, 2),
                "build_cpu_s": round(t_build, 3),
                "session_cpu_s": round(time.process_time() - t0, 1),
            }
        )
    return rows


def tables(paths, svm_rows=None, measures=("agreement", "balanced_accuracy")) -> None:
    rows = [json.loads(line) for p in paths for line in Path(p).read_text().splitlines() if line.strip()]
    # a session's other build (`filled` flipped) is a variant of its own: "+fill" or "-fill"
    rows += [
        {
            **r,
            "variant": r["variant"] + ("-fill" if r["filled"] else "+fill"),
            "agreement": r["other_agreement"],
            "balanced_accuracy": r["other_balanced_accuracy"],
            "simplices": r["other_simplices"],
            "build_cpu_s": None,  # the other build's time is not recorded
        }
        for r in list(rows)
        if "other_agreement" in r
    ]
    rows = list({(r["set"], r["variant"], r["seed"], r["budget"]): r for r in rows}.values())
    if svm_rows:
        for r in map(json.loads, Path(svm_rows).read_text().splitlines()):
            if r["strategy"] == "svm":
                rows.append({**r, "variant": "svm"})
    sets = list(dict.fromkeys(r["set"] for r in rows if r["variant"] != "svm"))
    variants = list(dict.fromkeys(r["variant"] for r in rows))
    budgets = sorted({r["budget"] for r in rows if r["variant"] != "svm"})
    for measure in measures:
        print(f"\nmedian {measure} over seeds [seeds]; questions to 0.95 (median, then per seed)")
        print(f"{'set':<22} {'variant':<16}" + "".join(f"{b:>7}" for b in budgets) + "  to 0.95  per seed")
        for name in sets:
            seeds = sorted({r["seed"] for r in rows if r["set"] == name and r["variant"] != "svm"})
            for v in variants:
                mine = [r for r in rows if r["set"] == name and r["variant"] == v and r["seed"] in seeds]
                if not mine or measure not in mine[0]:
                    continue
                have = sorted({r["seed"] for r in mine})
                curve = [np.median([r[measure] for r in mine if r["budget"] == b] or [np.nan]) for b in budgets]
                need = [
                    questions_to([r for r in mine if r["seed"] == sd and r["budget"] in budgets], 0.95, measure)
                    for sd in have
                ]
                print(curve_row(f"{name} [{len(have)}]", v, 16, curve, need))
    costs(rows, sets, variants, max(budgets))


def costs(rows, sets, variants, last: int) -> None:
    """Per set and variant at the last budget: each seed's agreement / balanced accuracy, the largest
    complex of the grid, and the median build() and question CPU (the session's ask time / questions)."""
    print(f"\nat {last} questions: agreement/balanced accuracy per seed; largest complex; median CPU")
    for name in sets:
        for v in variants:
            mine = [r for r in rows if r["set"] == name and r["variant"] == v]
            end = sorted((r for r in mine if r["budget"] == last), key=lambda r: r["seed"])
            if not end or "ask_cpu_s" not in end[0]:
                continue
            scores = " ".join(f"{r['agreement']:.3f}/{r['balanced_accuracy']:.3f}" for r in end)
            timed = [r["build_cpu_s"] for r in end if r["build_cpu_s"] is not None]
            build = f"{np.median(timed):.2f} s" if timed else "-"
            ask = np.median([1000 * r["ask_cpu_s"] / r["asked"] for r in end])
            print(
                f"{name:<22} {v:<16} {scores}  max simplices {max(r['simplices'] for r in mine):>7}  "
                f"build {build}  question {ask:.0f} ms"
            )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sets", nargs="+", default=None, help="default: every bundled set of 4 to 6 drawings")
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    ap.add_argument("--budgets", type=int, nargs="+", default=list(BUDGETS))
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--font-dir", help="directory of the unpacked npm font packages (foreign_families.py's sets)")
    ap.add_argument("--rows", default="benchmarks/results/surrogate_variants.rows.jsonl")
    ap.add_argument("--tables", nargs="+", metavar="JSONL", help="print the tables of these rows files and stop")
    ap.add_argument("--svm-rows", metavar="JSONL", help="with --tables: bench_labelling rows with svm sessions")
    ap.add_argument("--sign", action="store_true", help="with --tables: the surrogate's sign's scores too")
    args = ap.parse_args()
    if args.tables:
        extra = ("sign_agreement", "sign_balanced_accuracy") if args.sign else ()
        return tables(args.tables, args.svm_rows, ("agreement", "balanced_accuracy") + extra)
    use_font_dir(args.font_dir)
    sets = args.sets or [m for m in sf.examples.names() if len(sf.examples.load(m).drawings) >= 4]
    path = Path(args.rows)
    path.parent.mkdir(parents=True, exist_ok=True)
    done = rows_done(path, "set", "variant", "seed")
    # seed by seed: a stopped run has every set and variant at the first seeds
    tasks = [
        (name, v, seed, sorted(args.budgets))
        for seed in args.seeds
        for name in sets
        for v in args.variants
        if (name, v, seed) not in done
    ]
    with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        for future in as_completed([pool.submit(session, t) for t in tasks]):
            got = future.result()
            append_rows(path, got)
            last = got[-1]
            print(
                f"{last['set']} {last['variant']} seed {last['seed']} ({last['session_cpu_s']:.0f} s CPU) at "
                f"{last['budget']}: {last['agreement']:.3f}/{last['balanced_accuracy']:.3f} sign "
                f"{last['sign_agreement']:.3f}/{last['sign_balanced_accuracy']:.3f}",
                flush=True,
            )


if __name__ == "__main__":
    main()
