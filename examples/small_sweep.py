"""A small sweep of the planner over a grid of slice locations, and its cost heatmap.

Run: python examples/small_sweep.py [--step 0.2] [--rotations 4] [--out results/examples/sweep]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from rotclone_sim import SweepConfig, run_sweep
from rotclone_sim.show.plots import plot_cost_map, save


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--step", type=float, default=0.2, help="grid spacing [m]")
    parser.add_argument("--rotations", type=int, default=4, help="rotations tried per cell")
    parser.add_argument("--out", default="results/examples/sweep", help="sweep folder")
    args = parser.parse_args()

    config = SweepConfig(step=args.step, rotations=args.rotations)
    result = run_sweep(config, Path(args.out), workers=1, backend="inline", progress=False)
    feasible = sum(c.feasible for c in result.cells)
    print(f"{len(result.cells)} cells, {feasible} feasible")
    fig = plot_cost_map(result.cells, f"min joint path length, best of {args.rotations}")
    print(f"wrote {save(fig, Path(args.out) / 'cost_map.png')}")


if __name__ == "__main__":
    main()
