"""The one module that imports PyBullet and opens its clients.

PyBullet prints its build time on import and a stray "argv[0]=" on connect; both would land in
the CLI's output, so both happen here, silenced. Everything else in ``sim`` asks this module
for a client; nothing else in the package imports pybullet.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import sys


@contextlib.contextmanager
def silent_stdout():
    """Send C-level stdout and stderr to /dev/null: PyBullet prints its build time on import
    and a stray "argv[0]=" on connect, which would land in the CLI's output and messages."""
    for stream in (sys.stdout, sys.stderr):
        if stream is not None:
            stream.flush()
    try:
        libc_flush = ctypes.CDLL(None).fflush
    except (OSError, AttributeError):  # no C library handle (e.g. Windows): flush Python only
        libc_flush = None
    saved = {}
    try:
        for fd in (1, 2):
            try:
                saved[fd] = os.dup(fd)
            except OSError:  # no such descriptor to silence
                continue
        with open(os.devnull, "w") as null:
            for fd in saved:
                os.dup2(null.fileno(), fd)
        yield
    finally:
        if libc_flush is not None:
            libc_flush(None)
        for fd, copy in saved.items():
            os.dup2(copy, fd)
            os.close(copy)


with silent_stdout():
    import pybullet
    import pybullet_data
    from pybullet_utils.bullet_client import BulletClient

__all__ = ["Client", "connect", "pybullet", "pybullet_data", "silent_stdout"]


class Client(BulletClient):
    """A ``BulletClient`` that binds each PyBullet function to its client once.

    The base class looks the function up and wraps it anew (``inspect`` and
    ``functools.partial``) on every attribute access; a walk makes about 20 calls per physics
    step, and that wrapping cost it about a fifth of raw PyBullet's stepping. ``disconnect`` is
    never kept, so the base class still marks the client closed when it is looked up.
    """

    def __getattr__(self, name: str):
        attribute = super().__getattr__(name)
        if name != "disconnect" and callable(attribute):
            self.__dict__[name] = attribute
        return attribute


def connect() -> Client:
    """A new headless (DIRECT) PyBullet client, never the global one; connect chatter silenced."""
    with silent_stdout():
        return Client(connection_mode=pybullet.DIRECT)
