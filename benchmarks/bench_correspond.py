"""How well ``sf.correspond`` recovers a known correspondence, and how fast.

Every bundled example set and glyph masters from variable fonts (the packaged Roboto Flex and,
when given with ``--font``, other fonts) are registered: their correspondence is known (the
artist's, the type designer's). Each drawing is scrambled (curve order shuffled, some curves
reversed, closed curves started elsewhere, most curves resampled to other point counts at
uneven spacing, the drawing moved, scaled by 0.5-2 and turned by up to 30 degrees) and
``correspond`` runs on the scrambled drawings. Printed per set (several scrambles each):

- right: share of (drawing, curve) pairs matched to the right curve in the right direction;
- err med / p95: for each output point, the distance along the true partner curve between
  where it is and where the original registration puts it, as a fraction of curve length;
- arc med / p95: the same for plain arc-length registration (``sf.register``) of the scrambled
  drawings with their curves put back in the right order and direction by hand: what the
  dense matching adds;
- legal (ours / truth): share of 50 % blends of every pair of drawings that the set's oracle
  calls legal, with our registration and with the original;
- time: seconds per ``correspond`` call (median).

With ``--confidence``, every (drawing, curve) pair other than the reference's is also judged
right or wrong (curve and direction) and the confidence is measured as a detector of wrong
matches, per group of sets: the share of right pairs flagged low (false alarms), of wrong pairs
flagged (caught), of right pairs whose error p95 is above 4 % flagged, and the ROC AUC of
(1 - confidence) for wrongness (1: every wrong pair is less confident than every right one).

    PYTHONHASHSEED=0 nice -n 10 .venv/bin/python benchmarks/bench_correspond.py
    ... benchmarks/bench_correspond.py --font /tmp/inter.woff2 --seeds 3
    ... benchmarks/bench_correspond.py --only roboto --split-edges 6   # every edge cut in 6 first
    ... benchmarks/bench_correspond.py --confidence --no-speed           # confidence as a detector
"""

from __future__ import annotations

import argparse
import dataclasses
import time
from itertools import combinations
from pathlib import Path

import numpy as np

import sfwidgets as sf
from sfwidgets.examples import glyph_rule
from sfwidgets.fonts.sources import open_font
from sfwidgets.fonts.substitution import axes_of
from sfwidgets.geometry.correspondence.result import LOW_CONFIDENCE
from sfwidgets.geometry.correspondence.truth import index_to_fraction, input_index, score, scramble

ROBOTO = Path(sf.__file__).parent / "data" / "fonts" / "RobotoFlex-latin-full.woff2"
ROBOTO_LOCATIONS = [{"wght": 100}, {"wght": 400}, {"wght": 1000}, {"wght": 400, "wdth": 25}]
ROBOTO_GLYPHS = ["a", "e", "g", "R", "S", "B", "8", "&", "@", "k"]
OTHER_GLYPHS = ["a", "e", "g", "R", "S", "B", "8", "&", "k", "Q"]


def weight_locations(font):
    """The font's lightest, regular (400, or its default) and heaviest weights."""
    lo, default, hi = axes_of(open_font(font))["wght"]
    return [{"wght": lo}, {"wght": 400.0 if lo <= 400 <= hi else default}, {"wght": hi}]


def flip_y(drawings):
    return [d.with_points(d.points * np.array([1.0, -1.0])) for d in drawings]


def split_edges(drawing, parts):
    """Every edge of every curve cut into ``parts`` equal pieces: the same outline, flattened by a tool
    that also samples straight lines. Done alike in every master, so their correspondence is kept."""
    curves = []
    for c, closed in zip(drawing.curves, drawing.closed):
        ahead = np.roll(c, -1, axis=0) if closed else c[1:]
        base = c if closed else c[:-1]
        t = (np.arange(parts) / parts)[None, :, None]
        pts = (base[:, None] + t * (ahead - base)[:, None]).reshape(-1, 2)
        curves.append(pts if closed else np.vstack([pts, c[-1:]]))
    return sf.Drawing(curves, closed=drawing.closed, style=drawing.style)


def glyph_set(font, glyph, locations, parts=1):
    masters = sf.fonts.glyph_masters(font, glyph, locations)
    if parts > 1:
        masters = [split_edges(m, parts) for m in masters]
    return flip_y(masters), glyph_rule(masters[0])


