"""Real-browser fixtures: one JupyterLab server and one headless Chromium per session.

tests/browser/README.md explains the setup: the server runs on 127.0.0.1 with a free port,
isolated Jupyter/IPython dirs and no token; Playwright drives Debian's /usr/bin/chromium
(never `playwright install`). Every test gets a fresh browser context whose page errors,
console errors and outside requests fail the test, and whose kernels are shut down at
the end. Kernel-side state is read back through a second client on the page's kernel.
"""

from __future__ import annotations

import base64
import contextlib
import json
import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import nbformat
import numpy as np
import pytest

CHROMIUM = os.environ.get("SFW_CHROMIUM", "/usr/bin/chromium")
ALLOWED_PREFIXES = ("http://127.0.0.1", "ws://127.0.0.1", "data:", "blob:")
# Harmless console noise (WebGL readbacks in SwiftShader; Notebook 7's known 'schema' error).
CONSOLE_ALLOW = (
    "GPU stall due to ReadPixels",
    "Automatic fallback to software WebGL",
    # Notebook 7's own start-up noise (README.md; the second shows under load)
    "reading 'schema'",
    "Command 'filebrowser:open-path' not registered",
)


def pytest_configure(config):
    config.addinivalue_line("markers", "viewport(width, height): the browser window size of the `lab` fixture")


def pytest_collection_modifyitems(items):
    for item in items:
        if "tests/browser" in str(item.fspath):
            item.add_marker(pytest.mark.browser)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class LabServer:
    """A running JupyterLab: its URL, notebook root and runtime dir (kernel connection files)."""

    def __init__(self, url: str, root: Path, runtime: Path, log: Path):
        self.url = url
        self.root = root
        self.runtime = runtime
        self.log = log

    def api(self, path: str, method: str = "GET"):
        req = urllib.request.Request(f"{self.url}/api/{path}", method=method)
        with urllib.request.urlopen(req, timeout=10) as r:
            body = r.read()
        return json.loads(body) if body else None

    def write_notebook(self, name: str, cells: list[str]) -> str:
        """Write a notebook of code cells (with a kernelspec, so no kernel dialog) under the root."""
        nb = nbformat.v4.new_notebook()
        nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
        nb.metadata["language_info"] = {"name": "python"}
        nb.cells = [nbformat.v4.new_code_cell(src) for src in cells]
        path = self.root / name
        nbformat.write(nb, path)
        return name

    def shutdown_sessions(self) -> None:
        for s in self.api("sessions") or []:
            try:
                self.api(f"sessions/{s['id']}", method="DELETE")
            except urllib.error.URLError:
                pass

    def log_tail(self, n: int = 4000) -> str:
        try:
            return self.log.read_text(errors="replace")[-n:]
        except OSError:
            return ""


