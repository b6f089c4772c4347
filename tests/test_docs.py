"""The docs run as written: every command README.md and docs/*.md show, and the Code map.

Commands come from the shell code blocks (the lines after a ``$`` prompt where a block has
prompts, else every line that is not a comment) and from inline ``biped ...`` spans that name
no placeholder. The quick commands run in-process from an empty folder (``learn`` and
``execute`` on the grid backend with 3 strides: the options as written, smaller work). The
slow ones (``reproduce``, ``report``, ``walk``) run as written up to the point where the work
would start: the options are parsed, the config resolved and checked and, for ``reproduce``,
the sweep planned and its engine options checked; then a stand-in takes the call, so an
option that does not exist, a backend that is not one, or a bad value fails here with the
message a user would see. ``make`` targets must exist and benchmark scripts must be there.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path
from types import SimpleNamespace

import pytest
import typer

ROOT = Path(__file__).resolve().parent.parent
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
QUICK_STRIDES = "3"
PLACEHOLDER = re.compile(r"\[|\||\.\.\.|…|\b[A-Z][A-Z_/:]*\b")


def _blocks(text: str) -> list[tuple[str, str]]:
    return re.findall(r"^```(\w*)\n(.*?)^```", text, flags=re.S | re.M)


def _block_commands(body: str) -> list[str]:
    lines = body.splitlines()
    if any(line.startswith("$ ") for line in lines):  # a session: prompts, then output
        lines = [line[2:] for line in lines if line.startswith("$ ")]
    lines = [re.sub(r"\s+#.*$", "", line).strip() for line in lines]
    return [line for line in lines if line and not line.startswith("#")]


def _argv(line: str) -> list[str]:
    argv = shlex.split(line)
    while re.fullmatch(r"[A-Z_]+=\S*", argv[0]):  # VAR=value before the command
        argv.pop(0)
    argv[0] = argv[0].removeprefix(".venv/bin/")
    return argv


def shown_commands() -> list[tuple[str, list[str]]]:
    """(where, argv) of every command in a shell block of the docs, in document order."""
    found = []
    for path in DOCS:
        for lang, body in _blocks(path.read_text(encoding="utf-8")):
            if lang in ("", "sh", "bash", "console"):
                found += [(path.name, _argv(c)) for c in _block_commands(body)]
    return found


def inline_commands() -> list[tuple[str, list[str]]]:
    """(where, argv) of every inline ``biped ...`` span with no placeholder in it."""
    found = []
    for path in DOCS:
        text = re.sub(r"^```.*?^```", "", path.read_text(encoding="utf-8"), flags=re.S | re.M)
        for span in re.findall(r"`((?:\.venv/bin/)?biped(?: [^`]*)?)`", text):
            span = re.sub(r"\s+", " ", span)
            if not PLACEHOLDER.search(span.removeprefix("biped")):
                found.append((path.name, _argv(span)))
    return found


SHOWN = shown_commands()
INLINE = inline_commands()


def test_the_extractor_finds_the_commands():
    kinds = {argv[0] for _, argv in SHOWN}
    assert {"biped", "make", "ray"} <= kinds, kinds
    subcommands = {argv[1] for _, argv in SHOWN + INLINE if argv[0] == "biped" and argv[1:]}
    assert {"learn", "execute", "detect", "walk", "reproduce", "report"} <= subcommands
    # a session's output lines are not commands
    assert not any(argv[0] in ("hip", "wrote", "ball") for _, argv in SHOWN)


class StandIn:
    """Takes the call where a slow command's work would start, and records what it got."""

    def __init__(self, monkeypatch):
        import biped_cli.experiments.parallel as parallel
        import biped_cli.experiments.walk as walk
        import biped_cli.report.build as build
        import biped_cli.studies.reproduce as reproduce

        self.calls = []
        monkeypatch.setattr(parallel, "_loky_outcomes", self._outcomes("loky"))
        monkeypatch.setattr(parallel, "ray_outcomes", self._outcomes("ray"))
        monkeypatch.setattr(reproduce, "build_report", self._record("report"))
        monkeypatch.setattr(build, "build_report", self._stop("report"))
        monkeypatch.setattr(walk, "run_walk", self._stop("walk"))

    def _outcomes(self, engine):
        def outcomes(tasks, *args):
            self.calls.append((engine, len(tasks)))
            return iter(())
        return outcomes

    def _record(self, what):
        def record(*args, **kwargs):
            self.calls.append((what, args))
            return SimpleNamespace(damaged=[], walks=0, runs=0, seeds=0, holds=0, compared=0,
                                   figures=0, out=Path("report"))
        return record

    def _stop(self, what):
        def stop(config, *args, **kwargs):
            self.calls.append((what, config))
            raise typer.Exit(0)
        return stop


def _quick(argv: list[str]) -> list[str]:
    """learn and execute as written, on the grid backend with few strides."""
    argv = list(argv)
    if "--strides" in argv:
        argv[argv.index("--strides") + 1] = QUICK_STRIDES
    return argv + ([] if "--backend" in argv else ["--backend", "grid"])


