"""Hostile SVG input: entity bombs, external references, bad numbers, huge and deep files, and a
grammar fuzzer whose only allowed outcomes are a Drawing or SVGError (with SVGWarning)."""

from __future__ import annotations

import inspect
import json
import os
import subprocess
import sys
import textwrap
import time
import tracemalloc
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, note, settings
from hypothesis import strategies as st

from sfwidgets import Drawing
from sfwidgets.geometry import svg_read
from sfwidgets.geometry.svg_read import SVGError, SVGWarning, read_svg
from sfwidgets.importing import ImportSession

DATA = Path(__file__).parent / "data" / "svg"
NS = 'xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink"'


def svg(body: str, attrs: str = "") -> str:
    return f"<svg {NS} {attrs}>{body}</svg>"


# Quadratic blowup: one 100 kB entity referenced 10,000 times would expand to 1 GB.
QUADRATIC = (
    '<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY a "'
    + "x" * 100_000
    + '">]>'
    + svg('<path d="M0 0 L1 1"/><text>' + "&a;" * 10_000 + "</text>")
)
PARAMETER_ENTITY = '<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY % ext SYSTEM "file:///etc/passwd"> %ext;]>' + svg(
    '<path d="M0 0 L1 1"/>'
)
BOMBS = {
    "billion laughs": (DATA / "billion_laughs.svg").read_bytes(),
    "external entity (file:///etc/passwd)": (DATA / "external_entity.svg").read_bytes(),
    "quadratic blowup": QUADRATIC.encode(),
    "external parameter entity": PARAMETER_ENTITY.encode(),
}


def _refuse_all():
    """(name, seconds) for every bomb; each must raise SVGError saying it was refused."""
    times = []
    for name, data in BOMBS.items():
        t0 = time.perf_counter()
        with pytest.raises(SVGError, match="refused for safety"):
            read_svg(data)
        times.append((name, time.perf_counter() - t0))
    return times


@pytest.mark.timeout(60)  # a hang guard only; the measured times are printed (pytest -s) and in the docs
def test_entity_bombs_are_refused_in_bounded_memory():
    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        times = _refuse_all()
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    # The biggest input is the 0.1 MB quadratic file; expanding any bomb would need >= 1 GB.
    assert peak < 20 * 2**20, f"peak Python allocation {peak / 2**20:.1f} MiB"
    print(
        "\nentity bombs refused:",
        ", ".join(f"{n} {t * 1000:.1f} ms" for n, t in times),
        f"; tracemalloc peak {peak / 2**20:.2f} MiB",
    )


@pytest.mark.timeout(120)
def test_entity_bombs_peak_rss_in_a_fresh_process():
    """Peak RSS of a process that refuses every bomb, against the same process before (C allocations too)."""
    script = textwrap.dedent(f"""
        import json, resource, sys, time
        sys.path.insert(0, {str(Path(__file__).parent)!r})
        import sfwidgets.geometry.svg_read as r
        from test_reliability_svg import BOMBS
        before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        out = {{}}
        for name, data in BOMBS.items():
            t0 = time.perf_counter()
            try:
                r.read_svg(data)
                out[name] = "accepted"
            except r.SVGError as e:
                out[name] = [time.perf_counter() - t0, str(e)]
        after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        print(json.dumps({{"before_kib": before, "after_kib": after, "results": out}}))
    """)
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=110)
    assert proc.returncode == 0, proc.stderr
    report = json.loads(proc.stdout.strip().splitlines()[-1])
    for name, result in report["results"].items():
        assert result != "accepted", name
        assert "refused for safety" in result[1], (name, result)
        assert "root:" not in result[1]  # no content of /etc/passwd leaks into the message
    grown = (report["after_kib"] - report["before_kib"]) / 1024
    assert grown < 100, f"peak RSS grew by {grown:.1f} MiB"
    print(f"\npeak RSS growth {grown:.1f} MiB; times (s):", {n: round(r[0], 4) for n, r in report["results"].items()})


def test_external_dtd_and_xinclude_are_never_fetched(tmp_path):
    """A DOCTYPE naming an external DTD is allowed but not loaded: its entities stay undefined."""
    dtd = tmp_path / "evil.dtd"
    dtd.write_text('<!ENTITY stolen "from the external dtd">')
    text = f'<?xml version="1.0"?><!DOCTYPE svg SYSTEM "{dtd.as_uri()}">' + svg(
        '<path d="M0 0 L1 1"/><text>&stolen;</text>'
    )
    with pytest.raises(SVGError, match="not well-formed XML: undefined entity"):
        read_svg(text)
    # XInclude is not processed (ElementTree does not do it): the include is an ignored foreign element.
    d = read_svg(
        svg(
            '<xi:include xmlns:xi="http://www.w3.org/2001/XInclude" href="file:///etc/passwd" '
            'parse="text"/><path d="M0 0 L1 1"/>'
        )
    )
    assert d.counts == [2]
    # Stylesheet processing instructions and CSS @import are not followed either.
    d = read_svg(
        '<?xml-stylesheet href="http://127.0.0.1:9/x.css"?>'
        + svg('<style>@import url(http://127.0.0.1:9/y.css); path {stroke: #ff0000}</style><path d="M0 0 L1 1"/>')
    )
    assert d.counts == [2]


