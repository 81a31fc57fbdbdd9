"""The one writer of every file the package writes; imports nothing of its subpackages.

- ``write_bytes`` / ``write_text`` / ``write_json`` and ``atomic_path`` (for writers that
  take a path: figures, videos, meshes): a temporary file in the target's folder
  (``mkstemp``: created, never opened through a link), fsync, ``os.replace`` onto the
  target, fsync of the folder. A kill at any moment leaves the old file or the new one,
  never a mix; a failed write leaves the old file and no temporary one.
- ``Appender``: the one file that grows, a run's ``rows.jsonl``, opened with
  ``O_APPEND | O_NOFOLLOW``; each batch is written and fsynced, and a batch the disk
  refused is cut off again (``ftruncate``), so no torn line is left behind.
- ``truncate_tail``: cuts a torn last line (what a kill mid-batch leaves) and nothing else.
- ``check_output_folder``: a folder holding a symbolic link or a special file (a FIFO, a
  socket, a device) in it or its subfolders is refused before any work; no write follows a link.

Every failure of the disk (ENOSPC, EFBIG, EDQUOT) or of permissions is one ``OutputError``
naming the file and the bytes being written. ``checkpoint`` marks the points inside each
critical section where the tests kill the process (``on_checkpoint``).
"""

from __future__ import annotations

import errno
import json
import os
import re
import stat
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

from rotclone_sim.errors import OutputError

on_checkpoint: Callable[[str, Path], None] | None = None
"""Called at every ``checkpoint`` (None: nothing happens); the tests kill the process
there to prove each critical section leaves a folder that resumes."""

OUTPUT_ERRNOS = {errno.ENOSPC, errno.EFBIG, errno.EDQUOT, errno.EROFS, errno.EACCES, errno.EPERM}
"""The errors of writing that are the machine's, not the program's: one line, no
traceback."""
SPECIAL_FILES = {stat.S_IFIFO: "a FIFO", stat.S_IFSOCK: "a socket", stat.S_IFCHR: "a device"}
TEMP_MARK = ".tmp-"
"""What names a temporary file of ``atomic_path``: ``.<stem>.tmp-XXXXXXXX<suffix>``."""
_TEMP = re.compile(r"\..*\.tmp-[a-z0-9_]{8}(\.[A-Za-z0-9]+)?")


def checkpoint(name: str, path: Path) -> None:
    """A point inside a critical section (e.g. 'write.temp': the temporary file of
    ``path`` is written, nothing replaced yet), reported to ``on_checkpoint``."""
    if on_checkpoint is not None:
        on_checkpoint(name, path)


def output_error(exc: OSError, path: Path, nbytes: int) -> OutputError:
    """The one-line error of a failed write of ``nbytes`` bytes to ``path``."""
    if exc.errno in (errno.ENOSPC, errno.EDQUOT, errno.EFBIG):
        what = "the disk is full" if exc.errno != errno.EFBIG else "the file size limit is hit"
        fix = "free some space or give another --out"
    else:
        what, fix = "cannot write there", "give a folder you can write"
    return OutputError(
        f"{path}: {what} writing {nbytes} bytes ({exc.strerror}); nothing was changed; {fix}"
    )


def check_target(path: Path) -> None:
    """Raise ``OutputError`` unless ``path`` is absent, a regular file or a folder (a
    symbolic link or a special file there is refused, naming it)."""
    try:
        mode = os.lstat(path).st_mode
    except (FileNotFoundError, NotADirectoryError):
        return
    if stat.S_ISLNK(mode):
        raise OutputError(
            f"{path}: is a symbolic link (to {os.readlink(path)}); rotclone never writes "
            "through one: remove it or give another --out"
        )
    kind = SPECIAL_FILES.get(stat.S_IFMT(mode), "a block device")
    if not (stat.S_ISREG(mode) or stat.S_ISDIR(mode)):
        raise OutputError(f"{path}: is {kind}, not a regular file; remove it or give another --out")


def check_output_folder(folder: Path) -> None:
    """Refuse (``OutputError``, one line naming the entry) an output folder holding a
    symbolic link or a special file, in it or in its subfolders (a study's parts); a
    missing folder is fine."""
    folder = Path(folder)
    if not folder.is_dir():  # the folder itself may be reached through a link: the user's
        return
    for entry in os.scandir(folder):
        check_target(Path(entry.path))
        if entry.is_dir(follow_symlinks=False):  # a part of a study (planners: plans/)
            for inner in os.scandir(entry.path):
                check_target(Path(inner.path))


