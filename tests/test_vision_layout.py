"""The vision package's layout rules: pure functions, imports pointing down, small modules.

``biped_cli/vision/`` may import only numpy, cv2, scipy and the base modules below it; the
orchestration of a run lives in ``biped_cli/experiments/detection.py``. No vision module (or
detection experiment module) over 300 lines, no function over 60.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent / "biped_cli"
VISION = sorted((ROOT / "vision").glob("*.py"))
CHECKED = VISION + sorted((ROOT / "experiments").glob("detection*.py"))
ALLOWED_EXTERNAL = {"numpy", "cv2", "scipy", "__future__", "dataclasses", "math", "time",
                    "pathlib", "typing"}
ALLOWED_INTERNAL = ("biped_cli.config", "biped_cli.errors", "biped_cli.atomic",
                    "biped_cli.assets", "biped_cli.vision")


def _imports(path: Path) -> list[str]:
    tree = ast.parse(path.read_text())
    names = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            names.append(node.module or "")
    return names


@pytest.mark.parametrize("path", VISION, ids=lambda p: p.name)
def test_vision_imports_only_numpy_cv2_scipy_and_base_modules(path):
    for name in _imports(path):
        if name.startswith("biped_cli"):
            assert name.startswith(ALLOWED_INTERNAL), f"{path.name} imports {name}"
        else:
            assert name.split(".")[0] in ALLOWED_EXTERNAL, f"{path.name} imports {name}"


@pytest.mark.parametrize("path", CHECKED, ids=lambda p: p.name)
def test_modules_and_functions_are_small(path):
    text = path.read_text()
    assert text.count("\n") <= 300, f"{path.name}: {text.count(chr(10))} lines"
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            n = node.end_lineno - node.lineno + 1
            assert n <= 60, f"{path.name}:{node.name} is {n} lines"
