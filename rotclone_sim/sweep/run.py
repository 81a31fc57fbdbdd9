"""Run or resume a sweep of the planner over a grid of slice locations."""

from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

from rotclone_sim.errors import ConfigError
from rotclone_sim.sweep.backends import BACKENDS
from rotclone_sim.sweep.config import SweepConfig
from rotclone_sim.sweep.records import Cell
from rotclone_sim.sweep.store import (
    append_rows,
    cell_table,
    environment,
    load_rows,
    write_cells_csv,
)


@dataclass(frozen=True)
class SweepResult:
    """Where the sweep wrote, its cells, and timing."""

    out_dir: Path
    cells: list[Cell]
    wall_s: float
    computed_cells: int


def run_sweep(
    config: SweepConfig,
    out_dir: Path,
    workers: int | None = None,
    backend: str = "process",
    cells_per_task: int = 9,
    progress: bool = True,
) -> SweepResult:
    """Run (or resume) a sweep into ``out_dir``.

    Args:
        config: the grid and planner settings.
        out_dir: the sweep folder (created; a folder of another config raises ConfigError).
        workers: processes (default: all cores).
        backend: a name of ``BACKENDS``: 'process', 'ray' or 'inline' (no subprocesses).
        cells_per_task: cells planned per task (the unit of work and of resuming).
        progress: report progress on stderr (``rotclone_sim.progress``): a bar on a terminal, else
            one line per finished task.
    """
    if backend not in BACKENDS:
        raise ConfigError(f"backend: {backend!r}; use one of {sorted(BACKENDS)}")
    workers = workers or os.cpu_count() or 1
    if workers < 1:
        raise ConfigError(f"workers: {workers}; give at least 1")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    manifest_path = out_dir / "manifest.json"
    identity = config.identity()
    previous = json.loads(manifest_path.read_text()) if manifest_path.exists() else {}
    if previous:
        old = previous.get("config", {})
        diff = [k for k in sorted(set(old) | set(identity)) if old.get(k) != identity.get(k)]
        if diff:
            k = diff[0]
            raise ConfigError(
                f"{out_dir}: holds a sweep of another config ({k}: {old.get(k)!r} there, "
                f"{identity.get(k)!r} now); use another --out folder or delete it"
            )
    manifest = {"config": identity, "sessions": previous.get("sessions", []), "finished": None}
    session = {
        "started": datetime.now(UTC).isoformat(timespec="seconds"),
        "backend": backend,
        "workers": workers,
        "environment": environment(),
        "finished": None,
    }
    manifest["sessions"].append(session)
    manifest_path.write_text(json.dumps(manifest, indent=1))

    rows = load_rows(out_dir, config.rotations)
    done = {(r.ix, r.iy) for r in rows}
    todo = [c for c in config.cells() if (c[0], c[1]) not in done]
    tasks = [todo[i : i + cells_per_task] for i in range(0, len(todo), cells_per_task)]
    t0 = time.perf_counter()
    bar = None
    if progress:
        from rotclone_sim.progress import Progress

        n_cells = len(config.cells())
        bar = Progress(out_dir.name, n_cells, unit="cell", initial=n_cells - len(todo))
    with (out_dir / "rows.jsonl").open("a") as f:
        for task_rows in BACKENDS[backend](config, tasks, workers):
            append_rows(f, task_rows)
            rows.extend(task_rows)
            if bar is not None:
                n = len(task_rows) // config.rotations
                bar.advance(f"sweep {out_dir.name}: {n} cells planned", n)
    if bar is not None:
        bar.close()
    wall = time.perf_counter() - t0
    cells = cell_table(rows)
    write_cells_csv(out_dir / "cells.csv", cells)
    session.update(
        finished=datetime.now(UTC).isoformat(timespec="seconds"),
        wall_s=wall,
        computed_cells=len(todo),
        cells_per_s=len(todo) / wall if wall > 0 and todo else None,
    )
    manifest.update(
        finished=session["finished"],
        wall_s=sum(x.get("wall_s") or 0.0 for x in manifest["sessions"]),
    )
    manifest_path.write_text(json.dumps(manifest, indent=1))
    return SweepResult(out_dir, cells, wall, len(todo))