def legal_share(drawings, rule) -> float:
    """Share of 50 % blends of every pair that ``rule`` calls legal."""
    r = dataclasses.replace(rule, counts=tuple(drawings[0].counts), closed=tuple(drawings[0].closed))
    verdicts = [r.check(a.with_points(0.5 * (a.points + b.points))) for a, b in combinations(drawings, 2)]
    return float(np.mean(verdicts))


def in_original_frame(c, scr, original_curve):
    """Our registered drawings, curves in the original order, in the original coordinates."""
    n = len(scr[0].original.curves)
    if sorted(original_curve) != list(range(n)):
        return None
    place = np.argsort(original_curve)
    out = []
    for k, s in enumerate(scr):
        d = c.drawings[k]
        curves = [s.to_original(d.curves[j]) for j in place]
        out.append(sf.Drawing(curves, closed=[d.closed[j] for j in place]))
    return out


def arc_length_errors(scr) -> np.ndarray:
    """Errors of sf.register on the scrambled drawings put back in order and direction (the truth's arrangement)."""
    arranged = []
    for s in scr:
        inv = np.argsort(s.order)
        curves = []
        for o in range(len(inv)):
            b = inv[o]
            pts, idx = s.drawing.curves[b], s.index[b]
            if s.flipped[b]:
                pts, idx = pts[::-1], idx[::-1]
            curves.append((pts, idx))
        arranged.append(curves)
    errors = []
    for o in range(len(scr[0].original.curves)):
        closed = scr[0].original.closed[o]
        ds = [sf.Drawing([arranged[k][o][0]], closed=[closed]) for k in range(len(scr))]
        # start closed curves at the truth's start (the first vertex nearest original index 0)
        if closed:
            for k in range(len(ds)):
                idx = arranged[k][o][1]
                r = int(np.argmin(np.minimum(idx, len(scr[k].original.curves[o]) - idx)))
                ds[k] = sf.Drawing([np.roll(ds[k].curves[0], -r, axis=0)], closed=[True])
                arranged[k][o] = (ds[k].curves[0], np.roll(idx, -r))
        reg = sf.register(ds, align_closed=False)
        size = len(scr[0].original.curves[o])

        s0 = input_index(reg[0].curves[0], arranged[0][o][0], closed, arranged[0][o][1], size)
        for k in range(1, len(ds)):
            sk = input_index(reg[k].curves[0], arranged[k][o][0], closed, arranged[k][o][1], size)
            orig = scr[k].original.curves[o]
            e = np.abs(index_to_fraction(orig, closed, sk) - index_to_fraction(orig, closed, s0))
            errors.append(np.minimum(e, 1 - e) if closed else e)
    return np.concatenate(errors)


BAD_P95 = 0.04  # a right pair whose error p95 is above this is worth a look too


def pair_records(name, c, sc, scramble_id=0):
    """One record per (drawing, curve) pair other than the reference's: right?, error p95, confidence, evidence."""
    ev = c.evidence
    return [
        {
            "set": name,
            "case": (name, scramble_id, p.curve),  # one output curve of one scramble
            "curve_confidence": float(c.confidence[p.curve]),
            "right": p.right,
            "p95": float(np.percentile(p.errors, 95)) if p.right else np.nan,
            "confidence": float(c.confidence_by_drawing[p.drawing, p.curve]),
            "margin": float(ev.margin[p.drawing, p.curve]),
            "assignment_cost": float(ev.assignment_cost[p.drawing, p.curve]),
            "dense_cost": float(ev.dense_cost[p.drawing, p.curve]),
            "regret": float(ev.regret[p.drawing, p.curve]),
            "cycle_agreement": float(ev.cycle_agreement[p.drawing, p.curve]),
            "drawings": len(c.drawings),
        }
        for p in sc.pairs
    ]


def auc(scores_pos, scores_neg) -> float:
    """ROC AUC: the chance that a positive scores above a negative (ties count half); nan without both."""
    pos, neg = np.asarray(scores_pos, float), np.asarray(scores_neg, float)
    if not len(pos) or not len(neg):
        return np.nan
    above = (pos[:, None] > neg[None, :]).mean()
    ties = (pos[:, None] == neg[None, :]).mean()
    return float(above + 0.5 * ties)


