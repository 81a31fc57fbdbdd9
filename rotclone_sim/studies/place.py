"""Pick-and-place on the UR5 (``rotclone pickup --place X,Y``): plan the shipped place take
(``assets/demos/niryo_tomato_place.csv``) with the plate at X, Y, run it in physics, and
report the pickup and the place (``physics.place``).

A plate target the take cannot reach is one error line (no rotation of the take reaches
both the slice and the plate, or the plate would stand on the board); so is a slice the
take cannot release (the static model holds it on vertical tines, or beyond the take's
turn: ``physics.place.release_turn_deg``).
"""

from __future__ import annotations

import dataclasses
import math
from collections import Counter
from dataclasses import replace
from pathlib import Path

import numpy as np

from rotclone_sim.constants import BOARD_SIZE, DEFAULT_DEMO, SHIPPED_DEMOS
from rotclone_sim.errors import ConfigError
from rotclone_sim.models.plate import PLATE_RADIUS
from rotclone_sim.models.tomato import TomatoPreset
from rotclone_sim.physics.pick_place import PlaceTimes, pick_and_place
from rotclone_sim.physics.place import PlaceResult, release_turn_deg
from rotclone_sim.planning import Plan, Planner
from rotclone_sim.planning.registry import PlannerChoice
from rotclone_sim.studies.plan import slice_planner

TIP_BELOW_CENTRE_M = 0.0015
"""The shipped takes' tips end this far below the centre of the slice they are planned for
[m] (``motion.takes.PIERCE_HEIGHT``: 5.5 mm into an 8 mm slice)."""


def pierce_depth(thickness_m: float, planned_thickness_m: float) -> float:
    """Each tine's channel [m]: how far the take's tips end below the top of a slice
    ``thickness_m`` thick when planned for one ``planned_thickness_m`` thick."""
    return thickness_m - planned_thickness_m / 2 + TIP_BELOW_CENTRE_M


def parse_place(text: str | None) -> tuple[float, float] | None:
    """``'X,Y'`` [m] as (x, y); None (or '') as None; ConfigError otherwise."""
    if text is None or not text.strip():
        return None
    parts = text.split(",")
    try:
        xy = tuple(float(p) for p in parts)
    except ValueError:
        xy = ()
    if len(xy) != 2 or not all(math.isfinite(v) for v in xy):
        raise ConfigError(f"place: {text!r}; give the plate's centre as X,Y [m], e.g. 0.45,-0.20")
    return (xy[0], xy[1])


def check_plate_clear(
    slice_xy: tuple[float, float], plate_xy: tuple[float, float], radius: float = PLATE_RADIUS
) -> None:
    """ConfigError when the plate (``radius`` [m]) would overlap the board under the slice."""
    half = BOARD_SIZE[0] / 2
    dx = max(abs(plate_xy[0] - slice_xy[0]) - half, 0.0)
    dy = max(abs(plate_xy[1] - slice_xy[1]) - half, 0.0)
    if math.hypot(dx, dy) < radius:
        raise ConfigError(
            f"place: a plate at ({plate_xy[0]:g}, {plate_xy[1]:g}) overlaps the board under the "
            f"slice at ({slice_xy[0]:g}, {slice_xy[1]:g}); put its centre {radius:g} m or "
            "more from the 20 cm board"
        )


def place_choice(choice: PlannerChoice) -> PlannerChoice:
    """The planner choice of a pick-and-place: the shipped place take where the default
    (pickup) take was chosen, the choice as it is otherwise."""
    if Path(choice.demo) == Path(DEFAULT_DEMO):
        return replace(choice, demo=str(SHIPPED_DEMOS["place"]))
    return choice


def take_turn_deg(planner: Planner) -> float:
    """How far the take turns the tines below the horizontal after its carry [deg]."""
    times = PlaceTimes.of(planner.trajectory)
    after = planner.trajectory.t - planner.trajectory.t[0] >= times.turn_s
    axis_z = planner.trajectory.T_slice_tip[after, 2, 2]
    return float(np.degrees(np.arcsin(np.clip(-axis_z, -1.0, 1.0))).max())


