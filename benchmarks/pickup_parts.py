"""The pickup loop by parts, in one run: how much of ``run_pickup``'s time is ``mj_step`` and
how much the skewer, the measurements and the rest of the loop's Python.

Each part is timed step by step inside the same run (``time.perf_counter`` around every
``mj_step``, ``Skewer.step_update`` and ``Measurements.after_step`` call), so a machine
whose speed drifts between runs moves every part alike; ``bench_physics.py``'s variants run
minutes apart. The loop against bare ``mj_step`` is ``mj_step``'s time over the loop's.
The shipped demo planned at (0.45, 0.10), both presets, after one short warm-up run;
``--repeat`` runs of each (3), each printed, then their median: on a shared machine one run's
ratio moves by +-0.01-0.02.

Run: .venv/bin/python benchmarks/pickup_parts.py [--repeat N]
"""

from __future__ import annotations

import argparse
import importlib
import statistics
import time

from rotclone_sim.physics.outcome import Measurements
from rotclone_sim.physics.skewer import Skewer
from rotclone_sim.sweep import SweepConfig, sweep_planner

PARTS = ("mj_step", "skewer", "measurements")


def _timed(spent: dict, part: str, call):
    """``call`` with its time added to ``spent[part]`` [s]."""

    def timed(*args, **kwargs):
        t0 = time.perf_counter()
        out = call(*args, **kwargs)
        spent[part] += time.perf_counter() - t0
        return out

    return timed


def parts(plan, tomato: str) -> tuple[dict, float]:
    """({part: seconds}, the run's loop seconds) of one pickup of ``plan``."""
    import mujoco  # after rotclone_sim, which chooses the GL backend

    pickup = importlib.import_module("rotclone_sim.physics.pickup")
    spent = dict.fromkeys(PARTS, 0.0)
    originals = (mujoco.mj_step, Skewer.step_update, Measurements.after_step)
    mujoco.mj_step = _timed(spent, "mj_step", originals[0])
    Skewer.step_update = _timed(spent, "skewer", originals[1])
    Measurements.after_step = _timed(spent, "measurements", originals[2])
    try:
        model = pickup.build_pickup_model("ur5", plan.target_xy, tomato)
        result = pickup.run_pickup(
            plan.path_q, plan.path_t, "ur5", plan.target_xy, tomato, model=model
        )
    finally:
        mujoco.mj_step, Skewer.step_update, Measurements.after_step = originals
    return spent, result.wall_s


def main(repeat: int) -> None:
    pickup = importlib.import_module("rotclone_sim.physics.pickup")
    plan = sweep_planner(SweepConfig()).plan((0.45, 0.10))
    for tomato in ("firm", "ripe"):
        pickup.run_pickup(plan.path_q, plan.path_t, "ur5", plan.target_xy, tomato, 0.05)
        ratios = []
        for _ in range(repeat):
            spent, loop = parts(plan, tomato)
            rest = loop - sum(spent.values())
            shares = ", ".join(f"{p} {spent[p]:.2f} s" for p in PARTS)
            ratios.append(spent["mj_step"] / loop)
            print(
                f"{tomato:4s}: loop {loop:.2f} s = {shares}, the loop's own Python {rest:.2f} s; "
                f"Python against mj_step {(loop - spent['mj_step']) / spent['mj_step']:.1%}; "
                f"the loop at {ratios[-1]:.2f} x bare mj_step",
                flush=True,
            )
        print(
            f"{tomato:4s}: the loop at {statistics.median(ratios):.3f} x bare mj_step, the median "
            f"of {repeat} runs ({min(ratios):.3f}-{max(ratios):.3f}; goal >= 0.9)",
            flush=True,
        )


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="runs of each preset (>= 1)")
    args = parser.parse_args()
    if args.repeat < 1:
        parser.error(f"--repeat {args.repeat}: give 1 or more")
    main(args.repeat)
