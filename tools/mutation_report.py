"""Summarise a mutmut run (called by scripts/mutation.sh in a module's scratch copy).

Prints the module's score line (killed / judged, with the timeouts and the mutants no test
reaches counted apart) and then every surviving mutant, every one no test reaches and every
timeout, each with its diff, for benchmarks/README.md.
"""

from __future__ import annotations

import collections
import subprocess
import sys
from pathlib import Path

MUTMUT = str(Path(sys.executable).with_name("mutmut"))


def main(name: str, file: str) -> None:
    out = subprocess.run([MUTMUT, "results", "--all", "true"], capture_output=True, text=True, check=True).stdout
    status = {}
    for line in out.splitlines():
        key, _, verdict = line.strip().rpartition(": ")
        if key:
            status[key] = verdict
    counts = collections.Counter(status.values())
    killed = counts["killed"] + counts["timeout"]
    judged = killed + counts["survived"]
    score = f"{100 * killed / judged:.1f} %" if judged else "n/a"
    print(
        f"{name} ({file}): {len(status)} mutants, {killed} killed of {judged} judged ({score}); "
        + ", ".join(f"{v} {k}" for k, v in sorted(counts.items()))
    )
    # timeouts count as killed; they are listed too, to be checked by hand (a survivor whose
    # tests only ran slowly because the machine's load rose also times out)
    for key in sorted(k for k, v in status.items() if v in ("survived", "no tests", "timeout")):
        print()
        print(subprocess.run([MUTMUT, "show", key], capture_output=True, text=True).stdout.rstrip())


if __name__ == "__main__":
    main(*sys.argv[1:3])
