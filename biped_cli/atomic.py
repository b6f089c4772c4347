"""Files and folders appear whole or not at all: write to a temporary sibling, then rename.

Temporary siblings are hidden and carry the writer's process id (``.NAME.PID.*.tmp``, and
``.NAME.old-PID`` for a folder being replaced), so leftovers of a killed writer can be told
from a live one's: the next write of the same target removes them, and puts back an earlier
complete folder that a kill left parked under its ``.old`` name. The final swap of a folder
holds a lock on its parent folder, so identical runs finishing together both succeed, one
after the other.
"""

from __future__ import annotations

import fcntl
import os
import re
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from biped_cli.errors import OutputError


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # someone else's live process
        return True
    return True


def clean_leftovers(target: Path) -> None:
    """Remove what killed writers of ``target`` left; restore a parked complete folder."""
    target = Path(target)
    try:
        siblings = list(target.parent.iterdir())
    except OSError:
        return
    name = re.escape(target.name)
    tmp_re = re.compile(rf"\.{name}\.(\d+)\..*\.tmp")
    old_re = re.compile(rf"\.{name}\.old-(\d+)")
    for path in siblings:
        m_tmp, m_old = tmp_re.fullmatch(path.name), old_re.fullmatch(path.name)
        m = m_tmp or m_old
        if m is None or _alive(int(m.group(1))):
            continue
        if m_old and not target.exists():
            os.replace(path, target)  # the complete earlier run, parked when the kill came
        elif path.is_dir() and not path.is_symlink():
            shutil.rmtree(path, ignore_errors=True)
        else:
            path.unlink(missing_ok=True)


def _raise_output_error(exc: BaseException, target: Path) -> None:
    """A disk fault while writing ``target`` becomes one line naming it (exit code 4)."""
    if isinstance(exc, OSError) and not isinstance(exc, OutputError):
        why = exc.strerror or str(exc)
        raise OutputError(f"cannot write {target}: {why}; nothing half-written was kept "
                          "(free disk space or check the folder's permissions)") from None


@contextmanager
def atomic_path(target: Path) -> Iterator[Path]:
    """Yield a temporary path beside ``target``; rename it onto ``target`` on success."""
    target = Path(target)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.{os.getpid()}.", suffix=".tmp",
                                   dir=target.parent)
    except OSError as exc:
        _raise_output_error(exc, target)
        raise
    os.close(fd)
    os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; outputs are ordinary files
    try:
        yield Path(tmp)
        os.replace(tmp, target)
    except BaseException as exc:
        Path(tmp).unlink(missing_ok=True)
        _raise_output_error(exc, target)
        raise


def write_text(target: Path, text: str) -> None:
    """Write ``text`` to ``target`` atomically."""
    with atomic_path(target) as tmp:
        tmp.write_text(text, encoding="utf-8")


@contextmanager
def _locked(target: Path) -> Iterator[None]:
    """Hold an exclusive lock on ``target``'s parent folder (no lock file is left behind)."""
    fd = os.open(target.parent, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)  # closing releases the lock


@contextmanager
def atomic_dir(target: Path) -> Iterator[Path]:
    """Yield a temporary folder beside ``target``; on success it replaces ``target`` whole.

    On any failure, Ctrl-C included, the temporary folder is removed and an existing
    ``target`` is left as it was.
    """
    target = Path(target)
    clean_leftovers(target)
    try:
        tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.{os.getpid()}.", suffix=".tmp",
                                    dir=target.parent))
    except OSError as exc:
        _raise_output_error(exc, target)
        raise
    os.chmod(tmp, 0o777 & ~_umask())
    try:
        yield tmp
        with _locked(target):
            if target.exists():
                old = target.with_name(f".{target.name}.old-{os.getpid()}")
                os.replace(target, old)
                os.replace(tmp, target)
                shutil.rmtree(old, ignore_errors=True)
            else:
                os.replace(tmp, target)
    except BaseException as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        _raise_output_error(exc, target)
        raise
