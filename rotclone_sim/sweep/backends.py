"""Where a sweep's tasks run: a process pool, Ray, or this process (``BACKENDS``)."""

from __future__ import annotations

import itertools
import os
import signal
from collections.abc import Callable, Iterator

from rotclone_sim.errors import ConfigError
from rotclone_sim.planning.plan import RotationSummary
from rotclone_sim.planning.planner import Planner
from rotclone_sim.pool import WINDOW_PER_WORKER, map_tasks
from rotclone_sim.sweep.config import SweepConfig
from rotclone_sim.sweep.records import SweepRow, plan_summary

Task = list[tuple[int, int, float, float]]
"""Cells (ix, iy, x, y) planned together: the unit of work and of resuming."""

Work = Callable[[Task], list[SweepRow]]
"""A task's planning (``functools.partial(plan_cells, config)``)."""
Rows = Iterator[list[SweepRow]]
"""Each task's rows as it finishes; ``close()`` stops the tasks still running."""

_WORKER_PLANNER: tuple[SweepConfig, Planner] | None = None


def sweep_planner(config: SweepConfig) -> Planner:
    """The planner of a sweep config, built once per process."""
    global _WORKER_PLANNER
    if _WORKER_PLANNER is None or _WORKER_PLANNER[0] != config:
        planner = config.build()
        _WORKER_PLANNER = (config, planner)
    return _WORKER_PLANNER[1]


def cell_summaries(
    planner: Planner, xy: tuple[float, float], every_rotation: bool = False
) -> list[RotationSummary]:
    """What a sweep stores for a slice at ``xy``: for the grid planner its best rotation
    (``Planner.cheapest``), or with ``every_rotation`` one summary per rotation
    (``best_per_rotation``, the same as its ``plan``); for any other planner, whose
    ``plan`` goes beyond the grid, its plan's (``plan_summary``)."""
    if type(planner) is not Planner:
        return [plan_summary(planner.plan(xy))]
    return planner.best_per_rotation(xy) if every_rotation else [planner.cheapest(xy)]


def plan_cells(config: SweepConfig, cells: Task) -> list[SweepRow]:
    """Rows (``config.rows_per_cell`` per cell) for a task of cells; runs in a worker."""
    planner = sweep_planner(config)
    return [
        SweepRow.at(ix, iy, x, y, s)
        for ix, iy, x, y in cells
        for s in cell_summaries(planner, (x, y), config.every_rotation)
    ]


def _run_process_pool(work: Work, tasks: list[Task], workers: int) -> Rows:
    return map_tasks(work, tasks, workers, ordered=False)


def _call(work: Work, task: Task) -> list[SweepRow]:
    """A task in a Ray worker."""
    return work(task)


def _run_ray(work: Work, tasks: list[Task], workers: int) -> Rows:
    try:
        import ray
    except ImportError:
        raise ConfigError("backend: ray is not installed; pip install '.[ray]'") from None
    address = os.environ.get("RAY_ADDRESS")
    started_here = not ray.is_initialized()
    if started_here:
        # ray.init installs its own SIGTERM handler (exit 15, no resume line); the run's
        # handlers (``interrupts.Interrupts``) are put back so both signals stop it alike
        handlers = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
        ray.init(
            address=address,
            num_cpus=None if address else workers,
            include_dashboard=False,
            log_to_driver=False,
            runtime_env={"env_vars": {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}},
        )
        for signum, handler in handlers.items():
            signal.signal(signum, handler)
    remote = ray.remote(num_cpus=1)(_call)
    queue = iter(tasks)
    pending: list = []
    try:
        for task in itertools.islice(queue, WINDOW_PER_WORKER * workers):
            pending.append(remote.remote(work, task))
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            pending += [remote.remote(work, task) for task in itertools.islice(queue, 1)]
            yield ray.get(done[0])
    finally:
        if started_here:
            # shutting the cluster down stops its tasks; cancelling them first raced their
            # replies (Ray 2.61 aborts the driver with "Tried to complete task that was not
            # pending", a known cancel/reply race: ray-project/ray#54798)
            ray.shutdown()
        else:
            for ref in pending:  # left by Ctrl-C, SIGTERM or an error
                ray.cancel(ref, force=True)


def _run_inline(work: Work, tasks: list[Task], workers: int) -> Rows:
    yield from map(work, tasks)


Backend = Callable[[Work, list[Task], int], Rows]
BACKENDS: dict[str, Backend] = {
    "process": _run_process_pool,
    "ray": _run_ray,
    "inline": _run_inline,
}
"""Sweep backends by name (``--backend`` choices): ``backend(work, tasks, workers)``, the
``runfolder.run_jobs`` backend protocol."""
