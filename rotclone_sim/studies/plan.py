"""Plan one slice location: the plan table, its JSON and its picture (``rotclone plan``);
and the planner of a slice that every study of one location builds."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from rotclone_sim.errors import ConfigError
from rotclone_sim.models.slice_file import resolve_slice
from rotclone_sim.models.tomato import TomatoPreset
from rotclone_sim.planning import Plan, Planner
from rotclone_sim.planning.planner import ROTATION_BLOCK
from rotclone_sim.planning.registry import PlannerChoice
from rotclone_sim.progress import Progress
from rotclone_sim.studies.outputs import save_figure, write_json
from rotclone_sim.studies.texts import format_plan_table


@dataclass(frozen=True)
class PlanConfig:
    """One slice location to plan."""

    x: float
    """slice centre x [m]"""
    y: float
    """slice centre y [m]"""
    tomato: str = "firm"
    """the slice planned for: a preset (firm, ripe) or a .json slice file (its thickness
    places the demo, its size the contact checks' slice)"""
    planner: PlannerChoice = field(default_factory=PlannerChoice)
    """the planner"""

    def __post_init__(self) -> None:
        resolve_slice(self.tomato)  # a bad name or slice file fails here, before any work


@dataclass(frozen=True)
class PlanResult:
    """A plan, its table (text) and the files written."""

    plan: Plan
    text: str
    written: tuple[Path, ...]


PICKUP_ROBOTS = ("ur3", "ur5", "ur5e", "ur10", "niryo_one")
"""The arms a pickup runs in physics (pickup, compare, demo, strip): the scene is built from
the arm's own MJCF and its position servos track the plan (measured: the UR3, UR5e and UR10
at a reachable cell hold both presets, tracking within 0.003 rad; the Niryo One within
0.016 rad). Not the Panda: its estimated servo gains do not track its plans (1.6 rad off at
(0.45, 0.10), measured), nor a user's MJCF arm, which may have no actuators."""
PLACE_ROBOTS = ("ur5",)
"""The arms the pick-and-place runs (place-accuracy, plate): ``physics.pick_place`` builds
the UR5's scene."""


def check_physics_robot(choice: PlannerChoice, robots: tuple[str, ...] = PICKUP_ROBOTS) -> None:
    """ConfigError unless the arm of ``choice`` is one of ``robots`` (``PICKUP_ROBOTS``, or
    ``PLACE_ROBOTS`` for the deposit): the commands that run physics refuse another arm
    before any work."""
    if choice.robot not in robots:
        raise ConfigError(
            f"robot: {choice.robot}; this physics runs only {', '.join(robots)} so far; "
            f"plan it with `rotclone plan --robot {choice.robot}` (or sweep), or leave --robot out"
        )


def slice_planner(choice: PlannerChoice, tomato: str) -> tuple[Planner, TomatoPreset]:
    """The planner of ``choice`` for the slice ``tomato`` (a preset name or a slice file),
    and that slice."""
    preset = resolve_slice(tomato)
    return choice.build((preset.diameter, preset.thickness)), preset


def plan_figure(planner: Planner, plan: Plan):
    """The picture of a plan: every rotation's tip paths and the cost per rotation."""
    from rotclone_sim.show.plots import plot_plan

    return plot_plan(plan, planner.world_tip_poses(plan.target_xy), planner.T_tip_flange)


def plan_slice(
    config: PlanConfig, out: Path | None = None, plot: Path | None = None, progress: bool = True
) -> PlanResult:
    """Plan ``config``'s location; with ``out`` write the plan's JSON there, with ``plot``
    its picture (PNG, PDF or SVG by the suffix). With ``progress``, a plan of more than one
    block of rotations (``ROTATION_BLOCK``, about 2 s of checks) reports each block done on
    stderr."""
    planner, _ = slice_planner(config.planner, config.tomato)
    long_plan = progress and len(planner.thetas) > ROTATION_BLOCK
    with Progress("plan", len(planner.thetas), "rotation", enabled=long_plan) as bar:
        planner.rotation_progress = lambda done, total: bar.advance(
            f"rotations checked: {done} of {total}", n=done - bar.count
        )
        try:
            plan = planner.plan((config.x, config.y))
        finally:
            planner.rotation_progress = None
    written = []
    if out is not None:
        written.append(write_json(out, plan.to_json()))
    if plot is not None:
        written.append(save_figure(plan_figure(planner, plan), plot))
    return PlanResult(plan, format_plan_table(plan), tuple(written))
