"""Physics runs over a spawn process pool, results yielded in order as they are done."""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from typing import TypeVar

T = TypeVar("T")
R = TypeVar("R")


def ordered_map(func: Callable[[T], R], tasks: Sequence[T], workers: int) -> Iterator[R]:
    """``func`` of each task, in task order, each yielded once it and those before it are
    done; on ``workers`` spawned processes, or in this process for one worker or task
    (``func`` must then be importable by the workers: a module-level function)."""
    if workers <= 1 or len(tasks) <= 1:
        yield from map(func, tasks)
        return
    with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn")) as ex:
        yield from ex.map(func, tasks)
