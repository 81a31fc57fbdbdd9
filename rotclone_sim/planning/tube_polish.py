"""The tube's local polish: SLSQP (``scipy.optimize.minimize``) over the offsets of every
waypoint jointly, inside each waypoint's tube, on one IK branch, minimising the joint path
length [rad] with its gradient by forward differences (the five perturbed paths solved in
one IK batch with the unperturbed one).

The polish only proposes offsets; the planner checks the path they give (limits, speed,
executed-path contacts) and keeps it only if it passes and is cheaper.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from rotclone_sim.kinematics.ur5_ik_numba import ur5_ik_branch
from rotclone_sim.models.ur_arms import UrDh

PENALTY = 1e3
"""Cost [rad] of a polish step whose pose leaves the branch's reach."""
FD_STEP = 1e-6
"""Forward-difference step of the gradient [m, rad]."""


class TubePolish:
    """The polish problem of one path.

    Args:
        flange_poses: world flange poses (..., T, 4, 4) of offsets (..., T, 5).
        branch: the IK branch followed.
        q0: (6,) the path's first configuration [rad] (unwraps the branch's angles).
        eps_i, delta_i: (T,) each waypoint's position [m] and tilt [rad] radius.
    """

    def __init__(
        self,
        flange_poses: Callable[[np.ndarray], np.ndarray],
        branch: int,
        q0: np.ndarray,
        eps_i: np.ndarray,
        delta_i: np.ndarray,
        dh: UrDh | None = None,
    ):
        self.flange_poses, self.branch, self.q0 = flange_poses, branch, q0
        self.dh = dh
        self.eps_i, self.delta_i = eps_i, delta_i
        self.free = np.concatenate(
            [np.repeat(eps_i[:, None] > 0, 3, 1), np.repeat(delta_i[:, None] > 0, 2, 1)], 1
        )  # (T, 5): the coordinates the tube lets move
        self.rows = np.flatnonzero(self.free.any(axis=1))

    def paths(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Unwrapped paths (..., T, 6) [rad] of the branch through offsets x (..., T, 5),
        and (...) whether the branch reaches every pose."""
        a, ok = ur5_ik_branch(self.flange_poses(x), self.branch, dh=self.dh)
        q = np.empty_like(a)
        d0 = a[..., 0, :] - self.q0
        q[..., 0, :] = self.q0 + (d0 - 2 * np.pi * np.round(d0 / (2 * np.pi)))
        steps = np.diff(a, axis=-2)
        steps -= 2 * np.pi * np.round(steps / (2 * np.pi))
        q[..., 1:, :] = q[..., :1, :] + np.cumsum(steps, axis=-2)
        return q, np.asarray(ok.all(axis=-1))

    def joints(self, x: np.ndarray) -> np.ndarray | None:
        """(T, 6) the unwrapped path through offsets x (T, 5) [rad], None if lost."""
        q, ok = self.paths(x)
        return q if ok else None

    def unpack(self, z: np.ndarray) -> np.ndarray:
        """Offsets (T, 5) of the free coordinates z."""
        x = np.zeros(self.free.shape)
        x[self.free] = z
        return x

    def fun(self, z: np.ndarray) -> tuple[float, np.ndarray]:
        """Path length [rad] and its gradient."""
        x = self.unpack(z)
        steps5 = FD_STEP * np.eye(5)[:, None, :]  # (5, 1, 5): one coordinate moved
        Q, ok = self.paths(np.concatenate([x[None], x[None] + steps5]))  # (6, T, 6), (6,)
        if not ok[0]:
            return PENALTY, np.zeros_like(z)
        q = Q[0]
        step = np.diff(q, axis=0)
        n = np.linalg.norm(step, axis=1, keepdims=True)
        if not ok[1:].all():
            return float(n.sum()), np.zeros_like(z)
        u = step / np.maximum(n, 1e-12)
        dL_dq = np.zeros_like(q)
        dL_dq[1:] += u
        dL_dq[:-1] -= u
        grad = ((Q[1:] - q) / FD_STEP * dL_dq).sum(axis=2).T  # (T, 5)
        return float(n.sum()), grad[self.free]

    def cons(self, z: np.ndarray) -> np.ndarray:
        """The tube constraints (>= 0): squared radii minus squared offsets, per row."""
        x, rows = self.unpack(z), self.rows
        return np.concatenate(
            [
                self.eps_i[rows] ** 2 - (x[rows, :3] ** 2).sum(1),
                self.delta_i[rows] ** 2 - (x[rows, 3:] ** 2).sum(1),
            ]
        )

    def cons_jac(self, z: np.ndarray) -> np.ndarray:
        """(2 R, free) the exact Jacobian of ``cons``: -2 x of the row's coordinates."""
        x, rows = self.unpack(z), self.rows
        R = len(rows)
        pos_part = np.arange(5) < 3  # (5,): the position coordinates of an offset
        J = np.zeros((2, R, *x.shape))
        J[0, np.arange(R), rows] = -2 * x[rows] * pos_part
        J[1, np.arange(R), rows] = -2 * x[rows] * ~pos_part
        return J.reshape(2 * R, *x.shape)[:, self.free]

    def run(self, offsets: np.ndarray) -> np.ndarray:
        """SLSQP from ``offsets`` (T, 5); the result (T, 5) scaled back inside the tube."""
        from scipy.optimize import minimize  # here: a grid sweep never loads it

        result = minimize(
            self.fun,
            offsets[self.free],
            jac=True,
            method="SLSQP",
            constraints=[{"type": "ineq", "fun": self.cons, "jac": self.cons_jac}],
            options={"maxiter": 30, "ftol": 1e-6},
        )
        x = self.unpack(result.x)
        for part, radius in ((slice(0, 3), self.eps_i), (slice(3, 5), self.delta_i)):
            norm = np.maximum(np.linalg.norm(x[:, part], axis=1), 1e-15)
            x[:, part] *= np.minimum(1, radius / norm)[:, None]
        return x
