"""The rotation comparison: the best plan of every feasible rotation, run in physics, and
the rates of the rotation-independence check (``benchmarks/rotation_independence.py``).

The point of the benchmark: rotations change the cost, not the outcome of the pickup. A
planner other than ``grid`` plans beyond the grid rotations (its plan's candidates are the
grid's); its own chosen path runs too, as ``pickup`` runs it.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from rotclone_sim.errors import ConfigError
from rotclone_sim.models.tomato import TomatoPreset
from rotclone_sim.physics.pickup import PickupResult, perturbed_slice_xy, run_pickup
from rotclone_sim.physics.place import PlaceResult
from rotclone_sim.pool import map_tasks
from rotclone_sim.studies.plan import PLACE_ROBOTS
from rotclone_sim.studies.rates import wilson_interval
from rotclone_sim.writer import Appender

if TYPE_CHECKING:
    from rotclone_sim.planning.plan import Plan


@dataclass(frozen=True)
class RotationOutcome:
    """One rotation: its best candidate and what the physics made of it.

    ``planner`` is 'grid' for a grid rotation's best candidate, or the name of the planner
    whose chosen path ran (``Plan.planner_name``; its rotation may lie between the grid's).
    """

    rotation_index: int
    rotation_rad: float
    start_index: int
    cost: float
    result: PickupResult
    planner: str = "grid"
    place: PlaceResult | None = None
    """A pick and place's place (``result`` is then its pickup), else None."""


def _run(args) -> PickupResult:
    q, t, slice_xy, tomato, robot = args
    return run_pickup(q, t, robot, slice_xy, tomato)


def _run_place(args) -> PlaceResult:
    from rotclone_sim.physics.pick_place import run_pick_place

    q, t, slice_xy, tomato, (times, plate_xy) = args
    return run_pick_place(q, t, times, slice_xy, plate_xy, tomato)


def compare_rotations(
    planner,
    target_xy: tuple[float, float],
    tomato: str | TomatoPreset = "firm",
    seed: int = 0,
    slice_error_m: float = 0.0,
    workers: int = 2,
    on_outcome: Callable[[RotationOutcome, int], None] | None = None,
    rotation_indices: Sequence[int] | None = None,
    plan: Plan | None = None,
    with_plan_path: bool = True,
    place: tuple | None = None,
) -> list[RotationOutcome]:
    """Plan at ``target_xy``; run each feasible rotation's cheapest candidate in physics,
    then, for a planner other than ``grid``, its plan's own path (``plan.path_q``).

    Args:
        planner: a planner of ``rotclone_sim.planning.PLANNERS``.
        target_xy: slice location (x, y) [m].
        tomato: the slice: a preset or its name.
        seed, slice_error_m: the slice's position error (``pickup.perturbed_slice_xy``).
        workers: processes for the physics runs (1: in this process).
        on_outcome: called with each outcome, in order, as soon as it and the ones before
            it are done, and the number of runs (for progress).
        rotation_indices: run only these rotations (those of them that are feasible; the
            plan's path when its ``rotation_index`` is one of them).
        plan: ``planner.plan(target_xy)`` when already made (not planned again).
        with_plan_path: also run a non-grid plan's chosen path (the last outcome, its
            ``planner`` the plan's name).
        place: a pick and place's (``PlaceTimes``, plate target (x, y)): each run is then a
            pick and place (the planner's take planned with that target).
    """
    plan = planner.plan(target_xy) if plan is None else plan
    by_key = {(v.rotation_index, v.start_index): v for v in plan.candidates}
    verdicts = [
        by_key[(s.rotation_index, s.start_index)]
        for s in plan.rotation_summaries()
        if s.feasible and (rotation_indices is None or s.rotation_index in rotation_indices)
    ]
    slice_xy = perturbed_slice_xy(plan.target_xy, seed, slice_error_m)
    robot = plan.config.get("robot", "ur5")
    if place and robot not in PLACE_ROBOTS:
        raise ConfigError(
            f"robot: {robot}; the pick and place runs only {', '.join(PLACE_ROBOTS)} so far"
        )
    tasks = []
    runs = [(v, "grid") for v in verdicts]
    for v in verdicts:
        t, q = planner.dense_path(plan.target_xy, v)
        tasks.append((q, t, slice_xy, tomato, place) if place else (q, t, slice_xy, tomato, robot))
    best = plan.best
    if (
        with_plan_path
        and plan.planner_name != "grid"
        and best is not None
        and (rotation_indices is None or best.rotation_index in rotation_indices)
    ):
        runs.append((best, plan.planner_name))
        own = (plan.path_q, plan.path_t, slice_xy, tomato)
        tasks.append((*own, place) if place else (*own, robot))
    outcomes = []
    run: Callable[[tuple], PickupResult | PlaceResult] = _run_place if place else _run
    for (v, name), r in zip(runs, map_tasks(run, tasks, workers), strict=True):
        assert v.cost is not None  # feasible candidates have a cost
        placed = r if isinstance(r, PlaceResult) else None
        pickup = r.pickup if isinstance(r, PlaceResult) else r
        outcome = RotationOutcome(
            v.rotation_index, v.rotation_rad, v.start_index, v.cost, pickup, name, placed
        )
        outcomes.append(outcome)
        if on_outcome is not None:
            on_outcome(outcome, len(tasks))
    return outcomes


def run_rotation_set(
    planner,
    cells: Sequence[tuple[float, float]],
    presets: Sequence[str] = ("firm", "ripe"),
    path: Path | None = None,
    rotation_indices: Sequence[int] | None = None,
    workers: int = 1,
    on_row: Callable[[dict], None] | None = None,
) -> list[dict]:
    """Every feasible rotation of every cell on every preset, one row each (cell, preset,
    rotation, outcome). With ``path``, rows already in it (one JSON line each) are kept
    and the new ones appended as each (cell, preset) finishes: a cut run resumes. Only the
    grid rotations run (``compare_rotations(with_plan_path=False)``), whatever the
    planner."""
    done: dict[tuple, dict] = {}
    if path is not None and Path(path).exists():
        for line in Path(path).read_text().splitlines():
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                continue  # a line cut by an interrupted run
            done[(tuple(row["xy"]), row["tomato"], row["rotation_index"])] = row
    rows = []
    for xy in cells:
        for tomato in presets:
            mine = [r for k, r in done.items() if k[0] == tuple(xy) and k[1] == tomato]
            if mine and (
                rotation_indices is None
                or {r["rotation_index"] for r in mine} >= set(rotation_indices)
            ):
                rows.extend(sorted(mine, key=lambda r: r["rotation_index"]))
                continue
            new = [
                {
                    "xy": list(xy),
                    "tomato": tomato,
                    "rotation_index": o.rotation_index,
                    "rotation_deg": math.degrees(o.rotation_rad),
                    "outcome": o.result.outcome,
                    "success": o.result.success,
                    "carried_fraction": o.result.carried_fraction,
                }
                for o in compare_rotations(
                    planner,
                    xy,
                    tomato,
                    workers=workers,
                    rotation_indices=rotation_indices,
                    with_plan_path=False,
                )
            ]
            if path is not None:
                with Appender(path) as f:
                    f.append("".join(json.dumps(r) + "\n" for r in new).encode())
            for r in new:
                if on_row is not None:
                    on_row(r)
            rows.extend(new)
    return rows


def rotation_rates(rows: list[dict], by: str) -> dict:
    """Success rate with its 95 % Wilson interval per group of ``rows``: ``by='cell'``
    (cell and preset, over the cell's feasible rotations) or ``by='rotation'`` (rotation
    index and preset, over the cells). Returns {group: (successes, n, low, high)}."""
    groups: dict[tuple, list[bool]] = {}
    for r in rows:
        key = (tuple(r["xy"]) if by == "cell" else r["rotation_index"], r["tomato"])
        groups.setdefault(key, []).append(bool(r["success"]))
    out = {}
    for key, ok in groups.items():
        low, high = wilson_interval(sum(ok), len(ok))
        out[key] = (sum(ok), len(ok), low, high)
    return out


def intervals_agree(rates: dict) -> bool:
    """Whether every interval of ``rotation_rates`` shares a common rate with every other
    (the largest lower bound is below the smallest upper bound)."""
    return max(v[2] for v in rates.values()) <= min(v[3] for v in rates.values())


def rotation_table_markdown(rows: list[dict]) -> str:
    """Per cell and preset: held / feasible rotations with the Wilson interval."""
    rates = rotation_rates(rows, "cell")
    presets = sorted({k[1] for k in rates})
    cells = list(dict.fromkeys(k[0] for k in rates))
    lines = [
        "| cell (x, y) [m] | "
        + " | ".join(f"{p}: held / rotations [95 % Wilson]" for p in presets)
        + " |",
        "|---|" + "---|" * len(presets),
    ]
    for xy in cells:
        cells_text = []
        for p in presets:
            k, n, lo, hi = rates.get((xy, p), (0, 0, 0.0, 1.0))
            cells_text.append(f"{k}/{n} [{lo:.2f}, {hi:.2f}]" if n else "-")
        lines.append(f"| ({xy[0]:.2f}, {xy[1]:.2f}) | " + " | ".join(cells_text) + " |")
    return "\n".join(lines) + "\n"
