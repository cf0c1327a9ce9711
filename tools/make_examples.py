"""Author the bundled example drawings (sfwidgets/examples/data/*.svg).

This is how the project drew its example sets: every drawing is built from a few
hand-picked pose parameters with plain geometry (arcs, tapered strokes, Fourier
coastlines), so the files are reproducible and the sets stay registered (one function
builds each curve, whatever the pose). Deterministic: no randomness, fixed parameters.

    .venv/bin/python tools/make_examples.py          # rewrite the SVG files
    .venv/bin/python tools/make_examples.py --check  # only verify the files are current
    .venv/bin/python tools/make_examples.py --measure  # illegal share and oracle time per set
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools"))

from example_geometry import arc, drawing, place, rotate, stroke_path, unit  # noqa: E402

from sfwidgets.geometry.drawing import Drawing  # noqa: E402

DATA = ROOT / "sfwidgets" / "examples" / "data"


# ---------------------------------------------------------------------- hands
SKIN = [("#f1c27d", "#a0522d"), ("#c68642", "#5c3317")]


def finger(base, heading, length, width, tip_width=None, n_side=4, n_tip=5) -> np.ndarray:
    """Outline of one finger: up the left side, round the tip, down the right side."""
    tip_width = width * 0.85 if tip_width is None else tip_width
    d = unit(heading)
    r = np.array([-d[1], d[0]])
    reach = length - tip_width / 2
    s = np.linspace(0.0, 1.0, n_side)
    half = (width + (tip_width - width) * s)[:, None] / 2
    axis = np.asarray(base) + (reach * s)[:, None] * d
    left = axis - half * r
    right = (axis + half * r)[::-1]
    phi = np.linspace(0, np.pi, n_tip + 2)[1:-1]
    tip = axis[-1] + (tip_width / 2) * (-np.cos(phi)[:, None] * r + np.sin(phi)[:, None] * d)
    return np.vstack([left, tip, right])


def hand_outline(spread=12.0, thumb=-55.0, lengths=(44, 50, 47, 37), bend=0.0) -> np.ndarray:
    """A right hand seen from the back, fingers up, wrist down (local units, ~110 tall).

    ``spread``: degrees between neighbouring fingers; ``thumb``: thumb heading;
    ``bend``: extra heading added to all fingers (a wave of the hand).
    """
    bases_x = (-19.0, -6.0, 7.0, 19.0)
    widths = (12.0, 12.5, 12.0, 10.0)
    parts = [np.array([[-18.0, 55.0], [-25.0, 33.0]])]
    parts.append(finger((-27.0, 8.0), thumb, 36.0, 16.0, n_side=4, n_tip=5))
    parts.append(np.array([[-28.0, -18.0]]))
    for i, (x, w, length) in enumerate(zip(bases_x, widths, lengths)):
        heading = bend + (i - 1.5) * spread
        parts.append(finger((x, -30.0), heading, length, w))
        if i < 3:
            parts.append(np.array([[(x + bases_x[i + 1]) / 2, -27.0]]))
    parts.append(np.array([[26.0, -8.0], [27.0, 22.0], [18.0, 55.0], [0.0, 58.0]]))
    return np.vstack(parts)


def make_hands() -> list[Drawing]:
    """Two hands side by side, then passing above/below each other, then reaching in: the
    blends between the last two drawings and the first two push the hands into each other."""
    poses = [
        # (left hand: angle, position, spread, thumb, bend), (right hand: ...)
        ((-8, (135, 170), 10, -60, 0), (8, (265, 170), 10, -60, 0)),
        ((30, (265, 85), 16, -50, -10), (-30, (135, 265), 6, -70, 5)),
        ((90, (110, 170), 4, -75, 8), (-90, (290, 170), 14, -45, -8)),
    ]
    drawings = []
    for pose in poses:
        curves, styles = [], []
        for side, (angle, at, spread, thumb, bend) in enumerate(pose):
            local = hand_outline(spread=spread, thumb=thumb, bend=bend)
            curves.append(place(local, angle, 1.0, at, mirror=(side == 0)))
            fill, stroke = SKIN[side]
            styles.append({"stroke": stroke, "fill": fill, "stroke-width": 2.0, "stroke-linejoin": "round"})
        drawings.append(drawing(curves, closed=[True, True], style=styles))
    return drawings


# ---------------------------------------------------------------------- islands
SAND = [("#e9d8a6", "#7a6a3a"), ("#cfe0a4", "#55702f"), ("#d9c8a0", "#6d5a3a")]


def coastline(center, radius, harmonics, phase=0.0, stretch=1.0, tilt=0.0, n=80) -> np.ndarray:
    """Closed Fourier curve: a circle (start moved by ``phase`` degrees) plus harmonics.

    ``harmonics`` are (k, relative amplitude, phase in degrees); ``stretch`` and ``tilt``
    make the base circle an ellipse at an angle.
    """
    t = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    z = np.exp(1j * (t + np.radians(phase)))
    z = z.real * stretch + 1j * z.imag
    for k, amp, ph in harmonics:
        z = z + amp * np.exp(1j * (k * t + np.radians(ph)))
    z = z * np.exp(1j * np.radians(tilt)) * radius + complex(*center)
    return np.column_stack([z.real, z.imag])


ISLAND_COASTS = [
    [
        (-2, 0.07, 20),
        (3, 0.042, 50),
        (5, 0.021, 10),
        (-4, 0.028, 70),
        (8, 0.0084, 0),
        (11, 0.005, 30),
        (-9, 0.0042, 80),
        (14, 0.0028, 20),
        (17, 0.0021, 50),
    ],
    [
        (2, 0.06, 0),
        (-3, 0.07, 90),
        (6, 0.02, 40),
        (9, 0.01, 10),
        (-7, 0.01, 30),
        (13, 0.006, 70),
        (11, 0.008, 0),
        (-15, 0.004, 50),
        (19, 0.003, 10),
    ],
    [(-2, 0.12, 40), (4, 0.05, 0), (7, 0.015, 60), (-6, 0.012, 10), (10, 0.006, 45), (13, 0.006, 20), (-11, 0.005, 0)],
]


def make_islands() -> list[Drawing]:
    """Three islands; B and C trade places (they collide on the way), and island A's coastline
    starts at a different point in every drawing, so around the middle of the simplex its
    circle part cancels out and the wiggles fold the coast over itself."""
    poses = [
        # per island: (center, radius, phase, stretch, tilt)
        [((120, 150), 70, 0, 1.0, 0), ((290, 95), 40, 0, 1.5, 20), ((355, 250), 25, 0, 1.0, 0)],
        [((140, 160), 70, 130, 1.0, 0), ((280, 220), 40, 0, 1.5, -30), ((240, 105), 25, 0, 1.0, 0)],
        [((160, 140), 65, 250, 1.0, 0), ((295, 135), 40, 0, 1.5, 80), ((345, 270), 25, 0, 1.0, 0)],
    ]
    drawings = []
    for pose in poses:
        curves = [coastline(c, r, h, ph, st, tl) for (c, r, ph, st, tl), h in zip(pose, ISLAND_COASTS)]
        styles = [{"stroke": s, "fill": f, "stroke-width": 1.5, "stroke-linejoin": "round"} for f, s in SAND]
        drawings.append(drawing(curves, closed=[True] * 3, style=styles))
    return drawings


# ---------------------------------------------------------------------- palm
def trunk_outline(base, top, lean, width=(30.0, 14.0), n_side=16) -> np.ndarray:
    """Tapered, gently bent trunk with ring bumps; closed, base at ``base``, top at ``top``."""
    base, top = np.asarray(base, float), np.asarray(top, float)
    s = np.linspace(0.0, 1.0, n_side)
    axis = base + s[:, None] * (top - base)
    axis[:, 0] += lean * np.sin(np.pi * s)
    half = (width[0] + (width[1] - width[0]) * s) / 2 + 1.8 * (np.arange(n_side) % 2)
    left = axis - half[:, None] * np.array([1.0, 0.0])
    right = axis + half[:, None] * np.array([1.0, 0.0])
    return np.vstack([left, right[::-1]])


def frond(crown, heading0, heading1, length, curl=0.0, n=32, leaf=9.0) -> np.ndarray:
    """A frond: a drooping spine (heading0 -> heading1) that may curl at the end, drawn
    as a zigzag of leaflets that narrows to nothing at the tip."""
    n_main, n_tip = n - 10, 9
    spine = stroke_path(
        np.asarray(crown, float) + 5.0 * unit(heading0),
        [heading0, heading1, heading1 + curl],
        [0.7 * length, 0.3 * length],
        [n_main, n_tip],
    )
    tangent = np.gradient(spine, axis=0)
    normal = np.column_stack([-tangent[:, 1], tangent[:, 0]])
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    s = np.linspace(0.0, 1.0, len(spine))
    width = leaf * np.clip(np.sin(np.pi * np.minimum(s / 0.7, 1.0)), 0.0, None) * (s < 0.7)
    sign = np.where(np.arange(len(spine)) % 2 == 0, 1.0, -1.0)
    return spine + (sign * width)[:, None] * normal


def make_palm() -> list[Drawing]:
    """A palm in four winds. Frond 5 curls clockwise, anticlockwise, not at all and a little:
    blends of opposite curls scribble over themselves. Frond 3 flops to the right of frond 4
    in the last drawing, so blends towards it make the two cross."""
    # per drawing: trunk lean, crown offset, then per frond (heading0, heading1, length, curl)
    poses = [
        (
            8,
            (0, 0),
            [(-100, -160, 120, 0), (-45, -115, 115, 0), (5, 50, 105, 0), (55, 120, 115, 0), (100, 150, 125, 320)],
        ),
        (
            -10,
            (-15, 5),
            [(-110, -150, 110, 0), (-60, -125, 120, 0), (-10, -60, 105, 0), (50, 100, 125, 0), (95, 140, 130, -320)],
        ),
        (
            15,
            (20, 0),
            [(-95, -140, 125, 0), (-35, -90, 110, 0), (20, 80, 110, 0), (70, 130, 115, 0), (110, 175, 120, 0)],
        ),
        (
            0,
            (5, -10),
            [(-120, -175, 115, 0), (-70, -100, 125, 0), (60, 125, 115, 0), (25, 60, 110, 0), (90, 130, 135, 150)],
        ),
    ]
    drawings = []
    for lean, (dx, dy), fronds in poses:
        top = np.array([200.0 + dx, 140.0 + dy])
        curves = [trunk_outline((200, 300), top, lean)]
        styles = [{"stroke": "#5a3a1a", "fill": "#9c6b3c", "stroke-width": 1.5, "stroke-linejoin": "round"}]
        for h0, h1, length, curl in fronds:
            curves.append(frond(top, h0, h1, length, curl))
            styles.append(
                {
                    "stroke": "#2e7d32",
                    "fill": "none",
                    "stroke-width": 2.5,
                    "stroke-linejoin": "round",
                    "stroke-linecap": "round",
                }
            )
        for a in (-150, 180, 150):
            curves.append(arc(top + 13.0 * unit(a), 6.5, 0, 360, 12, endpoint=False))
            styles.append({"stroke": "#3b2410", "fill": "#6b4423", "stroke-width": 1.0})
        closed = [True] + [False] * len(fronds) + [True] * 3
        drawings.append(drawing(curves, closed=closed, style=styles))
    return drawings


# ---------------------------------------------------------------------- flowers
PETAL_COLOURS = ["#f48fb1", "#f06292", "#f8bbd0", "#ec407a", "#f48fb1", "#f06292"]


def petal(center, heading, gap, length, width, tilt=0.0, bend=0.0, lean=0.0, n_side=10) -> np.ndarray:
    """Closed petal from its base (``gap`` out from ``center`` at ``heading``) to a pointed tip.

    ``tilt``: the petal points ``tilt`` degrees off the radial direction (a pinwheel);
    ``bend``: total turn of its axis (a swirl); ``lean``: moves the widest part
    towards the tip (positive) or the base (negative).
    """
    u = np.linspace(0.0, 1.0, n_side)
    half = 0.5 * width * np.sin(np.pi * u ** (1.0 + lean)) ** 0.8
    axis = stroke_path(
        np.asarray(center, float) + gap * unit(heading), [heading + tilt, heading + tilt + bend], [length], [n_side - 1]
    )
    tangent = np.gradient(axis, axis=0)
    normal = np.column_stack([-tangent[:, 1], tangent[:, 0]])
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    upper = axis + half[:, None] * normal
    lower = (axis - half[:, None] * normal)[-2:0:-1]
    return np.vstack([upper, lower])


def flower_centre(center, radius, n=24) -> np.ndarray:
    t = np.linspace(0.0, 360.0, n, endpoint=False)
    r = radius * (1.0 + 0.04 * np.cos(np.radians(5 * t)))
    return np.asarray(center, float) + r[:, None] * unit(t)


def make_flowers() -> list[Drawing]:
    """Narrow, wide, pinwheel and offset flowers. The last one's petals sit one place further
    round (petal i about where the others have petal i+1): blending towards it turns the petals
    along straight chords, which pulls them in onto the centre."""
    # per drawing: centre radius, first petal heading, gap, length, width, tilt, bend, lean,
    # stem sway
    poses = [
        (22, 0, 31, 70, 26, 0, 0, 0.0, 0),
        (20, 10, 30, 58, 42, 0, 0, -0.4, 12),
        (22, -10, 30, 82, 22, 55, 10, 0.2, -10),
        (26, 80, 28, 64, 30, -25, -10, -0.2, 5),
    ]
    drawings = []
    for rc, h0, gap, length, width, tilt, bend, lean, sway in poses:
        c = np.array([200.0, 150.0])
        stem = stroke_path(c + (0, rc + 2), [180 + sway, 180 - sway], [150], [20])
        curves = [stem]
        styles = [{"stroke": "#2e7d32", "fill": "none", "stroke-width": 4.0, "stroke-linecap": "round"}]
        for i in range(6):
            curves.append(petal(c, h0 + 60 * i, gap, length, width, tilt, bend, lean))
            styles.append(
                {"stroke": "#ad1457", "fill": PETAL_COLOURS[i], "stroke-width": 1.5, "stroke-linejoin": "round"}
            )
        curves.append(flower_centre(c, rc))
        styles.append({"stroke": "#e65100", "fill": "#ffca28", "stroke-width": 1.5})
        drawings.append(drawing(curves, closed=[False] + [True] * 7, style=styles))
    return drawings


# ---------------------------------------------------------------------- figure
def torso_outline(center, width=58.0, height=88.0, lean=0.0, n=28) -> np.ndarray:
    """Closed, slightly pear-shaped torso (wider at the hips), rotated by ``lean`` degrees."""
    t = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    x = 0.5 * width * np.sin(t) * (1.0 - 0.12 * np.cos(t))
    y = -0.5 * height * np.cos(t)
    pts = np.column_stack([x, y])
    return rotate(pts, lean) + np.asarray(center, float)


def limb(start, headings, lengths, n_per) -> np.ndarray:
    """An arm or a leg: bones along ``headings`` (degrees clockwise from up), bent at joints."""
    pts = [np.asarray(start, float)]
    for (h0, h1), length, n in zip(headings, lengths, n_per):
        seg = stroke_path(pts[-1], [h0, h1], [length], [n])
        pts.extend(seg[1:])
    return np.array(pts)


# per drawing: lean, head offset, then per limb the (upper, lower, end) headings of the
# screen-left limb and of the screen-right limb; hands and feet are the short last bone.
FIGURE_POSES = [
    dict(
        lean=0,
        head=(0, 0),  # standing, arms hanging
        arms=((203, 190, 185), (157, 170, 175)),
        legs=((185, 180, 270), (175, 180, 90)),
    ),
    dict(
        lean=-4,
        head=(-3, -2),  # cheering, legs apart
        arms=((320, 20, 60), (40, 340, 300)),
        legs=((210, 195, 250), (150, 165, 110)),
    ),
    dict(
        lean=6,
        head=(6, 2),  # hand on hip, reaching over, kicking out
        arms=((230, 145, 110), (20, 320, 270)),
        legs=((250, 205, 275), (178, 180, 90)),
    ),
    dict(
        lean=-6,
        head=(-6, 2),  # reaching over, pointing, squatting
        arms=((340, 40, 100), (90, 95, 100)),
        legs=((220, 130, 95), (140, 215, 268)),
    ),
]


# two more poses for the 5- and 6-drawing figures (figure5 = the four above + the first,
# figure6 = all six): each kicks a leg out sideways and reaches over its head the other way
# from the existing poses, so blends wind those arms through the head.
FIGURE_MORE_POSES = [
    dict(
        lean=-8,
        head=(-4, 1),  # screen-left arm held out low, screen-right arm over the head, right leg kicked out
        arms=((220, 210, 200), (12, 305, 250)),
        legs=((195, 185, 270), (95, 70, 40)),
    ),
    dict(
        lean=8,
        head=(4, 1),  # screen-left arm over the head, screen-right arm held out low, left leg kicked out
        arms=((345, 50, 110), (140, 150, 160)),
        legs=((265, 290, 320), (165, 175, 90)),
    ),
]


def make_figure(poses=None) -> list[Drawing]:
    """Four poses (or ``poses``); two reach over the head to the other side, so blends with the
    hanging and cheering poses sweep those arms through the head or the torso."""
    poses = FIGURE_POSES if poses is None else poses
    drawings = []
    c = np.array([200.0, 170.0])
    for pose in poses:
        torso = torso_outline(c, lean=pose["lean"])
        head = arc(c + np.array([0.0, -72.0]) + pose["head"], 22.0, 0, 360, 24, endpoint=False)
        shoulders = [rotate(c + (-22, -30.0), pose["lean"], c), rotate(c + (22, -30.0), pose["lean"], c)]
        hips = [rotate(c + (-14.0, 48.0), pose["lean"], c), rotate(c + (14.0, 48.0), pose["lean"], c)]
        curves = [torso, head]
        for start, (h1, h2, h3) in zip(shoulders, pose["arms"]):
            curves.append(limb(start, [(h1, h1), (h2, h2), (h2, h3)], [46.0, 42.0, 12.0], [9, 9, 4]))
        for start, (h1, h2, h3) in zip(hips, pose["legs"]):
            curves.append(limb(start, [(h1, h1), (h2, h2), (h3, h3)], [48.0, 46.0, 16.0], [9, 9, 4]))
        styles = [
            {"stroke": "#1565c0", "fill": "#64b5f6", "stroke-width": 2.0},
            {"stroke": "#8d5524", "fill": "#ffdbac", "stroke-width": 2.0},
        ]
        styles += [
            {
                "stroke": "#8d5524",
                "fill": "none",
                "stroke-width": 5.0,
                "stroke-linecap": "round",
                "stroke-linejoin": "round",
            }
        ] * 2
        styles += [
            {
                "stroke": "#37474f",
                "fill": "none",
                "stroke-width": 6.0,
                "stroke-linecap": "round",
                "stroke-linejoin": "round",
            }
        ] * 2
        drawings.append(drawing(curves, closed=[True, True, False, False, False, False], style=styles))
    return drawings


SETS = {
    "hands": make_hands,
    "islands": make_islands,
    "palm": make_palm,
    "flowers": make_flowers,
    "figure": make_figure,
    "figure5": lambda: make_figure(FIGURE_POSES + FIGURE_MORE_POSES[:1]),
    "figure6": lambda: make_figure(FIGURE_POSES + FIGURE_MORE_POSES),
}


def build_all() -> dict[str, list[Drawing]]:
    return {name: fn() for name, fn in SETS.items()}


def measure(n: int = 4000, seed: int = 0) -> None:
    """Print, per bundled set, the illegal share of n Dirichlet(1) blends and the oracle time."""
    import time

    from sfwidgets import examples
    from sfwidgets.geometry.simplex import uniform_simplex_weights

    for name in examples.names():
        ex = examples.load(name)
        points = ex.blend(uniform_simplex_weights(n, len(ex.drawings), np.random.default_rng(seed)))
        start = time.perf_counter()
        legal = ex.oracle_batch(points)
        seconds = time.perf_counter() - start
        print(
            f"{name:22s} {len(ex.drawings)} drawings {ex.drawings[0].n_points:4d} points  "
            f"illegal {1.0 - legal.mean():.3f}  oracle_batch({n}) {seconds:.2f} s"
        )


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="verify the files instead of writing them")
    parser.add_argument("--measure", action="store_true", help="measure the bundled sets, write nothing")
    args = parser.parse_args(argv)
    if args.measure:
        measure()
        return 0
    DATA.mkdir(parents=True, exist_ok=True)
    stale = []
    for name, drawings in build_all().items():
        for i, d in enumerate(drawings):
            path = DATA / f"{name}_{i + 1}.svg"
            text = d.to_svg(title=f"{name} {i + 1}")
            if args.check:
                if not path.is_file() or path.read_text(encoding="utf-8") != text:
                    stale.append(path.name)
            else:
                d.save_svg(path, title=f"{name} {i + 1}")
    if stale:
        print("out of date:", ", ".join(stale))
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
