"""A small sweep from Python: the planner over a coarse grid, with its maps (the study that
``rotclone sweep`` runs).

Run: python examples/small_sweep.py [--step 0.2] [--rotations 4] [--out results/examples/sweep]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from rotclone_sim import SweepConfig
from rotclone_sim.studies import SweepStudyConfig, run_sweep_study


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--step", type=float, default=0.2, help="grid spacing [m]")
    parser.add_argument("--rotations", type=int, default=4, help="rotations tried per cell")
    parser.add_argument("--out", default="results/examples/sweep", help="sweep folder")
    args = parser.parse_args()

    config = SweepStudyConfig(SweepConfig(step=args.step, rotations=args.rotations))
    result = run_sweep_study(config, Path(args.out), workers=1, backend="inline", progress=False)
    print(result.text)
    print("wrote", ", ".join(p.name for p in result.written))


if __name__ == "__main__":
    main()