# ---------------------------------------------------------------------------- numbers and geometry
@pytest.mark.parametrize(
    "body, expected",
    [
        ('<rect id="r" x="nan" width="1" height="1"/>', "<rect id=\"r\">: NaN or infinite coordinate in x='nan'"),
        ('<rect id="r" width="inf" height="1"/>', "<rect id=\"r\">: NaN or infinite coordinate in width='inf'"),
        ('<circle id="c" cx="NaN" r="1"/>', "<circle id=\"c\">: NaN or infinite coordinate in cx='NaN'"),
        ('<ellipse id="e" rx="-Infinity" ry="1"/>', '<ellipse id="e">: NaN or infinite coordinate in rx'),
        ('<line id="l" x1="0" y1="0" x2="nan" y2="1"/>', '<line id="l">: NaN or infinite coordinate in x2'),
        ('<circle id="c" r="1e999"/>', '<circle id="c">: NaN or infinite coordinate'),
        ('<rect id="r" width="12 px wide" height="1"/>', "<rect id=\"r\">: malformed width value '12 px wide'"),
        (
            '<path id="p" transform="translate(nan, 0)" d="M0 0 L1 1"/>',
            '<path id="p">: NaN or infinite number in transform',
        ),
        (
            '<g id="g" transform="rotate(inf)"><path d="M0 0 L1 1"/></g>',
            '<g id="g">: NaN or infinite number in transform',
        ),
        (
            '<path id="p" transform="scale(1e300) scale(1e300)" d="M0 0 L1 1"/>',
            '<path id="p">: the transform has a NaN or infinite entry',
        ),
        ('<path id="p" d="M 0 0 L 1e400 0"/>', '<path id="p">: NaN or infinite coordinate'),
        ('<path id="p" d="M 0 0 C 1e308 0 -1e308 0 1 1"/>', '<path id="p">: '),
        ('<path id="p" d="M 0 0 A 1e300 1e300 0 0 1 1e300 1"/>', '<path id="p">: NaN or infinite coordinate'),
        ('<polygon id="q" points="0,0 nan,1 2,2"/>', '<polygon id="q">: malformed points data'),
        ('<polyline id="q" points="0,0 Infinity,1"/>', '<polyline id="q">: malformed points data'),
        ('<path id="p" d="M 0 0 L 1 1 Q"/>', '<path id="p">: malformed path data'),
        ('<path id="p" d="M 0 0 L 1 1 X 3 3"/>', '<path id="p">: malformed path data'),
        ('<path id="p" d="0 0 L 1 1"/>', '<path id="p">: malformed path data'),
    ],
)
def test_bad_numbers_and_path_data_name_the_element(body, expected):
    with pytest.raises(SVGError) as info:
        read_svg(svg('<path d="M5 5 L6 6"/>' + body))
    assert expected in str(info.value)


def test_percentages_units_and_auto_are_still_read():
    d = read_svg(
        svg(
            '<rect x="1px" y=" 2 " width="10%" height="4" rx="auto"/><circle cx="+.5" cy="1e1" r="2."/>',
            'width="100" height="100"',
        )
    )
    np.testing.assert_allclose(d.curves[0][0], [1, 2])
    np.testing.assert_allclose(d.curves[0][1], [11, 2])  # 10% of the 100 wide viewport
    np.testing.assert_allclose(np.linalg.norm(d.curves[1] - [0.5, 10], axis=1), 2.0)


@pytest.mark.parametrize(
    "body, expected",
    [
        ('<path id="p" d=""/>', '<path id="p">: the element has no points'),
        ('<path id="p" d="   "/>', '<path id="p">: the element has no points'),
        ('<polyline id="p" points=""/>', '<polyline id="p">: the element has no points'),
        ('<rect id="r" width="0" height="5"/>', '<rect id="r">: the element has no points'),
        ('<ellipse id="e" rx="3" ry="0"/>', '<ellipse id="e">: the element has no points'),
    ],
)
def test_empty_curves_name_the_element(body, expected):
    with pytest.raises(SVGError) as info:
        read_svg(svg('<path d="M5 5 L6 6"/>' + body))
    assert expected in str(info.value)


def test_files_without_curves_and_empty_sources():
    for text in (svg(""), svg("<g><g/></g>"), svg("<defs><path d='M0 0 L1 1'/></defs>")):
        with pytest.raises(SVGError, match="no usable curves"):
            read_svg(text)
    for source in ("", "   \n", b"", "\ufeff"):
        with pytest.raises(SVGError, match="empty|not well-formed"):
            read_svg(source)
    with pytest.raises(SVGError, match="not well-formed XML"):
        read_svg("garbage before <svg/>")  # text, not a file name (it holds a '<')
    with pytest.raises(SVGError, match="not well-formed XML"):
        read_svg(b"<svg \x00/>")


