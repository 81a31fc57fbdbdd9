"""Shared fixtures: the shipped demonstration as a task trajectory, planners."""

from __future__ import annotations

import pytest

from rotclone_sim.constants import SHIPPED_DEMOS
from rotclone_sim.glbackend import ensure_gl_backend

ensure_gl_backend()  # before any test module imports mujoco

from rotclone_sim.physics.rig import BOARD_TOP, board_root  # noqa: E402 (mujoco: after the GL)

HANG_S = 1800
"""The one time limit of a test's subprocess or wait [s]: a hang guard only, never what a
test checks, so a loaded or slow machine still finishes inside it and a hung process fails
the test in half an hour instead of never (the limits it replaced, 30 to 300 s, failed
under load on another machine: issue 18). The longest measured, test_two_sweeps_at_once's
two sweeps, took 2 min on 2 shared cores: 15x below it."""


def board_and_slice_root(preset, model: str = "board_and_slice", slice_yaw: float = 0.0):
    """An mjcf root with the physics options, the rig's board (``physics.rig.board_root``)
    and the slice resting centred on it."""
    from rotclone_sim.models import tomato

    root = board_root(model, tomato.PHYSICS_OPTIONS["timestep"])
    tomato.add_slice(root, (0.0, 0.0, BOARD_TOP + preset.thickness / 2), preset, yaw=slice_yaw)
    return root


PICKUP_DEMO = SHIPPED_DEMOS["tilt"]
VERTICAL_DEMO = SHIPPED_DEMOS["vertical"]


@pytest.fixture(scope="session")
def pickup_trajectory():
    from rotclone_sim.motion.demonstration import Demonstration
    from rotclone_sim.motion.trajectory import TaskTrajectory

    return TaskTrajectory.from_demo(Demonstration.from_csv(PICKUP_DEMO))


@pytest.fixture(scope="session")
def planner16(pickup_trajectory):
    from rotclone_sim.planning.planner import Planner, PlannerConfig

    return Planner(pickup_trajectory, PlannerConfig(rotations=16))


@pytest.fixture(scope="session")
def planner1(pickup_trajectory):
    from rotclone_sim.planning.planner import Planner, PlannerConfig

    return Planner(pickup_trajectory, PlannerConfig(rotations=1))


@pytest.fixture(scope="session")
def rig():
    """``physics.rig.run_rig``, cached for the session: each rig run happens once."""
    import functools

    from rotclone_sim.physics.rig import run_rig

    return functools.cache(run_rig)
