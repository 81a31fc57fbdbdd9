"""The refined planner: never worse than the grid, as good as a dense brute force on random
cells, its gap bound below the true minimum, deterministic."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from rotclone_sim.planning import PLANNERS, PlannerConfig
from rotclone_sim.planning.refined import RefinedPlan, RefinedPlanner, RefineSettings, gap_bounds

CELLS = [(0.45, 0.10), (0.30, -0.40), (-0.50, 0.20), (0.0, 0.55)]


@pytest.fixture(scope="module")
def refined(pickup_trajectory):
    return RefinedPlanner(pickup_trajectory, PlannerConfig(rotations=16))


def test_registered_under_its_name():
    assert PLANNERS["refined"] is RefinedPlanner


@pytest.mark.slow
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


def _dense_brute_force(planner: RefinedPlanner, xy, step_deg: float):
    """The cheapest feasible candidate over every rotation ``step_deg`` apart: every
    candidate that passes the checks before contacts, contact-checked cheapest first (the
    first feasible one is the cheapest feasible one)."""
    thetas = np.radians(np.arange(0.0, 360.0, step_deg))
    pending = [v for row in planner.pre_contact(xy, thetas) for v in row if v.reason == "pending"]
    for v in sorted(pending, key=lambda v: v.cost):
        final = planner.contact_verdict(xy, v)
        if final.feasible:
            return final
    return None


def _random_cells(n: int, seed: int) -> list[tuple[float, float]]:
    """``n`` slice centres drawn uniformly over the reach annulus 0.25-0.85 m."""
    rng = np.random.default_rng(seed)
    r = np.sqrt(rng.uniform(0.25**2, 0.85**2, n))
    a = rng.uniform(0, 2 * np.pi, n)
    return [
        (round(float(x), 3), round(float(y), 3))
        for x, y in zip(r * np.cos(a), r * np.sin(a), strict=True)
    ]


def _assert_as_good_as_brute_force(planner, cells, step_deg=0.1):
    for xy in cells:
        brute, plan = _dense_brute_force(planner, xy, step_deg), planner.plan(xy)
        assert (brute is None) == (plan.best is None), xy
        if brute is not None:
            assert plan.best.cost <= brute.cost + 1e-3, (xy, plan.best.cost, brute.cost)


@pytest.mark.slow
def test_the_branch_the_2_percent_rule_skipped_is_found(refined):
    """The review's cell, where the 2 % rule skipped the branch holding the optimum (the
    take of physics model 2: grid 2.5697, the optimum 2.5314 rad at 28.1 deg). With the
    re-authored take the grid's best is 2.5761 rad and a dense brute force at 0.1 deg finds
    2.5424 rad at 27.5 deg: refined reaches it."""
    xy = (-0.426, 0.437)
    plan, brute = refined.plan(xy), _dense_brute_force(refined, xy, 0.1)
    assert brute.cost < 0.99 * plan.grid_best_cost  # the branch is worth finding
    assert plan.best.cost <= brute.cost + 1e-3


@pytest.mark.slow
def test_as_good_as_a_dense_brute_force_on_random_cells(refined):
    _assert_as_good_as_brute_force(refined, _random_cells(2, seed=7))


@pytest.mark.slow
@pytest.mark.parametrize("cost", ["path_length", "duration"])
def test_as_good_as_a_dense_brute_force_on_more_random_cells(pickup_trajectory, cost):
    planner = RefinedPlanner(pickup_trajectory, PlannerConfig(rotations=16, cost=cost))
    _assert_as_good_as_brute_force(planner, _random_cells(8, seed=11))


def test_gap_bound_is_below_the_minimum_of_a_lipschitz_cost():
    """A cost of slope at most 1 between samples: every gap's bound is at most the cost's
    minimum over the gap; a gap with no finite end gets no bound (inf)."""
    fine = np.linspace(0, 2 * np.pi, 3601)[:-1]
    curve = 2 + 0.3 * np.sin(3 * fine) + 0.1 * np.sin(11 * fine)  # slope <= 2
    thetas = fine[::20]  # a 2 deg scan
    cost = np.tile(curve[::20, None], (1, 8))
    cost[10:14, 3] = np.inf  # a stretch where a check before contacts fails
    cost[:, 5] = np.inf  # a branch that never passes them
    bounds, h = gap_bounds(thetas, cost, factor=2.0)
    assert h == pytest.approx(np.full(len(thetas), np.radians(2.0)))
    for k in range(len(thetas)):
        inside = curve[20 * k : 20 * k + 21] if k + 1 < len(thetas) else curve[20 * k :]
        assert (bounds[k, [0, 1, 2, 4, 6, 7]] <= inside.min() + 1e-12).all(), k
    assert np.isinf(bounds[:, 5]).all() and np.isinf(bounds[10:13, 3]).all()
    assert np.isfinite(bounds[9, 3]) and np.isfinite(bounds[13, 3])  # the edges' gaps


def test_json_has_the_grid_shape_plus_planner_settings_and_gain(refined):
    plan = refined.plan(CELLS[0])
    assert isinstance(plan, RefinedPlan)
    doc = json.loads(json.dumps(plan.to_json()))
    assert doc["planner"] == "refined"
    assert set(doc["settings"]) == set(RefineSettings().to_json())
    assert doc["cost_unit"] == "rad" and doc["gaps_searched"] >= 1
    assert doc["gain"] >= 0 and doc["grid_best_cost"] >= doc["best"]["cost"]
    assert doc["best"]["rotation_deg"] == round(math.degrees(doc["best"]["rotation_rad"]), 1)
    assert len(doc["candidates"]) == 16 * 8
    assert len(doc["best"]["q"]) == len(doc["best"]["t"]) == len(doc["best"]["tip_pos"])


@pytest.mark.slow
def test_same_inputs_give_the_same_outputs(pickup_trajectory, refined):
    other = RefinedPlanner(pickup_trajectory, PlannerConfig(rotations=16))
    a, b = refined.plan(CELLS[1]).to_json(), other.plan(CELLS[1]).to_json()
    assert a == b


def test_unreachable_cell_has_no_plan(refined):
    plan = refined.plan((2.0, 0.0))
    assert plan.best is None and plan.gain is None and plan.to_json()["gain"] is None


def test_a_contact_at_the_branchs_hint_settles_a_search_candidate(refined, monkeypatch):
    """The search's check tries the branch's last contact waypoint first: a candidate that
    collides there is infeasible without the path's check; one that is free there gets the
    path's check, feasibility as ``contact_verdict`` says (the only field the search reads
    besides the cost)."""
    from rotclone_sim.planning.refined import _Search

    xy = CELLS[0]
    grid = refined.plan(xy)
    search = _Search(refined, xy, grid)
    rows = refined.pre_contact(xy, np.radians(np.arange(0.0, 360.0, 5.0)))
    pending = [v for row in rows for v in row if v.reason == "pending"]
    full = {id(v): refined.contact_verdict(xy, v, fail_fast=True) for v in pending}
    hit = next(v for v in pending if not full[id(v)].feasible and full[id(v)].reason != "speed")
    free = next(v for v in pending if full[id(v)].feasible)
    calls = []
    monkeypatch.setattr(
        refined, "contact_verdict", lambda *a, **k: calls.append(a) or full[id(a[1])]
    )
    search.hint[hit.start_index] = full[id(hit)].waypoint
    settled = search._checked(hit)
    assert not settled.feasible and settled.waypoint == full[id(hit)].waypoint and not calls
    search.hint[free.start_index] = len(free.q) // 2  # a waypoint of a free path: no contact
    assert search._checked(free) == full[id(free)] and len(calls) == 1