def test_unsupported_elements_are_named_in_one_warning():
    with pytest.warns(SVGWarning) as record:
        d = read_svg(
            svg(
                '<text id="t">hi</text><image id="im" href="x.png"/><video/><foo id="bar"/>'
                '<mesh/><path d="M0 0 L1 1"/><text>again</text>'
                '<x:thing xmlns:x="urn:other"/>'
            )
        )  # other namespaces are silently ignored
    assert len(record) == 1
    msg = str(record[0].message)
    for part in ('<text id="t">', '<image id="im">', "<video> #1", '<foo id="bar">', "<mesh> #1", "<text> #2"):
        assert part in msg
    assert "thing" not in msg
    assert d.counts == [2]


def test_nesting_depth_is_limited_with_a_clear_error():
    deep = svg("<g>" * 3000 + '<path d="M0 0 L1 1"/>' + "</g>" * 3000)
    with pytest.raises(SVGError, match=rf"<g> #{svg_read.MAX_DEPTH}: elements are nested more than"):
        read_svg(deep)
    ok = svg("<g>" * 400 + '<path d="M0 0 L1 1"/>' + "</g>" * 400)
    assert read_svg(ok).counts == [2]


def test_use_chains_that_nest_too_deeply_are_refused():
    """Each nest is under MAX_DEPTH, but <use> stacks them: the expanded tree is ~2000 deep."""

    def nest(k, inner):
        return f'<g id="n{k}">' + "<g>" * 450 + inner + "</g>" * 451

    levels = [nest(0, '<path d="M 0 0 L 1 1"/>')] + [nest(k, f'<use href="#n{k - 1}"/>') for k in range(1, 5)]
    with pytest.raises(SVGError, match="nested too deeply"):
        read_svg(svg("<defs>" + "".join(levels) + '</defs><use href="#n4"/>'))


def test_max_points_default_is_a_million_and_counts_written_points():
    assert inspect.signature(read_svg).parameters["max_points"].default == 1_000_000
    pts = " ".join(f"{i},{i % 3}" for i in range(1001))
    with pytest.raises(SVGError, match=r'<polyline id="big">: the file has more than max_points=1000 points'):
        read_svg(svg(f'<polyline id="big" points="{pts}"/>'), max_points=1000)
    # path data is counted from its commands before svgelements parses it (implicit linetos too)
    implicit = "M0 0 " + " ".join(f"{i} {i % 3}" for i in range(1, 1001))
    with pytest.raises(SVGError, match=r'<path id="p">: the file has more than max_points=1000 points'):
        read_svg(svg(f'<path id="p" d="{implicit}"/>'), max_points=1000)
    assert read_svg(svg(f'<path d="{implicit}"/>'), max_points=1001).n_points == 1001
    assert svg_read._path_points_at_least("M0 0 L1 1 2 2 Z h 5 v 6 C 1 2 3 4 5 6 7 8 9 10 11 12 A 1 1 0 0 1 5 5") == 8


@pytest.mark.slow
@pytest.mark.timeout(300)
def test_a_million_points_read_and_one_more_refused():
    pts = " ".join(f"{i},{i % 7}" for i in range(1_000_000))
    assert read_svg(svg(f'<polyline points="{pts}"/>')).n_points == 1_000_000
    for body in (
        f'<polyline id="big" points="{pts} 5,5"/>',
        '<path id="big" d="M0 0 ' + " ".join(f"L{i} {i % 7}" for i in range(1_000_000)) + '"/>',
    ):
        with pytest.raises(
            SVGError,
            match=r'<(polyline|path) id="big">: the file has more than '
            r"max_points=1000000 points",
        ):
            read_svg(svg(body))


@pytest.mark.timeout(60)
def test_a_long_attribute_is_read():
    """10 MB of class names (ElementTree's 16 KiB chunks made this quadratic in expat 2.5; now one feed)."""
    d = read_svg(svg('<path d="M0 0 L1 1" class="' + "a" * 10_000_000 + '"/>'))
    assert d.counts == [2]


# ---------------------------------------------------------------------------- work bounds (issue #20)
def read_in_child(path: Path, cpu_seconds: int = 30, mem_mib: int = 1536, call: str = "read_svg(path)"):
    """Run `call` on `path` in a fresh process under RLIMIT_CPU / RLIMIT_AS; (outcome, seconds, peak RSS MiB).

    The limits are hang and memory guards (the unfixed reader took minutes or gigabytes on these
    inputs); the figures are printed (pytest -s), no test asserts a time.
    """
    script = textwrap.dedent(f"""
        import json, resource, sys, time, warnings
        lim = {mem_mib} * 2**20
        resource.setrlimit(resource.RLIMIT_AS, (lim, lim))
        resource.setrlimit(resource.RLIMIT_CPU, ({cpu_seconds}, {cpu_seconds}))
        from sfwidgets.geometry.svg_read import read_svg
        from sfwidgets.importing import ImportSession
        from sfwidgets import Drawing
        warnings.simplefilter("ignore")
        path = {str(path)!r}
        t0 = time.perf_counter()
        try:
            result = {call}
            out = f"ok {{getattr(result, 'n_points', result)}}"
        except MemoryError:
            out = "MemoryError"
        except Exception as e:
            out = f"{{type(e).__name__}}: {{e}}"
        hwm = [line for line in open("/proc/self/status") if line.startswith("VmHWM:")]  # not ru_maxrss: it
        print(json.dumps([out, time.perf_counter() - t0, int(hwm[0].split()[1]) / 1024]))  # keeps the parent's
    """)
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=cpu_seconds * 4 + 60)
    lines = proc.stdout.strip().splitlines()
    assert lines, f"the child died (return code {proc.returncode}, a CPU or memory limit?): {proc.stderr[-500:]}"
    out, seconds, rss = json.loads(lines[-1])
    print(f"\n{path.name}: {out[:120]}; {seconds:.2f} s, peak RSS {rss:.0f} MiB")
    return out, seconds, rss


