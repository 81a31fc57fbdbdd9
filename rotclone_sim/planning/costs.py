"""Trajectory costs: a registry of named costs of a joint path, each with its unit and the
way it adds up along the path.

A cost is either a **sum** over the path's steps of a step term (``path_length``: the
Euclidean norm of the joint step [rad], the paper's; ``duration``: the time of the step
when the slowest joint runs at its limit [s]) or a **maximum** over the path's waypoints of
a configuration term (``gravity_torque``: the largest static gravity torque over the effort
limit [-]). The layered DP (``planning.ladder``) minimises a sum cost by min-sum and a
maximum cost by min-max. Lower is better.

A ``Cost`` is called on paths ``q`` (..., T, 6) [rad] with times ``t`` (T,) [s] and a
``CostContext`` and returns costs (...), a float for one path.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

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


StepNorm = Literal["euclidean", "time"]
"""The step term of a sum cost: ``euclidean`` ||d|| [rad], ``time`` max_j |d_j| / v_j [s]."""


@dataclass(frozen=True)
class Cost:
    """A named cost of a joint path.

    Attributes:
        name: registry key (``COSTS``).
        unit: unit of its values ('rad', 's', or '-' for a ratio).
        label: what it measures, for axis labels and tables.
        aggregate: 'sum' (over the steps, of ``step``'s term) or 'max' (over the
            waypoints, of ``node``'s term).
        step: the step term of a sum cost (``StepNorm``), None for a maximum cost.
        node: the configuration term of a maximum cost, (N, 6) [rad] -> (N,), None for a
            sum cost.
    """

    name: str
    unit: str
    label: str
    aggregate: Literal["sum", "max"]
    step: StepNorm | None = None
    node: Callable[[np.ndarray, CostContext], np.ndarray] | None = None

    def __call__(self, q: np.ndarray, t: np.ndarray, ctx: CostContext):
        """The cost of paths q (..., T, 6) [rad] at times t (T,) [s]: (...)."""
        if self.aggregate == "sum":
            return step_terms(self.step, np.diff(q, axis=-2), ctx).sum(axis=-1)
        assert self.node is not None
        flat = q.reshape(-1, *q.shape[-2:])
        worst = np.full(len(flat), np.nan)
        for n, path in enumerate(flat):
            if not np.isnan(path).any():
                worst[n] = self.node(path, ctx).max()
        return worst.reshape(q.shape[:-2])

    def step_weights(self, ctx: CostContext) -> np.ndarray:
        """(6,) per-joint weights of the step term: ones for ``euclidean``, 1 / v_j [s/rad]
        for ``time`` (a sum cost only)."""
        if self.step == "euclidean":
            return np.ones(6)
        if self.step == "time":
            return 1.0 / np.asarray(ctx.max_velocity, float)
        raise ValueError(f"cost {self.name}: a maximum cost has no step term")

    def text(self, value: float | None, digits: int = 4) -> str:
        """A value with its unit, e.g. '2.5317 rad' (a ratio bare; '-' for None)."""
        if value is None:
            return "-"
        return f"{value:.{digits}f}" + ("" if self.unit == "-" else f" {self.unit}")


def step_terms(step: StepNorm | None, d: np.ndarray, ctx: CostContext) -> np.ndarray:
    """The step terms of joint steps d (..., 6) [rad]: (...)."""
    if step == "euclidean":
        return np.linalg.norm(d, axis=-1)
    if step == "time":
        return (np.abs(d) / ctx.max_velocity).max(axis=-1)
    raise ValueError(f"step term: {step!r}; use 'euclidean' or 'time'")


def gravity_ratio(q: np.ndarray, ctx: CostContext) -> np.ndarray:
    """(N,) the largest static gravity torque over the effort limit of configurations
    q (N, 6) [rad], over the joints [-]."""
    data = mujoco.MjData(ctx.model)
    dof = ctx.model.jnt_dofadr[[ctx.model.jnt_qposadr.tolist().index(a) for a in ctx.qpos_adr]]
    out = np.empty(len(q))
    for n, config in enumerate(q):
        data.qpos[ctx.qpos_adr] = config
        mujoco.mj_kinematics(ctx.model, data)
        mujoco.mj_comPos(ctx.model, data)
        mujoco.mj_rne(ctx.model, data, 0, data.qfrc_bias)  # qvel = 0: gravity only
        out[n] = np.max(np.abs(data.qfrc_bias[dof]) / ctx.max_effort)
    return out


COSTS: dict[str, Cost] = {
    c.name: c
    for c in (
        Cost("path_length", "rad", "joint path length", "sum", step="euclidean"),
        Cost("duration", "s", "duration at the speed limits", "sum", step="time"),
        Cost("gravity_torque", "-", "peak gravity torque / effort", "max", node=gravity_ratio),
    )
}
"""Costs by name: ``--cost`` choices."""


def get_cost(name: str) -> Cost:
    """The registered cost ``name``; ConfigError naming the choices otherwise."""
    try:
        return COSTS[name]
    except KeyError:
        raise ConfigError(f"cost: unknown {name!r}; use one of {sorted(COSTS)}") from None
