"""`biped learn --joint hip --strides 200 --backend grid` against a plain script, in one run.

    python benchmarks/bench_learn.py [--repeats 5] [--strides 200]

The reference (``learn_reference.py``) is an independent pure-Python replica of the same
learning that writes three workbooks of the same shape with xlsxwriter and three matplotlib
plots. Both run as whole processes, alternately, so a busy machine slows both alike; the
figures are medians, and the ratio is the project's median over the reference's. The cells of
each side's workbooks are counted from the files, to show the shapes match.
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


def reference(out: Path, strides: int) -> float:
    """Wall seconds of the reference script writing into ``out``."""
    t0 = time.perf_counter()
    subprocess.run([sys.executable, str(HERE / "learn_reference.py"), str(out), "--strides",
                    str(strides)], check=True, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--strides", type=int, default=200)
    args = ap.parse_args()
    ours, ref = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeats):
            a, b = Path(tmp) / f"ours{i}", Path(tmp) / f"ref{i}"
            ref.append(reference(b, args.strides))
            ours.append(run_process(["learn", "--joint", "hip", "--strides", str(args.strides),
                                     "--backend", "grid", "--results", str(a), "-q"])[0])
        n_ours, n_ref = cells(Path(tmp) / "ours0"), cells(Path(tmp) / "ref0")
    mo, mr = statistics.median(ours), statistics.median(ref)
    print(f"load average {os.getloadavg()[0]:.2f} (2 cores), {args.repeats} repeats each")
    print(f"biped learn hip {args.strides} --backend grid: median {mo:.2f} s "
          f"(min {min(ours):.2f}, max {max(ours):.2f}); {n_ours} workbook cells")
    print(f"reference (replica + xlsxwriter + matplotlib): median {mr:.2f} s "
          f"(min {min(ref):.2f}, max {max(ref):.2f}); {n_ref} workbook cells")
    print(f"ratio {mo / mr:.2f} (target <= 1.5)")


if __name__ == "__main__":
    main()
