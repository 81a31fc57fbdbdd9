"""The one writer of every study's files, and the checks of output paths before any work.

Every file goes through ``rotclone_sim.writer`` (a temporary file in the target's folder,
fsync, ``os.replace``; never through a link), so an interrupted run never leaves a
half-written result; ``save_figure`` is its figure writer.
``check_file`` and ``check_folder`` refuse, with a ConfigError naming the flag and the fix,
a path whose kind is wrong (a folder where a file is expected, or the reverse), whose
parent is a file, or whose folder cannot be written (probed by creating a temporary file,
since ``os.access`` says yes to root everywhere); and, with an ``OutputError`` naming the
entry, a file that is a symbolic link or a folder holding one (``writer``).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from rotclone_sim.errors import ConfigError
from rotclone_sim.writer import (
    atomic_path,
    check_output_folder,
    check_target,
    write_json,
    write_text,
)

__all__ = ["atomic_path", "check_file", "check_folder", "save_figure", "write_json", "write_text"]


def check_file(path: str | Path, flag: str, suffixes: tuple[str, ...] = ()) -> Path:
    """``path`` as a file that can be written, with one of ``suffixes`` (any when empty)."""
    path = Path(path)
    if suffixes and path.suffix.lower() not in suffixes:
        raise ConfigError(
            f"{flag} {path}: unsupported file type {path.suffix or '(none)'!r}; "
            f"give a name ending in {' or '.join(suffixes)}"
        )
    if path.is_dir():
        raise ConfigError(f"{flag} {path}: is a folder; give a file name")
    _check_writable_folder(path.parent, flag, path)
    check_target(path)
    return path


def check_folder(path: str | Path, flag: str) -> Path:
    """``path`` as a folder that exists or can be created, and can be written."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise ConfigError(f"{flag} {path}: is a file; give a folder")
    _check_writable_folder(path, flag, path)
    check_output_folder(path)
    return path


def _check_writable_folder(folder: Path, flag: str, target: Path) -> None:
    """Raise unless ``folder`` is, or can be created as, a folder that takes new files."""
    existing = folder.absolute()
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        raise ConfigError(f"{flag} {target}: {existing} is a file, not a folder; give another path")
    fix = "give a path in a folder you can write"
    if not os.access(existing, os.W_OK | os.X_OK):
        raise ConfigError(f"{flag} {target}: cannot write in {existing}; {fix}")
    try:
        fd, probe = tempfile.mkstemp(dir=existing, prefix=".rotclone-probe-")
    except OSError as exc:
        raise ConfigError(
            f"{flag} {target}: cannot write in {existing} ({exc.strerror}); {fix}"
        ) from None
    os.close(fd)
    os.unlink(probe)


def save_figure(fig, path: str | Path) -> Path:
    """Save a matplotlib figure atomically (format by the suffix) and close it."""
    from rotclone_sim.show.plots import save

    return save(fig, Path(path))