P = '<path d="M0 0 L1 1"/>'


def test_use_references_without_hash_are_not_followed():
    """href="xp" or href=" #p" named no element, but svgelements looked up href[1:] ("p", "#p") anyway,
    dodging the expansion and cycle checks: a 1 kB file of such doubling references ran > 90 s and 4 GB."""
    d = read_svg(
        svg(
            '<defs><path id="p" d="M5 5 L6 6"/><path id="#q" d="M7 7 L8 8"/></defs>'
            + P
            + '<use href="xp"/><use href=" #q"/><use xlink:href="#p" href="other.svg#p"/>'
        )
    )
    assert d.counts == [2]  # only the path itself: none of the three references is a same-document #id
    assert read_svg(svg('<defs><path id="p" d="M5 5 L6 6"/></defs><use href="#p"/>')).counts == [2]
    # the doubling chain from the issue (2**17 instances if followed) gives no drawing at once
    chain = (
        '<g id="a0">'
        + P
        + "</g>"
        + "".join(f'<g id="a{k}"><use href="xa{k - 1}"/><use href="xa{k - 1}"/></g>' for k in range(1, 18))
    )
    with pytest.raises(SVGError, match="no usable curves"):
        read_svg(svg("<defs>" + chain + '</defs><use href="xa17"/>'))


def test_use_instances_count_their_points_again():
    """A 100-point path in <defs> used 20 times is 2,000 points for svgelements to parse (drawn or not)."""
    d100 = "M0 0 " + " ".join(f"L{i} {i % 3}" for i in range(1, 100))
    body = P + f'<defs><path id="p" d="{d100}"/><g id="g">' + '<use href="#p"/>' * 20 + "</g></defs>"
    with pytest.raises(SVGError, match=r"more than max_points=1000 points in total, counting each <use> instance"):
        read_svg(svg(body), max_points=1000)
    assert read_svg(svg(body), max_points=3000).counts == [2]


def test_element_count_is_bounded_while_parsing(tmp_path):
    """12.5 million empty <g/> (50 MB) built a 6 GB tree; the count now stops the XML parse itself."""
    assert inspect.signature(read_svg).parameters["max_elements"].default == 100_000
    with pytest.raises(SVGError, match=r"more than max_elements=100 elements"):
        read_svg(svg(P + "<g/>" * 100), max_elements=100)
    assert read_svg(svg(P + "<g/>" * 90), max_elements=100).counts == [2]
    with pytest.raises(SVGError, match=r"more than max_elements=10 elements \(or more than 100 attributes\)"):
        read_svg(svg(P + "<g " + " ".join(f'a{i}="1"' for i in range(100)) + "/>"), max_elements=10)
    path = tmp_path / "empty_groups.svg"
    path.write_text(svg(P + "<g/>" * 12_500_000))
    out, _, rss = read_in_child(path, mem_mib=1536)
    assert out.startswith("SVGError") and "more than max_elements=100000 elements" in out, out
    path.write_text(svg(P + "<defs>" + '<rect width="1" height="1"/>' * 1_700_000 + "</defs>"))  # 48 MB of shapes
    out, _, _ = read_in_child(path, mem_mib=1536)
    assert out.startswith("SVGError") and "more than max_elements=100000 elements" in out, out


@pytest.mark.parametrize(
    "body, expected",
    [
        # svgelements copies every inherited attribute into each descendant: 1,000 x 5,000 = 5 million entries
        (
            "<g " + " ".join(f'data-a{i}="1"' for i in range(1000)) + ">" + P * 5000 + "</g>",
            r"<g> #1: reading the file needs more than max_elements=100000 element-equivalents of work \(5001 element "
            r"instances counting each <use> copy, 50\d{5} inherited attribute entries",
        ),
        # ... and re-parses the transforms it inherits: 1,000 translates x 2,000 paths took 18.7 s
        ('<g transform="' + "translate(1) " * 1000 + '">' + P * 2000 + "</g>", r"characters of inherited transforms"),
        # ... and joins and splits the CSS each element matches: 110 kB of '*' rules x 2,000 paths
        ("<style>* {" + "stroke:red;" * 10_000 + "}</style>" + P * 2000, r"characters of matched CSS"),
        # ... and decodes an embedded image again for every <use> copy: 1 MB used 1,000 times took 770 MiB
        (
            '<defs><image id="i" width="1" height="1" href="data:image/png;base64,'
            + "QUFB" * 62_500
            + '"/></defs>'
            + '<use href="#i"/>' * 1000
            + P,
            r"250272022 characters of embedded image data",
        ),
    ],
)
def test_inherited_work_is_bounded(body, expected):
    with pytest.raises(SVGError, match=expected):
        read_svg(svg(body))


