"""Plan the cloned pickup for one slice location and print one line per rotation.

Run: python examples/plan_one_slice.py [--x 0.45] [--y 0.10] [--rotations 16]
"""

from __future__ import annotations

import argparse
import math

from rotclone_sim import PlannerConfig, build_planner
from rotclone_sim.constants import DEFAULT_DEMO


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--x", type=float, default=0.45, help="slice centre x [m]")
    parser.add_argument("--y", type=float, default=0.10, help="slice centre y [m]")
    parser.add_argument(
        "--rotations", type=int, default=PlannerConfig.rotations, help="rotations tried"
    )
    args = parser.parse_args()

    planner = build_planner(DEFAULT_DEMO, PlannerConfig(rotations=args.rotations))
    plan = planner.plan((args.x, args.y))
    print(f"{'rot [deg]':>9}  {'best cost [rad]':>15}  verdict")
    for s in plan.rotation_summaries():
        cost = "-" if s.cost is None else f"{s.cost:.4f}"
        print(f"{math.degrees(s.rotation_rad):9.1f}  {cost:>15}  {s.reason}")
    if plan.best is None:
        print("no feasible rotation")
    else:
        print(
            f"plan: rotation {math.degrees(plan.best.rotation_rad):.1f} deg, "
            f"cost {plan.best.cost:.4f} rad"
        )


if __name__ == "__main__":
    main()
