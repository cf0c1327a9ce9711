"""The README's first command: scripts/studio.sh serves JupyterLab, and the URL the README prints
opens the studio notebook (not JupyterLab's "Could not find path")."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
URL_RE = re.compile(r"http://127\.0\.0\.1:8888(/lab/tree/[^\s>)]+)")


def readme_url_paths() -> list[str]:
    return URL_RE.findall((REPO / "README.md").read_text(encoding="utf-8"))


def test_readme_and_studio_sh_print_the_same_url():
    paths = set(readme_url_paths())
    assert paths, "the README prints no JupyterLab URL"
    script = (REPO / "scripts" / "studio.sh").read_text(encoding="utf-8")
    for p in paths:
        assert p in script, f"the README's {p} is not the URL scripts/studio.sh prints"


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def studio_server(tmp_path):
    """scripts/studio.sh --serve-only (the server part of the main job), isolated from the
    user's Jupyter config; yields its base URL."""
    port = _free_port()
    cfg = tmp_path / "config"
    notes = cfg / "lab" / "user-settings" / "@jupyterlab" / "apputils-extension"
    notes.mkdir(parents=True)
    (notes / "notification.jupyterlab-settings").write_text(
        json.dumps({"fetchNews": "false", "checkForUpdates": False})
    )
    env = dict(
        os.environ,
        PORT=str(port),
        VENV=sys.prefix,
        JUPYTER_CONFIG_DIR=str(cfg),
        JUPYTER_RUNTIME_DIR=str(tmp_path / "runtime"),
        JUPYTER_DATA_DIR=str(tmp_path / "data"),
        IPYTHONDIR=str(tmp_path / "ipython"),
        JUPYTER_PLATFORM_DIRS="1",
    )
    env.pop("CI", None)
    log = tmp_path / "server.log"
    with open(log, "wb") as logf:
        proc = subprocess.Popen(
            ["bash", str(REPO / "scripts" / "studio.sh"), "--serve-only"],
            env=env,
            stdout=logf,
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 90
        while True:
            if proc.poll() is not None:
                raise RuntimeError(f"studio.sh exited with {proc.returncode}:\n{log.read_text()[-3000:]}")
            try:
                urllib.request.urlopen(f"{url}/api", timeout=5).read()
                break
            except (urllib.error.URLError, ConnectionError, OSError):
                if time.monotonic() > deadline:
                    raise RuntimeError(f"studio.sh's server did not answer:\n{log.read_text()[-3000:]}") from None
                time.sleep(0.2)
        yield url
    finally:
        try:
            for s in json.loads(urllib.request.urlopen(f"{url}/api/sessions", timeout=5).read() or b"[]"):
                urllib.request.urlopen(
                    urllib.request.Request(f"{url}/api/sessions/{s['id']}", method="DELETE"), timeout=5
                )
        except Exception:  # noqa: BLE001 - the server may be gone already
            pass
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(15)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(5)


def test_the_readme_url_opens_the_studio_notebook(studio_server, browser):
    path = readme_url_paths()[0]
    ctx = browser.new_context(viewport={"width": 1280, "height": 800})
    try:
        page = ctx.new_page()
        page.goto(studio_server + path)
        page.wait_for_selector(".jp-NotebookPanel .jp-Cell", timeout=90_000)
        # the studio notebook's first heading is on the page, and no error dialog is open
        page.wait_for_function(
            "() => document.querySelector('.jp-NotebookPanel').innerText.includes('Studio: author a family')",
            timeout=30_000,
        )
        dialogs = page.locator(".jp-Dialog").all_inner_texts()
        assert not any("Could not find path" in d for d in dialogs), dialogs
        assert page.locator(".lm-TabBar-tab.lm-mod-current", has_text="studio.ipynb").count() >= 1
    finally:
        ctx.close()
