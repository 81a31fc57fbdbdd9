"""The one writer of every study's files, and the checks of output paths before any work.

``atomic_path`` gives a temporary name in the target's folder and moves it onto the target
(``os.replace``: a link there is replaced, never written through) only when writing
succeeded and the data reached the disk (fsync), so an interrupted run never leaves a
half-written result; ``write_text``, ``write_json`` and ``save_figure`` go through it.
``check_file`` and ``check_folder`` refuse, with a ConfigError naming the flag and the fix,
a path whose kind is wrong (a folder where a file is expected, or the reverse), whose
parent is a file, or whose folder cannot be written (probed by creating a temporary file,
since ``os.access`` says yes to root everywhere).
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from rotclone_sim.errors import ConfigError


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
    return path


def check_folder(path: str | Path, flag: str) -> Path:
    """``path`` as a folder that exists or can be created, and can be written."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise ConfigError(f"{flag} {path}: is a file; give a folder")
    _check_writable_folder(path, flag, path)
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


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """A temporary path next to ``path`` (same suffix, so writers pick the same format);
    on a clean exit it replaces ``path``, on an error it is removed."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}-", suffix=path.suffix)
    os.close(fd)
    tmp = Path(name)
    tmp.chmod(0o666 & ~_umask())  # mkstemp makes it 0600; give the usual mode
    try:
        yield tmp
        with tmp.open("rb") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def _umask() -> int:
    """The process umask (read by setting and restoring it)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` to ``path`` atomically; returns the path."""
    with atomic_path(path) as tmp:
        tmp.write_text(text)
    return Path(path)


def write_json(path: str | Path, doc: object) -> Path:
    """Write ``doc`` as indented JSON to ``path`` atomically; returns the path."""
    return write_text(path, json.dumps(doc, indent=1))


def save_figure(fig, path: str | Path) -> Path:
    """Save a matplotlib figure atomically (format by the suffix) and close it."""
    from rotclone_sim.show.plots import save

    with atomic_path(path) as tmp:
        save(fig, tmp)
    return Path(path)
