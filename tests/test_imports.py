"""Each command imports what it uses: facts of the import graph, read from a fresh process's
sys.modules (``benchmarks/bench_imports.py`` prints what they cost)."""

import subprocess
import sys

import pytest

HEAVY = ("matplotlib", "pandas", "cv2", "pybullet", "scipy", "openpyxl", "xlsxwriter", "ray",
         "rich", "gymnasium")


def loaded(code: str) -> set[str]:
    """The HEAVY libraries a fresh interpreter has loaded after running ``code``."""
    probe = f"{code}\nimport sys\nprint(' '.join(m for m in {HEAVY!r} if m in sys.modules))"
    res = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         check=True)
    return set(res.stdout.split())


def test_help_imports_none_of_the_heavy_libraries():
    code = ("import contextlib, io\nfrom biped_cli.cli.main import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n    main(['--help'])")
    assert loaded(code) == set()


@pytest.mark.parametrize(
    ("module", "never"),
    [
        # the walk renders, detects and simulates, but plots, tables and the sighting's
        # workbook load their libraries only when they are written, and the environments
        # (Gymnasium) only when a segment's table is learned
        ("biped_cli.experiments.walk", {"matplotlib", "pandas", "openpyxl", "ray", "gymnasium"}),
        # learn and detect: the learning stack and OpenCV come with the run that uses them
        ("biped_cli.experiments.scenario", set(HEAVY)),
        # a detection renders and matches; SciPy only regenerates a shipped texture
        ("biped_cli.experiments.detection", {"matplotlib", "pandas", "scipy", "openpyxl", "ray"}),
    ],
)
def test_commands_defer_what_they_use_late(module, never):
    assert loaded(f"import biped_cli.cli.main, {module}") & never == set()
