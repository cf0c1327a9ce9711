"""Crash safety: a real Jupyter kernel (and a plain Python process) running `fam.answer` /
`fam.undo` is killed with SIGKILL at random moments; loading the family must restore every
acknowledged answer, in order, and give the same next question as an uninterrupted session."""

from __future__ import annotations

import json
import os
import queue
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import sfwidgets as sf
from sfwidgets.persistence import journal_path
from test_family import oracle, triangle_family

TESTS = Path(__file__).resolve().parent


# ---------------------------------------------------------------------------- the session
def session_family():
    """3 drawings, paper order, level 6: some 2,000 questions, more than any run here asks."""
    return triangle_family(seed=4)


def session_step(fam, step: int) -> None:
    """Step `step` of the session: an oracle answer to the pending question, every fifth step an undo."""
    if step % 5 == 4 and fam.answers:
        fam.undo()
    else:
        q = fam.pending
        fam.answer(q.id, oracle(q.drawing))


def run_steps(fam, start: int, count: int) -> None:
    """Steps start .. start+count-1, printing the number of steps done after each (the acknowledgement)."""
    for step in range(start, start + count):
        session_step(fam, step)
        print(step + 1, flush=True)


def history(fam) -> list:
    return [(pid, legal) for pid, legal, _ in fam._state.events]


def reference(n: int):
    """(history after each step 0..n, next question id after each step) of an uninterrupted session."""
    fam = session_family()
    states, nexts = [history(fam)], [fam.pending.id]
    for step in range(n):
        session_step(fam, step)
        states.append(history(fam))
        nexts.append(fam.pending.id)
    return states, nexts


def check_restored(path: Path, acked: int, states, nexts) -> int:
    """Load `path`: its history must be the uninterrupted session's after some step s >= acked, with
    the same answers and next question. Returns s (where the next run resumes)."""
    loaded = sf.Family.load(path, read_only=True)  # a reader: the next run takes the lock
    got = history(loaded)
    matches = [s for s in range(acked, len(states)) if states[s] == got]
    assert matches, f"loaded history ({len(got)} events) is no state of the session at or after step {acked}"
    s = matches[0]
    # no step is lost, and at most the ones running when the kill came are extra
    assert s <= acked + 12, (s, acked)
    assert loaded.next_question().id == nexts[s]
    assert loaded.answers == sf_answers(states[s])
    return s


def sf_answers(hist) -> list:
    """Answers as Family.answers reports them (a re-answered id counts once, at its last place)."""
    latest: dict = {}
    for pid, legal in hist:
        latest.pop(pid, None)
        latest[pid] = legal
    return list(latest.items())


# ---------------------------------------------------------------------------- a real Jupyter kernel
class Kernel:
    """A real ipykernel (the venv's python3 kernel) driven over ZMQ by jupyter_client."""

    def __init__(self):
        from jupyter_client import KernelManager

        self.km = KernelManager(kernel_name="python3")
        self.km.start_kernel(cwd=str(TESTS))
        self.kc = self.km.client()
        self.kc.start_channels()
        self.kc.wait_for_ready(timeout=120)
        self.pid = self.km.provisioner.process.pid

    def run(self, code: str, timeout: float = 120.0) -> tuple[list[str], bool]:
        """Execute a cell; (stdout lines, True if it finished) - False when the kernel died meanwhile."""
        msg_id = self.kc.execute(code)
        lines, buf = [], ""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                msg = self.kc.get_iopub_msg(timeout=0.2)
            except queue.Empty:
                if not self.km.is_alive():
                    return lines, False
                continue
            if msg["parent_header"].get("msg_id") != msg_id:
                continue
            kind, content = msg["msg_type"], msg["content"]
            if kind == "stream" and content["name"] == "stdout":
                buf += content["text"]
                *done, buf = buf.split("\n")
                lines.extend(done)
            elif kind == "error":
                raise AssertionError("kernel error: " + "\n".join(content["traceback"]))
            elif kind == "status" and content["execution_state"] == "idle":
                return lines, True
        raise AssertionError(f"cell did not finish in {timeout} s")

    def stop(self):
        self.kc.stop_channels()
        if self.km.is_alive():
            self.km.shutdown_kernel(now=True)
        else:
            self.km.cleanup_resources()


