"""The fast sweep against the straightforward one on the same cells, in one run.

Straightforward: mink tracker, every candidate of every rotation fully checked (contacts at
every waypoint, one query per Python call), one process. Fast: closed-form tracker, the
cheapest candidate first with an early stop, each path stopped at its first contact.
Also: the cost of the executed-path contact check (between waypoints) on the same cells,
and cells/s against grid size and worker count.

Run: .venv/bin/python benchmarks/bench_sweep.py   (or `make bench`)
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from rotclone_sim.planning.collision import Collision, collision_kind
from rotclone_sim.planning.plan import summarize_rotations
from rotclone_sim.sweep import SweepConfig, run_sweep, sweep_planner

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


def compare_on_sample() -> None:
    fast = sweep_planner(SweepConfig())
    slow = sweep_planner(SweepConfig(tracker="mink"))
    check_every_waypoint(slow.checker)
    fast.best_per_rotation(SAMPLE[0])
    times = []
    for _ in range(3):  # the fast path is short: the median of 3 runs against noise
        t0 = time.perf_counter()
        fast_rows = [fast.best_per_rotation(xy) for xy in SAMPLE]
        times.append(time.perf_counter() - t0)
    t_fast = sorted(times)[1]
    t0 = time.perf_counter()
    slow_rows = [summarize_rotations(slow.evaluate(xy, exhaustive=True)) for xy in SAMPLE]
    t_slow = time.perf_counter() - t0
    agree = all(
        (a.feasible, a.reason, a.start_index) == (b.feasible, b.reason, b.start_index)
        and (a.cost is None) == (b.cost is None)
        and (a.cost is None or abs(a.cost - b.cost) < 1e-6)
        for ra, rb in zip(fast_rows, slow_rows, strict=True)
        for a, b in zip(ra, rb, strict=True)
    )
    print(f"sample of {len(SAMPLE)} cells x {SweepConfig.rotations} rotations (one process each):")
    print(f"  straightforward (mink, all checked): {t_slow:8.2f} s")
    print(f"  fast (closed-form, early stop):     {t_fast:8.2f} s (median of 3)")
    print(f"  ratio: {t_slow / t_fast:.0f}x; every verdict and cost agrees: {agree}")


def executed_path_cost() -> None:
    """The sample's cells with the contact check between waypoints and without it (the
    checker's ``first_collision_between`` replaced by one that finds nothing)."""
    with_check = sweep_planner(SweepConfig())
    without = sweep_planner(SweepConfig())
    without.checker.first_collision_between = lambda *_: None
    times = {}
    for name, planner in (("with", with_check), ("without", without)):
        planner.best_per_rotation(SAMPLE[0])
        t0 = time.perf_counter()
        for xy in SAMPLE:
            planner.best_per_rotation(xy)
        times[name] = time.perf_counter() - t0
    n = SweepConfig.rotations
    print(f"executed-path check, {len(SAMPLE)} cells x {n} rotations (one process):")
    print(
        f"  without: {times['without']:6.2f} s; with: {times['with']:6.2f} s; "
        f"ratio {times['with'] / times['without']:.2f}"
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
    compare_on_sample()
    executed_path_cost()
    scaling()
