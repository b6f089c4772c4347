"""`biped learn --joint hip --strides 200 --backend grid` against a plain script, in one run.

    python benchmarks/bench_learn.py [--repeats 5] [--strides 200]

The reference (``learn_reference.py``) is an independent pure-Python replica of the same
learning that writes three workbooks of the same shape with xlsxwriter and three matplotlib
plots, once with xlsxwriter's defaults (temporary files) and once in its in-memory mode (the
project's choice for a workbook this size, and the faster on this disk). All run as whole
processes, in turn, so a busy machine slows each alike; the figures are medians, and the
ratio is the project's median over the reference's. The cells of each side's workbooks are
counted from the files, to show the shapes match.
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

from measure import run_process

HERE = Path(__file__).resolve().parent


def cells(folder: Path) -> int:
    """Cells written in every workbook under ``folder`` (counted in the sheets' XML)."""
    n = 0
    for book in folder.rglob("*.xlsx"):
        with zipfile.ZipFile(book) as z:
            for name in z.namelist():
                if name.startswith("xl/worksheets/sheet"):
                    n += z.read(name).count(b"<c ")
    return n


def reference(out: Path, strides: int, in_memory: bool) -> float:
    """Wall seconds of the reference script writing into ``out``."""
    t0 = time.perf_counter()
    subprocess.run([sys.executable, str(HERE / "learn_reference.py"), str(out), "--strides",
                    str(strides), *(["--in-memory"] if in_memory else [])], check=True,
                   stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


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
            ours.append(run_process(["learn", "--joint", "hip", "--strides", str(args.strides),
                                     "--backend", "grid", "--results", str(a), "-q"])[0])
        n_ours, n_ref = cells(Path(tmp) / "ours0"), cells(Path(tmp) / "ref0")
    mo, mr, mm = statistics.median(ours), statistics.median(ref), statistics.median(ref_mem)
    print(f"load average {os.getloadavg()[0]:.2f} (2 cores), {args.repeats} repeats each")
    print(f"biped learn hip {args.strides} --backend grid: median {mo:.2f} s "
          f"(min {min(ours):.2f}, max {max(ours):.2f}); {n_ours} workbook cells")
    print(f"reference (replica + xlsxwriter + matplotlib): median {mr:.2f} s "
          f"(min {min(ref):.2f}, max {max(ref):.2f}); {n_ref} workbook cells")
    print(f"reference, xlsxwriter in memory: median {mm:.2f} s "
          f"(min {min(ref_mem):.2f}, max {max(ref_mem):.2f})")
    print(f"ratio {mo / mr:.2f} to the default reference, {mo / mm:.2f} to the in-memory one "
          "(target <= 1.5)")


if __name__ == "__main__":
    main()
