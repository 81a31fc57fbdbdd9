"""The grid and refined planners on a few fixed cells: time per cell, ratio, cost gain.

Run: python benchmarks/bench_planners.py
"""

from __future__ import annotations

import math
import time

from rotclone_sim.constants import DEFAULT_DEMO
from rotclone_sim.planning import PlannerConfig, build_planner

CELLS = [(0.45, 0.10), (0.30, -0.40), (-0.50, 0.20), (0.0, 0.55), (-0.35, -0.45), (0.6, 0.3)]


def main() -> None:
    config = PlannerConfig(rotations=16)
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


if __name__ == "__main__":
    main()
