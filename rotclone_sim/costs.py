"""Trajectory costs: a registry of functions of a joint path.

Each cost maps a path ``q`` (T, 6) [rad] with times ``t`` (T,) [s] and a ``CostContext`` to
a float; lower is better. ``path_length`` is the paper's.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np

from rotclone_sim.errors import ConfigError


@dataclass(frozen=True)
class CostContext:
    """What the model-based costs need.

    Attributes:
        model: a compiled scene holding the arm.
        qpos_adr: (6,) qpos addresses of the arm joints.
        max_velocity: (6,) joint speed limits [rad/s].
        max_effort: (6,) joint torque limits [N m].
    """

    model: mujoco.MjModel
    qpos_adr: np.ndarray
    max_velocity: np.ndarray
    max_effort: np.ndarray


def path_length(q: np.ndarray, t: np.ndarray, ctx: CostContext) -> float:
    """Sum over waypoints of the Euclidean norm of the joint step [rad]."""
    return float(np.linalg.norm(np.diff(q, axis=0), axis=1).sum())


def duration(q: np.ndarray, t: np.ndarray, ctx: CostContext) -> float:
    """Time [s] to run the path with each step as fast as the slowest joint allows."""
    return float((np.abs(np.diff(q, axis=0)) / ctx.max_velocity).max(axis=1).sum())


def gravity_torque_ratio(q: np.ndarray, t: np.ndarray, ctx: CostContext) -> float:
    """Largest static gravity torque over the effort limit, over joints and waypoints [-]."""
    data = mujoco.MjData(ctx.model)
    dof = ctx.model.jnt_dofadr[[ctx.model.jnt_qposadr.tolist().index(a) for a in ctx.qpos_adr]]
    worst = 0.0
    for config in q:
        data.qpos[ctx.qpos_adr] = config
        mujoco.mj_kinematics(ctx.model, data)
        mujoco.mj_comPos(ctx.model, data)
        mujoco.mj_rne(ctx.model, data, 0, data.qfrc_bias)  # qvel = 0: gravity only
        worst = max(worst, float(np.max(np.abs(data.qfrc_bias[dof]) / ctx.max_effort)))
    return worst


CostFunction = Callable[[np.ndarray, np.ndarray, CostContext], float]
COSTS: dict[str, CostFunction] = {
    "path_length": path_length,
    "duration": duration,
    "gravity_torque": gravity_torque_ratio,
}


def get_cost(name: str) -> CostFunction:
    """The registered cost ``name``; ConfigError naming the choices otherwise."""
    try:
        return COSTS[name]
    except KeyError:
        raise ConfigError(f"cost: unknown {name!r}; use one of {sorted(COSTS)}") from None
