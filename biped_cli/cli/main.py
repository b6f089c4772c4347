"""``biped``: the entry point. Every known failure is one line on stderr and an exit code."""

from __future__ import annotations

import os
import signal
import sys
import threading

import typer

from biped_cli.cli import runs, studies, walk  # noqa: F401  (they register their commands)
from biped_cli.cli.app import app
from biped_cli.errors import BipedError, OutputError


def disk_fault(exc: OSError) -> str:
    """One line for an OSError: what could not be done to which path, and why."""
    path = exc.filename or "a file"
    why = exc.strerror or type(exc).__name__
    hint = {28: "free some disk space", 13: "check its permissions", 30: "it is read-only",
            1: "check its permissions"}.get(exc.errno or 0, "check the path")
    return f"cannot write or read {path}: {why}; {hint}; nothing half-written was kept"


class Terminated(BaseException):
    """SIGTERM, raised where the program is, so every temporary is removed on the way out."""


def _terminate(signum, frame):
    raise Terminated


def main(argv: list[str] | None = None) -> int:
    """Entry point: every known failure is one line on stderr and a non-zero exit code.

    SIGTERM is handled like Ctrl-C (exit 143): the atomic writers remove their temporaries.
    """
    if argv is None:  # a console that cannot show a character shows its escape instead
        for stream in (sys.stdout, sys.stderr):
            if hasattr(stream, "reconfigure"):
                stream.reconfigure(errors="backslashreplace")
    in_main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _terminate) if in_main else None
    try:
        code = _run(argv)
    finally:
        if in_main:
            signal.signal(signal.SIGTERM, signal.SIG_DFL if previous is None else previous)
    if argv is None:
        sys.exit(code)
    return code


def not_text(args: list[str]) -> str | None:
    """The first argument that is not valid UTF-8 (bytes the OS passed through as surrogate
    escapes, e.g. a path named b'bad\\xff'), as a one-line refusal; None when all are."""
    for arg in args:
        try:
            arg.encode("utf-8")
        except UnicodeEncodeError:
            shown = os.fsencode(arg) if isinstance(arg, str) else arg
            return (f"argument {shown!r} is not valid UTF-8 text, and biped records its "
                    "arguments and paths in run.json and command.txt as UTF-8; rename the "
                    "file or folder, or pass another")
    return None


def _run(argv: list[str] | None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    refusal = not_text(args)
    if refusal is not None:  # before anything is created
        print(f"biped: error: {refusal}", file=sys.stderr)
        return 2
    # Objects collected after a handled failure (openpyxl's write-only sheets once their file
    # is closed) report "Exception ignored ..." at exit; the one-line message already says it.
    sys.unraisablehook = lambda unraisable: None
    if argv is not None:
        sys.argv = ["biped", *args]
    try:
        code = app(args=args, prog_name="biped", standalone_mode=False)
    except typer.TyperException as exc:  # usage errors: bad option, value, or none at all
        ctx = getattr(exc, "ctx", None)
        if type(exc).__name__ == "NoArgsIsHelpError" and ctx is not None:
            print(ctx.get_help(), file=sys.stderr)
        else:
            where = ctx.command_path if ctx is not None else "biped"
            print(f"biped: error: {exc.format_message()} (see `{where} --help`)", file=sys.stderr)
        code = 2
    except (typer.Abort, KeyboardInterrupt):
        code = 130
    except Terminated:
        print("biped: terminated; no partial outputs were kept", file=sys.stderr)
        code = 143
    except BipedError as exc:
        print(f"biped: error: {exc}", file=sys.stderr)
        code = exc.exit_code
    except typer.Exit as exc:
        code = exc.exit_code
    except OSError as exc:  # a disk or permission fault anywhere: the path and the reason
        print(f"biped: error: {disk_fault(exc)}", file=sys.stderr)
        code = OutputError.exit_code
    except MemoryError:
        print("biped: error: out of memory; lower --strides or run.max_records", file=sys.stderr)
        code = OutputError.exit_code
    if code == 130:  # typer turns Ctrl-C into an exit code of 130
        print("biped: interrupted; no partial outputs were kept", file=sys.stderr)
    return int(code or 0)
