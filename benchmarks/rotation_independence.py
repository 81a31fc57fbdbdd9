"""Rotation independence: the shipped demo at every feasible rotation of 6 spread cells,
both presets, in physics; prints the success rate per cell with its 95 % Wilson interval.

Resumable: rows go to ``--out`` (one JSON line per run), finished (cell, preset) pairs are
skipped on a restart.

Run: .venv/bin/python benchmarks/rotation_independence.py [--out FILE] [--workers K]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from rotclone_sim.constants import DEFAULT_DEMO
from rotclone_sim.planning import PlannerConfig, build_planner
from rotclone_sim.studies.rotations import (
    intervals_agree,
    rotation_rates,
    rotation_table_markdown,
    run_rotation_set,
)

CELLS = [(0.45, 0.10), (0.30, -0.40), (-0.50, 0.20), (0.0, 0.55), (-0.35, -0.45), (0.60, -0.15)]
"""The first six spread locations of the pickup tests (tests/test_pickup.py SPREAD)."""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results/rotation/rows.jsonl"))
    parser.add_argument("--workers", type=int, default=1)
    args = parser.parse_args()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    planner = build_planner(DEFAULT_DEMO, PlannerConfig())

    def report(row: dict) -> None:
        print(
            f"{tuple(row['xy'])} {row['tomato']} rotation {row['rotation_deg']:.1f} deg: "
            f"{row['outcome']} ({row['carried_fraction']:.3f})",
            flush=True,
        )

    rows = run_rotation_set(planner, CELLS, path=args.out, workers=args.workers, on_row=report)
    print(rotation_table_markdown(rows), end="")
    for by in ("cell", "rotation"):
        print(f"intervals agree by {by}: {intervals_agree(rotation_rates(rows, by))}")


if __name__ == "__main__":
    main()
