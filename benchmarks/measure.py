"""Wall time and peak memory of one whole process, for the benchmark scripts."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

BIPED = Path(sys.executable).with_name("biped")


def run_process(args: list[str]) -> tuple[float, float]:
    """Run ``biped ARGS`` to completion: (wall seconds, peak resident set size in MB)."""
    t0 = time.perf_counter()
    proc = subprocess.Popen([str(BIPED), *args])
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != 0:
        raise subprocess.CalledProcessError(proc.returncode, ["biped", *args])
    return wall, usage.ru_maxrss / 1024  # Linux reports kilobytes