def kill_kernels(path: Path, kills: int, seed: int) -> list[tuple[int, int]]:
    """Run the session in a fresh kernel per kill (each resumes from the file), SIGKILL it at a
    random moment; check the file after every kill. Returns (acknowledged, restored step) per kill."""
    n_ref = 60 + 150 * kills  # a kill comes at most ~110 steps after the previous one
    states, nexts = reference(n_ref)
    rng = np.random.default_rng(seed)
    done, log = 0, []
    for k in range(kills):
        kernel = Kernel()
        try:
            setup = (
                f"import sys; sys.path.insert(0, {str(TESTS)!r})\n"
                "import sfwidgets as sf\n"
                "from test_crash_safety import session_family, run_steps\n"
                + ("fam = session_family()\nfam.save({p!r})\n" if k == 0 else "fam = sf.Family.load({p!r})\n").format(
                    p=str(path)
                )
                + "print(sys.executable)"
            )
            out, finished = kernel.run(setup)
            assert finished and Path(out[-1]).resolve() == Path(sys.executable).resolve(), out
            # after a random number of steps, kill at a random moment of the next few cells
            target = done + int(rng.integers(1, 100))
            killer = threading.Timer(float(rng.uniform(0.0, 0.05)), os.kill, (kernel.pid, signal.SIGKILL))
            acked, finished = done, True
            while finished:
                lines, finished = kernel.run(f"run_steps(fam, {acked}, 10)")
                acked = int(lines[-1]) if lines else acked
                if acked >= target and not killer.is_alive() and not killer.finished.is_set():
                    killer.start()
                assert acked < n_ref - 20, "the kill never came"
            killer.join()
        finally:
            kernel.stop()
        done = check_restored(path, acked, states, nexts)
        log.append((acked, done))
    return log


@pytest.mark.timeout(600)
def test_sigkilled_jupyter_kernel_loses_no_answer(tmp_path):
    log = kill_kernels(tmp_path / "fam.json", kills=2, seed=11)
    assert log[-1][1] > log[0][1] > 0  # the second kernel went on from where the first one stopped
    print("\nkernel kills (acknowledged steps, restored step):", log)


@pytest.mark.slow
@pytest.mark.timeout(1800)
def test_sigkilled_jupyter_kernel_many_times(tmp_path):
    log = kill_kernels(tmp_path / "fam.json", kills=8, seed=12)
    print("\nkernel kills (acknowledged steps, restored step):", log)


# ---------------------------------------------------------------------------- a plain process, more kills
PLAIN = textwrap.dedent("""
    import sys
    sys.path.insert(0, {tests!r})
    import sfwidgets as sf
    from test_crash_safety import session_family, run_steps
    fam = session_family() if {first} else sf.Family.load({path!r})
    if {first}:
        fam.save({path!r})
    print("ready", flush=True)
    run_steps(fam, {start}, 10**6)
""")


def kill_plain(path: Path, kills: int, seed: int) -> list[tuple[int, int]]:
    n_ref = 60 + 150 * kills  # a kill comes at most ~110 steps after the previous one
    states, nexts = reference(n_ref)
    rng = np.random.default_rng(seed)
    done, log = 0, []
    for k in range(kills):
        code = PLAIN.format(tests=str(TESTS), first=k == 0, path=str(path), start=done)
        proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
        assert proc.stdout.readline().strip() == "ready"
        target = done + int(rng.integers(1, 100))  # after a random number of steps,
        last = done
        for line in proc.stdout:
            last = int(line)
            if last >= target:
                break
        time.sleep(float(rng.uniform(0.0, 0.01)))  # kill at a random moment of the next few
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        out = proc.stdout.read().split()
        proc.stdout.close()
        acked = int(out[-1]) if out else last
        assert acked < n_ref - 20
        done = check_restored(path, acked, states, nexts)
        log.append((acked, done))
    return log


@pytest.mark.timeout(600)
def test_sigkilled_process_loses_no_answer_across_repeated_kills(tmp_path):
    log = kill_plain(tmp_path / "fam.json", kills=4, seed=21)
    assert all(b >= a for a, b in log)
    lines = journal_path(tmp_path / "fam.json").read_text().splitlines()
    assert json.loads(lines[0])["op"] == "base" and all(json.loads(x)["op"] in ("answer", "undo") for x in lines[1:])
    print("\nprocess kills (acknowledged steps, restored step):", log)


@pytest.mark.slow
@pytest.mark.timeout(1800)
def test_sigkilled_process_many_times(tmp_path):
    log = kill_plain(tmp_path / "fam.json", kills=15, seed=22)
    print("\nprocess kills (acknowledged steps, restored step):", log)