def confidence_row(label, records) -> None:
    """The confidence as a detector of wrong (and of imprecise right) pairs, as one table row."""
    conf = np.array([r["confidence"] for r in records])
    right = np.array([r["right"] for r in records])
    p95 = np.array([r["p95"] for r in records])
    low = conf < LOW_CONFIDENCE
    off = right & (p95 > BAD_P95)
    fine = right & ~off

    def share(mask):
        return f"{100 * low[mask].mean():.1f} % of {mask.sum()}" if mask.any() else "- of 0"

    curves = {}  # per output curve: flagged (its least confident drawing's), and right in every drawing
    for r in records:
        flagged, all_right = curves.get(r["case"], (r["curve_confidence"] < LOW_CONFIDENCE, True))
        curves[r["case"]] = (flagged, all_right and r["right"])
    cf = np.array(list(curves.values()), dtype=bool).reshape(-1, 2)
    print(
        f"| {label} | {len(conf)} | {100 * low.mean():.1f} % | {share(right)} | {share(~right)} | {share(off)} | "
        f"{share(fine)} | {auc(1 - conf[~right], 1 - conf[right]):.3f} | {auc(1 - conf[off], 1 - conf[fine]):.3f} | "
        f"{100 * cf[:, 0].mean():.1f} % of {len(cf)} | {100 * cf[cf[:, 1], 0].mean():.1f} % |",
        flush=True,
    )


CONFIDENCE_HEADER = (
    "| sets | pairs | flagged | right flagged (false alarms) | wrong flagged (caught) | right, p95 > 4 %, flagged | "
    "right, p95 <= 4 %, flagged | AUC wrong | AUC p95 > 4 % among right | curves flagged | curves right everywhere, "
    "flagged |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
)


def run_set(name, drawings, rule, seeds, first_seed=1000):
    right = total = 0
    errs, arc_errs, legal, times, records = [], [], [], [], []
    truth_legal = legal_share(drawings, rule)
    for seed in range(seeds):
        rng = np.random.default_rng(first_seed + seed)
        scr = [scramble(d, rng) for d in drawings]
        t0 = time.perf_counter()
        c = sf.correspond([s.drawing for s in scr])
        times.append(time.perf_counter() - t0)
        sc = score(c, scr)
        records += pair_records(name, c, sc, seed)
        right += sc.right
        total += sc.total
        errs.append(sc.errors)
        arc_errs.append(arc_length_errors(scr))
        back = in_original_frame(c, scr, sc.original_curve)
        legal.append(legal_share(back, rule) if back is not None else np.nan)
    e, a = np.concatenate(errs), np.concatenate(arc_errs)
    row = {
        "set": name,
        "drawings": len(drawings),
        "curves": len(drawings[0].curves),
        "right": right / total,
        "med": np.median(e) if len(e) else np.nan,
        "p95": np.percentile(e, 95) if len(e) else np.nan,
        "arc_med": np.median(a),
        "arc_p95": np.percentile(a, 95),
        "legal": np.nanmean(legal),
        "truth_legal": truth_legal,
        "time": float(np.median(times)),
        "pairs": records,
    }
    print(
        f"| {name} | {row['drawings']} x {row['curves']} | {100 * row['right']:.1f} % | "
        f"{100 * row['med']:.2f} / {100 * row['p95']:.2f} % | "
        f"{100 * row['arc_med']:.2f} / {100 * row['arc_p95']:.2f} % | "
        f"{100 * row['legal']:.0f} / {100 * row['truth_legal']:.0f} % | {row['time']:.2f} s |",
        flush=True,
    )
    return row


def summary(label, rows):
    right = np.mean([r["right"] for r in rows])
    worst = min(rows, key=lambda r: r["right"])
    med = np.median([r["med"] for r in rows])
    p95 = np.median([r["p95"] for r in rows])
    print(
        f"| **{label}** (mean right, median of set medians / p95s) | | {100 * right:.1f} % "
        f"(worst {worst['set']} {100 * worst['right']:.0f} %) | {100 * med:.2f} / {100 * p95:.2f} % | | | |"
    )


def speed_line(seed: int = 7):
    """6 drawings of about 50 curves and 1,300-1,400 points each (8,000 in all): glyph outlines of a line of text,
    scrambled (every curve resampled)."""
    text = "Simplicial families of drawings BBQ"
    locations = [
        {"wght": w, "wdth": wd} for w, wd in [(100, 100), (400, 100), (1000, 100), (400, 25), (700, 151), (250, 60)]
    ]
    per_glyph = []
    x = 0.0
    for ch in text.replace(" ", ""):
        ms = sf.fonts.glyph_masters(ROBOTO, ch, locations, samples_per_segment=3)
        per_glyph.append([[c + np.array([x, 0.0]) for c in m.curves] for m in ms])
        x += 700.0
    drawings = [sf.Drawing([c for g in per_glyph for c in g[k]], closed=True) for k in range(len(locations))]
    rng = np.random.default_rng(seed)
    return drawings, [scramble(d, rng, resample=1.0, counts=(0.8, 1.2)) for d in drawings]


