"""Costs against independent computations."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from rotclone_sim.errors import ConfigError
from rotclone_sim.models.robots import UR5
from rotclone_sim.planning.collision import planning_model
from rotclone_sim.planning.costs import COSTS, CostContext, get_cost


@pytest.fixture(scope="module")
def ctx():
    model = planning_model()
    return CostContext(model, np.arange(6), UR5.max_velocity, model.actuator_forcerange[:, 1])


def test_path_length_and_duration(ctx):
    q = np.array([[0, 0, 0, 0, 0, 0], [3, 4, 0, 0, 0, 0], [3, 4, 0, 0, 0, 1.0]])
    t = np.array([0.0, 1.0, 2.0])
    assert get_cost("path_length")(q, t, ctx) == pytest.approx(6.0)
    assert get_cost("duration")(q, t, ctx) == pytest.approx((4 + 1) / np.pi)


def test_gravity_torque_against_finite_differences_of_potential_energy(ctx):
    """tau_g = dU/dq; U from MuJoCo's energy computation, differentiated numerically."""
    model = ctx.model
    model.opt.enableflags |= mujoco.mjtEnableBit.mjENBL_ENERGY
    data = mujoco.MjData(model)
    q0 = np.array([0.3, -1.0, 1.2, -1.5, -1.57, 0.1])

    def energy(q):
        data.qpos[:6] = q
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        mujoco.mj_energyPos(model, data)
        return data.energy[0]

    eps = 1e-6
    grad = np.array([(energy(q0 + eps * e) - energy(q0 - eps * e)) / (2 * eps) for e in np.eye(6)])
    expected = np.max(np.abs(grad) / ctx.max_effort)
    assert get_cost("gravity_torque")(q0[None], np.zeros(1), ctx) == pytest.approx(
        expected, rel=1e-5
    )


def test_unknown_cost_is_a_config_error():
    assert "path_length" in COSTS
    with pytest.raises(ConfigError, match="path_length"):
        get_cost("comfort")