@pytest.mark.parametrize(
    "body, expected",
    [
        (f'<path id="p" clip-path="{"url(" * 100}" d="M0 0 L1 1"/>', '<path id="p">: malformed clip-path value'),
        (f'<path id="p" transform="{"translate(" * 100}" d="M0 0 L1 1"/>', '<path id="p">: malformed transform value'),
        (
            f'<path id="p" style="fill:red;transform:{"rotate(" * 100}" d="M0 0 L1 1"/>',
            '<path id="p">: malformed transform value',
        ),
        ('<path id="p" transform="translate(translate(1))" d="M0 0 L1 1"/>', "its parentheses do not pair up"),
        ("<style>.c { clip-path: " + "url(" * 100 + "}</style>" + P, r"malformed CSS \.c \{clip-path\} value"),
    ],
)
def test_unpaired_parentheses_in_transforms_and_clip_paths_are_refused(body, expected):
    """svgelements' transform and url() regexes rescan an unclosed 'name(' to the end of the value from every
    occurrence: 200 kB of 'translate(' ran for minutes, 160 kB of 'url(' in clip-path > 20 s."""
    with pytest.raises(SVGError, match=expected):
        read_svg(svg(P + body))


def test_css_is_read_in_linear_time(tmp_path):
    """svgelements' CSS regexes are quadratic on malformed text (40 kB of '<style>aaa...' took 17 s) and its
    per-rule appends on repeated selectors; the rules are now merged per selector before it sees them."""
    cases = {
        "no_braces": "a" * 400_000,
        "open_comments": "/*" * 200_000,
        "open_brace": "a{" + "b" * 400_000,
        "empty_bodies": "a" * 400_000 + "{}",
        "repeated": "path{stroke:red}" * 50_000,
    }
    for label, css in cases.items():
        path = tmp_path / f"css_{label}.svg"
        path.write_text(svg(P + "<style>" + css + "</style>"))
        out, _, _ = read_in_child(path, cpu_seconds=20)
        assert out == "ok 2", (label, out)


def test_css_applies_to_the_whole_document_as_in_browsers():
    """svgelements applied a <style> only to elements after it, and one inside <use>d content once per copy."""
    d = read_svg(
        svg(
            '<path d="M0 0 L1 1"/><style>path { stroke: #ff0000 } .b, .c { fill: #00ff00 }'
            '/* a comment */ .b { stroke-width: 3 }</style><path class="b" d="M2 2 L3 3"/>'
        )
    )
    assert d.style[0]["stroke"] == "#ff0000" and d.style[1]["stroke"] == "#ff0000"
    assert d.style[1]["fill"] == "#00ff00" and d.style[1]["stroke-width"] == 3
    # the merge reproduces svgelements' own reading of odd CSS: junk is skipped, the next rule is kept
    from sfwidgets.geometry import svg_budget  # (imported here so that this test runs, and fails, without it)

    assert svg_budget.parse_css(["a{} b{fill:red} c{ } d{x:1;y:2} d{z:3} e,f{w:4} g{"]) == {
        "} b": "fill:red",
        "c": "",
        "d": "x:1;y:2;z:3",
        "e": "w:4",
        "f": "w:4",
    }


def test_a_nested_viewport_of_no_area_draws_nothing_and_the_rest_is_read():
    """svgelements stopped reading the whole file at <svg viewBox="0 0 0 0">: the shapes after it were lost
    and reported as having no points."""
    d = read_svg(
        svg(
            '<svg viewBox="0 0 0 0"><path d="M5 5 L6 6"/></svg>'
            + P
            + '<svg viewBox="0 0 10 10" width="0" height="5"><path d="M5 5 L6 6"/></svg>'
            + '<path d="M2 2 L3 3"/>'
        )
    )
    assert d.counts == [2, 2]
    np.testing.assert_allclose(d.curves[1], [[2, 2], [3, 3]])


def test_a_nested_viewbox_of_negative_size_or_unreadable_is_ignored():
    """A viewBox of negative size or unreadable is an error browsers ignore (the content is drawn without it);
    a negative size was read as a mirroring scale: the line below came out at (0, 3000)-(-5000, -2000)."""
    for vb in ("0 0 -1 5", "a b"):
        d = read_svg(svg(f'<svg viewBox="{vb}"><path d="M0 0 L5 5"/></svg>' + P))
        np.testing.assert_allclose(d.curves[0], [[0, 0], [5, 5]])