def remove_stale_temps(folder: Path) -> list[Path]:
    """Remove the temporary files that a killed writer left in ``folder`` (regular files
    named as ``atomic_path`` names them; call it holding the folder's lock); returns them."""
    removed = []
    for entry in os.scandir(folder):
        if _TEMP.fullmatch(entry.name) and entry.is_file(follow_symlinks=False):
            os.unlink(entry.path)
            removed.append(Path(entry.path))
    return removed


def _fsync_folder(folder: Path) -> None:
    fd = os.open(folder, os.O_RDONLY | os.O_DIRECTORY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _umask() -> int:
    """The process umask (read by setting and restoring it)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """A temporary path next to ``path`` (same suffix, so writers pick the same format)
    that the block writes; on a clean exit it is fsynced and replaces ``path``, on an error
    it is removed. A link or special file at ``path`` is refused before anything is written."""
    path = Path(path)
    check_target(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        fd, name = tempfile.mkstemp(
            dir=path.parent, prefix=f".{path.stem}{TEMP_MARK}", suffix=path.suffix
        )
    except OSError as exc:
        raise output_error(exc, path, 0) from None
    os.close(fd)
    tmp = Path(name)
    try:
        tmp.chmod(0o666 & ~_umask())  # mkstemp makes it 0600; give the usual mode
        try:
            yield tmp
            checkpoint("write.temp", path)
            fd = os.open(tmp, os.O_RDONLY | os.O_NOFOLLOW)
            try:
                os.fsync(fd)
            finally:
                os.close(fd)
        except OSError as exc:
            if exc.errno not in OUTPUT_ERRNOS:
                raise
            size = tmp.stat().st_size if tmp.exists() else 0
            raise output_error(exc, path, size) from None
        checkpoint("write.synced", path)
        os.replace(tmp, path)
        checkpoint("write.replaced", path)
        _fsync_folder(path.parent)
    finally:
        tmp.unlink(missing_ok=True)


def write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (``atomic_path``); returns the path."""
    with atomic_path(path) as tmp:
        fd = os.open(tmp, os.O_WRONLY | os.O_NOFOLLOW)
        try:
            _write_all(fd, data, Path(path))
        finally:
            os.close(fd)
    return Path(path)


def _write_all(fd: int, data: bytes, path: Path) -> None:
    """Write every byte of ``data`` to ``fd``; an OutputError names ``path`` and the
    bytes."""
    view = memoryview(data)
    try:
        while view:
            view = view[os.write(fd, view) :]
    except OSError as exc:
        if exc.errno not in OUTPUT_ERRNOS:
            raise
        raise output_error(exc, path, len(data)) from None


def write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically; returns the path."""
    return write_bytes(path, text.encode())


def write_json(path: str | Path, doc: object) -> Path:
    """Write ``doc`` as indented JSON to ``path`` atomically; returns the path."""
    return write_text(path, json.dumps(doc, indent=1))


class Appender:
    """``path`` opened for appending batches of bytes (``O_APPEND | O_NOFOLLOW``, created
    when missing): each ``append`` is written and fsynced; a batch the disk refuses is cut
    off again, so the file never ends in a torn batch of this writer."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        check_target(self.path)
        flags = os.O_WRONLY | os.O_APPEND | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC
        try:
            self._fd = os.open(self.path, flags, 0o666)
        except OSError as exc:
            raise output_error(exc, self.path, 0) from None

    def append(self, data: bytes) -> None:
        """Append ``data`` and fsync it; OutputError (the file as it was) when refused."""
        start = os.fstat(self._fd).st_size
        try:
            _write_all(self._fd, data, self.path)
        except BaseException:
            os.ftruncate(self._fd, start)  # no torn batch, whatever stopped it
            raise
        checkpoint("append.written", self.path)
        try:
            os.fsync(self._fd)
        except OSError as exc:
            os.ftruncate(self._fd, start)
            if exc.errno not in OUTPUT_ERRNOS:
                raise
            raise output_error(exc, self.path, len(data)) from None
        checkpoint("append.synced", self.path)

    def close(self) -> None:
        os.close(self._fd)

    def __enter__(self) -> Appender:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def truncate_tail(path: Path, length: int) -> None:
    """Cut ``path`` to ``length`` bytes (a torn last line off), fsynced."""
    checkpoint("rows.truncate", path)
    fd = os.open(path, os.O_WRONLY | os.O_NOFOLLOW | os.O_CLOEXEC)
    try:
        os.ftruncate(fd, length)
        os.fsync(fd)
    finally:
        os.close(fd)
    checkpoint("rows.truncated", path)
