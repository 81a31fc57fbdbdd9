"""The fast sweep against the straightforward one on the same cells, in one run.

Three ways on the same cells (``three_ways``), by CPU time: straightforward (mink tracker,
every candidate of every rotation fully checked: contacts at every waypoint, one query per
Python call, and between them on the executed path), fast with waypoint contacts only, and
fast with the full executed-path check (closed-form tracker, the cheapest candidate first
with an early stop, each path stopped at its first contact). The fast ones twice: storing
every rotation's best (``Planner.best_per_rotation``, ``--every-rotation``) and a cell's
best (``Planner.cheapest``, the sweep's default). Then cells/s against grid size and worker
count.

Run: .venv/bin/python benchmarks/bench_sweep.py   (or `make bench`)
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from rotclone_sim.planning.collision import Collision, collision_kind
from rotclone_sim.planning.plan import best_rotation, summarize_rotations
from rotclone_sim.sweep import SweepConfig, run_sweep

SAMPLE = [(x, y) for x in np.arange(-0.9, 0.91, 0.3) for y in np.arange(-0.9, 0.91, 0.3)]


def check_every_waypoint(checker):
    """The straightforward contact check: every waypoint, one query per call, first hit."""

    def first_collision(path):
        hits = [(k, checker.contacts(q)) for k, q in enumerate(path)]
        hits = [(k, pairs) for k, pairs in hits if pairs]
        if not hits:
            return None
        k, pairs = hits[0]
        return Collision(k, collision_kind(pairs[0]), pairs[0])

    checker.first_collision = first_collision


def _per_rotation(planner, xy, exhaustive: bool = False):
    return summarize_rotations(planner.evaluate(xy, exhaustive=exhaustive))


def _cell_best(planner, xy):
    return [planner.cheapest(xy)]


def _timed_rows(planner, rows_of, repeat: int = 1):
    """The sample's rows (``rows_of(planner, xy)`` per cell) and the median CPU time of
    ``repeat`` passes [s]."""
    rows_of(planner, SAMPLE[0])  # compiled kernels and caches warm
    times, rows = [], []
    for _ in range(repeat):
        c0 = time.process_time()
        rows = [rows_of(planner, xy) for xy in SAMPLE]
        times.append(time.process_time() - c0)
    return rows, sorted(times)[len(times) // 2]


def _agree(rows_a, rows_b) -> bool:
    """Same verdicts, reasons, rotations, start branches and costs (to 1e-6 rad) in every
    row."""
    return all(
        (a.feasible, a.reason, a.rotation_index, a.start_index)
        == (b.feasible, b.reason, b.rotation_index, b.start_index)
        and (a.cost is None) == (b.cost is None)
        and (a.cost is None or abs(a.cost - b.cost) < 1e-6)
        for ra, rb in zip(rows_a, rows_b, strict=True)
        for a, b in zip(ra, rb, strict=True)
    )


def three_ways() -> None:
    """The sample's cells three ways, by CPU time of one process: the straightforward path
    (mink, every candidate, every waypoint one query per call, plus the executed-path
    check), the fast path with waypoint contacts only (``first_collision_between`` finds
    nothing), and the fast path with the full executed-path check; the fast ones storing
    every rotation's best (``best_per_rotation``) and a cell's best (``cheapest``)."""
    straightforward = SweepConfig(tracker="mink").build()  # not sweep_planner's one a process
    check_every_waypoint(straightforward.checker)
    waypoints_only = SweepConfig().build()
    waypoints_only.checker.first_collision_between = lambda *_: None
    full = SweepConfig().build()
    n = SweepConfig.rotations
    rows_slow, t_slow = _timed_rows(
        straightforward, lambda p, xy: _per_rotation(p, xy, exhaustive=True)
    )
    print(f"sample of {len(SAMPLE)} cells x {n} rotations, CPU time of one process:")
    print(f"  straightforward (mink, all checked, executed path): {t_slow:8.2f} s")
    for label, rows_of in (("every rotation", _per_rotation), ("the cell's best", _cell_best)):
        rows_full, t_full = _timed_rows(full, rows_of, repeat=3)
        _, t_wp = _timed_rows(waypoints_only, rows_of, repeat=3)
        slow = rows_slow if rows_of is _per_rotation else [[best_rotation(r)] for r in rows_slow]
        print(f"  fast, {label}: waypoint contacts only {t_wp:6.2f} s, full check {t_full:6.2f} s")
        print(
            f"    full check / waypoint-only: {t_full / t_wp:.2f}x (goal <= 1.2); "
            f"straightforward / full check: {t_slow / t_full:.0f}x (goal >= 300); "
            f"every verdict, rotation and cost as the straightforward: {_agree(slow, rows_full)}"
        )


def scaling() -> None:
    print("fast sweep wall time (N = 16, process pool):")
    for step, workers in ((0.2, 2), (0.1, 2), (0.05, 2), (0.05, 1)):
        config = SweepConfig(step=step)
        with tempfile.TemporaryDirectory() as tmp:
            result = run_sweep(config, Path(tmp), workers=workers, progress=False)
        n = len(result.cells)
        print(
            f"  step {step:5.3f} m: {n:5d} cells, {workers} worker(s): {result.wall_s:6.1f} s, "
            f"{n / result.wall_s:6.1f} cells/s"
        )


if __name__ == "__main__":
    three_ways()
    scaling()
