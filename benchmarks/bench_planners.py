"""The grid and refined planners on a few fixed cells: time per cell, ratio, cost gain;
then tube (eps 10 mm, delta 10 deg) and freeyaw with their graph sizes, against the
published ladder-graph figure of descartes_light (50 waypoints x 100 samples: 0.70 s build
+ 0.05 s search).

Run: NUMBA_NUM_THREADS=1 python benchmarks/bench_planners.py
"""

from __future__ import annotations

import math
import statistics
import time

from rotclone_sim.constants import DEFAULT_DEMO
from rotclone_sim.planning import PlannerConfig, build_planner

CELLS = [(0.45, 0.10), (0.30, -0.40), (-0.50, 0.20), (0.0, 0.55), (-0.35, -0.45), (0.6, 0.3)]


def main() -> None:
    config = PlannerConfig()
    grid, refined = (build_planner(DEFAULT_DEMO, config, n) for n in ("grid", "refined"))
    grid.plan(CELLS[0]), refined.plan(CELLS[0])  # warm-up
    t_grid = t_refined = 0.0
    for xy in CELLS:
        t0 = time.perf_counter()
        g = grid.plan(xy)
        t1 = time.perf_counter()
        r = refined.plan(xy)
        t_grid, t_refined = t_grid + t1 - t0, t_refined + time.perf_counter() - t1
        if g.best is None:
            print(f"({xy[0]:+.2f}, {xy[1]:+.2f}) m: no feasible plan")
            continue
        print(
            f"({xy[0]:+.2f}, {xy[1]:+.2f}) m: grid {g.best.cost:.4f} rad at "
            f"{math.degrees(g.best.rotation_rad):5.1f} deg, refined {r.best.cost:.4f} rad at "
            f"{math.degrees(r.best.rotation_rad):5.1f} deg, gain {r.gain:.4f} rad, "
            f"{r.evaluations} extra rotations"
        )
    n = len(CELLS)
    print(
        f"per cell: grid {1000 * t_grid / n:.1f} ms, refined {1000 * t_refined / n:.1f} ms, "
        f"ratio refined / grid {t_refined / t_grid:.1f}x"
    )


def ladders() -> None:
    """Median time per cell of tube and freeyaw, with graph sizes beside each."""
    config = PlannerConfig()
    for name in ("tube", "freeyaw"):
        planner = build_planner(DEFAULT_DEMO, config, name)
        planner.plan(CELLS[0])  # warm-up (numba compile)
        times = []
        for xy in CELLS:
            t0 = time.perf_counter()
            plan = planner.plan(xy)
            times.append(time.perf_counter() - t0)
            g = plan.graph
            cost = "none" if plan.best is None else f"{plan.best.cost:.4f} rad"
            print(
                f"{name} ({xy[0]:+.2f}, {xy[1]:+.2f}) m: {cost}, {times[-1]:.2f} s, graph "
                f"{g.get('layers')} layers x {g.get('samples')} samples "
                f"({g.get('nodes')} nodes, {g.get('edges')} edges, {g.get('solves')} solves)"
            )
        print(f"{name}: median {statistics.median(times):.2f} s per cell")
    print("descartes_light (published): 50 x 100 ladder, 0.70 s build + 0.05 s search")


if __name__ == "__main__":
    main()
    ladders()
