"""The rotation comparison runs each feasible rotation's best candidate in physics."""

from __future__ import annotations

import pytest

from rotclone_sim.planning.planner import Planner, PlannerConfig
from rotclone_sim.studies.rotations import compare_rotations

pytestmark = pytest.mark.physics


def test_each_feasible_rotation_runs_once_with_the_planned_cost(pickup_trajectory):
    planner = Planner(pickup_trajectory, PlannerConfig(rotations=2))
    outcomes = compare_rotations(planner, (0.45, 0.10), "firm", workers=1)
    summaries = [s for s in planner.plan((0.45, 0.10)).rotation_summaries() if s.feasible]
    assert [(o.rotation_index, o.start_index, o.cost) for o in outcomes] == [
        (s.rotation_index, s.start_index, s.cost) for s in summaries
    ]
    assert all(o.result.success for o in outcomes)


def test_a_refined_plan_runs_its_own_path_after_the_grid_rotations(pickup_trajectory):
    """A non-grid planner's chosen rotation lies between the grid's: the comparison runs
    the grid rotation it reports, then the plan's own path, which is what ``pickup`` runs."""
    from rotclone_sim.physics.pickup import pickup
    from rotclone_sim.planning.refined import RefinedPlanner

    planner = RefinedPlanner(pickup_trajectory, PlannerConfig(rotations=2))
    plan = planner.plan((0.45, 0.10))
    best = plan.best
    only = [best.rotation_index]
    outcomes = compare_rotations(
        planner, plan.target_xy, "firm", workers=1, rotation_indices=only, plan=plan
    )
    assert [o.planner for o in outcomes] == ["grid", "refined"]
    grid, own = outcomes
    assert grid.rotation_index == best.rotation_index and grid.cost > best.cost
    assert (own.rotation_rad, own.start_index, own.cost) == (
        best.rotation_rad,
        best.start_index,
        best.cost,
    )
    direct = pickup(plan, "firm")
    assert own.result.outcome == direct.outcome == "held"
    assert own.result.carried_fraction == direct.carried_fraction
    assert own.result.slice_height_m == direct.slice_height_m
