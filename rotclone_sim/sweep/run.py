"""Run or resume a sweep of the planner over a grid of slice locations."""

from __future__ import annotations

import json
import os
import time
from contextlib import closing
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import NotRequired, TypedDict

from rotclone_sim.errors import ConfigError
from rotclone_sim.runfolder import config_hash, folder_lock
from rotclone_sim.sweep.backends import BACKENDS, sweep_planner
from rotclone_sim.sweep.config import SweepConfig, identity_value, rows_per_cell
from rotclone_sim.sweep.records import Cell
from rotclone_sim.sweep.store import (
    append_rows,
    cell_table,
    environment,
    load_rows,
    read_sweep_manifest,
    write_cells_csv,
)


@dataclass(frozen=True)
class SweepResult:
    """Where the sweep wrote, its cells, and timing."""

    out_dir: Path
    cells: list[Cell]
    wall_s: float
    computed_cells: int


class SweepInterrupted(Exception):
    """Ctrl-C stopped a sweep; its finished cells are stored and a rerun resumes it.

    Attributes:
        out_dir: the sweep folder.
        stored_cells: cells stored in ``rows.jsonl``.
        total_cells: cells of the grid.
    """

    def __init__(self, out_dir: Path, stored_cells: int, total_cells: int) -> None:
        super().__init__(f"interrupted: {stored_cells} of {total_cells} cells stored in {out_dir}")
        self.out_dir, self.stored_cells, self.total_cells = out_dir, stored_cells, total_cells


class Session(TypedDict):
    """One run of ``run_sweep`` on a folder, as ``manifest.json`` records it.

    ``finished`` is None until it ends; an interrupted one has ``interrupted`` instead.
    ``wall_s`` and ``computed_cells`` are set when it ends either way, ``cells_per_s``
    (None when nothing was computed) when it finishes.
    """

    started: str
    backend: str
    workers: int
    environment: dict
    finished: str | None
    interrupted: NotRequired[str]
    wall_s: NotRequired[float]
    computed_cells: NotRequired[int]
    cells_per_s: NotRequired[float | None]


class Manifest(TypedDict):
    """``manifest.json``: the config identity and every session on the folder;
    ``finished`` and ``wall_s`` (all sessions) are set when the last one finishes."""

    config: dict
    sessions: list[Session]
    finished: str | None
    wall_s: NotRequired[float]


def _now() -> str:
    return datetime.now(UTC).isoformat(timespec="seconds")


def check_workers(workers: int | None) -> int:
    """Worker processes: 1 up to the cores of this machine; None means all cores."""
    cores = os.cpu_count() or 1
    if workers is None:
        return cores
    if not 1 <= workers <= cores:
        raise ConfigError(f"workers: {workers}; give 1..{cores} (this machine's cores)")
    return workers


def _previous_sessions(out_dir: Path, identity: dict) -> list[Session]:
    """The sessions of ``out_dir``'s manifest when it holds this config; [] for a new folder
    or one of another config that stores no complete cell (taken over: its rows go).
    ConfigError for a folder storing cells of another config."""
    previous = read_sweep_manifest(out_dir / "manifest.json")
    if previous is None:
        return []
    old = previous["config"]
    keys = sorted(set(old) | set(identity), key=lambda k: (k != "planner", k))  # it first
    diff = [k for k in keys if identity_value(old, k) != identity_value(identity, k)]
    if not diff:
        return previous["sessions"]
    if load_rows(out_dir, rows_per_cell(old), config_hash(old)):
        k = diff[0]
        raise ConfigError(
            f"{out_dir}: holds a sweep of another config ({k}: {identity_value(old, k)!r} "
            f"there, {identity_value(identity, k)!r} now); use another --out folder or "
            "delete it"
        )
    (out_dir / "rows.jsonl").unlink(missing_ok=True)
    return []


