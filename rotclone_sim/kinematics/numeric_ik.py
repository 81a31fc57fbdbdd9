"""Numeric IK starts: the distinct solutions of one tip pose from many seeded solves.

For an arm without a closed form (the Niryo One, a user's MJCF arm) the planner's start
configurations are found numerically: ``n_seeds`` seeds drawn uniformly inside the joint
limits (each joint's draw within [-pi, pi], since a turn of 2 pi is the same pose), solved
together by damped least squares on the chain's geometric Jacobian with every iterate
clipped into the limits, kept where they reach the pose within ``pos_tol`` and ``rot_tol``,
and clustered wrap-aware (two solutions are one when every joint agrees to ``cluster_tol``
modulo 2 pi). The seeds come from ``numpy.random.default_rng(seed)``, the same for every
pose, so the starts are deterministic for a seed.

A 7-joint arm has a 1-dimensional family of solutions per pose: its last joint (q7, the
redundancy parameter of He & Liu 2021) is sampled at ``redundant_values`` angles evenly
spread over its limits (the centres of as many equal parts), held at each while the other
six are solved for, and the solutions of every sampled angle are the starts.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from rotclone_sim.errors import ConfigError
from rotclone_sim.kinematics.chain import SerialChain
from rotclone_sim.kinematics.numeric_ik_numba import solve_seeds

TWO_PI = 2 * np.pi


@dataclass(frozen=True)
class NumericIK:
    """Seeded numeric IK of a site pose within joint limits.

    Attributes:
        chain: the arm's chain to the site whose pose is solved for.
        lower, upper: (n,) joint limits [rad].
        n_seeds: seeds per pose.
        seed: the seeds' generator seed.
        pos_tol, rot_tol: a solve counts within these [m], [rad].
        cluster_tol: two solutions closer than this on every joint (modulo 2 pi) [rad] are
            one.
        max_starts: at most this many distinct solutions are returned (a generic 6R arm
            has at most 16).
        max_iterations: damped least-squares iterations per solve.
        damping: the damping lambda of ``dq = J^T (J J^T + lambda^2 I)^-1 e``.
        max_step: the largest joint step of one iteration [rad].
        redundant_values: the sampled angles of the last joint of a 7-joint arm (each
            keeps at most ``max_starts`` solutions).
    """

    chain: SerialChain
    lower: np.ndarray
    upper: np.ndarray
    n_seeds: int = 128
    seed: int = 0
    pos_tol: float = 1e-8
    rot_tol: float = 1e-7
    cluster_tol: float = 1e-3
    max_starts: int = 16
    max_iterations: int = 150
    damping: float = 1e-3
    max_step: float = 0.5
    redundant_values: int = 8
    _seeds: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.n_seeds, int) or self.n_seeds < 1:
            raise ConfigError(f"n_seeds: {self.n_seeds!r}; give a positive integer")
        if self.chain.n_joints not in (6, 7):
            raise ConfigError(
                f"robot: {self.chain.n_joints} joints; numeric IK starts take 6 or 7 joints"
            )
        lo = np.maximum(self.lower, -np.pi)
        hi = np.minimum(self.upper, np.pi)
        rng = np.random.default_rng(self.seed)
        object.__setattr__(self, "_seeds", rng.uniform(lo, hi, (self.n_seeds, len(lo))))

    @property
    def redundant_angles(self) -> np.ndarray:
        """The sampled angles (K,) [rad] of a 7-joint arm's last joint; (0,) for 6 joints."""
        if self.chain.n_joints == 6:
            return np.zeros(0)
        lo, hi = self.lower[-1], self.upper[-1]
        K = self.redundant_values
        return lo + (np.arange(K) + 0.5) * (hi - lo) / K

    def solve(
        self, T_target: np.ndarray, seeds: np.ndarray, hold: int | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Damped least squares from every seed (S, n) [rad] towards the site pose
        T_target (4, 4), joint ``hold`` (an index) kept at its seed's angle, by the
        compiled kernel (``numeric_ik_numba``). Returns q (S, n) within the limits and
        reached (S,) bool."""
        c = self.chain
        q = solve_seeds(
            np.asarray(T_target, float), np.asarray(seeds, float), self.lower, self.upper,
            c.T_fixed, c.anchors, c.axes, c.T_last_site,
            -1 if hold is None else hold % c.n_joints,
            self.max_iterations, self.damping, self.max_step,
            0.1 * self.pos_tol, 0.1 * self.rot_tol,
        )  # fmt: skip
        return q, self._reached(T_target, q)

    def solve_reference(
        self, T_target: np.ndarray, seeds: np.ndarray, hold: int | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """``solve`` in numpy, all seeds together: the oracle the kernel is tested
        against."""
        q = np.clip(np.array(seeds, float), self.lower, self.upper)
        eye = np.eye(6)
        active = np.ones(len(q), bool)
        for _ in range(self.max_iterations):
            T, J = self.chain.jacobian(q[active])
            e = pose_error(T_target, T)  # (A, 6)
            done = (np.linalg.norm(e[:, :3], axis=1) < 0.1 * self.pos_tol) & (
                np.linalg.norm(e[:, 3:], axis=1) < 0.1 * self.rot_tol
            )
            idx = np.flatnonzero(active)
            active[idx[done]] = False
            if not active.any():
                break
            J, e = J[~done], e[~done]
            if hold is not None:
                J[..., hold] = 0.0
            JJ = J @ np.swapaxes(J, -1, -2) + self.damping**2 * eye
            dq = np.einsum("aji,aj->ai", J, np.linalg.solve(JJ, e[..., None])[..., 0])
            big = np.abs(dq).max(axis=1, keepdims=True)
            dq *= np.minimum(1.0, self.max_step / np.maximum(big, 1e-300))
            q[active] = np.clip(q[active] + dq, self.lower, self.upper)
        return q, self._reached(T_target, q)

    def _reached(self, T_target: np.ndarray, q: np.ndarray) -> np.ndarray:
        """(S,) bool: q (S, n) [rad] puts the site within ``pos_tol`` and ``rot_tol`` of
        T_target (4, 4)."""
        e = pose_error(T_target, self.chain.forward(q))
        return (np.linalg.norm(e[:, :3], axis=1) < self.pos_tol) & (
            np.linalg.norm(e[:, 3:], axis=1) < self.rot_tol
        )

    def starts(self, T_target: np.ndarray) -> np.ndarray:
        """The distinct solutions (K, n) [rad] of the site pose T_target (4, 4), K <=
        ``max_starts`` (0 rows: none found), in lexicographic order of their angles (a
        7-joint arm: those of each sampled last-joint angle in turn)."""
        if self.chain.n_joints == 6:
            q, reached = self.solve(T_target, self._seeds)
            return cluster(q[reached], self.lower, self.upper, self.cluster_tol)[: self.max_starts]
        out = []
        for angle in self.redundant_angles:
            seeds = self._seeds.copy()
            seeds[:, -1] = angle
            q, reached = self.solve(T_target, seeds, hold=-1)
            out.append(
                cluster(q[reached], self.lower, self.upper, self.cluster_tol)[: self.max_starts]
            )
        return np.concatenate(out)


def cluster(q: np.ndarray, lower: np.ndarray, upper: np.ndarray, tol: float) -> np.ndarray:
    """Distinct configurations of q (S, n) [rad]: each joint wrapped to [-pi, pi) (moved by
    the 2 pi that brings it inside [lower, upper] where the wrap leaves them), then those
    within ``tol`` [rad] of an earlier one on every joint modulo 2 pi dropped, in
    lexicographic order of the wrapped angles. Returns (K, n)."""
    if not len(q):
        return q.reshape(0, len(lower))
    w = _into_limits(wrap(q), lower, upper)
    w = w[np.lexsort(np.round(w, 6).T[::-1])]
    kept: list[np.ndarray] = []
    for row in w:
        if not any(np.abs(wrap(row - k)).max() < tol for k in kept):
            kept.append(row)
    return np.stack(kept)


def wrap(q: np.ndarray) -> np.ndarray:
    """Angles q (...) [rad] wrapped to [-pi, pi)."""
    return (np.asarray(q) + np.pi) % TWO_PI - np.pi


def _into_limits(q: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """q (S, n) with each joint outside [lower, upper] moved by the 2 pi k that brings it
    inside, if any (the smallest |k|)."""
    out = q.copy()
    for k in (1, -1, 2, -2):
        bad = (out < lower) | (out > upper)
        moved = q + TWO_PI * k
        fits = bad & (moved >= lower) & (moved <= upper)
        out[fits] = moved[fits]
    return out


def pose_error(T_target: np.ndarray, T: np.ndarray) -> np.ndarray:
    """Twists (..., 6) from poses T (..., 4, 4) to T_target (4, 4): position error [m],
    then the rotation vector of R_target R^T [rad] (world frame)."""
    dp = T_target[:3, 3] - T[..., :3, 3]
    return np.concatenate(
        [dp, rotation_vector(T_target[:3, :3] @ np.swapaxes(T[..., :3, :3], -1, -2))], -1
    )


def rotation_vector(R: np.ndarray) -> np.ndarray:
    """Rotation vectors (..., 3) [rad] of rotation matrices R (..., 3, 3) (the log map;
    angles near pi from the diagonal)."""
    v = 0.5 * np.stack(
        [R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]], -1
    )
    s = np.linalg.norm(v, axis=-1)
    c = 0.5 * (np.trace(R, axis1=-2, axis2=-1) - 1.0)
    angle = np.arctan2(s, c)
    scale = np.where(s > 1e-9, angle / np.maximum(s, 1e-300), 1.0)
    out = v * scale[..., None]
    near_pi = (s <= 1e-6) & (c < 0)
    if near_pi.any():  # axis from the largest diagonal of (R + I) / 2 = a a^T
        B = 0.5 * (R[near_pi] + np.eye(3))
        i = np.argmax(np.diagonal(B, axis1=-2, axis2=-1), axis=-1)
        col = B[np.arange(len(i)), :, i]
        axis = col / np.linalg.norm(col, axis=-1, keepdims=True)
        out[near_pi] = axis * angle[near_pi][..., None]
    return out