def check_releases(planner: Planner, preset: TomatoPreset, depth_m: float) -> None:
    """ConfigError when the static model keeps ``preset`` on the take's tines (channels
    ``depth_m`` long): it slides off only beyond ``release_turn_deg``."""
    turn = take_turn_deg(planner)
    needed = release_turn_deg(preset, depth_m)
    if needed >= 90.0 or needed > turn:
        raise ConfigError(
            f"place: the take cannot release this slice ({preset.name}, {1000 * preset.mass:.1f} "
            f"g): the grip of {1000 * depth_m:.1f} mm channels holds it "
            + ("even on vertical tines" if needed >= 90.0 else f"up to {needed:.0f} deg")
            + f" and the take turns the tines {turn:.0f} deg; pierce shallower or use a lighter "
            "grip (docs/physics.md, Pick and place)"
        )


def place_planner(
    choice: PlannerChoice,
    tomato: str,
    slice_xy: tuple[float, float],
    plate_xy,
    plate: tuple[tuple[float, float], float] | None = None,
) -> tuple[Planner, TomatoPreset, PlaceTimes]:
    """The planner of the pick-and-place take with its target at ``plate_xy``, the slice and
    the take's times; ConfigError for a plate on the board or a slice it cannot release.
    ``plate``: the plate's centre and radius when the target is not its centre."""
    centre, radius = plate or (plate_xy, PLATE_RADIUS)
    check_plate_clear(slice_xy, centre, radius)
    planner, preset = slice_planner(place_choice(choice), tomato)
    planner.set_place_target(plate_xy)
    times = PlaceTimes.of(planner.trajectory)
    check_releases(planner, preset, pierce_depth(preset.thickness, preset.thickness))
    return planner, preset, times


def plan_place(planner: Planner, slice_xy: tuple[float, float], plate_xy) -> Plan:
    """The pick-and-place plan; ConfigError naming why when no rotation is feasible."""
    plan = planner.plan(slice_xy)
    if plan.best is None:
        reasons = Counter(v.reason for v in plan.candidates).most_common(3)
        why = ", ".join(f"{n} {r}" for r, n in reasons)
        raise ConfigError(
            f"place: no rotation of the pick-and-place take reaches both the slice at "
            f"({slice_xy[0]:g}, {slice_xy[1]:g}) and the plate at ({plate_xy[0]:g}, "
            f"{plate_xy[1]:g}) (candidates: {why}); move the plate nearer the arm"
        )
    return plan


def run_place(
    config, preset: TomatoPreset, plan: Plan, times: PlaceTimes, plate_xy, on_frame=None
) -> PlaceResult:
    """Run the plan in physics for a ``PickupConfig`` (its seed and position error)."""
    return pick_and_place(
        plan, times, plate_xy, preset, config.seed, config.slice_error_m, on_frame=on_frame
    )


def place_text(plan: Plan, result: PlaceResult, tomato: str) -> str:
    """Three lines: the plan, the pickup, the place."""
    best = plan.best
    assert best is not None and best.cost is not None
    p = result.pickup
    release = (
        "never left the fork"
        if result.release_s is None
        else f"left the fork {result.release_s:.2f} s into the turn, the tines "
        f"{result.release_turn_deg:.0f} deg below the horizontal"
    )
    face = "face down" if result.face_down else "face up"
    return (
        f"plan: rotation {np.degrees(best.rotation_rad):.1f} deg, cost {best.cost:.4f} "
        f"[{plan.cost_unit}] (pick and place)\n"
        f"pickup ({tomato}): {p.outcome}, {100 * p.carried_fraction:.0f} % of the weight carried "
        "at the end of the lift\n"
        f"place: {result.outcome}, {1000 * result.landing_error_m:.1f} mm from the target "
        f"({result.target_xy[0]:g}, {result.target_xy[1]:g}); {release}; tilt "
        f"{result.tilt_deg:.1f} deg {face}{', folded' if result.folded else ''}; plate bears "
        f"{100 * result.plate_support:.0f} %, the fork {100 * result.carried_fraction:.0f} %"
    )


def place_doc(plan: Plan, result: PlaceResult, preset: TomatoPreset, config) -> dict:
    """The result's JSON (``rotclone pickup --place --out``)."""
    assert plan.best is not None
    doc = result.to_json()
    doc.update(
        slice_target_xy=list(plan.target_xy),
        tomato=preset.name,
        slice=dataclasses.asdict(preset),
        seed=config.seed,
        slice_error_m=config.slice_error_m,
        rotation_rad=plan.best.rotation_rad,
        cost=plan.best.cost,
        cost_unit=plan.cost_unit,
    )
    return doc