def run_sweep(
    config: SweepConfig,
    out_dir: Path,
    workers: int | None = None,
    backend: str = "process",
    cells_per_task: int = 9,
    progress: bool = True,
) -> SweepResult:
    """Run (or resume) a sweep into ``out_dir``, holding its lock (``folder_lock``).

    Args:
        config: the grid and planner settings.
        out_dir: the sweep folder (created; a folder storing cells of another config, or
            one another sweep is writing, raises ConfigError).
        workers: processes, 1 up to the cores of this machine (default: all cores).
        backend: a name of ``BACKENDS``: 'process', 'ray' or 'inline' (no subprocesses).
        cells_per_task: cells planned per task (the unit of work and of resuming).
        progress: report progress on stderr (``rotclone_sim.progress``): a bar on a
            terminal, else one line per finished task.

    Raises:
        SweepInterrupted: on Ctrl-C, once the workers are stopped; the rows of every
            finished task are kept.
    """
    if backend not in BACKENDS:
        raise ConfigError(f"backend: {backend!r}; use one of {sorted(BACKENDS)}")
    workers = check_workers(workers)
    sweep_planner(config)  # a bad demo fails here, before the folder is touched
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    with folder_lock(out_dir):
        return _run_locked(config, out_dir, workers, backend, cells_per_task, progress)


def _run_locked(
    config: SweepConfig,
    out_dir: Path,
    workers: int,
    backend: str,
    cells_per_task: int,
    progress: bool,
) -> SweepResult:
    manifest_path = out_dir / "manifest.json"
    identity = config.identity()
    key = config_hash(identity)
    manifest: Manifest = {
        "config": identity,
        "sessions": _previous_sessions(out_dir, identity),
        "finished": None,
    }
    session: Session = {
        "started": _now(),
        "backend": backend,
        "workers": workers,
        "environment": environment(),
        "finished": None,
    }
    rows = load_rows(out_dir, config.rows_per_cell, key)  # checked before the manifest changes
    manifest["sessions"].append(session)
    manifest_path.write_text(json.dumps(manifest, indent=1))
    done = {(r.ix, r.iy) for r in rows}
    todo = [c for c in config.cells() if (c[0], c[1]) not in done]
    tasks = [todo[i : i + cells_per_task] for i in range(0, len(todo), cells_per_task)]
    total = len(config.cells())
    t0 = time.perf_counter()
    bar = None
    if progress:
        from rotclone_sim.progress import Progress

        bar = Progress(out_dir.name, total, unit="cell", initial=total - len(todo))
    try:
        with (
            (out_dir / "rows.jsonl").open("a") as f,
            closing(BACKENDS[backend](config, tasks, workers)) as results,
        ):
            for task_rows in results:
                append_rows(f, task_rows, key)
                rows.extend(task_rows)
                if bar is not None:
                    n = len(task_rows) // config.rows_per_cell
                    bar.advance(f"sweep {out_dir.name}: {n} cells planned", n)
    except KeyboardInterrupt:
        stored = len(rows) // config.rows_per_cell
        session.update(
            {
                "interrupted": _now(),
                "wall_s": time.perf_counter() - t0,
                "computed_cells": stored - (total - len(todo)),
            }
        )
        manifest_path.write_text(json.dumps(manifest, indent=1))
        raise SweepInterrupted(out_dir, stored, total) from None
    finally:
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - t0
    cells = cell_table(rows)
    write_cells_csv(out_dir / "cells.csv", cells)
    session.update(
        {
            "finished": _now(),
            "wall_s": wall,
            "computed_cells": len(todo),
            "cells_per_s": len(todo) / wall if wall > 0 and todo else None,
        }
    )
    manifest.update(
        {
            "finished": session["finished"],
            "wall_s": sum(x.get("wall_s") or 0.0 for x in manifest["sessions"]),
        }
    )
    manifest_path.write_text(json.dumps(manifest, indent=1))
    return SweepResult(out_dir, cells, wall, len(todo))
