"""Errors a user can fix, each carrying its exit code; the CLI prints them as one line."""

from __future__ import annotations


class BipedError(Exception):
    """A known, user-facing failure: the message says what is wrong and what to do."""

    exit_code = 2


class ConfigError(BipedError):
    """A configuration file or option is missing, malformed or out of range."""


class StoreError(BipedError):
    """The lookup store is missing data, corrupt, or of an unknown schema."""

    exit_code = 3


class DamagedTableError(StoreError):
    """One stored table is out of range or the wrong shape (the store itself is sound)."""


class StoreBusyError(StoreError):
    """The lookup store is locked by another process for longer than we wait: retry."""

    exit_code = 6


class OutputError(BipedError):
    """An output location cannot be written."""

    exit_code = 4


class FilmError(OutputError):
    """The walk's film could not be drawn: its renderer process stopped (its last line says
    why)."""


class ModelError(BipedError):
    """The robot model (URDF) is missing, malformed or lacks a named joint."""

    exit_code = 5


class NotFoundError(BipedError):
    """Detection ran but found no ball (not a crash, not a guess)."""

    exit_code = 10


class WalkFellError(BipedError):
    """The walk ended in a fall (its run folder is complete and says so)."""

    exit_code = 20


class BallLostError(BipedError):
    """The ball should be in view but detection did not find it: the walk never started."""

    exit_code = 21


class UnreachableError(BipedError):
    """The ball is behind, outside the view, too far or too far aside for a walk."""

    exit_code = 22


class MissedError(BipedError):
    """The robot stopped standing, but not in front of the ball: outside the stop band, or
    the ball was touched and moved before the stop (the simulation's truth says so)."""

    exit_code = 23