def speed(repeats: int = 3):
    """Time ``correspond`` on :func:`speed_line`; returns its pair records."""
    drawings, scr = speed_line()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        c = sf.correspond([s.drawing for s in scr])
        times.append(time.perf_counter() - t0)
    sc = score(c, scr)
    n_pts = [s.drawing.n_points for s in scr]
    print(
        f"\nspeed: {len(drawings)} drawings x {len(drawings[0].curves)} curves, "
        f"{min(n_pts)}-{max(n_pts)} points each ({sum(n_pts)} in all): "
        f"correspond {min(times):.2f} s (best of {repeats}), {100 * sc.right / sc.total:.1f} % right"
    )
    return pair_records("speed line", c, sc, 7)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seeds", type=int, default=3, help="scrambles per set")
    parser.add_argument("--first-seed", type=int, default=1000, help="seed of the first scramble (then +1, +2, ...)")
    parser.add_argument("--font", action="append", default=[], help="another variable font (woff2/ttf) to measure")
    parser.add_argument("--no-speed", action="store_true")
    parser.add_argument("--only", default=None, help="bundled, roboto or other")
    parser.add_argument(
        "--split-edges",
        type=int,
        default=1,
        help="cut every edge of every curve into this many pieces before scrambling (a font's straight "
        "edges are one segment: resampling a 4-point leg at 2-6 random points cuts its corners off)",
    )
    parser.add_argument(
        "--confidence",
        action="store_true",
        help="also measure the confidence as a detector of wrong matches (a table per group of sets at the end)",
    )
    args = parser.parse_args()
    groups = {}
    header = (
        "| set | drawings x curves | right | err med / p95 | arc-length med / p95 | legal blends ours / truth | time |"
    )
    print(header)
    print("| --- | --- | --- | --- | --- | --- | --- |")
    if args.only in (None, "bundled"):
        rows = []
        for name in sf.examples.names():
            ex = sf.examples.load(name)
            drawings = [split_edges(d, args.split_edges) for d in ex.drawings] if args.split_edges > 1 else ex.drawings
            rows.append(run_set(name, drawings, ex.rule, args.seeds, args.first_seed))
        summary("bundled sets", rows)
        groups["bundled sets"] = rows
    if args.only in (None, "roboto"):
        rows = []
        for g in ROBOTO_GLYPHS:
            drawings, rule = glyph_set(ROBOTO, g, ROBOTO_LOCATIONS, args.split_edges)
            rows.append(run_set(f"Roboto Flex {g}", drawings, rule, args.seeds, args.first_seed))
        summary("Roboto Flex glyphs", rows)
        groups["Roboto Flex glyphs"] = rows
    if args.only in (None, "other"):
        for font in args.font:
            rows = []
            for g in OTHER_GLYPHS:
                drawings, rule = glyph_set(font, g, weight_locations(font), args.split_edges)
                rows.append(run_set(f"{Path(font).stem} {g}", drawings, rule, args.seeds, args.first_seed))
            summary(f"{Path(font).stem} glyphs", rows)
            groups[f"{Path(font).stem} glyphs"] = rows
    line = [] if args.no_speed else speed()
    if args.confidence:
        print(f"\nconfidence below {LOW_CONFIDENCE} = flagged; {args.seeds} scrambles per set\n")
        print(CONFIDENCE_HEADER)
        everything = []
        for label, rows in groups.items():
            records = [p for r in rows for p in r["pairs"]]
            everything += records
            confidence_row(label, records)
        if line:  # the timed scramble (seed 7) and two more
            confidence_row("speed line, seed 7", line)
            everything += line
            for seed in (8, 9):
                _, scr = speed_line(seed)
                c = sf.correspond([s.drawing for s in scr])
                records = pair_records("speed line", c, score(c, scr), seed)
                confidence_row(f"speed line, seed {seed}", records)
                everything += records
        confidence_row("all", everything)


if __name__ == "__main__":
    main()
