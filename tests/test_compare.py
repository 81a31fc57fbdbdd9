"""The rotation comparison runs each feasible rotation's best candidate in physics."""

from __future__ import annotations

from rotclone_sim.physics.rotation_comparison import compare_rotations
from rotclone_sim.planning.planner import Planner, PlannerConfig


def test_each_feasible_rotation_runs_once_with_the_planned_cost(pickup_trajectory):
    planner = Planner(pickup_trajectory, PlannerConfig(rotations=2))
    outcomes = compare_rotations(planner, (0.45, 0.10), "firm", workers=1)
    summaries = [s for s in planner.plan((0.45, 0.10)).rotation_summaries() if s.feasible]
    assert [(o.rotation_index, o.start_index, o.cost) for o in outcomes] == [
        (s.rotation_index, s.start_index, s.cost) for s in summaries
    ]
    assert all(o.result.success for o in outcomes)