@pytest.mark.timeout(120)
def test_only_regular_files_are_read_and_with_a_bound(tmp_path):
    """read_svg (so Drawing.from_svg) read /dev/zero until MemoryError and hung on a FIFO; ImportSession.add_file
    (ImportPanel.add_files) called them "no SVG file" and read any regular file whole."""
    fifo = tmp_path / "pipe.svg"
    os.mkfifo(fifo)
    for call in ("read_svg(path)", "Drawing.from_svg(path)", "ImportSession().add_file(path)"):
        out, _, _ = read_in_child(Path("/dev/zero"), call=call, mem_mib=1024)
        assert out.startswith("SVGError") and "is a character device, not a regular file" in out, (call, out)
        out, _, _ = read_in_child(fifo, call=call, cpu_seconds=10)
        assert out.startswith("SVGError") and "is a FIFO (named pipe), not a regular file" in out, (call, out)
    big = tmp_path / "big.svg"
    with open(big, "wb") as fh:  # sparse: no disk space used
        fh.truncate(svg_read.MAX_SVG_BYTES + 1)
    for call in (read_svg, lambda p: ImportSession().add_file(p)):
        with pytest.raises(SVGError, match=rf"big.svg: file is {svg_read.MAX_SVG_BYTES + 1} bytes, larger than"):
            call(big)
    with pytest.raises(SVGError, match=rf"the SVG is {svg_read.MAX_SVG_BYTES + 1} bytes, larger than the"):
        read_svg(b" " * (svg_read.MAX_SVG_BYTES + 1))
    with pytest.raises(SVGError, match=rf"the SVG is {svg_read.MAX_SVG_BYTES + 1} characters, larger than the"):
        read_svg("<" + " " * svg_read.MAX_SVG_BYTES)


# ---------------------------------------------------------------------------- the fuzzer
# Hypothesis draws a list of integers (the "genome"); `Genome` reads it as a sequence of grammar
# choices. Option 0 of every choice is the plain, valid one and a used-up genome reads as zeros,
# so shrinking the list shrinks the document towards a minimal valid SVG. (Drawing the grammar
# with composite strategies directly was ~50 ms per example, this is ~1 ms.)
class Genome:
    def __init__(self, ints):
        self.ints, self.i = ints, 0

    def pick(self, n: int) -> int:
        if self.i >= len(self.ints):
            return 0
        self.i += 1
        return self.ints[self.i - 1] % n

    def choice(self, options):
        return options[self.pick(len(options))]

    def chance(self, one_in: int) -> bool:
        """True with probability about 1/one_in (False once used up)."""
        return self.pick(one_in) == one_in - 1


ODD_NUMBERS = [
    "nan",
    "inf",
    "-inf",
    "1e999",
    "-1e-320",
    ".5",
    "1.",
    "+3",
    "1e",
    "0x10",
    "",
    "--1",
    "1.2.3",
    "1e308",
    "-0",
    "1E+2",
    "١",
]
GARBAGE = [
    "",
    " ",
    "<",
    ">",
    '"',
    "'",
    "&",
    "&amp;",
    "&#0;",
    "&#xD800;",
    "]]>",
    "<!--",
    "/>",
    "\x00",
    "\x7f",
    "\ufffd",
    "é",
    "😀",
    "\u202e",
    "%",
    ";",
    "url(",
    ")",
    "#",
    "\\",
    "\n",
    "\t",
    "{",
    "}",
    "*",
    "@import",
    "%s%n",
]
ARITY = {"M": 2, "L": 2, "T": 2, "H": 1, "V": 1, "C": 6, "S": 4, "Q": 4, "A": 7, "Z": 0}
TAGS = [
    "path",
    "rect",
    "circle",
    "ellipse",
    "line",
    "polyline",
    "polygon",
    "g",
    "use",
    "defs",
    "symbol",
    "svg",
    "text",
    "image",
    "style",
    "title",
    "foreignObject",
    "clipPath",
    "mask",
    "marker",
    "a",
    "switch",
    "linearGradient",
    "stop",
    "video",
    "x:foo",
    "tspan",
    "pattern",
    "desc",
]
COLOURS = [
    "red",
    "none",
    "#123",
    "#12345",
    "currentColor",
    "url(#g)",
    "url(#g",
    "rgb(1,2,",
    "rgba(300,0,0,2)",
    "inherit",
    "transparent",
    "hsl(1,2%,3%)",
    "#gggggg",
    "url(#a) blue",
]
IDS = ["a", "b", "c", "g"]


def g_number(g: Genome) -> str:
    kind = g.pick(8)
    if kind < 4:
        return str(g.pick(200) - 100)
    if kind < 7:
        return f"{(g.pick(2**16) - 2**15) / (1 + g.pick(1000)):g}"
    return g.choice(ODD_NUMBERS)


def g_path(g: Genome) -> str:
    parts = [] if g.chance(4) else ["M 0 0"]
    for _ in range(g.pick(9)):
        c = g.choice(list(ARITY) + ["X", "e", ""])
        n = g.pick(9) if g.chance(5) else ARITY.get(c, 2)
        args = [g_number(g) for _ in range(n)]
        if c == "A" and n == 7:
            args[3:5] = [str(g.pick(2)), str(g.pick(2))]
        parts.append((c.lower() if g.pick(2) else c) + " " + g.choice([" ", ","]).join(args))
    return " ".join(parts)


def g_transform(g: Genome) -> str:
    names = ["translate", "scale", "rotate", "skewX", "skewY", "matrix", "bogus"]
    return " ".join(f"{g.choice(names)}({','.join(g_number(g) for _ in range(g.pick(8)))})" for _ in range(g.pick(4)))


