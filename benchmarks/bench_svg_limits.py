"""Time and peak memory of read_svg on hostile SVG files (docs/reliability.md, "SVG work bounds").

Each input is written to a temporary file and read in a fresh process under a CPU-time and an
address-space limit (so the unbounded cases end as "CPU limit" or MemoryError instead of taking
hours or gigabytes); the table gives the outcome, wall time of read_svg and the child's peak RSS.

    .venv/bin/python benchmarks/bench_svg_limits.py                 # this checkout
    .venv/bin/python benchmarks/bench_svg_limits.py --code /path    # another checkout (before/after)
    .venv/bin/python benchmarks/bench_svg_limits.py --only css_no_braces use_without_hash
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

NS = 'xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink"'
P = '<path d="M0 0 L1 1"/>'


def svg(body: str, attrs: str = "") -> str:
    return f"<svg {NS} {attrs}>{body}</svg>"


def _doubling(href: str, ids: str, n: int = 18) -> str:
    chain = f'<g id="{ids}0">{P}</g>' + "".join(
        f'<g id="{ids}{k}"><use href="{href}{k - 1}"/><use href="{href}{k - 1}"/></g>' for k in range(1, n)
    )
    return svg("<defs>" + chain + f'</defs><use href="{href}{n - 1}"/>')


INPUTS = {
    "use_without_hash": lambda: _doubling("xa", "a"),  # issue #20 item 10 (2**17 instances)
    "use_space_hash": lambda: _doubling(" #a", "#a"),
    "empty_groups_12.5M": lambda: svg(P + "<g/>" * 12_500_000),  # item 11
    "defs_rects_48MB": lambda: svg(P + "<defs>" + '<rect width="1" height="1"/>' * 1_700_000 + "</defs>"),
    "use_of_1000pt_path_x1000": lambda: svg(
        '<defs><path id="p" d="M0 0 '
        + " ".join(f"L{i} {i % 3}" for i in range(1000))
        + '"/></defs>'
        + '<use href="#p"/>' * 1000
    ),
    "inherited_attrs_1000x5000": lambda: svg(
        "<g " + " ".join(f'data-a{i}="1"' for i in range(1000)) + ">" + P * 5000 + "</g>"
    ),
    "inherited_transform_1000x2000": lambda: svg('<g transform="' + "translate(1) " * 1000 + '">' + P * 2000 + "</g>"),
    "css_star_110kB_x2000": lambda: svg("<style>* {" + "stroke:red;" * 10_000 + "}</style>" + P * 2000),
    "image_data_1MB_x1000": lambda: svg(
        '<defs><image id="i" width="1" height="1" href="data:image/png;base64,'
        + "QUFB" * 250_000
        + '"/></defs>'
        + '<use href="#i"/>' * 1000
        + P
    ),
    "css_no_braces_40kB": lambda: svg(P + "<style>" + "a" * 40_000 + "</style>"),
    "css_no_braces_400kB": lambda: svg(P + "<style>" + "a" * 400_000 + "</style>"),
    "css_open_comments_400kB": lambda: svg(P + "<style>" + "/*" * 200_000 + "</style>"),
    "css_repeated_rule_400k": lambda: svg(P + "<style>" + "a{fill:red}" * 400_000 + "</style>"),
    "clip_path_open_url_160kB": lambda: svg(f'<path clip-path="{"url(" * 40_000}" d="M0 0 L1 1"/>'),
    "transform_open_200kB": lambda: svg(f'<path transform="{"translate(" * 20_000}" d="M0 0 L1 1"/>'),
    "elements_at_the_bound_99k": lambda: svg(P * 99_000),
}

CHILD = r"""
import json, resource, sys, time, warnings
lim = int(sys.argv[3]) * 2**20
resource.setrlimit(resource.RLIMIT_AS, (lim, lim))
resource.setrlimit(resource.RLIMIT_CPU, (int(sys.argv[2]), int(sys.argv[2])))
from sfwidgets.geometry.svg_read import read_svg
warnings.simplefilter("ignore")
t0 = time.perf_counter()
try:
    d = read_svg(sys.argv[1])
    out = f"Drawing, {d.n_points} points"
except MemoryError:
    out = "MemoryError"
except Exception as e:
    out = f"{type(e).__name__}: {str(e).split(': ', 2)[-1][:90]}"
hwm = [line for line in open("/proc/self/status") if line.startswith("VmHWM:")]  # ru_maxrss keeps the parent's
use = resource.getrusage(resource.RUSAGE_SELF)
print(json.dumps([out, time.perf_counter() - t0, int(hwm[0].split()[1]) / 1024, use.ru_utime + use.ru_stime]))
"""


def run(path: Path, code: str, cpu: int, mem: int):
    env = dict(os.environ, PYTHONPATH=code, PYTHONHASHSEED="0")
    # cwd: `python -c` puts the working folder first on sys.path, before PYTHONPATH
    try:
        proc = subprocess.run(
            [sys.executable, "-c", CHILD, str(path), str(cpu), str(mem)],
            env=env,
            cwd=path.parent,
            capture_output=True,
            text=True,
            timeout=cpu * 10 + 120,
        )
    except subprocess.TimeoutExpired:
        return f"wall-clock timeout ({cpu * 10 + 120} s; CPU limit {cpu} s not reached: paging?)", None, None, None
    if not proc.stdout.strip():
        return f"killed (CPU limit {cpu} s or memory)", None, None, None
    return tuple(json.loads(proc.stdout.strip().splitlines()[-1]))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument(
        "--code", default=str(Path(__file__).resolve().parents[1]), help="checkout to import sfwidgets from"
    )
    ap.add_argument("--cpu", type=int, default=60, help="CPU seconds allowed per input")
    ap.add_argument("--mem", type=int, default=2048, help="address space allowed per input, MiB")
    ap.add_argument("--only", nargs="*", help="input names")
    args = ap.parse_args()
    names = args.only or list(INPUTS)
    print(f"code: {args.code}; limits {args.cpu} s CPU, {args.mem} MiB address space; load {os.getloadavg()[0]:.1f}")
    print("| input | size | outcome | read_svg wall time | process CPU time | peak RSS |\n|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            text = INPUTS[name]()
            path = Path(tmp) / f"{name}.svg"
            path.write_text(text)
            out, secs, rss, cpu = run(path, args.code, args.cpu, args.mem)
            size = f"{len(text) / 1e6:.1f} MB" if len(text) > 1e6 else f"{len(text) / 1e3:.0f} kB"
            secs = "-" if secs is None else f"{secs:.2f} s"
            rss = "-" if rss is None else f"{rss:.0f} MiB"
            cpu = "-" if cpu is None else f"{cpu:.2f} s"
            print(f"| {name} | {size} | {out} | {secs} | {cpu} | {rss} |", flush=True)
            path.unlink()


if __name__ == "__main__":
    main()
