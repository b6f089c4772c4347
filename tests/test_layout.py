"""The package's layout: imports point one way, no cycles, modules and functions stay small."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parent.parent / "biped_cli"

#: Lowest first: a module may import its own subpackage and anything listed before it.
ORDER = (
    "errors", "atomic", "assets",  # foundation modules at the package root
    "config", "vision", "sim", "envs", "learning", "locomotion", "outputs", "experiments",
    "report", "studies", "cli",
)  # fmt: skip
RANK = {name: i for i, name in enumerate(ORDER)}
MAX_MODULE_LINES, MAX_FUNCTION_LINES = 300, 60
WAIVER = "# size:"  # a one-line comment that says why a module or function is longer


def module_name(path: Path) -> str:
    rel = path.relative_to(PKG.parent).with_suffix("")
    parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
    return ".".join(parts)


def imports(path: Path) -> set[str]:
    """Every biped_cli module ``path`` imports, at any depth of its code."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("biped_cli"):
            found.add(node.module)
            for alias in node.names:  # `from biped_cli.sim import scene` imports a module
                if (PKG.parent / (node.module + "." + alias.name).replace(".", "/")).with_suffix(
                    ".py"
                ).exists():
                    found.add(f"{node.module}.{alias.name}")
        elif isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("biped_cli")}
    return found


def graph() -> dict[str, set[str]]:
    return {module_name(p): imports(p) for p in PKG.rglob("*.py")}


def stage(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def test_every_stage_is_in_the_order():
    stages = {stage(m) for m in graph()} - {"__init__", "__main__"}
    assert stages <= set(ORDER), stages - set(ORDER)


def test_imports_point_down_the_flow():
    wrong = []
    for module, deps in graph().items():
        src = stage(module)
        if src in ("__init__", "__main__"):
            continue
        for dep in deps:
            dst = stage(dep)
            if dst == "__init__" or dst == src:
                continue
            if RANK[dst] > RANK[src]:
                wrong.append(f"{module} -> {dep}")
    assert not wrong, "imports against the flow:\n" + "\n".join(sorted(wrong))


def test_no_import_cycles():
    g = graph()
    done, path, cycles = set(), [], []

    def visit(m):
        if m in path:
            cycles.append(" -> ".join(path[path.index(m):] + [m]))
            return
        if m in done:
            return
        path.append(m)
        for dep in g.get(m, ()):
            visit(dep)
        path.pop()
        done.add(m)

    for m in g:
        visit(m)
    assert not cycles, "\n".join(cycles)


def test_report_never_reaches_the_runner_or_the_simulator():
    g = graph()
    seen, todo = set(), [m for m in g if stage(m) == "report"]
    while todo:
        m = todo.pop()
        if m not in seen:
            seen.add(m)
            todo.extend(g.get(m, ()))
    banned = {m for m in seen if stage(m) in ("sim", "envs")} | (
        {"biped_cli.learning.runner"} & seen
    )
    assert not banned


def test_only_sim_client_imports_pybullet():
    users = []
    for p in PKG.rglob("*.py"):
        for node in ast.walk(ast.parse(p.read_text())):
            names = (
                [a.name for a in node.names] if isinstance(node, ast.Import)
                else [node.module or ""] if isinstance(node, ast.ImportFrom) else []
            )
            if any(n.split(".")[0] in ("pybullet", "pybullet_data", "pybullet_utils")
                   for n in names):
                users.append(module_name(p))
    assert set(users) == {"biped_cli.sim.client"}


#: What vision's pure functions may use from outside the package.
VISION_EXTERNAL = {"numpy", "cv2", "scipy", "__future__", "dataclasses", "math", "time",
                   "pathlib", "typing"}


@pytest.mark.parametrize("path", sorted((PKG / "vision").glob("*.py")), ids=lambda p: p.name)
def test_vision_uses_only_numpy_opencv_and_scipy(path):
    for node in ast.walk(ast.parse(path.read_text())):
        names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                 else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
        for name in names:
            if not name.startswith("biped_cli"):
                assert name.split(".")[0] in VISION_EXTERNAL, f"{path.name} imports {name}"


@pytest.mark.parametrize("path", sorted(PKG.rglob("*.py")), ids=lambda p: module_name(p))
def test_modules_and_functions_stay_small(path):
    text = path.read_text()
    lines = text.splitlines()
    if len(lines) > MAX_MODULE_LINES:
        assert any(line.startswith(WAIVER) for line in lines), f"{len(lines)} lines"
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            n = node.end_lineno - node.body[0].lineno + 1  # the body: Typer signatures are long
            if n > MAX_FUNCTION_LINES:
                before = lines[node.lineno - 2] if node.lineno > 1 else ""
                assert before.strip().startswith(WAIVER), f"{node.name}: {n} lines"


def test_every_subpackage_says_what_lives_there():
    for init in PKG.glob("*/__init__.py"):
        doc = ast.get_docstring(ast.parse(init.read_text()))
        assert doc and "import" in doc, init