def g_attribute(g: Genome) -> tuple[str, str]:
    kind = g.pick(14)
    if kind == 0:
        return "d", g_path(g)
    if kind == 1:
        return "points", " ".join(g_number(g) for _ in range(g.pick(13)))
    if kind in (2, 3):
        name = g.choice(["width", "height", "x", "y", "cx", "cy", "r", "rx", "ry", "x1", "y1", "x2", "y2"])
        return name, g_number(g) + g.choice(["", "", "", "%", "mm", "px", "em", " px wide"])
    if kind == 4:
        return "transform", g_transform(g)
    if kind == 5:
        return g.choice(["fill", "stroke", "color"]), g.choice(COLOURS)
    if kind == 6:
        return g.choice(["stroke-width", "opacity", "fill-opacity", "stroke-opacity"]), g_number(g)
    if kind == 7:
        key = g.choice(["fill", "stroke", "display", "opacity", "stroke-width"])
        return "style", f"{key}:{g.choice(COLOURS + ['none', g_number(g)])}"
    if kind == 8:
        return "id", g.choice(IDS)
    if kind == 9:
        # same-document references, and the ones browsers do not follow (no '#', a space, another file)
        return g.choice(["href", "xlink:href"]), g.choice(["#", "#", "", " #", "x.svg#"]) + g.choice(IDS)
    if kind == 12:
        return "clip-path", g.choice(["url(#a)", "url(", "url(#a", "url(url(#b))", "none", "inset(1px)"])
    if kind == 10:
        return g.choice(["display", "visibility"]), g.choice(["none", "inline", "hidden"])
    if kind == 11:
        return "viewBox", " ".join(g_number(g) for _ in range(g.pick(6)))
    return g.choice(["class", "data-x", "preserveAspectRatio", "style"]), g.choice(GARBAGE)


CSS_SELECTORS = ["path", "*", ".a", "#a", "rect.b", "path, rect", "", "a{", "}", "@media x"]
CSS_BITS = [
    "stroke:red",
    "fill:#00f",
    "stroke-width:3",
    "transform:rotate(5)",
    "transform:rotate(",
    "clip-path:url(",
    "display:none",
    "",
    ";",
    "/*",
    "*/",
    "//",
    "{",
    "}",
]


def g_css(g: Genome) -> str:
    """A <style> text: rules, repeated selectors, comments and the odd unclosed brace or comment."""
    rules = []
    for _ in range(g.pick(5)):
        body = ";".join(g.choice(CSS_BITS) for _ in range(g.pick(4)))
        rules.append(f"{g.choice(CSS_SELECTORS)} {{{body}}}" if not g.chance(6) else g.choice(CSS_BITS))
    return " ".join(rules)


def _points(g: Genome) -> str:
    return " ".join(f"{g.pick(50)},{g.pick(50)}" for _ in range(1 + g.pick(6)))


SHAPE_BASICS = {
    "path": lambda g: {"d": g_path(g) if g.pick(2) else f"M 0 0 L {1 + g.pick(9)} {g.pick(9)}"},
    "rect": lambda g: {"width": str(1 + g.pick(20)), "height": str(1 + g.pick(20))},
    "circle": lambda g: {"r": str(1 + g.pick(20))},
    "ellipse": lambda g: {"rx": str(1 + g.pick(20)), "ry": str(1 + g.pick(20))},
    "line": lambda g: {"x2": str(1 + g.pick(20)), "y2": str(g.pick(20))},
    "polyline": lambda g: {"points": _points(g)},
    "polygon": lambda g: {"points": _points(g)},
}


def _escape(value: str) -> str:
    return value.replace("&", "&amp;").replace("<", "&lt;").replace('"', "&quot;")


def g_element(g: Genome, depth: int) -> str:
    tag = g.choice(TAGS)
    attrs = {}
    if tag in SHAPE_BASICS and not g.chance(5):  # usually give a shape what it needs to have points
        attrs.update(SHAPE_BASICS[tag](g))
    attrs.update(g_attribute(g) for _ in range(g.pick(6)))  # XML forbids duplicate attributes: last wins
    text = " ".join(f'{k}="{_escape(v)}"' for k, v in attrs.items())
    kids = [g_element(g, depth + 1) for _ in range(g.pick(4) if depth < 4 else 0)]
    if tag == "style":
        kids = [_escape(g_css(g))]
    if g.chance(6):
        kids.append(_escape(g.choice(GARBAGE)))
    return f"<{tag} {text}>{''.join(kids)}</{tag}>" if kids else f"<{tag} {text}/>"


