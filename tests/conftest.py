"""Shared fixtures: the shipped demonstration as a task trajectory, planners."""

from __future__ import annotations

import pytest

from rotclone_sim.robots import ASSETS_DIR

PICKUP_DEMO = ASSETS_DIR / "demos" / "niryo_tomato_pickup.csv"
VERTICAL_DEMO = ASSETS_DIR / "demos" / "niryo_tomato_vertical.csv"


@pytest.fixture(scope="session")
def pickup_trajectory():
    from rotclone_sim.demo import Demonstration
    from rotclone_sim.trajectory import TaskTrajectory

    return TaskTrajectory.from_demo(Demonstration.from_csv(PICKUP_DEMO))


@pytest.fixture(scope="session")
def planner16(pickup_trajectory):
    from rotclone_sim.planner import Planner, PlannerConfig

    return Planner(pickup_trajectory, PlannerConfig(rotations=16))


@pytest.fixture(scope="session")
def planner1(pickup_trajectory):
    from rotclone_sim.planner import Planner, PlannerConfig

    return Planner(pickup_trajectory, PlannerConfig(rotations=1))
