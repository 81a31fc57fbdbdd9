"""The planners by name, and the one way from a demo file to a planner."""

from __future__ import annotations

from pathlib import Path

from rotclone_sim.errors import ConfigError
from rotclone_sim.motion.trajectory import TaskTrajectory
from rotclone_sim.planning.planner import Planner, PlannerConfig
from rotclone_sim.planning.refined import RefinedPlanner

PLANNERS: dict[str, type[Planner]] = {"grid": Planner, "refined": RefinedPlanner}
"""Planners by name: ``grid`` is the paper's rigid clone at N rotations; ``refined`` the
rigid clone at the best continuous rotation, bracketed by that grid."""


def build_planner(
    demo: str | Path, config: PlannerConfig | None = None, name: str = "grid"
) -> Planner:
    """The planner ``name`` with ``config`` for the demo file ``demo`` (a joint recording
    with its sidecar, or a pose file: ``TaskTrajectory.from_file``); used by the CLI, sweeps
    and the regression set alike."""
    if name not in PLANNERS:
        raise ConfigError(f"planner: unknown {name!r}; use one of {sorted(PLANNERS)}")
    return PLANNERS[name](TaskTrajectory.from_file(demo), config or PlannerConfig())
