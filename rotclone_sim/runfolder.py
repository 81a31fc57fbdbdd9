"""The one job runner of every long run (sweeps, regress, robustness, strategies,
planners, predictions) and its folder: an exclusive lock, JSON-lines rows tagged with the
hash of their config (``rowfile``), a checked ``manifest.json`` with one entry per session
and the environment it ran in (``provenance``), the lock (``runlock``). Imports nothing of
the package's subpackages.

What is safe: the rows are only appended and fsynced per batch (``writer.Appender``); the
manifest and every other file are replaced whole (``writer``); a resume reads the rows,
keeps those of complete jobs, and at most cuts a torn last line. Ctrl-C (or SIGTERM, which
the CLI turns into the same) stops the workers (``pool``), records the session as
interrupted and raises ``JobsInterrupted``.
"""

from __future__ import annotations

import dataclasses
import json
import time
from collections.abc import Callable, Hashable, Iterator, Sequence
from contextlib import closing
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any, Generic, TypeVar

from rotclone_sim.errors import ConfigError
from rotclone_sim.interrupts import critical
from rotclone_sim.progress import Progress
from rotclone_sim.provenance import config_hash, environment
from rotclone_sim.rowfile import RunFormat, scan_rows, torn_tail
from rotclone_sim.runlock import folder_lock
from rotclone_sim.writer import (
    Appender,
    check_output_folder,
    remove_stale_temps,
    truncate_tail,
)
from rotclone_sim.writer import write_json as _write_json

J = TypeVar("J", bound=Hashable)
R = TypeVar("R")
if TYPE_CHECKING:
    from _typeshed import DataclassInstance

    D = TypeVar("D", bound=DataclassInstance)
else:
    D = TypeVar("D")

ROWS_FILE = "rows.jsonl"
MANIFEST_FILE = "manifest.json"
Backend = Callable[[Callable[[list], list], list[list], int], Iterator[list]]
"""Where tasks run: ``backend(work, tasks, workers)`` yields each task's rows as it
finishes (``pool.map_tasks``, or the sweep's Ray); closing it stops the running tasks."""


def read_manifest(path: Path, config_problem: Callable[[dict], str]) -> dict | None:
    """``manifest.json`` (None when absent), checked for its shape: ``config`` an object,
    ``sessions`` a list of objects, and ``config_problem(config)`` (a message naming the
    field, or '' when the config is sound)."""
    from rotclone_sim.jsonio import read_json

    path = Path(path)
    if not path.exists():
        return None
    fix = "delete it (the rows stay, checked by their config hash) or use another --out"
    doc = read_json(path, str(path), fix)
    problem = _manifest_problem(doc, config_problem)
    if problem:
        raise ConfigError(f"{path}: {problem}; {fix}")
    return doc  # type: ignore[return-value]


def _manifest_problem(doc: object, config_problem: Callable[[dict], str]) -> str:
    if not isinstance(doc, dict):
        return f"not a JSON object (a JSON {type(doc).__name__})"
    config, sessions = doc.get("config"), doc.get("sessions")
    if not isinstance(config, dict):
        return "field config: not an object"
    if not isinstance(sessions, list) or not all(isinstance(x, dict) for x in sessions):
        return "field sessions: not a list of objects"
    return config_problem(config)


class JobsInterrupted(KeyboardInterrupt):
    """Ctrl-C (or SIGTERM) stopped a run once its workers were stopped; its finished jobs
    are stored and a rerun resumes it (a KeyboardInterrupt, so every caller that catches
    Ctrl-C catches it).

    Attributes:
        out_dir: the run's folder.
        stored, total: jobs stored, jobs of the run.
        unit: what a job is ('cell', 'run').
    """

    def __init__(self, out_dir: Path, stored: int, total: int, unit: str) -> None:
        super().__init__(f"interrupted: {stored} of {total} {unit}s stored in {out_dir}")
        self.out_dir, self.stored, self.total, self.unit = out_dir, stored, total, unit


@dataclasses.dataclass(frozen=True)
class JobRun(Generic[R]):
    """What ``run_jobs`` returns: every job's row in job order (empty with
    ``keep_rows=False``: ``stored_rows`` streams them), the jobs computed this session
    (the others were stored) and its wall time [s]."""

    rows: list[R]
    computed: int
    wall_s: float
    path: Path
    fmt: RunFormat[R]
    key: str
    parts: int

    def stored_rows(self) -> Iterator[R]:
        """The rows of the folder's complete jobs, streamed from disk (``rowfile``)."""
        return scan_rows(self.path, self.fmt, self.key, self.parts)


@dataclasses.dataclass(frozen=True)
class _EachJob:
    """A task of jobs run one by one (a picklable wrapper of a one-job ``work``)."""

    work: Callable[[Any], Any]

    def __call__(self, jobs: list) -> list:
        return [self.work(job) for job in jobs]


def _default_backend(work: Callable[[list], list], tasks: list[list], workers: int):
    from rotclone_sim.pool import map_tasks

    return map_tasks(work, tasks, workers)


