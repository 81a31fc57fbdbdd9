"""Grid sweeps of the planner over slice locations, on a process pool or Ray, resumable.

A sweep folder holds ``manifest.json`` (config, versions, host, and the start, end, wall
time and cells/s of each session that worked on it; ``wall_s`` is their total), ``rows.jsonl`` (one
JSON object per cell x rotation, appended and flushed as tasks finish) and, when done,
``cells.csv`` (the best over rotations per cell). Started again on the same folder, a
sweep skips the cells whose rows are all there; a folder of a different config is refused.
"""

from __future__ import annotations

import csv
import hashlib
import json
import math
import os
import platform
import subprocess
import sys
import time
from collections.abc import Iterator
from dataclasses import asdict, dataclass
from datetime import UTC, datetime
from pathlib import Path

from rotclone_sim.demo import SHIPPED_DEMOS
from rotclone_sim.errors import ConfigError
from rotclone_sim.robots import PROJECT_ROOT

CELL_COLUMNS = (
    "x",
    "y",
    "feasible",
    "best_cost",
    "best_rotation_rad",
    "best_rotation_index",
    "best_start",
    "reason",
)


@dataclass(frozen=True)
class SweepConfig:
    """What a sweep computes (everything that changes its numbers).

    Attributes:
        xmin, xmax, ymin, ymax: grid bounds of slice centres [m] (inclusive).
        step: grid spacing [m].
        rotations: N rotations per cell (1: the unrotated Figure 3; 16: Figure 4).
        tracker: 'closed-form' or 'mink'.
        cost: cost name of ``rotclone_sim.costs``.
        demo: recording (CSV + JSON sidecar) or pose file.
    """

    xmin: float = -1.0
    xmax: float = 1.0
    ymin: float = -1.0
    ymax: float = 1.0
    step: float = 0.025
    rotations: int = 16
    tracker: str = "closed-form"
    cost: str = "path_length"
    demo: str = str(SHIPPED_DEMOS["tilt"])

    def __post_init__(self) -> None:
        for name in ("xmin", "xmax", "ymin", "ymax", "step"):
            if not math.isfinite(getattr(self, name)):
                raise ConfigError(f"{name}: {getattr(self, name)!r}; give a finite number [m]")
        if not self.step > 0:
            raise ConfigError(f"step: {self.step}; give a positive grid spacing [m]")
        if self.xmax < self.xmin or self.ymax < self.ymin:
            raise ConfigError("xmax/ymax: below xmin/ymin; give min <= max")
        if not Path(self.demo).is_file():
            raise ConfigError(f"demo: {self.demo} does not exist; give a recording CSV")
        from rotclone_sim.planner import PlannerConfig

        PlannerConfig(rotations=self.rotations, tracker=self.tracker, cost=self.cost)

    def axis(self, lo: float, hi: float) -> list[float]:
        n = int(math.floor((hi - lo) / self.step + 1e-9)) + 1
        return [round(lo + i * self.step, 10) for i in range(n)]

    def cells(self) -> list[tuple[int, int, float, float]]:
        """(ix, iy, x, y) of every cell, row by row."""
        xs, ys = self.axis(self.xmin, self.xmax), self.axis(self.ymin, self.ymax)
        return [(ix, iy, x, y) for iy, y in enumerate(ys) for ix, x in enumerate(xs)]

    def identity(self) -> dict:
        """The config as stored in the manifest, with the demo file's content hash."""
        doc = asdict(self)
        doc["demo"] = str(
            Path(self.demo).resolve().relative_to(PROJECT_ROOT)
            if Path(self.demo).resolve().is_relative_to(PROJECT_ROOT)
            else Path(self.demo).resolve()
        )
        doc["demo_sha256"] = _demo_hash(Path(self.demo))
        return doc


def _demo_hash(path: Path) -> str:
    h = hashlib.sha256(path.read_bytes())
    sidecar = path.with_suffix(".json")
    if sidecar.exists():
        h.update(sidecar.read_bytes())
    return h.hexdigest()


# ----------------------------------------------------------------------------- workers

_WORKER_PLANNER = None


