"""Start-up cost of the commands: what each imports before it does any work, and how long.

    python benchmarks/bench_imports.py [--repeats 9]

Each case is a fresh process, run ``--repeats`` times in turn with the others (a busy machine
slows all alike); the figures are median wall seconds, with a bare ``python -c pass`` as the
floor. For each case it lists which of the heavy libraries the process loaded. For where the
time goes inside one case: ``python -X importtime -c "import biped_cli.experiments.walk"``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

BIPED = str(Path(sys.executable).with_name("biped"))
HEAVY = ("matplotlib", "pandas", "cv2", "pybullet", "scipy", "openpyxl", "xlsxwriter", "ray",
         "PIL", "rich", "pydantic", "gymnasium")
SHOW = "import sys; print(' '.join(m for m in {heavy!r} if m in sys.modules), file=sys.stderr)"
CASES = {
    "python -c pass (the floor)": [sys.executable, "-c", "pass"],
    "biped --help": [BIPED, "--help"],
    "import what `biped walk` needs": [sys.executable, "-c", "import biped_cli.cli.main, "
                                       "biped_cli.experiments.walk"],
    "import what `biped learn`/`detect` need": [sys.executable, "-c", "import biped_cli.cli.main,"
                                                " biped_cli.experiments.scenario"],
    "import biped_cli.experiments.detection": [sys.executable, "-c",
                                               "import biped_cli.experiments.detection"],
}


def loaded(cmd: list[str]) -> str:
    """The heavy libraries the case's process has loaded when its imports are done."""
    if cmd[0] == BIPED:  # the entry point, with --help, through main()
        code = (f"import sys; sys.argv = ['biped', *{cmd[1:]!r}]\nfrom biped_cli.cli.main import"
                f" main\ntry: main()\nexcept SystemExit: pass\n{SHOW.format(heavy=HEAVY)}")
        cmd = [sys.executable, "-c", code]
    else:
        cmd = [*cmd[:-1], cmd[-1] + "; " + SHOW.format(heavy=HEAVY)]
    res = subprocess.run(cmd, capture_output=True, text=True, check=True)
    return res.stderr.strip() or "none"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=9)
    args = ap.parse_args()
    times: dict[str, list[float]] = {name: [] for name in CASES}
    for _ in range(args.repeats):
        for name, cmd in CASES.items():
            t0 = time.perf_counter()
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
            times[name].append(time.perf_counter() - t0)
    print(f"load average {os.getloadavg()[0]:.2f} (2 cores), {args.repeats} repeats, median s")
    for name, cmd in CASES.items():
        t = times[name]
        print(f"{name:42s} {statistics.median(t):5.2f} (min {min(t):.2f})  loads: {loaded(cmd)}")


if __name__ == "__main__":
    main()
