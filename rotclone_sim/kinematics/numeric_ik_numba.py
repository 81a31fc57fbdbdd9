"""The damped least-squares solve of ``numeric_ik.NumericIK`` as a compiled (numba) kernel:
what ``NumericIK.solve`` calls (``NumericIK.solve_reference``, numpy, is the oracle the
tests compare it with).

Same iteration as the reference, seed by seed: the chain's FK and geometric Jacobian
(``chain.SerialChain``), the pose error (position, then the rotation vector of
R_target R^T), a stop once both are below a tenth of the tolerances, the step
dq = J^T (J J^T + lambda^2 I)^-1 e scaled so no joint moves more than ``max_step``, and
every iterate clipped into the limits. It differs only in rounding: the products are
summed in another order and the 6 x 6 system (symmetric positive definite) is solved by
Cholesky, not LU (tests/test_numeric_ik.py). Faster because each seed is solved in a few
preallocated arrays, with no (S, n, 4, 4) temporaries.
"""

from __future__ import annotations

import math

import numba
import numpy as np


@numba.njit(cache=True, error_model="numpy", inline="always")
def _compose(P, Q, out):
    """Write the product of rigid transforms P Q (both (4, 4), bottom row 0 0 0 1) into
    out (4, 4); out may not be P or Q."""
    for r in range(3):
        for k in range(4):
            out[r, k] = P[r, 0] * Q[0, k] + P[r, 1] * Q[1, k] + P[r, 2] * Q[2, k]
        out[r, 3] += P[r, 3]
    out[3, 0], out[3, 1], out[3, 2], out[3, 3] = 0.0, 0.0, 0.0, 1.0


@numba.njit(cache=True, error_model="numpy")
def _site_jacobian(q, T_fixed, anchors, axes, T_last_site, work, points, world_axes, T, J):
    """Write the site pose T (4, 4) and geometric Jacobian J (6, n) at q (n,) [rad]
    (scratch: work (4, 4, 4), the joints' world anchors and axes (n, 3))."""
    n = q.shape[0]
    F, G, turn, H = work[0], work[1], work[2], work[3]
    F[:, :] = 0.0
    for r in range(4):
        F[r, r] = 1.0
    turn[3, :] = 0.0
    turn[3, 3] = 1.0
    for i in range(n):
        a, p = axes[i], anchors[i]
        c, s = math.cos(q[i]), math.sin(q[i])
        v = 1.0 - c
        # Rodrigues: R = I + s K + (1 - c) K^2, K the cross matrix of the unit axis a
        turn[0, 0] = c + v * a[0] * a[0]
        turn[0, 1] = v * a[0] * a[1] - s * a[2]
        turn[0, 2] = v * a[0] * a[2] + s * a[1]
        turn[1, 0] = v * a[0] * a[1] + s * a[2]
        turn[1, 1] = c + v * a[1] * a[1]
        turn[1, 2] = v * a[1] * a[2] - s * a[0]
        turn[2, 0] = v * a[0] * a[2] - s * a[1]
        turn[2, 1] = v * a[1] * a[2] + s * a[0]
        turn[2, 2] = c + v * a[2] * a[2]
        for r in range(3):
            turn[r, 3] = p[r] - (turn[r, 0] * p[0] + turn[r, 1] * p[1] + turn[r, 2] * p[2])
        _compose(F, T_fixed[i], G)
        _compose(G, turn, F)
        for r in range(3):
            world_axes[i, r] = F[r, 0] * a[0] + F[r, 1] * a[1] + F[r, 2] * a[2]
            points[i, r] = F[r, 3] + F[r, 0] * p[0] + F[r, 1] * p[1] + F[r, 2] * p[2]
    _compose(F, T_last_site, H)
    T[:, :] = H
    for i in range(n):
        w = world_axes[i]
        d0, d1, d2 = T[0, 3] - points[i, 0], T[1, 3] - points[i, 1], T[2, 3] - points[i, 2]
        J[0, i] = w[1] * d2 - w[2] * d1
        J[1, i] = w[2] * d0 - w[0] * d2
        J[2, i] = w[0] * d1 - w[1] * d0
        J[3, i], J[4, i], J[5, i] = w[0], w[1], w[2]


