"""Where a sweep's tasks run: a process pool, Ray, or this process (``BACKENDS``)."""

from __future__ import annotations

import itertools
import os
import signal
from collections.abc import Callable, Generator, Iterator
from typing import TypeVar

from rotclone_sim.errors import ConfigError
from rotclone_sim.planning.plan import RotationSummary
from rotclone_sim.planning.planner import Planner
from rotclone_sim.sweep.config import SweepConfig
from rotclone_sim.sweep.records import SweepRow, plan_summary

Task = list[tuple[int, int, float, float]]
"""Cells (ix, iy, x, y) planned together: the unit of work and of resuming."""

Rows = Generator[list[SweepRow], None, None]
"""Each task's rows as it finishes; ``close()`` stops the tasks still running."""

WINDOW_PER_WORKER = 2
"""Tasks submitted and not yet returned, per worker: enough to keep the workers busy, few
enough that an interrupted sweep has little queued work to cancel."""

Handle = TypeVar("Handle")

_WORKER_PLANNER: tuple[SweepConfig, Planner] | None = None


def sweep_planner(config: SweepConfig) -> Planner:
    """The planner of a sweep config, built once per process."""
    global _WORKER_PLANNER
    if _WORKER_PLANNER is None or _WORKER_PLANNER[0] != config:
        planner = config.build()
        _WORKER_PLANNER = (config, planner)
    return _WORKER_PLANNER[1]


def cell_summaries(planner: Planner, xy: tuple[float, float]) -> list[RotationSummary]:
    """What a sweep stores for a slice at ``xy``: for the grid planner itself, one summary
    per rotation (``best_per_rotation``, the same as its ``plan``); for any other planner,
    whose ``plan`` goes beyond the grid, one: its plan's (``plan_summary``)."""
    if type(planner) is Planner:
        return planner.best_per_rotation(xy)
    return [plan_summary(planner.plan(xy))]


def plan_cells(config: SweepConfig, cells: Task) -> list[SweepRow]:
    """Rows (``config.rows_per_cell`` per cell) for a task of cells; runs in a worker."""
    planner = sweep_planner(config)
    return [
        SweepRow.at(ix, iy, x, y, s)
        for ix, iy, x, y in cells
        for s in cell_summaries(planner, (x, y))
    ]


def _limit_blas_threads() -> None:
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = "1"


def _init_worker() -> None:
    """A pool worker: BLAS at 1 thread, and Ctrl-C left to the parent, which stops it."""
    _limit_blas_threads()
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _windowed(
    tasks: list[Task],
    window: int,
    submit: Callable[[Task], Handle],
    next_done: Callable[[list[Handle]], tuple[list[SweepRow], list[Handle]]],
) -> Iterator[list[SweepRow]]:
    """Task rows as they finish, with at most ``window`` tasks submitted and not yet
    returned: ``submit`` starts a task, ``next_done`` waits for one of the pending and
    returns its rows and the others."""
    queue = iter(tasks)
    pending = [submit(task) for task in itertools.islice(queue, window)]
    while pending:
        rows, pending = next_done(pending)
        pending += [submit(task) for task in itertools.islice(queue, 1)]
        yield rows


def _run_process_pool(config: SweepConfig, tasks: list[Task], workers: int) -> Rows:
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait

    if not tasks:
        return

    def next_done(pending: list[Future]) -> tuple[list[SweepRow], list[Future]]:
        first = next(iter(wait(pending, return_when=FIRST_COMPLETED)[0]))
        return first.result(), [f for f in pending if f is not first]

    _limit_blas_threads()
    pool = ProcessPoolExecutor(
        max_workers=min(workers, len(tasks)),
        mp_context=multiprocessing.get_context("spawn"),
        initializer=_init_worker,
    )
    try:
        window = WINDOW_PER_WORKER * workers
        yield from _windowed(tasks, window, lambda t: pool.submit(plan_cells, config, t), next_done)
    except BaseException:  # Ctrl-C, the consumer closing early, or a task's error
        processes = list((pool._processes or {}).values())
        pool.shutdown(wait=False, cancel_futures=True)
        for process in processes:  # stop the running tasks too
            process.terminate()
        for process in processes:
            process.join()
        raise
    pool.shutdown()


def _run_ray(config: SweepConfig, tasks: list[Task], workers: int) -> Rows:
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
    pending: list = []

    def submit(task: Task):
        pending.append(remote.remote(config, task))
        return pending[-1]

    def next_done(refs: list) -> tuple[list[SweepRow], list]:
        done, rest = ray.wait(refs, num_returns=1)
        pending.remove(done[0])
        return ray.get(done[0]), rest

    try:
        remote = ray.remote(num_cpus=1)(plan_cells)
        yield from _windowed(tasks, WINDOW_PER_WORKER * workers, submit, next_done)
    finally:
        for ref in pending:  # left by Ctrl-C or an error
            ray.cancel(ref, force=True)
        if started_here:
            ray.shutdown()


def _run_inline(config: SweepConfig, tasks: list[Task], workers: int) -> Rows:
    for task in tasks:
        yield plan_cells(config, task)


Backend = Callable[[SweepConfig, list[Task], int], Rows]
BACKENDS: dict[str, Backend] = {
    "process": _run_process_pool,
    "ray": _run_ray,
    "inline": _run_inline,
}
"""Sweep backends by name: ``--backend`` choices."""