def run_jobs(
    out_dir: Path,
    identity: dict,
    jobs: Sequence[J],
    work: Callable[[Any], Any],
    row_of: Callable[[dict], R] | None = None,
    job_of: Callable[[R], J] | None = None,
    *,
    fmt: RunFormat[R] | None = None,
    workers: int = 2,
    progress: str | None = None,
    describe: Callable[[Any], str] = str,
    session_extra: dict | None = None,
    batch: int | None = None,
    backend: Backend | None = None,
    backend_name: str = "process",
    keep_rows: bool = True,
    unit: str = "job",
) -> JobRun[R]:
    """Run (or resume) ``work`` on every job into ``out_dir`` holding its lock.

    The rows (stored as JSON lines tagged with the hash of ``identity``) are parsed by
    ``row_of`` and name their job by ``job_of``, or are described by ``fmt`` (a
    ``RunFormat``: rows of several parts a job). ``work`` takes a job and returns its row,
    or with ``batch`` a list of up to ``batch`` jobs and returns all their rows. ``backend``
    (default the process pool, ``pool.map_tasks``) runs the tasks on ``workers``
    (``backend_name`` records it in the session; ``session_extra``: more of its
    environment). With
    ``progress`` (a label) each finished task is reported: ``describe(row)`` (with
    ``batch``: ``describe(rows)``); ``unit`` names a job there and in messages.

    A folder is of the run's kind when its manifest's ``config['kind']`` is
    ``identity.get('kind')`` and ``fmt.config_problem(config)`` is ''; a folder of another
    config is refused (ConfigError naming the first field that differs) when it stores a
    complete job of it, else taken over. With ``keep_rows=False`` the rows are not held in
    memory (``JobRun.stored_rows`` streams them). Ctrl-C records the session as
    interrupted (the finished rows stay) and raises ``JobsInterrupted``.
    """
    identity = json.loads(json.dumps(identity))  # as the manifest stores it: tuples as lists
    if fmt is None:
        assert row_of is not None and job_of is not None
        fmt = RunFormat(identity["kind"], row_of, job_of)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    check_output_folder(out_dir)
    with folder_lock(out_dir):
        remove_stale_temps(out_dir)  # what a writer killed mid-write left
        state = _resume(out_dir, identity, fmt, keep_rows)
        state.manifest["unit"] = unit
        extra = session_extra or {}
        state.session.update(
            backend=backend_name, workers=workers, environment=environment(**extra)
        )
        state.save()
        todo = [j for j in jobs if j not in state.done]
        work_of_task = work if batch else _EachJob(work)
        tasks = _tasks(todo, batch or 1)
        results: Any = (backend or _default_backend)(work_of_task, tasks, workers)
        t0 = time.perf_counter()
        with Progress(
            progress or "", len(jobs), unit, len(jobs) - len(todo), enabled=bool(progress)
        ) as bar:
            try:
                for rows, n in _stored(results, state):
                    bar.advance(describe(rows if batch else rows[-1]), n)
            except KeyboardInterrupt:
                stored = sum(j in state.done for j in jobs)
                computed = stored - (len(jobs) - len(todo))
                state.end("interrupted", time.perf_counter() - t0, computed)
                raise JobsInterrupted(out_dir, stored, len(jobs), unit) from None
        wall = time.perf_counter() - t0
        state.end("finished", wall, len(todo))
    by_job = state.by_job or {}
    rows = [r for j in jobs for r in by_job.get(j, ())]
    return JobRun(rows, len(todo), wall, out_dir / fmt.file, fmt, state.key, state.parts)


def _stored(results: Any, state: _State[R]) -> Iterator[tuple[list[R], int]]:
    """Each task's rows and the number of its jobs, once they are appended to the rows
    file and counted (both or neither: ``critical``); the backend is closed (its workers
    stopped) on leaving."""
    with Appender(state.out_dir / state.fmt.file) as f, closing(results):
        for rows in results:
            with critical():
                f.append(state.fmt.lines(rows, state.key))
                state.add(rows)
            yield rows, len({state.fmt.job_of(r) for r in rows})


def _tasks(todo: list, size: int) -> list[list]:
    return [todo[i : i + size] for i in range(0, len(todo), size)]


@dataclasses.dataclass
class _State(Generic[R]):
    """A run's folder while it runs: its manifest, its session and the jobs stored."""

    out_dir: Path
    manifest: dict
    session: dict
    fmt: RunFormat[R]
    key: str
    parts: int
    done: set
    by_job: dict[Hashable, list[R]] | None

    def add(self, rows: list[R]) -> None:
        """Record a task's rows."""
        for r in rows:
            job = self.fmt.job_of(r)
            self.done.add(job)
            if self.by_job is not None:
                self.by_job.setdefault(job, []).append(r)

    def save(self) -> None:
        _write_json(self.out_dir / MANIFEST_FILE, self.manifest)

    def end(self, how: str, wall_s: float, computed: int) -> None:
        """Record the session's end ('finished' or 'interrupted') and save."""
        stamp = _now()
        self.session.update({how: stamp, "wall_s": wall_s, "computed": computed})
        if how == "finished":
            self.session["per_s"] = computed / wall_s if computed and wall_s > 0 else None
            sessions = self.manifest["sessions"]
            self.manifest.update(finished=stamp, wall_s=sum(s.get("wall_s") or 0 for s in sessions))
        self.save()


