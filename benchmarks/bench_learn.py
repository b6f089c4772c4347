"""`biped learn --joint hip --strides 200 --backend grid` against a plain script, in one run.

    python benchmarks/bench_learn.py [--repeats 5] [--strides 200]

The reference (``learn_reference.py``) is an independent pure-Python replica of the same
learning that writes three workbooks of the same shape with xlsxwriter and three matplotlib
plots, once with xlsxwriter's defaults (temporary files) and once in its in-memory mode (the
project's choice for a workbook this size, and the faster on this disk). All run as whole
processes, in turn, so a busy machine slows each alike; the figures are medians, and the
ratio is the project's median over the reference's. CPU seconds (user + system of the process)
are printed too: on a shared machine they move less with the load than wall time. The cells
of each side's workbooks are counted from the files, to show the shapes match.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
BIPED = Path(sys.executable).with_name("biped")


def cells(folder: Path) -> int:
    """Cells written in every workbook under ``folder`` (counted in the sheets' XML)."""
    n = 0
    for book in folder.rglob("*.xlsx"):
        with zipfile.ZipFile(book) as z:
            for name in z.namelist():
                if name.startswith("xl/worksheets/sheet"):
                    n += z.read(name).count(b"<c ")
    return n


def timed(cmd: list[str]) -> tuple[float, float]:
    """Run ``cmd`` to completion: (wall seconds, CPU seconds of the process)."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        raise subprocess.CalledProcessError(os.waitstatus_to_exitcode(status), cmd)
    return time.perf_counter() - t0, usage.ru_utime + usage.ru_stime


def reference(out: Path, strides: int, in_memory: bool) -> tuple[float, float]:
    """(wall, CPU) seconds of the reference script writing into ``out``."""
    return timed([sys.executable, str(HERE / "learn_reference.py"), str(out), "--strides",
                  str(strides), *(["--in-memory"] if in_memory else [])])


def _line(name: str, runs: list[tuple[float, float]]) -> tuple[float, float]:
    wall, cpu = statistics.median(r[0] for r in runs), statistics.median(r[1] for r in runs)
    print(f"{name}: median {wall:.2f} s wall (min {min(r[0] for r in runs):.2f}), "
          f"{cpu:.2f} s CPU")
    return wall, cpu


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--strides", type=int, default=200)
    args = ap.parse_args()
    ours, ref, ref_mem = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeats):
            a, b = Path(tmp) / f"ours{i}", Path(tmp) / f"ref{i}"
            ref.append(reference(b, args.strides, False))
            ref_mem.append(reference(Path(tmp) / f"mem{i}", args.strides, True))
            ours.append(timed([str(BIPED), "learn", "--joint", "hip", "--strides",
                               str(args.strides), "--backend", "grid", "--results", str(a), "-q"]))
        n_ours, n_ref = cells(Path(tmp) / "ours0"), cells(Path(tmp) / "ref0")
    print(f"load average {os.getloadavg()[0]:.2f} (2 cores), {args.repeats} repeats each; "
          f"workbook cells: ours {n_ours}, the reference's {n_ref}")
    mo = _line(f"biped learn hip {args.strides} --backend grid", ours)
    mr = _line("reference (replica + xlsxwriter defaults + matplotlib)", ref)
    mm = _line("reference, xlsxwriter in memory", ref_mem)
    for name, m in (("default", mr), ("in-memory", mm)):
        print(f"ratio to the {name} reference: {mo[0] / m[0]:.2f} wall, {mo[1] / m[1]:.2f} CPU "
              "(target <= 1.5)")


if __name__ == "__main__":
    main()
