"""Files and folders appear whole or not at all: write to a temporary sibling, then rename.

Temporary siblings are hidden and carry the writer's process id (``.NAME.PID.*.tmp``, and
``.NAME.old-PID`` for a folder being replaced), so leftovers of a killed writer can be told
from a live one's: every folder written into (a results folder, a new run or sighting folder's
parent, a store's folder) is first cleared of dead writers' leftovers, and an earlier complete
folder that a kill left parked under its ``.old`` name is put back. The final swap of a
folder holds a lock on its parent folder, so identical runs finishing together both succeed,
one after the other.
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


_TMP = re.compile(r"\.(?P<name>.+)\.(?P<pid>\d+)\.[^.]*\.tmp")
_OLD = re.compile(r"\.(?P<name>.+)\.old-(?P<pid>\d+)")


def _leftover(path: Path, only: str | None) -> tuple[re.Match | None, bool]:
    """(the match of a hidden temporary or parked folder of a dead writer, is it parked)."""
    m_tmp, m_old = _TMP.fullmatch(path.name), _OLD.fullmatch(path.name)
    m = m_tmp or m_old
    if m is None or (only is not None and m["name"] != only) or _alive(int(m["pid"])):
        return None, False
    return m, m_old is not None


def clean_folder(folder: Path, only: str | None = None) -> None:
    """Remove what killed writers left in ``folder`` (of the target ``only``, else of any):
    their hidden temporaries; a complete folder parked under ``.NAME.old-PID`` whose target
    is missing is put back."""
    folder = Path(folder)
    try:
        entries = list(folder.iterdir())
    except OSError:
        return
    for path in entries:
        m, parked = _leftover(path, only)
        if m is None:
            continue
        target = folder / m["name"]
        try:
            if parked and not target.exists():
                os.replace(path, target)  # the complete earlier run, parked when the kill came
            elif path.is_dir() and not path.is_symlink():
                shutil.rmtree(path, ignore_errors=True)
            else:
                path.unlink(missing_ok=True)
        except OSError:  # another cleaner was first, or the folder is read-only: harmless
            continue


def clean_leftovers(target: Path) -> None:
    """Remove what killed writers of ``target`` left; restore a parked complete folder."""
    target = Path(target)
    clean_folder(target.parent, only=target.name)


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
    clean_folder(target.parent)  # every dead writer's leftovers where this one writes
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
