"""A second Python process that works for the walk while it steps (the film's crew).

TinyRenderer holds the interpreter lock, so a thread cannot draw while PyBullet steps; a
process on the other core can. A crew is ``python -m <module> <in-fd> <out-fd>`` with two
pipes (its standard streams carry PyBullet's chatter): pickled requests in, pickled answers
out. Its request pipe is widened (Linux) so that the walk never waits on a full pipe for a
crew that lags. It ends when its input closes, so a walk that dies leaves no crew behind; one
that stopped is one ``FilmError`` naming the last line it wrote. (A crew at a lower priority
was tried: on a machine busy with other low-priority work the film then waited 7 s.)

Taking the guided walk's looks in such a process too (answered at the next landing, where the
aim is first read: the same walk) was built and measured: the walk's own process spent
0.5 s less CPU, but its wall time did not fall (2.08-2.33 s against 1.86-2.17 s for the 3 m
walk on two quiet cores), since the stepping slows while the other core works; not kept.
"""

from __future__ import annotations

import contextlib
import os
import pickle
import subprocess
import sys
import tempfile
from collections.abc import Callable
from typing import BinaryIO

from biped_cli.errors import FilmError

try:
    import fcntl
except ImportError:  # Windows: pipes keep their size
    fcntl = None

PIPE_BYTES = 1 << 20  # a walk's requests (the film's 146 poses are ~75 kB) fit at once


class Crew:
    """The walk's side of a crew: ``send`` requests, ``receive`` answers in order."""

    def __init__(self, module: str, what: str, first) -> None:
        """Start ``python -m module`` (``what`` names it in errors) and send it ``first``."""
        crew_in, self._to_crew = os.pipe()
        self._from_crew, crew_out = os.pipe()
        _widen(self._to_crew)  # requests queue there, not in a walk blocked on a full pipe
        self.what = what
        self._log = tempfile.TemporaryFile()
        self._proc = subprocess.Popen(
            [sys.executable, "-m", module, str(crew_in), str(crew_out)],
            pass_fds=(crew_in, crew_out), stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL, stderr=self._log)
        os.close(crew_in)
        os.close(crew_out)
        self.handed = False  # it has given its last answer and may exit by itself
        self._out = os.fdopen(self._to_crew, "wb")
        self._in = os.fdopen(self._from_crew, "rb")
        self.send(first)

    def send(self, message) -> None:
        """Hand the crew a message at once, not when a buffer fills: it works meanwhile."""
        try:
            pickle.dump(message, self._out, protocol=pickle.HIGHEST_PROTOCOL)
            self._out.flush()
        except BrokenPipeError:
            raise self.failed() from None

    def receive(self):
        """The crew's next answer (waits for it)."""
        try:
            return pickle.load(self._in)
        except (EOFError, pickle.UnpicklingError):
            raise self.failed() from None

    def end_input(self) -> None:
        """No more requests: the crew answers what it has and ends."""
        self.send(None)
        self._out.close()

    def failed(self) -> FilmError:
        """The error of a crew that stopped: its exit code and the last line it wrote."""
        self._proc.wait()
        self._log.seek(0)
        lines = self._log.read().decode(errors="replace").strip().splitlines()
        return FilmError(f"the walk's {self.what} stopped (exit {self._proc.returncode}): "
                         f"{lines[-1] if lines else 'no message'}")

    def close(self) -> None:
        """End the crew and release its pipes: it exits by itself once it has handed its
        last answer back, else (the walk failed or was stopped) it is killed at once."""
        for f in (self._out, self._in):
            with contextlib.suppress(OSError):  # a pipe the crew no longer reads
                f.close()
        try:
            self._proc.wait(timeout=10 if self.handed else 0)
        except subprocess.TimeoutExpired:
            self._proc.kill()
            self._proc.wait()
        self._log.close()


def _widen(fd: int, size: int = PIPE_BYTES) -> None:
    """Let a pipe hold ``size`` bytes where the system allows it (Linux), else leave it."""
    grow = getattr(fcntl, "F_SETPIPE_SZ", None) if fcntl is not None else None
    if grow is not None:
        with contextlib.suppress(OSError):  # above the system's pipe-max-size
            fcntl.fcntl(fd, grow, size)


def serve(work: Callable[[BinaryIO, BinaryIO], None]) -> None:
    """A crew's ``__main__``: ``work(requests, answers)`` on the pipes named by argv; a walk
    that has gone (its pipe closed) ends it quietly."""
    in_fd, out_fd = (int(a) for a in sys.argv[1:3])
    with os.fdopen(in_fd, "rb") as requests, os.fdopen(out_fd, "wb") as answers:
        try:
            work(requests, answers)
        except EOFError:  # the walk is gone: nothing to hand back
            sys.exit(0)


def answer(out: BinaryIO, message) -> None:
    """Hand the walk one answer at once."""
    pickle.dump(message, out, protocol=pickle.HIGHEST_PROTOCOL)
    out.flush()
