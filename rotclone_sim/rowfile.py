"""A long run's rows file (``rows.jsonl``): JSON objects, one a line, each tagged with the
hash of its config (``CONFIG_KEY``); imports nothing of the package's subpackages.

The file is only ever appended (``writer.Appender``). Reading filters, it never rewrites:
``scan_rows`` streams the rows of complete jobs (a job's rows all there; the first copy of
a row kept when a resumed job stored it again); ``torn_tail`` finds a last line cut by a
kill (no newline), which is the one thing a resume may cut off. Any other bad line is a
ConfigError naming the file, the line and the field. Memory stays bounded by the rows of
the jobs not yet complete, whatever the file's size.
"""

from __future__ import annotations

import dataclasses
import json
import os
import stat
from collections.abc import Callable, Hashable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Generic, TypeVar

from rotclone_sim.errors import ConfigError

R = TypeVar("R")

CONFIG_KEY = "config"
"""The field of a ``rows.jsonl`` line holding its ``config_hash``."""
TAIL_BYTES = 1 << 16
"""How far from the end ``torn_tail`` looks for the last newline [bytes]."""


def _one(identity: dict) -> int:
    return 1


def _whole(row: Any) -> None:
    return None


def _sound(config: dict) -> str:
    return ""


@dataclass(frozen=True)
class RunFormat(Generic[R]):
    """How a kind of run stores its rows, what completes a job, and how its folder's
    config is checked.

    Attributes:
        what: what the rows are of, in messages (e.g. 'sweep').
        parse: a row from its stored JSON object (ValueError: not a row, naming the field).
        job_of: the job a row belongs to (the unit of resuming).
        to_json: a row as its JSON object (default ``dataclasses.asdict``).
        part_of: which part of its job a row is (default: a job is one row).
        parts: the parts that complete a job, of a config identity (default 1).
        file: the rows file's name in the folder.
        config_problem: what is wrong with a stored config (a message naming the field,
            or '' when it is sound).
        defaults: the value of a field a stored config leaves out (for messages).
    """

    what: str
    parse: Callable[[dict], R]
    job_of: Callable[[R], Hashable]
    to_json: Callable[[R], dict] = dataclasses.asdict  # type: ignore[assignment]
    part_of: Callable[[R], Hashable] = _whole
    parts: Callable[[dict], int] = _one
    file: str = "rows.jsonl"
    config_problem: Callable[[dict], str] = _sound
    defaults: Mapping[str, object] = field(default_factory=dict)

    def lines(self, rows: list[R], config: str) -> bytes:
        """The rows as tagged JSON lines."""
        text = "".join(json.dumps({**self.to_json(r), CONFIG_KEY: config}) + "\n" for r in rows)
        return text.encode()


def _open_regular(path: Path):
    """``path`` opened for reading in binary, never through a link or into a FIFO."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC)
    except OSError as exc:
        raise ConfigError(
            f"{path}: cannot read it ({exc.strerror}); remove it or use another --out"
        ) from None
    if not stat.S_ISREG(os.fstat(fd).st_mode):
        os.close(fd)
        raise ConfigError(f"{path}: not a regular file; remove it or use another --out")
    return os.fdopen(fd, "rb")


def torn_tail(path: Path) -> int | None:
    """The length ``path`` has without a torn last line (one with no newline: a kill cut
    it), or None when it has none (or does not exist)."""
    path = Path(path)
    if not path.exists():
        return None
    with _open_regular(path) as f:
        size = f.seek(0, os.SEEK_END)
        start = max(0, size - TAIL_BYTES)
        while True:
            f.seek(start)
            tail = f.read(size - start)
            if not tail or tail.endswith(b"\n"):
                return None
            cut = tail.rfind(b"\n")
            if cut >= 0 or start == 0:
                return start + cut + 1
            start = max(0, start - TAIL_BYTES)


def _stored_lines(path: Path) -> Iterator[tuple[int, bytes]]:
    """(line number, bytes) of every complete line of ``path`` (a torn last one left out)."""
    with _open_regular(path) as f:
        for n, raw in enumerate(f, 1):
            if raw.endswith(b"\n"):
                yield n, raw


def _row(path: Path, n: int, raw: bytes, config: str, fmt: RunFormat[R]) -> R:
    """The row of line ``n``; ConfigError when it is not one of config ``config``."""
    try:
        doc = json.loads(raw)
    except (ValueError, RecursionError) as exc:  # not UTF-8, not JSON, a number too long
        problem = f"not JSON ({exc})"
    else:
        row_config = doc.pop(CONFIG_KEY, None) if isinstance(doc, dict) else None
        if row_config != config:
            found = f"config hash {row_config!r}" if row_config else "no config hash"
            raise ConfigError(
                f"{path}:{n}: field {CONFIG_KEY}: a row of another config ({found}, this "
                f"{fmt.what}'s is {config!r}); use another --out folder, delete this one or "
                "pass --fresh"
            )
        try:
            return fmt.parse(doc)
        except ValueError as exc:
            problem = str(exc)
    raise ConfigError(
        f"{path}:{n}: not a {fmt.what} row ({problem}); delete this line (its run is "
        "recomputed) or the folder"
    )


def scan_rows(path: Path, fmt: RunFormat[R], config: str, parts: int) -> Iterator[R]:
    """The rows of complete jobs in ``path`` (a job complete with ``parts`` distinct
    parts), each job's rows yielded once it completes, the first copy of a part kept; a
    missing file has none. A torn last line is skipped; any other line that is not a row
    of config hash ``config`` raises ConfigError naming the file, the line and the field."""
    path = Path(path)
    if not path.exists():
        return
    pending: dict[Hashable, dict[Hashable, R]] = {}
    complete: set[Hashable] = set()
    for n, raw in _stored_lines(path):
        row = _row(path, n, raw, config, fmt)
        job = fmt.job_of(row)
        if job in complete:
            continue  # stored again by a resumed run
        have = pending.setdefault(job, {})
        have.setdefault(fmt.part_of(row), row)
        if len(have) >= parts:
            complete.add(job)
            yield from pending.pop(job).values()
