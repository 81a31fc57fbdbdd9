"""Run or resume a sweep of the planner over a grid of slice locations."""

from __future__ import annotations

import functools
import os
from dataclasses import dataclass
from pathlib import Path

from rotclone_sim.errors import ConfigError
from rotclone_sim.models.ur5_visuals import visual_source
from rotclone_sim.runfolder import run_jobs
from rotclone_sim.sweep.backends import BACKENDS, plan_cells, sweep_planner
from rotclone_sim.sweep.config import SweepConfig
from rotclone_sim.sweep.records import Cell
from rotclone_sim.sweep.store import SWEEP_FORMAT, cell_table, write_cells_csv


@dataclass(frozen=True)
class SweepResult:
    """Where the sweep wrote, its cells, and timing."""

    out_dir: Path
    cells: list[Cell]
    wall_s: float
    computed_cells: int


def check_workers(workers: int | None) -> int:
    """Worker processes: 1 up to the cores of this machine; None means all cores."""
    cores = os.cpu_count() or 1
    if workers is None:
        return cores
    if not 1 <= workers <= cores:
        raise ConfigError(f"workers: {workers}; give 1..{cores} (this machine's cores)")
    return workers


def run_sweep(
    config: SweepConfig,
    out_dir: Path,
    workers: int | None = None,
    backend: str = "process",
    cells_per_task: int = 9,
    progress: bool = True,
) -> SweepResult:
    """Run (or resume) a sweep into ``out_dir`` (``runfolder.run_jobs``: its lock,
    manifest and resume; the rows stream to disk and back, never all held in memory).

    Args:
        config: the grid and planner settings.
        out_dir: the sweep folder (created; a folder storing cells of another config, or
            one another sweep is writing, raises ConfigError).
        workers: processes, 1 up to the cores of this machine (default: all cores).
        backend: a name of ``BACKENDS``: 'process', 'ray' or 'inline' (no subprocesses).
        cells_per_task: cells planned per task (the unit of work).
        progress: report progress on stderr (``rotclone_sim.progress``): a bar on a
            terminal, else one line per finished task.

    Raises:
        JobsInterrupted: on Ctrl-C or SIGTERM, once the workers are stopped; the rows of
            every finished task are kept.
    """
    if backend not in BACKENDS:
        raise ConfigError(f"backend: {backend!r}; use one of {sorted(BACKENDS)}")
    workers = check_workers(workers)
    sweep_planner(config)  # a bad demo fails here, before the folder is touched
    out_dir = Path(out_dir)
    name = out_dir.name

    def describe(rows: list) -> str:
        return f"sweep {name}: {len(rows) // config.rows_per_cell} cells planned"

    run = run_jobs(
        out_dir,
        config.identity(),
        config.cells(),
        functools.partial(plan_cells, config),
        fmt=SWEEP_FORMAT,
        workers=workers,
        progress=name if progress else None,
        describe=describe,
        session_extra={"ur5_visuals": visual_source("ur5")},
        batch=cells_per_task,
        backend=BACKENDS[backend],
        backend_name=backend,
        keep_rows=False,
        unit="cell",
    )
    cells = cell_table(run.stored_rows())
    write_cells_csv(out_dir / "cells.csv", cells)
    return SweepResult(out_dir, cells, run.wall_s, run.computed)