def sweep_planner(config: SweepConfig):
    """The planner of a sweep config, built once per process."""
    global _WORKER_PLANNER
    if _WORKER_PLANNER is None or _WORKER_PLANNER[0] != config:
        from rotclone_sim.demo import Demonstration
        from rotclone_sim.planner import Planner, PlannerConfig
        from rotclone_sim.trajectory import TaskTrajectory

        path = Path(config.demo)
        trajectory = (
            TaskTrajectory.from_demo(Demonstration.from_csv(path))
            if path.with_suffix(".json").exists()
            else TaskTrajectory.from_pose_csv(path)
        )
        planner = Planner(
            trajectory,
            PlannerConfig(rotations=config.rotations, tracker=config.tracker, cost=config.cost),
        )
        _WORKER_PLANNER = (config, planner)
    return _WORKER_PLANNER[1]


def plan_cells(config: SweepConfig, cells: list[tuple[int, int, float, float]]) -> list[dict]:
    """Rows (one per cell x rotation) for a task of cells; runs in a worker."""
    planner = sweep_planner(config)
    rows = []
    for ix, iy, x, y in cells:
        for s in planner.best_per_rotation((x, y)):
            rows.append(
                {
                    "ix": ix,
                    "iy": iy,
                    "x": x,
                    "y": y,
                    "rotation_index": s.rotation_index,
                    "rotation_rad": s.rotation_rad,
                    "feasible": s.feasible,
                    "reason": s.reason,
                    "cost": s.cost,
                    "start_index": s.start_index,
                }
            )
    return rows


def _limit_blas_threads() -> None:
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = "1"


def _run_process_pool(config, tasks, workers) -> Iterator[list[dict]]:
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    _limit_blas_threads()
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(
        max_workers=workers, mp_context=context, initializer=_limit_blas_threads
    ) as pool:
        futures = [pool.submit(plan_cells, config, task) for task in tasks]
        for future in as_completed(futures):
            yield future.result()


def _run_ray(config, tasks, workers) -> Iterator[list[dict]]:
    try:
        import ray
    except ImportError:
        raise ConfigError("backend: ray is not installed; pip install '.[ray]'") from None
    address = os.environ.get("RAY_ADDRESS")
    started_here = not ray.is_initialized()
    if started_here:
        ray.init(
            address=address,
            num_cpus=None if address else workers,
            include_dashboard=False,
            log_to_driver=False,
            runtime_env={"env_vars": {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}},
        )
    try:
        remote = ray.remote(num_cpus=1)(plan_cells)
        pending = [remote.remote(config, task) for task in tasks]
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            yield ray.get(done[0])
    finally:
        if started_here:
            ray.shutdown()


def _run_inline(config, tasks, workers) -> Iterator[list[dict]]:
    for task in tasks:
        yield plan_cells(config, task)


BACKENDS = {"process": _run_process_pool, "ray": _run_ray, "inline": _run_inline}


# ----------------------------------------------------------------------------- the store


