"""Planning: candidates, checks (reach, limits, speed, contacts), costs and the plan."""

from __future__ import annotations

from rotclone_sim.planning.collision import CollisionChecker
from rotclone_sim.planning.costs import COSTS, get_cost
from rotclone_sim.planning.plan import REASONS, Plan, RotationSummary, Verdict, selection_key
from rotclone_sim.planning.planner import Planner, PlannerConfig
from rotclone_sim.planning.registry import PLANNERS, PlannerSpec, build_planner

__all__ = [
    "REASONS",
    "Plan",
    "RotationSummary",
    "Verdict",
    "selection_key",
    "COSTS",
    "get_cost",
    "CollisionChecker",
    "Planner",
    "PlannerConfig",
    "PLANNERS",
    "PlannerSpec",
    "build_planner",
]