@contextlib.contextmanager
def running_lab(tmp: Path, env_extra: dict | None = None):
    """Start `python -m jupyterlab` on 127.0.0.1 in `tmp` (README.md, "The server fixture"); stop it on exit."""
    root = tmp / "nb"
    root.mkdir()
    runtime, config, data, ipy = tmp / "runtime", tmp / "config", tmp / "data", tmp / "ipython"
    for d in (runtime, config, data, ipy):
        d.mkdir()
    settings = tmp / "settings" / "@jupyterlab" / "apputils-extension"
    settings.mkdir(parents=True)
    (settings / "notification.jupyterlab-settings").write_text(
        json.dumps({"fetchNews": "false", "checkForUpdates": False})
    )
    port = _free_port()
    env = dict(
        os.environ,
        JUPYTER_RUNTIME_DIR=str(runtime),
        JUPYTER_CONFIG_DIR=str(config),
        JUPYTER_DATA_DIR=str(data),
        IPYTHONDIR=str(ipy),
        JUPYTER_PLATFORM_DIRS="1",
        PYTHONUNBUFFERED="1",
        **(env_extra or {}),
    )
    env.pop("JUPYTER_TOKEN", None)
    cmd = [
        sys.executable,
        "-m",
        "jupyterlab",
        "--no-browser",
        "--allow-root",
        "--ServerApp.ip=127.0.0.1",
        f"--ServerApp.port={port}",
        "--ServerApp.port_retries=0",
        "--IdentityProvider.token=",
        "--ServerApp.password=",
        "--ServerApp.disable_check_xsrf=True",
        f"--ServerApp.root_dir={root}",
        "--LabApp.expose_app_in_browser=True",
        "--JupyterNotebookApp.expose_app_in_browser=True",
        "--LabApp.news_url=None",
        "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
        "--LabApp.extension_manager=readonly",
        f"--LabApp.workspaces_dir={tmp / 'ws'}",
        f"--LabApp.user_settings_dir={tmp / 'settings'}",
    ]
    log = tmp / "server.log"
    with open(log, "wb") as logf:
        proc = subprocess.Popen(cmd, stdout=logf, stderr=subprocess.STDOUT, env=env, cwd=root)
        server = LabServer(f"http://127.0.0.1:{port}", root, runtime, log)
        deadline = time.monotonic() + 90
        try:
            while True:
                if proc.poll() is not None:
                    raise RuntimeError(f"JupyterLab exited with {proc.returncode}:\n{server.log_tail()}")
                try:
                    server.api("")
                    break
                except (urllib.error.URLError, ConnectionError, OSError):
                    if time.monotonic() > deadline:
                        raise RuntimeError(f"JupyterLab did not answer on {server.url}:\n{server.log_tail()}") from None
                    time.sleep(0.1)
            yield server
        finally:
            try:
                server.shutdown_sessions()
            except Exception:  # noqa: BLE001 - the server may be gone already
                pass
            proc.terminate()
            try:
                proc.wait(10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(5)


@contextlib.contextmanager
def chromium():
    """Headless Debian Chromium through Playwright (README.md, "Setup")."""
    from playwright.sync_api import sync_playwright

    if not (os.path.exists(CHROMIUM) or shutil.which(CHROMIUM)):
        raise RuntimeError(f"Chromium not found at {CHROMIUM}; install it with `apt-get install -y chromium`")
    with sync_playwright() as p:
        b = p.chromium.launch(
            executable_path=CHROMIUM,
            headless=True,
            args=[
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--disable-quic",
                "--no-first-run",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
            ],
        )
        try:
            yield b
        finally:
            b.close()


@pytest.fixture(scope="session")
def lab_server(tmp_path_factory):
    with running_lab(tmp_path_factory.mktemp("lab")) as server:
        yield server


@pytest.fixture(scope="session")
def browser():
    with chromium() as b:
        yield b


class KernelProbe:
    """A second client on the page's kernel: evaluates Python and returns its JSON result."""

    def __init__(self, connection_file: Path):
        from jupyter_client import BlockingKernelClient

        self.client = BlockingKernelClient(connection_file=str(connection_file))
        self.client.load_connection_file()
        self.client.start_channels()
        self.client.wait_for_ready(timeout=30)

    def run(self, code: str, timeout: float = 60) -> str:
        """Run code; return its stdout. Raises with the traceback on an error."""
        out: list[str] = []
        err: list[str] = []

        def hook(msg):
            t, c = msg["msg_type"], msg["content"]
            if t == "stream" and c.get("name") == "stdout":
                out.append(c["text"])
            elif t == "error":
                err.append("\n".join(c.get("traceback", [])) or c.get("evalue", ""))

        self.client.execute_interactive(code, output_hook=hook, store_history=False, timeout=timeout)
        if err:
            raise AssertionError(f"kernel error running {code!r}:\n{err[0]}")
        return "".join(out)

    def value(self, expr: str):
        """The JSON value of a Python expression evaluated in the kernel."""
        text = self.run(f"import json as _j\nprint('@@' + _j.dumps({expr}))")
        line = [ln for ln in text.splitlines() if ln.startswith("@@")][-1]
        return json.loads(line[2:])

    def close(self) -> None:
        self.client.stop_channels()


# Decode a PNG with the browser (an <img> drawn on a 2-D canvas): pick(points) and find(colour).
_PNG_JS = """async ({b64, pts, rgb, tol, maxX}) => {
    const img = new Image();
    img.src = 'data:image/png;base64,' + b64;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width; c.height = img.height;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const data = g.getImageData(0, 0, c.width, c.height);
    const pick = (d, ps) => ps.map(([x, y]) => { const i = 4 * (y * d.width + x); return [d.data[i], d.data[i + 1], d.data[i + 2]]; });
    const find = (d, want, t, mx) => { let sx = 0, sy = 0, n = 0;
        const w = mx == null ? d.width : Math.min(d.width, Math.floor(mx));
        for (let y = 0; y < d.height; y++) for (let x = 0; x < w; x++) { const i = 4 * (y * d.width + x);
            if (Math.abs(d.data[i] - want[0]) <= t && Math.abs(d.data[i + 1] - want[1]) <= t
                && Math.abs(d.data[i + 2] - want[2]) <= t) { sx += x; sy += y; n++; } }
        return n ? {x: sx / n, y: sy / n, n} : {x: null, y: null, n: 0}; };
"""


class LabPage:
    """A JupyterLab tab on one notebook, with its kernel probe."""

    def __init__(self, page, server: LabServer):
        self.page = page
        self.server = server
        self.kernel_id: str | None = None
        self._probe: KernelProbe | None = None

    def open(self, name: str, timeout: float = 90_000, app: str = "lab") -> str:
        """Open a notebook in JupyterLab (app="lab") or Notebook 7 (app="notebook"), wait
        until its kernel is idle; return the kernel id."""
        page = self.page
        page.goto(f"{self.server.url}/lab/tree/{name}?reset" if app == "lab" else f"{self.server.url}/notebooks/{name}")
        page.wait_for_function(
            "() => window.jupyterapp && window.jupyterapp.shell.currentWidget"
            " && window.jupyterapp.shell.currentWidget.sessionContext"
            " && window.jupyterapp.shell.currentWidget.context",
            timeout=timeout,
        )
        self.kernel_id = page.evaluate(
            """async () => {
                const panel = window.jupyterapp.shell.currentWidget;
                await panel.context.ready; await panel.sessionContext.ready;
                for (;;) {
                    const k = panel.sessionContext.session && panel.sessionContext.session.kernel;
                    if (k && k.status === 'idle') return k.id;
                    await new Promise(r => setTimeout(r, 50));
                }
            }"""
        )
        return self.kernel_id

    def run_notebook(self, name: str, cells: list[str]):
        """Write a notebook of these code cells, open it in JupyterLab and run every cell;
        returns (page, kernel probe)."""
        self.server.write_notebook(name, cells)
        self.open(name)
        self.run_all()
        return self.page, self.kernel

    def run_all(self) -> None:
        """Run every cell; returns once all have finished (the command's promise, README.md)."""
        ok = self.page.evaluate("() => window.jupyterapp.commands.execute('notebook:run-all-cells')")
        self.wait_idle()
        self.assert_no_cell_errors()
        assert ok is not False, "run-all failed"

    def run_cell(self, i: int) -> None:
        self.page.evaluate(
            """async (i) => { const nb = window.jupyterapp.shell.currentWidget.content;
                nb.activeCellIndex = i;
                await window.jupyterapp.commands.execute('notebook:run-cell'); }""",
            i,
        )
        self.wait_idle()

    def append_cell(self, code: str) -> None:
        """Add a code cell at the end of the open notebook and run it, as a person would."""
        self.page.evaluate(
            """async (code) => { const app = window.jupyterapp; const nb = app.shell.currentWidget.content;
                nb.activeCellIndex = nb.widgets.length - 1;
                await app.commands.execute('notebook:insert-cell-below');
                nb.activeCell.model.sharedModel.setSource(code);
                await app.commands.execute('notebook:run-cell'); }""",
            code,
        )
        self.wait_idle()
        self.assert_no_cell_errors()

    def wait_idle(self) -> None:
        self.page.wait_for_function(
            """() => { const ind = document.querySelector('.jp-Notebook-ExecutionIndicator');
                if (ind && ind.dataset.status && ind.dataset.status !== 'idle') return false;
                const ps = [...document.querySelectorAll('.jp-Notebook .jp-CodeCell .jp-InputPrompt')];
                return ps.every(p => /^\\[\\d+\\]:$/.test(p.textContent.trim()) || p.textContent.trim() === '');
            }""",
            polling=100,
            timeout=120_000,
        )

    def assert_no_cell_errors(self) -> None:
        # JupyterLab renders a cell's exception as a stderr output holding the traceback.
        outs = self.page.locator(".jp-Notebook .jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']")
        texts = [t for t in outs.all_inner_texts() if "Traceback (most recent call last)" in t]
        assert not texts, f"a notebook cell raised:\n{texts[0][-3000:]}"

    def open_file_browser(self) -> None:
        """Show JupyterLab's file browser in the left sidebar (as a user usually has it)."""
        self.page.evaluate("() => window.jupyterapp.shell.activateById('filebrowser')")
        self.page.wait_for_function(
            "() => !window.jupyterapp.shell.leftCollapsed"
            " && document.querySelector('.jp-FileBrowser').offsetWidth > 100"
        )

    def pixels(self, png: bytes, points) -> list[list[int]]:
        """RGB of a PNG screenshot at pixel (x, y) points, decoded by the browser itself."""
        return self.page.evaluate(
            _PNG_JS + "return pick(data, pts); }",
            {"b64": base64.b64encode(png).decode(), "pts": [list(map(int, p)) for p in points]},
        )

    def find_color(self, png: bytes, rgb, tol: int = 40, max_x: float | None = None):
        """(x, y) centroid and count of the screenshot's pixels within ``tol`` of ``rgb`` per channel
        (left of ``max_x`` if given)."""
        return self.page.evaluate(
            _PNG_JS + "return find(data, rgb, tol, maxX); }",
            {"b64": base64.b64encode(png).decode(), "rgb": list(rgb), "tol": tol, "maxX": max_x},
        )

    def widget(self, testid: str, nth: int = 0, timeout: float = 60_000):
        """The nth rendered widget root with this data-testid, once it says data-ready=1."""
        loc = self.page.locator(f".jp-OutputArea-output [data-testid='{testid}'][data-ready='1']").nth(nth)
        loc.wait_for(state="attached", timeout=timeout)
        loc.scroll_into_view_if_needed()
        return loc

    @property
    def kernel(self) -> KernelProbe:
        if self._probe is None:
            assert self.kernel_id, "open a notebook first"
            self._probe = KernelProbe(self.server.runtime / f"kernel-{self.kernel_id}.json")
        return self._probe

    def close(self) -> None:
        if self._probe is not None:
            self._probe.close()
            self._probe = None


@pytest.fixture
def lab(browser, lab_server, request):
    """A fresh browser context + JupyterLab page; fails the test on page errors or outside requests.
    ``@pytest.mark.viewport(w, h)`` sets the window size (default 1400 x 1000)."""
    mark = request.node.get_closest_marker("viewport")
    width, height = mark.args if mark else (1400, 1000)
    ctx = browser.new_context(viewport={"width": width, "height": height})
    page = ctx.new_page()
    page_errors: list[str] = []
    console_errors: list[str] = []
    outside: list[str] = []
    page.on("pageerror", lambda e: page_errors.append(str(e)))

    def on_console(msg):
        if msg.type == "error" and not any(a in msg.text for a in CONSOLE_ALLOW):
            console_errors.append(msg.text)

    page.on("console", on_console)
    page.on("request", lambda r: None if r.url.startswith(ALLOWED_PREFIXES) else outside.append(r.url))
    lp = LabPage(page, lab_server)
    lp.page_errors, lp.console_errors, lp.outside_requests = page_errors, console_errors, outside
    try:
        yield lp
    finally:
        lp.close()
        try:
            ctx.close()
        finally:
            lab_server.shutdown_sessions()
    assert not outside, f"the page requested outside URLs: {outside[:5]}"
    page_errors = [e for e in page_errors if not any(a in e for a in CONSOLE_ALLOW)]
    assert not page_errors, f"page errors: {page_errors[:5]}"
    # a broken ESM shows only here (README.md, "Writing a test"), so every console error fails the test
    assert not console_errors, f"console errors: {console_errors[:5]}"


# ---------------------------------------------------------------------------- notebook code
def family_setup_code(
    example: str = "hands", n_drawings: int | None = None, answers: int = 0, build: bool = False
) -> str:
    """Notebook code that makes `fam` from a bundled example set (default "hands")."""
    take = "" if n_drawings is None else f"[:{n_drawings}]"
    code = f"""
import numpy as np
import sfwidgets as sf
from sfwidgets.family import Family
ex = sf.examples.load({example!r})
fam = Family(ex.drawings{take}, oracle=ex.oracle)
"""
    if answers:
        code += f"fam.classify_with(budget={answers})\n"
    if build:
        code += "fam.build()\n"
    return code


@pytest.fixture(scope="session")
def setup_code():
    """`family_setup_code` for tests (conftest modules are not imported by name)."""
    return family_setup_code


TUG_ELEMENT = "document.querySelector(\"[data-testid='sfw-tug']\")"


def drag_tug_point(page, source, target, steps: int = 12, synced: bool = False):
    """Drag the tug canvas's point drawn at ``source`` (drawing coordinates) to ``target`` with
    the mouse and return the weights and the (n, 2) points the canvas then holds. Waits until the
    canvas has counted the drag, or with ``synced`` (a canvas on a kernel) until it has sent
    Python the drag and Python has echoed its last update."""
    tug = TUG_ELEMENT
    start = page.evaluate(f"([x, y]) => {tug}.sfw.toScreen(x, y)", list(source))
    end = page.evaluate(f"([x, y]) => {tug}.sfw.toScreen(x, y)", list(target))
    sent = int(page.evaluate(f"() => Number({tug}.dataset.sentSeq || 0)"))
    page.mouse.move(*start)
    page.mouse.down()
    page.mouse.move(*end, steps=steps)
    page.mouse.up()
    if synced:
        page.wait_for_function(
            f"() => Number({tug}.dataset.sentSeq) > {sent} && {tug}.dataset.sentSeq === {tug}.dataset.echoSeq",
            polling="raf",
            timeout=20_000,
        )
    else:
        page.wait_for_function(f"() => Number({tug}.dataset.drags || 0) >= 1", timeout=10_000)
    weights = np.array(page.evaluate(f"() => Array.from({tug}.sfw.current.weights)"))
    points = np.array(page.evaluate(f"() => Array.from({tug}.sfw.current.points)")).reshape(-1, 2)
    return weights, points


@pytest.fixture(scope="session")
def tug_drag():
    """`drag_tug_point` for tests (conftest modules are not imported by name)."""
    return drag_tug_point


# Kernel code. `top_simplices(k, seed)` draws k top-dimensional simplices of fam.complex and
# `top_centroids(k, seed)` gives their centroids (legal drawings well inside the complex).
# `tug_goal(j)` puts fam.current at the centroid w0 of simplex j; toward each example drawing it
# walks the straight line from w0 while the complex contains it (checked at 1/40 steps) and takes
# the point half-way along that stretch; of those, the one that moves some point p the most is
# the goal: returns w0, p, P0 (p's start) and goal (p's position there). No morph is needed.
TUG_GOAL_CODE = """
import numpy as np
def top_simplices(k, seed):
    cx = fam.complex
    top = np.flatnonzero(cx.sizes == cx.sizes.max())
    return np.random.default_rng(seed).choice(top, size=min(k, len(top)), replace=False)
def top_centroids(k, seed):
    return np.array([fam.complex.simplex_points(int(j)).mean(axis=0) for j in top_simplices(k, seed)])
def tug_goal(j):
    w0 = fam.complex.simplex_points(int(j)).mean(axis=0)
    fam.current = w0
    P = fam.render(w0).points
    t = np.linspace(0, 1, 41)[1:, None]
    best = (0.0, None)
    for corner in np.eye(len(w0)):
        inside = fam.complex.contains(w0 + t * (corner - w0))
        stretch = len(t) if inside.all() else int(np.argmin(inside))
        if stretch:
            Q = fam.render(w0 + 0.5 * t[stretch - 1] * (corner - w0)).points
            d = np.linalg.norm(Q - P, axis=1)
            if d.max() > best[0]:
                best = (d.max(), Q[int(np.argmax(d))], int(np.argmax(d)))
    if best[1] is None:
        raise RuntimeError("no straight stretch from the centroid stays inside the complex")
    return w0, best[2], P[best[2]], best[1]
"""


@pytest.fixture(scope="session")
def tug_goal_code():
    return TUG_GOAL_CODE
