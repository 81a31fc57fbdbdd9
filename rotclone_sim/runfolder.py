"""A results folder on disk, for every long run (sweeps, robustness): an exclusive lock,
JSON-lines rows tagged with the hash of their config (a torn last line from a kill is
dropped, any other bad line refused), a checked ``manifest.json``, and the environment of
each session. Imports nothing of the package's subpackages, so every one of them can use it.
"""

from __future__ import annotations

import dataclasses
import fcntl
import hashlib
import json
import os
import platform
import subprocess
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Generic, TypeVar

from rotclone_sim.constants import ASSETS_DIR, DATA_ROOT, VERSION
from rotclone_sim.errors import ConfigError

T = TypeVar("T")
J = TypeVar("J")
if TYPE_CHECKING:
    from _typeshed import DataclassInstance

    R = TypeVar("R", bound=DataclassInstance)
else:
    R = TypeVar("R")

CONFIG_KEY = "config"
"""The field of a ``rows.jsonl`` line holding its ``config_hash``."""


@contextmanager
def folder_lock(out_dir: Path) -> Iterator[None]:
    """Hold an exclusive, non-blocking ``flock`` on ``out_dir/lock`` (which records the
    holder's pid) while the block runs; ConfigError when another process holds it."""
    path = Path(out_dir) / "lock"
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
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
        yield
    finally:
        os.close(fd)  # releases the lock


def config_hash(identity: dict) -> str:
    """Short hash of a config identity (e.g. ``SweepConfig.identity``), stored in every row."""
    return hashlib.sha256(json.dumps(identity, sort_keys=True).encode()).hexdigest()[:16]


def read_manifest(path: Path, config_problem: Callable[[dict], str]) -> dict | None:
    """``manifest.json`` (None when absent), checked for its shape: ``config`` an object,
    ``sessions`` a list of objects, and ``config_problem(config)`` (a message, or '' when the
    config is sound)."""
    path = Path(path)
    if not path.exists():
        return None
    try:
        doc = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        problem = "empty" if not path.read_bytes().strip() else f"not JSON ({exc})"
    else:
        problem = _manifest_problem(doc, config_problem)
    if problem:
        raise ConfigError(
            f"{path}: {problem}; delete it (the rows stay, checked by their config hash) "
            "or use another --out"
        )
    return doc


def _manifest_problem(doc: object, config_problem) -> str:
    if not isinstance(doc, dict):
        return "not a JSON object"
    config, sessions = doc.get("config"), doc.get("sessions")
    if not isinstance(config, dict):
        return "no 'config' object"
    if not isinstance(sessions, list) or not all(isinstance(x, dict) for x in sessions):
        return "no 'sessions' list of objects"
    return config_problem(config)


def demo_identity(path: Path) -> tuple[str, str]:
    """A demo file's name in a manifest (relative to ``assets/`` when shipped, e.g.
    'demos/niryo_tomato_pickup.csv', the same in a checkout and a wheel; else absolute) and
    the sha256 of the file and its JSON sidecar."""
    demo, data = Path(path).resolve(), ASSETS_DIR.resolve()
    h = hashlib.sha256(demo.read_bytes())
    sidecar = demo.with_suffix(".json")
    if sidecar.exists():
        h.update(sidecar.read_bytes())
    name = str(demo.relative_to(data) if demo.is_relative_to(data) else demo)
    return name, h.hexdigest()


def environment(**extra: object) -> dict:
    """Versions, git sha (None outside a git checkout, e.g. a wheel install), CPU, host,
    and the ``extra`` items the caller adds."""
    from importlib.metadata import PackageNotFoundError, version

    import mujoco
    import numpy

    try:
        mink = version("mink")  # mink has no __version__
    except PackageNotFoundError:
        mink = None

    try:
        sha = (
            subprocess.run(
                ["git", "rev-parse", "HEAD"],
                cwd=DATA_ROOT,
                text=True,
                capture_output=True,
                check=False,
            ).stdout.strip()
            or None
        )
    except OSError:
        sha = None
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {
        "python": sys.version.split()[0],
        "mujoco": mujoco.__version__,
        "numpy": numpy.__version__,
        "mink": mink,
        "rotclone_sim": VERSION,
        "git_sha": sha,
        "cpu": cpu,
        "cpu_count": os.cpu_count(),
        "host": platform.node(),
        **extra,
    }


def read_tagged_lines(
    path: Path, config: str, parse: Callable[[dict], T], what: str
) -> tuple[list[T], bool]:
    """The rows of a JSON-lines file whose lines all carry config hash ``config``
    (``CONFIG_KEY``), each made by ``parse`` of its fields (a ValueError: not a row), and
    whether a torn last line (a kill mid-write) was skipped. [] for a missing file; any other
    bad line raises ConfigError naming the file, the line and ``what`` the rows are of."""
    path = Path(path)
    if not path.exists():
        return [], False
    lines = path.read_text().splitlines()
    rows = [
        _parse_line(path, n, line, config, n == len(lines), parse, what)
        for n, line in enumerate(lines, 1)
    ]
    return [r for r in rows if r is not None], None in rows


