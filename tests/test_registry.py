"""Every planner of the registry with every cost: never worse than the grid in that cost,
the cost's unit in the plan's JSON, and the one interface (name, settings, plan)."""

from __future__ import annotations

import json

import pytest

from rotclone_sim.errors import ConfigError
from rotclone_sim.planning import COSTS, PLANNERS, PlannerConfig, build_planner
from rotclone_sim.planning.plan import cost_key
from tests.conftest import PICKUP_DEMO

CELLS = {"path_length": (0.45, 0.10), "duration": (0.0, 0.55), "gravity_torque": (0.45, 0.10)}
"""A cell per cost (each planner plans it): the gravity torque's is the slowest to plan."""


@pytest.fixture(scope="module")
def planners():
    return {
        (name, cost): build_planner(PICKUP_DEMO, PlannerConfig(rotations=4, cost=cost), name)
        for name in PLANNERS
        for cost in COSTS
    }


@pytest.mark.slow
@pytest.mark.parametrize("cost", list(COSTS))
def test_every_planner_is_never_worse_than_grid_in_every_cost(planners, cost):
    xy = CELLS[cost]
    grid = planners["grid", cost].plan(xy)
    assert grid.best is not None
    for name in PLANNERS:
        plan = planners[name, cost].plan(xy)
        doc = json.loads(json.dumps(plan.to_json()))
        assert doc["planner"] == name and doc["cost_unit"] == COSTS[cost].unit
        assert doc["config"]["cost"] == cost
        assert plan.best is not None, name
        # the plan's cost is the cost of its own path, in the planner's cost
        assert plan.best.cost == pytest.approx(
            float(planners[name, cost].path_cost(plan.best.q)), rel=1e-9, abs=1e-12
        )
        assert cost_key(plan.best.cost) <= cost_key(grid.best.cost), (name, cost)


def test_every_planner_names_itself_and_takes_its_own_settings(planners):
    for name, cls in PLANNERS.items():
        planner = planners[name, "path_length"]
        assert cls.name == name and isinstance(planner.settings, cls.Settings)
    with pytest.raises(ConfigError, match="FreeYawSettings"):
        build_planner(
            PICKUP_DEMO, PlannerConfig(rotations=4), "freeyaw", PLANNERS["tube"].Settings()
        )


@pytest.mark.parametrize(("cost", "unit"), [("duration", "[s]"), ("gravity_torque", "[-]")])
def test_the_plan_table_and_the_comparison_name_the_cost_unit(planners, cost, unit):
    from rotclone_sim.studies.texts import format_plan_table

    table = format_plan_table(planners["grid", cost].plan(CELLS[cost])).splitlines()
    assert f"best cost {unit}" in table[1] and table[-1].endswith(unit)
    assert "rad" not in "\n".join(table)
