"""The planners by name, and the one way from a demo file to a planner."""

from __future__ import annotations

from pathlib import Path

from rotclone_sim.errors import ConfigError
from rotclone_sim.motion.trajectory import TaskTrajectory
from rotclone_sim.planning.freeyaw import FreeYawPlanner
from rotclone_sim.planning.planner import Planner, PlannerConfig
from rotclone_sim.planning.refined import RefinedPlanner
from rotclone_sim.planning.tube import TubePlanner

PLANNERS: dict[str, type[Planner]] = {
    "grid": Planner,
    "refined": RefinedPlanner,
    "tube": TubePlanner,
    "freeyaw": FreeYawPlanner,
}
"""Planners by name: ``grid`` is the paper's rigid clone at N rotations; ``refined`` the
rigid clone at the best continuous rotation, bracketed by that grid; ``tube`` lets each
waypoint leave the demonstrated pose inside a tube at that rotation; ``freeyaw`` lets each
waypoint's yaw about the slice vary (Descartes-style)."""


def build_planner(
    demo: str | Path, config: PlannerConfig | None = None, name: str = "grid", **settings
) -> Planner:
    """The planner ``name`` with ``config`` for the demo file ``demo`` (a joint recording
    with its sidecar, or a pose file: ``TaskTrajectory.from_file``); used by the CLI, sweeps
    and the regression set alike. ``settings``: the planner's own settings object by
    keyword (``tube=TubeSettings(...)``, ``yaw=FreeYawSettings(...)``)."""
    if name not in PLANNERS:
        raise ConfigError(f"planner: unknown {name!r}; use one of {sorted(PLANNERS)}")
    return PLANNERS[name](TaskTrajectory.from_file(demo), config or PlannerConfig(), **settings)
