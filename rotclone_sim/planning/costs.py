"""Trajectory costs: a registry of functions of a joint path.

Each cost maps paths ``q`` (..., T, 6) [rad] with times ``t`` (T,) [s] and a ``CostContext``
to costs (...), a float for one path; lower is better. ``path_length`` is the paper's.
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


def path_length(q: np.ndarray, t: np.ndarray, ctx: CostContext):
    """Sum over waypoints of the Euclidean norm of the joint step [rad]."""
    return np.linalg.norm(np.diff(q, axis=-2), axis=-1).sum(axis=-1)


def duration(q: np.ndarray, t: np.ndarray, ctx: CostContext):
    """Time [s] to run the path with each step as fast as the slowest joint allows."""
    return (np.abs(np.diff(q, axis=-2)) / ctx.max_velocity).max(axis=-1).sum(axis=-1)


def gravity_torque_ratio(q: np.ndarray, t: np.ndarray, ctx: CostContext):
    """Largest static gravity torque over the effort limit, over joints and waypoints [-]."""
    data = mujoco.MjData(ctx.model)
    dof = ctx.model.jnt_dofadr[[ctx.model.jnt_qposadr.tolist().index(a) for a in ctx.qpos_adr]]
    flat = q.reshape(-1, *q.shape[-2:])
    worst = np.full(len(flat), np.nan)
    for n, path in enumerate(flat):
        if np.isnan(path).any():
            continue
        ratios = []
        for config in path:
            data.qpos[ctx.qpos_adr] = config
            mujoco.mj_kinematics(ctx.model, data)
            mujoco.mj_comPos(ctx.model, data)
            mujoco.mj_rne(ctx.model, data, 0, data.qfrc_bias)  # qvel = 0: gravity only
            ratios.append(np.max(np.abs(data.qfrc_bias[dof]) / ctx.max_effort))
        worst[n] = max(ratios)
    return worst.reshape(q.shape[:-2])


CostFunction = Callable[[np.ndarray, np.ndarray, CostContext], np.ndarray]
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