def _now() -> str:
    return datetime.now(UTC).isoformat(timespec="seconds")


def _resume(out_dir: Path, identity: dict, fmt: RunFormat[R], keep_rows: bool) -> _State[R]:
    """The folder's state before this session: its sessions, the stored jobs (the rows
    checked, a torn last line cut off), a new session started."""
    sessions = _previous_sessions(out_dir, identity, fmt)
    key, parts = config_hash(identity), fmt.parts(identity)
    path = out_dir / fmt.file
    if sessions is None:  # a folder of another config that stores no complete job
        path.unlink(missing_ok=True)
        sessions = []
    by_job: dict[Hashable, list[R]] | None = {} if keep_rows else None
    done: set = set()
    for row in scan_rows(path, fmt, key, parts):
        job = fmt.job_of(row)
        done.add(job)
        if by_job is not None:
            by_job.setdefault(job, []).append(row)
    cut = torn_tail(path)
    if cut is not None:
        truncate_tail(path, cut)
    session = {"started": _now(), "finished": None}
    manifest = {"config": identity, "sessions": [*sessions, session], "finished": None}
    return _State(out_dir, manifest, session, fmt, key, parts, done, by_job)


def _previous_sessions(out_dir: Path, identity: dict, fmt: RunFormat) -> list | None:
    """The sessions of ``out_dir``'s manifest when it holds ``identity``; [] for a new
    folder, None for one of another config storing no complete job (to take over: its
    rows go); ConfigError for a manifest of another kind or a folder storing jobs of
    another config. Reads only."""
    kind = identity.get("kind")

    def problem(config: dict) -> str:
        if config.get("kind") != kind:
            return f"field config.kind: {config.get('kind')!r}, not a {fmt.what} manifest"
        return fmt.config_problem(config)

    previous = read_manifest(out_dir / MANIFEST_FILE, problem)
    if previous is None:
        return []  # rows without a manifest are checked by their config hash
    old = previous["config"]
    if old == identity:
        return previous["sessions"]
    rows = out_dir / fmt.file
    if next(scan_rows(rows, fmt, config_hash(old), fmt.parts(old)), None) is not None:
        first = list(fmt.defaults)  # the fields a stored config may leave out come first
        keys = sorted(
            {*identity, *old}, key=lambda k: (first.index(k) if k in first else len(first), k)
        )
        k = next(k for k in keys if old.get(k) != identity.get(k))
        there, now = (fmt.defaults.get(k) if k not in d else d[k] for d in (old, identity))
        raise ConfigError(
            f"{out_dir}: holds rows of another {fmt.what} config (field {k}: "
            f"{_short(there)} there, {_short(now)} now); use another --out folder, delete "
            "it or pass --fresh"
        )
    rows.unlink(missing_ok=True)
    return []


def stored_jobs(out_dir: Path, identity: dict, fmt: RunFormat) -> int:
    """How many complete jobs of ``identity`` the run folder ``out_dir`` stores, read only
    (for ``--dry-run``); ConfigError as ``run_jobs`` would refuse the folder."""
    identity = json.loads(json.dumps(identity))
    out_dir = Path(out_dir)
    if not out_dir.is_dir() or _previous_sessions(out_dir, identity, fmt) is None:
        return 0
    rows = scan_rows(out_dir / fmt.file, fmt, config_hash(identity), fmt.parts(identity))
    return len({fmt.job_of(r) for r in rows})


def _short(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def row_from_json(cls: type[D], doc: object) -> D:
    """A dataclass row back from its stored JSON object; ValueError names the fields when
    they are not exactly the class's (for ``rowfile.RunFormat.parse``)."""
    names = {f.name for f in dataclasses.fields(cls)}
    if not isinstance(doc, dict) or set(doc) != names:
        found = sorted(doc) if isinstance(doc, dict) else type(doc).__name__
        raise ValueError(f"fields {found}, expected {sorted(names)}")
    return cls(**doc)


def discard_rows(out_dir: Path) -> list[Path]:
    """``--fresh``: remove the rows and manifest of the run folder ``out_dir`` and of its
    subfolders (a study's parts), each under its lock; returns what was removed."""
    removed = []
    out_dir = Path(out_dir)
    folders = [out_dir, *sorted(p for p in out_dir.glob("*/") if p.is_dir())]
    for folder in folders:
        names = [ROWS_FILE, MANIFEST_FILE, *(p.name for p in folder.glob("*.jsonl"))]
        targets = [folder / n for n in dict.fromkeys(names) if (folder / n).exists()]
        if not targets:
            continue
        with folder_lock(folder):
            for path in targets:
                path.unlink()
                removed.append(path)
    return removed
