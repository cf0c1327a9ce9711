"""Run node's test runner on tests/js/*.mjs and read its verdict from the JUnit reporter.

node writes one <testcase> per test (with a <failure> or <skipped> child when it did not pass)
to an XML file; the counts come from there, never from grepping the human-readable output.
The spec reporter still goes to stdout, for the assertion message of a failure.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

NODE = shutil.which("node") or "/usr/bin/node"
JS_TESTS = Path(__file__).resolve().parent / "js"


@dataclass
class NodeRun:
    """What one `node --test` run reported: the names of passed, failed and skipped tests."""

    returncode: int
    output: str
    passed: list[str] = field(default_factory=list)
    failed: list[str] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)

    def explain(self) -> str:
        return f"passed {len(self.passed)}, failed {self.failed}, skipped {self.skipped}\n{self.output[-4000:]}"


def parse_junit(text: str) -> tuple[list[str], list[str], list[str]]:
    """(passed, failed, skipped) test names of node's JUnit report (nested suites included)."""
    passed, failed, skipped = [], [], []
    for case in ET.fromstring(text).iter("testcase"):
        name = case.get("name", "?")
        if case.find("failure") is not None or case.find("error") is not None:
            failed.append(name)
        elif case.find("skipped") is not None:
            skipped.append(name)
        else:
            passed.append(name)
    return passed, failed, skipped


def run_node_tests(*files: str | Path, env: dict | None = None, timeout: float = 300) -> NodeRun:
    """Run `node --test` on the given files (names are taken relative to tests/js)."""
    paths = [str(JS_TESTS / f) for f in files]
    with tempfile.TemporaryDirectory() as tmp:
        report = Path(tmp) / "junit.xml"
        proc = subprocess.run(
            [
                NODE,
                "--test",
                "--test-reporter=spec",
                "--test-reporter-destination=stdout",
                "--test-reporter=junit",
                f"--test-reporter-destination={report}",
                *paths,
            ],
            env={**os.environ, **(env or {})},
            capture_output=True,
            text=True,
            timeout=timeout,
        )
        output = proc.stdout + proc.stderr
        if not report.is_file() or not report.read_text().strip():
            return NodeRun(proc.returncode, output, failed=["<node wrote no JUnit report>"])
        passed, failed, skipped = parse_junit(report.read_text())
    return NodeRun(proc.returncode, output, passed, failed, skipped)


def node_missing() -> bool:
    """True when node is not installed here, outside CI (CI must run the JS tests: no skip there)."""
    return not os.path.exists(NODE) and not os.environ.get("CI")
