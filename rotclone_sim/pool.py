"""The one worker pool of every long run: spawned processes, results yielded as they are
done, and stopped at once when the consumer stops (Ctrl-C, SIGTERM, an error, ``close``).

Workers ignore SIGINT (the parent stops them), run BLAS on one thread, and on Linux die
with their parent (``PR_SET_PDEATHSIG``), so even a parent killed by SIGKILL leaves no
worker computing. Stopping terminates the workers (SIGTERM), waits ``STOP_GRACE_S`` and
kills what is left: no child process outlives the pool.

Within ``shared_workers()`` the calls of ``map_tasks`` with the same number of workers run
on one set of workers, started once (a study that maps twice pays the start-up once, and
the workers keep what they cached).
"""

from __future__ import annotations

import collections
import contextlib
import itertools
import multiprocessing
import os
import signal
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from typing import TypeVar

T = TypeVar("T")
R = TypeVar("R")

WINDOW_PER_WORKER = 2
"""Tasks submitted and not yet returned, per worker: enough to keep the workers busy, few
enough that a stopped run has little queued work to cancel."""
STOP_GRACE_S = 1.0
"""How long stopped workers get to exit on SIGTERM before they are killed [s]."""
BLAS_THREADS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def limit_blas_threads() -> None:
    """One BLAS thread in this process and the processes it starts (one per core)."""
    for var in BLAS_THREADS:
        os.environ[var] = "1"


def _die_with_parent() -> None:
    """Ask Linux to kill this process when its parent dies (no-op elsewhere)."""
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def init_worker(parent: int) -> None:
    """A pool worker of process ``parent``: BLAS at one thread, Ctrl-C left to the parent
    (which stops it), and dead with its parent."""
    limit_blas_threads()
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _die_with_parent()
    if os.getppid() != parent:  # the parent died before the request took effect
        os._exit(1)


def stop_processes(processes: Sequence[multiprocessing.process.BaseProcess]) -> None:
    """Terminate ``processes``, give them ``STOP_GRACE_S`` to exit, kill the rest, reap all."""
    for p in processes:
        if p.is_alive():
            p.terminate()
    deadline = time.monotonic() + STOP_GRACE_S
    for p in processes:
        p.join(max(0.0, deadline - time.monotonic()))
    for p in processes:
        if p.is_alive():
            p.kill()
        p.join()


def map_tasks(
    func: Callable[[T], R], tasks: Sequence[T], workers: int, ordered: bool = True
) -> Iterator[R]:
    """``func`` of each task, in task order (``ordered``) or as each is done, on
    ``workers`` spawned processes (``func`` importable by them: a module-level function or
    a ``functools.partial`` of one), or in this process for one worker or task. Leaving
    the loop early (an error, Ctrl-C, ``close()``) stops the workers at once."""
    if workers <= 1 or len(tasks) <= 1:
        yield from map(func, tasks)
        return
    if _shared is None:
        pool = _start(min(workers, len(tasks)))
    else:
        pool = _shared.get(workers) or _start(workers)
        _shared[workers] = pool
    try:
        queue = iter(tasks)
        with _sigint_held():  # the first submissions start the workers
            pending = collections.deque(
                pool.submit(func, task)
                for task in itertools.islice(queue, WINDOW_PER_WORKER * workers)
            )
        while pending:
            if ordered:
                done = pending.popleft()
            else:
                done = next(iter(wait(pending, return_when=FIRST_COMPLETED)[0]))
                pending.remove(done)
            result = done.result()
            pending.extend(pool.submit(func, task) for task in itertools.islice(queue, 1))
            yield result
    except BaseException:
        if _shared is not None:
            _shared.pop(workers, None)
        _stop(pool)
        raise
    if _shared is None:
        pool.shutdown()


_shared: dict[int, ProcessPoolExecutor] | None = None
"""Inside ``shared_workers``: the running pools by number of workers; else None."""


@contextlib.contextmanager
def shared_workers() -> Iterator[None]:
    """Within this block ``map_tasks`` calls with the same ``workers`` share one pool (its
    workers started at the first call), shut down on leaving; a call that stops (an error,
    Ctrl-C) stops the pool's workers at once, and the next call starts new ones."""
    global _shared
    outer, _shared = _shared, {}
    try:
        yield
    except BaseException:
        for pool in _shared.values():
            _stop(pool)
        raise
    finally:
        pools, _shared = _shared, outer
        for pool in pools.values():
            pool.shutdown()


def _start(workers: int) -> ProcessPoolExecutor:
    """``workers`` spawned processes (``init_worker``), BLAS at one thread in each."""
    limit_blas_threads()
    return ProcessPoolExecutor(
        max_workers=workers,
        mp_context=multiprocessing.get_context("spawn"),
        initializer=init_worker,
        initargs=(os.getpid(),),
    )


@contextlib.contextmanager
def _sigint_held() -> Iterator[None]:
    """SIGINT blocked in this thread while workers are spawned: a spawned process inherits
    the signal mask, so a Ctrl-C while a worker imports cannot raise there (it printed a
    ``KeyboardInterrupt`` traceback from ``spawn_main`` after the resume line); this process
    receives the held signal on leaving."""
    held = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, held)


def _stop(pool: ProcessPoolExecutor) -> None:
    """Cancel the queued tasks, stop the running ones (``stop_processes``), then wait for
    the executor's manager thread. Left running, it races the interpreter's exit: CPython
    3.11 closes the thread's wake-up pipe at exit while the thread may still write to it,
    and 1 exit in 30 printed an ``OSError: Bad file descriptor`` traceback after the resume
    line. With its workers gone the thread has nothing left to wait for; the join's bound
    (``STOP_GRACE_S``) is a hang guard only."""
    processes = list((pool._processes or {}).values())
    manager = pool._executor_manager_thread
    pool.shutdown(wait=False, cancel_futures=True)
    stop_processes(processes)
    if manager is not None:
        manager.join(STOP_GRACE_S)
