"""The runner's comparison: the best plan of every feasible rotation, run in physics.

The point of the benchmark: rotations change the cost, not the outcome of the pickup.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from rotclone_sim.physics.pickup import PickupResult, perturbed_slice_xy, run_pickup
from rotclone_sim.physics.pool import ordered_map


@dataclass(frozen=True)
class RotationOutcome:
    """One rotation: its best candidate and what the physics made of it."""

    rotation_index: int
    rotation_rad: float
    start_index: int
    cost: float
    result: PickupResult


def _run(args) -> PickupResult:
    q, t, slice_xy, tomato = args
    return run_pickup(q, t, "ur5", slice_xy, tomato)


def compare_rotations(
    planner,
    target_xy: tuple[float, float],
    tomato: str = "firm",
    seed: int = 0,
    slice_error_m: float = 0.0,
    workers: int = 2,
    on_outcome: Callable[[RotationOutcome, int], None] | None = None,
) -> list[RotationOutcome]:
    """Plan at ``target_xy``; run each feasible rotation's cheapest candidate in physics.

    Args:
        planner: a ``rotclone_sim.planning.planner.Planner``.
        target_xy: slice location (x, y) [m].
        tomato: preset name.
        seed, slice_error_m: the slice's position error (``pickup.perturbed_slice_xy``).
        workers: processes for the physics runs (1: in this process).
        on_outcome: called with each outcome, in rotation order, as soon as it and the
            ones before it are done, and the number of runs (for progress).
    """
    plan = planner.plan(target_xy)
    by_key = {(v.rotation_index, v.start_index): v for v in plan.candidates}
    verdicts = [
        by_key[(s.rotation_index, s.start_index)] for s in plan.rotation_summaries() if s.feasible
    ]
    slice_xy = perturbed_slice_xy(plan.target_xy, seed, slice_error_m)
    tasks = []
    for v in verdicts:
        t, q = planner.dense_path(plan.target_xy, v)
        tasks.append((q, t, slice_xy, tomato))
    outcomes = []
    for v, r in zip(verdicts, ordered_map(_run, tasks, workers), strict=True):
        outcome = RotationOutcome(v.rotation_index, v.rotation_rad, v.start_index, v.cost, r)
        outcomes.append(outcome)
        if on_outcome is not None:
            on_outcome(outcome, len(tasks))
    return outcomes
