"""Plan 20 fixed table locations with both trackers; time per location, ratio, agreement.

Run: .venv/bin/python benchmarks/bench_plan.py   (or `make bench`)
"""

from __future__ import annotations

import time

import numpy as np

from rotclone_sim.constants import DEFAULT_DEMO
from rotclone_sim.motion.demonstration import Demonstration
from rotclone_sim.motion.trajectory import TaskTrajectory
from rotclone_sim.planning.planner import Planner, PlannerConfig

# 20 locations spread over the reachable ring and its edges, fixed once.
RADII = (0.25, 0.4, 0.55, 0.7, 0.85)
LOCATIONS = [
    (r * np.cos(a), r * np.sin(a))
    for i, r in enumerate(RADII)
    for a in np.radians([20 + 90 * k + 17 * i for k in range(4)])
]


def _time_plans(planner: Planner) -> tuple[float, list]:
    planner.plan(LOCATIONS[0])  # warm-up
    t0 = time.perf_counter()
    plans = [planner.plan(xy) for xy in LOCATIONS]
    return (time.perf_counter() - t0) / len(LOCATIONS), plans


def main() -> None:
    demo = Demonstration.from_csv(DEFAULT_DEMO)
    trajectory = TaskTrajectory.from_demo(demo)
    fast = Planner(trajectory, PlannerConfig(tracker="closed-form"))
    slow = Planner(trajectory, PlannerConfig(tracker="mink"))
    t_fast, plans_fast = _time_plans(fast)
    t_slow, plans_slow = _time_plans(slow)
    same = all(
        (a.feasible, a.reason, a.waypoint) == (b.feasible, b.reason, b.waypoint)
        and (a.cost is None) == (b.cost is None)
        and (a.cost is None or abs(a.cost - b.cost) < 1e-6)
        for pa, pb in zip(plans_fast, plans_slow, strict=True)
        for a, b in zip(pa.candidates, pb.candidates, strict=True)
    )
    feasible = sum(p.best is not None for p in plans_fast)
    print(
        f"{len(LOCATIONS)} locations x {PlannerConfig.rotations} rotations x 8 IK branches, "
        f"{len(fast.waypoints)} waypoints, {feasible} locations feasible"
    )
    print(f"closed-form tracker: {1000 * t_fast:8.1f} ms per location")
    print(f"mink tracker:        {1000 * t_slow:8.1f} ms per location")
    print(f"ratio mink / closed-form: {t_slow / t_fast:.1f}x; same verdicts and costs: {same}")


if __name__ == "__main__":
    main()