def _parse_line(
    path: Path, n: int, line: str, config: str, last: bool, parse: Callable[[dict], T], what: str
) -> T | None:
    """The row of line ``n``, or None for a torn last line."""
    try:
        doc = json.loads(line)
    except json.JSONDecodeError:
        if last:
            return None  # a line torn by a kill
        problem = "not JSON"
    else:
        row_config = doc.pop(CONFIG_KEY, None) if isinstance(doc, dict) else None
        if row_config != config:
            found = f"config hash {row_config!r}" if row_config else "no config hash"
            raise ConfigError(
                f"{path}:{n}: a row of another config ({found}, this {what}'s is {config!r}); "
                "use another --out folder or delete this one"
            )
        try:
            return parse(doc)
        except ValueError as exc:
            problem = str(exc)
    raise ConfigError(
        f"{path}:{n}: not a {what} row ({problem}); delete this line (its run is recomputed) "
        "or the folder"
    )


def append_tagged(f, docs: list[dict], config: str) -> None:
    """Append JSON objects, one a line, each tagged with config hash ``config``
    (``CONFIG_KEY``), to an open file and flush them to disk."""
    f.write("".join(json.dumps({**d, CONFIG_KEY: config}) + "\n" for d in docs))
    f.flush()


def run_jobs(
    out_dir: Path,
    identity: dict,
    jobs: Sequence[J],
    work: Callable[[J], R],
    row_of: Callable[[dict], R],
    job_of: Callable[[R], J],
    *,
    workers: int = 2,
    progress: str | None = None,
    describe: Callable[[R], str] = str,
    session_extra: dict | None = None,
) -> JobRun[R]:
    """Run (or resume) ``work`` on every job into ``out_dir`` holding its lock: the rows
    (dataclasses, stored as JSON lines tagged with the hash of ``identity``) in job order,
    with the jobs computed this session and its wall time.

    ``identity`` must hold a ``kind`` (e.g. 'planners'); a manifest of another kind or a
    folder holding rows of another identity raises ConfigError. ``row_of`` parses a stored
    line (ValueError: not a row), ``job_of`` names the job of a row. With ``progress`` (a
    label) each finished job is reported (``describe``). On Ctrl-C the session is recorded as
    interrupted (the finished rows stay) and KeyboardInterrupt propagates.
    """
    from rotclone_sim.pool import ordered_map

    def now() -> str:
        return datetime.now(UTC).isoformat(timespec="seconds")

    identity = json.loads(json.dumps(identity))  # as the manifest stores it: tuples as lists
    kind = identity["kind"]
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    key = config_hash(identity)
    manifest_path, rows_path = out_dir / "manifest.json", out_dir / "rows.jsonl"
    with folder_lock(out_dir):
        sessions = _previous_sessions(out_dir, identity)
        stored, torn = read_tagged_lines(rows_path, key, row_of, kind)
        by_job = {job_of(r): r for r in stored}
        if torn or len(by_job) != len(stored):
            with rows_path.open("w") as f:
                append_tagged(f, [dataclasses.asdict(r) for r in by_job.values()], key)
        session = {
            "started": now(),
            "workers": workers,
            "environment": environment(**(session_extra or {})),
        }
        manifest = {"config": identity, "sessions": [*sessions, session]}
        manifest_path.write_text(json.dumps(manifest, indent=1))
        todo = [j for j in jobs if j not in by_job]
        bar = None
        if progress:
            from rotclone_sim.progress import Progress

            bar = Progress(progress, len(jobs), unit="job", initial=len(jobs) - len(todo))
        t0 = time.perf_counter()
        try:
            with rows_path.open("a") as f:
                for row in ordered_map(work, todo, workers):
                    append_tagged(f, [dataclasses.asdict(row)], key)
                    by_job[job_of(row)] = row
                    if bar is not None:
                        bar.advance(describe(row))
        except KeyboardInterrupt:
            session.update(interrupted=now(), wall_s=time.perf_counter() - t0)
            manifest_path.write_text(json.dumps(manifest, indent=1))
            raise
        finally:
            if bar is not None:
                bar.close()
        wall = time.perf_counter() - t0
        session.update(finished=now(), wall_s=wall, computed=len(todo))
        manifest_path.write_text(json.dumps(manifest, indent=1))
    return JobRun([by_job[j] for j in jobs], len(todo), wall)


def _previous_sessions(out_dir: Path, identity: dict) -> list[dict]:
    """The sessions of ``out_dir``'s manifest when it holds ``identity``; [] for a new
    folder; ConfigError for a manifest of another kind or rows of another config."""
    kind = identity["kind"]
    previous = read_manifest(
        out_dir / "manifest.json",
        lambda c: "" if c.get("kind") == kind else f"not a {kind} manifest",
    )
    if previous is not None and previous["config"] == identity:
        return previous["sessions"]
    rows_path = out_dir / "rows.jsonl"
    if rows_path.exists() and rows_path.stat().st_size:
        raise ConfigError(
            f"{out_dir}: holds rows of another {kind} config; use another --out folder or delete it"
        )
    return []


@dataclasses.dataclass(frozen=True)
class JobRun(Generic[R]):
    """What ``run_jobs`` returns: every job's row in job order, the jobs computed this
    session (the others were stored) and its wall time [s]."""

    rows: list[R]
    computed: int
    wall_s: float


def row_from_json(cls: type[R], doc: object) -> R:
    """A dataclass row back from its stored JSON object; ValueError names the fields when
    they are not exactly the class's (for ``read_tagged_lines``)."""
    names = {f.name for f in dataclasses.fields(cls)}
    if not isinstance(doc, dict) or set(doc) != names:
        found = sorted(doc) if isinstance(doc, dict) else type(doc).__name__
        raise ValueError(f"fields {found}, expected {sorted(names)}")
    return cls(**doc)