def _environment() -> dict:
    import mink
    import mujoco
    import numpy

    from rotclone_sim import __version__

    try:
        sha = (
            subprocess.run(
                ["git", "rev-parse", "HEAD"],
                cwd=PROJECT_ROOT,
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
        "mink": getattr(mink, "__version__", "unknown"),
        "rotclone_sim": __version__,
        "git_sha": sha,
        "cpu": cpu,
        "cpu_count": os.cpu_count(),
        "host": platform.node(),
    }


def load_rows(out_dir: Path, rotations: int) -> list[dict]:
    """Rows of complete cells in ``rows.jsonl``; a torn last line and rows of cells that
    lack some rotation are dropped (the file is rewritten without them)."""
    path = Path(out_dir) / "rows.jsonl"
    if not path.exists():
        return []
    rows = []
    for line in path.read_text().splitlines():
        try:
            rows.append(json.loads(line))
        except json.JSONDecodeError:
            continue  # a line torn by a kill
    per_cell: dict[tuple[int, int], set[int]] = {}
    for r in rows:
        per_cell.setdefault((r["ix"], r["iy"]), set()).add(r["rotation_index"])
    complete = {c for c, ks in per_cell.items() if len(ks) == rotations}
    kept = [r for r in rows if (r["ix"], r["iy"]) in complete]
    seen, unique = set(), []
    for r in kept:
        key = (r["ix"], r["iy"], r["rotation_index"])
        if key not in seen:
            seen.add(key)
            unique.append(r)
    if len(unique) != len(rows):
        path.write_text("".join(json.dumps(r) + "\n" for r in unique))
    return unique


def cell_table(rows: list[dict]) -> list[dict]:
    """Per cell, the best rotation (cheapest feasible; else the most advanced failure)."""
    from rotclone_sim.planner import cost_key, progress_rank

    per_cell: dict[tuple[int, int], list[dict]] = {}
    for r in rows:
        per_cell.setdefault((r["iy"], r["ix"]), []).append(r)
    cells = []
    for key in sorted(per_cell):
        group = per_cell[key]
        best = min(
            group,
            key=lambda r: (
                -progress_rank(r["reason"]),
                cost_key(r["cost"]),
                r["rotation_index"],
            ),
        )
        cells.append(
            {
                "x": best["x"],
                "y": best["y"],
                "feasible": int(best["feasible"]),
                "best_cost": best["cost"] if best["feasible"] else None,
                "best_rotation_rad": best["rotation_rad"] if best["feasible"] else None,
                "best_rotation_index": best["rotation_index"] if best["feasible"] else None,
                "best_start": best["start_index"] if best["feasible"] else None,
                "reason": best["reason"],
            }
        )
    return cells


def write_cells_csv(path: Path, cells: list[dict]) -> Path:
    with Path(path).open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(CELL_COLUMNS)
        for c in cells:
            writer.writerow(
                [
                    "" if c[k] is None else (repr(c[k]) if isinstance(c[k], float) else c[k])
                    for k in CELL_COLUMNS
                ]
            )
    return Path(path)


def read_cells_csv(path: Path) -> list[dict]:
    """Cells back from ``cells.csv`` (numbers as floats/ints, empty as None)."""
    out = []
    with Path(path).open(newline="") as f:
        for row in csv.DictReader(f):
            cell = {}
            for k in CELL_COLUMNS:
                v = row[k]
                if k == "reason":
                    cell[k] = v
                elif v == "":
                    cell[k] = None
                elif k in ("feasible", "best_rotation_index", "best_start"):
                    cell[k] = int(v)
                else:
                    cell[k] = float(v)
            out.append(cell)
    return out


@dataclass(frozen=True)
class SweepResult:
    """Where the sweep wrote, its cells, and timing."""

    out_dir: Path
    cells: list[dict]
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
        backend: 'process', 'ray' or 'inline' (no subprocesses).
        cells_per_task: cells planned per task (the unit of work and of resuming).
        progress: show a progress bar on stderr.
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
    if manifest_path.exists():
        old = json.loads(manifest_path.read_text()).get("config", {})
        diff = [k for k in sorted(set(old) | set(identity)) if old.get(k) != identity.get(k)]
        if diff:
            k = diff[0]
            raise ConfigError(
                f"{out_dir}: holds a sweep of another config ({k}: {old.get(k)!r} there, "
                f"{identity.get(k)!r} now); use another --out folder or delete it"
            )
    previous = json.loads(manifest_path.read_text()) if manifest_path.exists() else {}
    manifest = {
        "config": identity,
        "environment": _environment(),
        "sessions": previous.get("sessions", []),
        "finished": None,
    }
    session = {
        "started": datetime.now(UTC).isoformat(timespec="seconds"),
        "backend": backend,
        "workers": workers,
        "finished": None,
    }
    manifest["sessions"].append(session)
    manifest_path.write_text(json.dumps(manifest, indent=1))

    rows = load_rows(out_dir, config.rotations)
    done = {(r["ix"], r["iy"]) for r in rows}
    todo = [c for c in config.cells() if (c[0], c[1]) not in done]
    tasks = [todo[i : i + cells_per_task] for i in range(0, len(todo), cells_per_task)]
    t0 = time.perf_counter()
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(
            total=len(config.cells()),
            initial=len(config.cells()) - len(todo),
            unit="cell",
            desc=out_dir.name,
            file=sys.stderr,
            smoothing=0.1,
        )
    with (out_dir / "rows.jsonl").open("a") as f:
        for task_rows in BACKENDS[backend](config, tasks, workers):
            f.write("".join(json.dumps(r) + "\n" for r in task_rows))
            f.flush()
            rows.extend(task_rows)
            if bar is not None:
                bar.update(len(task_rows) // config.rotations)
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