@numba.njit(cache=True, error_model="numpy")
def _pose_error(T_target, T, e):
    """Write the twist e (6,) from T to T_target (both (4, 4)): position error [m], then
    the rotation vector of R_target R^T [rad] (``numeric_ik.rotation_vector``)."""
    R = np.empty((3, 3))
    for r in range(3):
        e[r] = T_target[r, 3] - T[r, 3]
        for k in range(3):
            R[r, k] = T_target[r, 0] * T[k, 0] + T_target[r, 1] * T[k, 1] + T_target[r, 2] * T[k, 2]
    v0 = 0.5 * (R[2, 1] - R[1, 2])
    v1 = 0.5 * (R[0, 2] - R[2, 0])
    v2 = 0.5 * (R[1, 0] - R[0, 1])
    s = math.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
    c = 0.5 * (R[0, 0] + R[1, 1] + R[2, 2] - 1.0)
    angle = math.atan2(s, c)
    if s <= 1e-6 and c < 0:  # near pi: the axis from the largest diagonal of (R + I) / 2
        i = 0
        for k in range(1, 3):
            if R[k, k] > R[i, i]:
                i = k
        col = np.empty(3)
        for r in range(3):
            col[r] = 0.5 * (R[r, i] + (1.0 if r == i else 0.0))
        norm = math.sqrt(col[0] ** 2 + col[1] ** 2 + col[2] ** 2)
        for r in range(3):
            e[3 + r] = col[r] / norm * angle
        return
    scale = angle / s if s > 1e-9 else 1.0
    e[3], e[4], e[5] = v0 * scale, v1 * scale, v2 * scale


@numba.njit(cache=True, error_model="numpy")
def _damped_step(J, e, damping, dq):
    """Write dq (n,) = J^T (J J^T + damping^2 I)^-1 e for J (6, n), e (6,), solving the
    symmetric positive definite 6 x 6 system by Cholesky."""
    n = J.shape[1]
    L = np.zeros((6, 6))
    for r in range(6):
        for k in range(r + 1):
            acc = 0.0
            for j in range(n):
                acc += J[r, j] * J[k, j]
            if r == k:
                acc += damping * damping
            for j in range(k):
                acc -= L[r, j] * L[k, j]
            L[r, k] = math.sqrt(acc) if r == k else acc / L[k, k]
    y = np.empty(6)
    for r in range(6):  # L y = e
        acc = e[r]
        for j in range(r):
            acc -= L[r, j] * y[j]
        y[r] = acc / L[r, r]
    for r in range(5, -1, -1):  # L^T x = y
        acc = y[r]
        for j in range(r + 1, 6):
            acc -= L[j, r] * y[j]
        y[r] = acc / L[r, r]
    for j in range(n):
        acc = 0.0
        for r in range(6):
            acc += J[r, j] * y[r]
        dq[j] = acc


@numba.njit(cache=True, error_model="numpy")
def solve_seeds(
    T_target, seeds, lower, upper, T_fixed, anchors, axes, T_last_site, hold,
    max_iterations, damping, max_step, stop_pos, stop_rot,
):  # fmt: skip
    """Damped least squares from each seed (S, n) [rad] to the site pose T_target (4, 4),
    joint ``hold`` (an index; -1: none) kept at its seed's angle; stops a seed once its
    position and rotation errors are below ``stop_pos`` [m] and ``stop_rot`` [rad].
    Returns q (S, n) within the limits."""
    S, n = seeds.shape
    q_all = np.empty((S, n))
    work, T, J = np.empty((4, 4, 4)), np.empty((4, 4)), np.empty((6, n))
    points, world_axes = np.empty((n, 3)), np.empty((n, 3))
    e, q, dq = np.empty(6), np.empty(n), np.empty(n)
    for k in range(S):
        for j in range(n):
            q[j] = min(max(seeds[k, j], lower[j]), upper[j])
        for _ in range(max_iterations):
            _site_jacobian(q, T_fixed, anchors, axes, T_last_site, work, points, world_axes, T, J)
            _pose_error(T_target, T, e)
            if (
                math.sqrt(e[0] ** 2 + e[1] ** 2 + e[2] ** 2) < stop_pos
                and math.sqrt(e[3] ** 2 + e[4] ** 2 + e[5] ** 2) < stop_rot
            ):
                break
            if hold >= 0:
                J[:, hold] = 0.0
            _damped_step(J, e, damping, dq)
            big = 0.0
            for j in range(n):
                big = max(big, abs(dq[j]))
            scale = min(1.0, max_step / max(big, 1e-300))
            for j in range(n):
                q[j] = min(max(q[j] + scale * dq[j], lower[j]), upper[j])
        q_all[k] = q
    return q_all
