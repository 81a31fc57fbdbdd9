"""The refined planner: never worse than the grid, close to brute force, deterministic."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from rotclone_sim.planning import PLANNERS, PlannerConfig
from rotclone_sim.planning.refined import RefinedPlan, RefinedPlanner

CELLS = [(0.45, 0.10), (0.30, -0.40), (-0.50, 0.20), (0.0, 0.55)]


@pytest.fixture(scope="module")
def refined(pickup_trajectory):
    return RefinedPlanner(pickup_trajectory, PlannerConfig(rotations=16))


def test_registered_under_its_name():
    assert PLANNERS["refined"] is RefinedPlanner


def test_never_costs_more_than_the_grid(refined, planner16):
    for xy in CELLS:
        grid, plan = planner16.plan(xy), refined.plan(xy)
        assert (grid.best is None) == (plan.best is None)
        if grid.best is not None:
            assert plan.best.feasible
            assert plan.best.cost <= grid.best.cost
            assert plan.gain == pytest.approx(grid.best.cost - plan.best.cost)
            # The plan's path is the executed, checked path at its rotation.
            assert plan.best.cost == pytest.approx(
                np.linalg.norm(np.diff(plan.best.q, axis=0), axis=1).sum(), rel=1e-12
            )


def test_close_to_brute_force_over_720_rotations(refined):
    xy = CELLS[2]
    thetas = 2 * np.pi * np.arange(720) / 720
    brute = min(v.cost for v in refined.evaluate_thetas(xy, thetas, True) if v.feasible)
    plan = refined.plan(xy)
    assert abs(plan.best.cost - brute) < 1e-3
    assert plan.best.cost <= brute + 1e-3


def test_json_has_the_grid_shape_plus_planner_settings_and_gain(refined):
    plan = refined.plan(CELLS[0])
    assert isinstance(plan, RefinedPlan)
    doc = json.loads(json.dumps(plan.to_json()))
    assert doc["planner"] == "refined"
    assert set(doc["settings"]) == {"edge_tol_deg", "cost_tol_deg", "margin"}
    assert doc["gain"] >= 0 and doc["grid_best_cost"] >= doc["best"]["cost"]
    assert doc["best"]["rotation_deg"] == round(math.degrees(doc["best"]["rotation_rad"]), 1)
    assert len(doc["candidates"]) == 16 * 8
    assert len(doc["best"]["q"]) == len(doc["best"]["t"]) == len(doc["best"]["tip_pos"])


def test_same_inputs_give_the_same_outputs(pickup_trajectory, refined):
    other = RefinedPlanner(pickup_trajectory, PlannerConfig(rotations=16))
    a, b = refined.plan(CELLS[1]).to_json(), other.plan(CELLS[1]).to_json()
    assert a == b


def test_unreachable_cell_has_no_plan(refined):
    plan = refined.plan((2.0, 0.0))
    assert plan.best is None and plan.gain is None and plan.to_json()["gain"] is None