def _run(argv: list[str], cli, stand_in: StandIn) -> None:
    """Run ``biped ARGV`` as the docs show it (slow work handed to the stand-in)."""
    args = [a.replace("HEAD:", "127.0.0.1:") for a in argv[1:]]  # the cluster example's host
    if args[:1] in (["learn"], ["execute"]):
        args = _quick(args)
    before = len(stand_in.calls)
    code, out, err = cli(*args)
    assert code == 0, f"biped {' '.join(argv[1:])}: exit {code}: {err.strip()}"
    assert "Traceback" not in err
    if args[:1] in (["reproduce"], ["report"], ["walk"]):
        assert len(stand_in.calls) > before, f"biped {' '.join(args)} never reached its work"
        if args[0] == "reproduce":  # the sweep was planned and handed to an engine
            engine = args[args.index("--engine") + 1] if "--engine" in args else "loky"
            assert (engine, stand_in.calls[before][1]) == stand_in.calls[before]
            assert stand_in.calls[before][1] > 0


def test_every_shown_biped_command_runs(tmp_path, monkeypatch, cli):
    """The shell blocks' biped commands, in order from one folder (execute after learn)."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("RAY_ADDRESS", raising=False)
    stand_in = StandIn(monkeypatch)
    commands = [argv for _, argv in SHOWN if argv[0] == "biped"]
    assert len(commands) >= 10
    for argv in commands:
        _run(argv, cli, stand_in)


@pytest.mark.parametrize("argv", [a for _, a in INLINE],
                         ids=[" ".join(a)[:60] for _, a in INLINE])
def test_every_inline_biped_command_parses(argv):
    """Inline commands name real options with values of the right type (Click's parser)."""
    from biped_cli.cli.main import app

    command = typer.main.get_command(app)
    args = argv[1:]
    if not args or args == ["--help"]:
        return
    sub = command.get_command(None, args[0])
    assert sub is not None, f"no command {args[0]!r}"
    options = {name for p in sub.params for name in p.opts + p.secondary_opts}
    if len(args) == 2 and args[1] in options:  # the span names an option: `biped detect --scene`
        return
    if len(args) > 1 and "--help" not in args:  # more than a command's name
        with sub.make_context(f"biped {args[0]}", args[1:]):  # names, types, ranges
            pass


def _make_targets() -> set[str]:
    text = (ROOT / "Makefile").read_text(encoding="utf-8")
    return set(re.findall(r"^([a-z][\w.-]*):", text, flags=re.M))


def test_the_cluster_commands_are_the_token_set_up_the_cluster_test_does():
    """tests/test_cluster_auth.py runs these on this machine's address; the README shows them."""
    ray = [" ".join(argv) for _, argv in SHOWN if argv[0] == "ray"]
    assert ray[0] == "ray get-auth-token --generate"  # before any node starts
    assert any(c.startswith("ray start --head") for c in ray)
    assert any(c.startswith("ray start --address=") for c in ray)
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    assert "~/.ray/auth_token" in text and "RAY_AUTH_TOKEN_PATH=" in text


def test_every_make_target_shown_exists():
    targets = _make_targets()
    shown = {argv[1] for _, argv in SHOWN if argv[0] == "make"}
    for path in DOCS:
        text = path.read_text(encoding="utf-8")
        shown |= set(re.findall(r"`make ([a-z][\w-]*)`", text))
    assert shown and shown <= targets, shown - targets


def test_every_benchmark_script_shown_exists():
    scripts = set()
    for path in DOCS:
        scripts |= set(re.findall(r"python (benchmarks/\w+\.py|docs/\w+\.py)",
                                  path.read_text(encoding="utf-8")))
    assert scripts
    assert all((ROOT / s).is_file() for s in scripts), [s for s in scripts
                                                        if not (ROOT / s).is_file()]


def test_the_python_example_runs():
    """README's Gymnasium example, executed as written."""
    (code,) = [body for lang, body in _blocks((ROOT / "README.md").read_text(encoding="utf-8"))
               if lang == "python"]
    scope: dict = {}
    exec(compile(code, "README.md", "exec"), scope)  # noqa: S102 - the docs' own example
    scope["env"].close()


def _code_map() -> dict[str, set[str]]:
    """README Code map: subpackage -> the module names its 'what it owns' cell names."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text[text.index("## Code map"):]
    rows = re.findall(r"^\| `(\w+)/` \| (.*?) \|", section, flags=re.M)
    return {name: set(re.findall(r"`([a-z_]+)`", cell)) for name, cell in rows}


def test_the_code_map_names_exactly_the_modules_in_the_tree():
    pkg = ROOT / "biped_cli"
    code_map = _code_map()
    subpackages = {p.parent.name for p in pkg.glob("*/__init__.py")}
    assert set(code_map) == subpackages | {"data"}
    for name in subpackages:
        modules = {p.stem for p in (pkg / name).glob("*.py") if p.stem != "__init__"}
        assert code_map[name] == modules, (name, code_map[name] ^ modules)
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    foundation = {p.stem for p in pkg.glob("*.py") if not p.stem.startswith("__")}
    prose = text[text.index("## Code map"):text.index("| subpackage |")]
    assert foundation <= set(re.findall(r"`(\w+)`", prose)), foundation


def test_the_screenshots_script_imports():
    """`make screenshots` needs tools CI lacks; what it imports from biped must still exist."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("screenshots", ROOT / "docs/screenshots.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert callable(module.build) and callable(module.main)