PROLOGS = [
    "",
    '<?xml version="1.0"?>',
    '<?xml version="1.0" encoding="ISO-8859-1"?>',
    "<!-- c -->",
    '<!DOCTYPE svg PUBLIC "-//W3C//DTD SVG 1.1//EN" "http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd">',
    '<!DOCTYPE svg [<!ENTITY e "M 0 0 L 1 1">]>',
    '<!DOCTYPE svg [<!ENTITY x SYSTEM "file:///etc/passwd">]>',
    "<!DOCTYPE svg [<!ELEMENT svg ANY>]>",
    "\ufeff",
    "<?pi data?>",
    '<?xml version="1.0" encoding="SO-8859"?>',
    '<?xml version="1.0" encoding="UTF-16"?>',
]
ROOT_ATTRS = [
    'width="10"',
    'height="1e400"',
    'viewBox="0 0 10 10"',
    'viewBox="0 0 0 1"',
    'viewBox="a b"',
    'width="50%"',
    'x:y="z"',
    'xmlns:x="urn:x"',
]
EXTRAS = ["&e;", "&x;", "&amp;", "<![CDATA[<path d='M0 0 L1 1'/>]]>", "&#0;", "&#x41;", "<!-- -- -->", "<?pi?>"]
REAL_FILES = sorted(p.read_text(encoding="utf-8") for p in DATA.glob("*.svg"))


def g_document(g: Genome) -> str:
    """Grammar-built SVG text or one of the test files, then possibly mutated at the character
    level (insert, delete, replace, cut)."""
    if g.chance(5):
        text = g.choice(REAL_FILES)
    else:
        body = "".join(g_element(g, 1) for _ in range(1 + g.pick(4)))
        if g.chance(4):
            body += g.choice(EXTRAS)
        roots = " ".join(dict.fromkeys(g.choice(ROOT_ATTRS) for _ in range(g.pick(3))))
        text = g.choice(PROLOGS) + f"<svg {NS} {roots}>{body}</svg>"
    for _ in range(max(0, g.pick(7) - 3)):  # no mutation about half of the time
        at = g.pick(len(text) + 1)
        kind = g.pick(4)
        if kind == 0:
            text = text[:at] + g.choice(GARBAGE + ["<path d='M0 0 L1 1'>", "<svg>", "</svg>"]) + text[at:]
        elif kind == 1:
            text = text[:at] + text[at + 1 + g.pick(20) :]
        elif kind == 2:
            text = text[:at] + g.choice(GARBAGE) + text[at + 1 :]
        else:
            text = text[:at]
    return text


genomes = st.lists(st.integers(0, 2**16 - 1), min_size=8, max_size=400)


def read_or_svgerror(text: str, **kwargs):
    """The fuzz contract: a Drawing or SVGError; the only warnings are SVGWarnings."""
    source = text.encode("utf-8") if kwargs.pop("as_bytes") else text
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            result = read_svg(source, **kwargs)
        except SVGError as exc:
            # a str with no '<' and no newline is a path (e.g. "/", a folder): the error names it
            names = (
                ("<svg text>",) if isinstance(source, bytes) or "<" in text or "\n" in text else ("<svg text>", text)
            )
            assert str(exc).startswith(names), exc
            result = exc
        except OSError:  # str input that names no file: only text without '<' is treated as a path
            assert "<" not in text and "\n" not in text
            result = None
    others = [w for w in caught if not issubclass(w.category, SVGWarning)]
    assert not others, [str(w.message) for w in others]
    if isinstance(result, Drawing):
        assert result.curves and all(np.all(np.isfinite(c)) for c in result.curves)
        assert result.n_points <= kwargs.get("max_points", 1_000_000)
    return result, caught


FUZZ_ARGS = dict(
    genome=genomes,
    as_bytes=st.booleans(),
    max_points=st.integers(1, 5000),
    max_elements=st.sampled_from([100_000, 100_000, 30, 5]),
    tolerance=st.sampled_from([1e-3, 0.1, 10.0]),
)


@pytest.mark.timeout(900)  # hang guard only
@settings(max_examples=1000, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(**FUZZ_ARGS)
def test_fuzz_read_svg_gives_a_drawing_or_svgerror(genome, as_bytes, max_points, max_elements, tolerance):
    text = g_document(Genome(genome))
    note(f"document: {text!r}")
    read_or_svgerror(text, as_bytes=as_bytes, max_points=max_points, max_elements=max_elements, tolerance=tolerance)


@pytest.mark.slow
@pytest.mark.timeout(3600)
@settings(max_examples=10_000, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(**FUZZ_ARGS)
def test_fuzz_read_svg_long_run(genome, as_bytes, max_points, max_elements, tolerance):
    text = g_document(Genome(genome))
    note(f"document: {text!r}")
    read_or_svgerror(text, as_bytes=as_bytes, max_points=max_points, max_elements=max_elements, tolerance=tolerance)


def test_fuzz_grammar_reaches_both_outcomes():
    """The generator is not vacuous: its documents give drawings, errors and warnings."""
    outcomes: dict[str, int] = {}

    @settings(
        max_examples=300,
        deadline=None,
        database=None,
        derandomize=True,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    )
    @given(genomes)
    def collect(genome):
        result, caught = read_or_svgerror(g_document(Genome(genome)), as_bytes=True)
        for kind in [type(result).__name__] + (["warning"] if caught else []):
            outcomes[kind] = outcomes.get(kind, 0) + 1

    collect()
    assert {"Drawing", "SVGError", "warning"} <= set(outcomes), outcomes
    print("\nfuzz outcomes of 300 documents:", outcomes)
