"""Where a sweep's tasks run: a process pool, Ray, or this process (``BACKENDS``)."""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator

from rotclone_sim.errors import ConfigError
from rotclone_sim.planning.planner import Planner
from rotclone_sim.planning.registry import build_planner
from rotclone_sim.sweep.config import SweepConfig
from rotclone_sim.sweep.records import SweepRow

Task = list[tuple[int, int, float, float]]
"""Cells (ix, iy, x, y) planned together: the unit of work and of resuming."""

_WORKER_PLANNER: tuple[SweepConfig, Planner] | None = None


def sweep_planner(config: SweepConfig) -> Planner:
    """The planner of a sweep config, built once per process."""
    global _WORKER_PLANNER
    if _WORKER_PLANNER is None or _WORKER_PLANNER[0] != config:
        _WORKER_PLANNER = (config, build_planner(config.demo, config.planner_config()))
    return _WORKER_PLANNER[1]


def plan_cells(config: SweepConfig, cells: Task) -> list[SweepRow]:
    """Rows (one per cell x rotation) for a task of cells; runs in a worker."""
    planner = sweep_planner(config)
    return [
        SweepRow(
            ix=ix,
            iy=iy,
            x=x,
            y=y,
            rotation_index=s.rotation_index,
            rotation_rad=s.rotation_rad,
            feasible=s.feasible,
            reason=s.reason,
            cost=s.cost,
            start_index=s.start_index,
        )
        for ix, iy, x, y in cells
        for s in planner.best_per_rotation((x, y))
    ]


def _limit_blas_threads() -> None:
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = "1"


def _run_process_pool(config: SweepConfig, tasks: list[Task], workers: int):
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


def _run_ray(config: SweepConfig, tasks: list[Task], workers: int):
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


def _run_inline(config: SweepConfig, tasks: list[Task], workers: int):
    for task in tasks:
        yield plan_cells(config, task)


Backend = Callable[[SweepConfig, list[Task], int], Iterator[list[SweepRow]]]
BACKENDS: dict[str, Backend] = {
    "process": _run_process_pool,
    "ray": _run_ray,
    "inline": _run_inline,
}
"""Sweep backends by name: ``--backend`` choices."""
