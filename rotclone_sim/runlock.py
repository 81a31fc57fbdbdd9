"""The lock of a results folder: one writer at a time, across processes; imports nothing
of the package's subpackages."""

from __future__ import annotations

import fcntl
import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from rotclone_sim.errors import ConfigError
from rotclone_sim.writer import check_target

_HELD: dict[Path, int] = {}
"""The folders whose lock this process holds, with how many ``folder_lock`` blocks hold it
(a study that locks its folder runs its jobs there)."""


@contextmanager
def folder_lock(out_dir: Path) -> Iterator[None]:
    """Hold an exclusive, non-blocking ``flock`` on ``out_dir/lock`` (which records the
    holder's pid, opened never through a link) while the block runs; ConfigError when
    another process holds it. Re-entrant within this process."""
    path = Path(out_dir) / "lock"
    key = path.resolve()
    if key in _HELD:
        _HELD[key] += 1
        try:
            yield
        finally:
            _HELD[key] -= 1
        return
    check_target(path)
    fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            pid = os.pread(fd, 32, 0).decode(errors="replace").strip() or "?"
            raise ConfigError(
                f"{out_dir}: another run (pid {pid}) is writing here; wait for it or use "
                "another --out"
            ) from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        _HELD[key] = 1
        try:
            yield
        finally:
            del _HELD[key]
    finally:
        os.close(fd)  # releases the lock
