"""The UR5's standard DH parameters (facts.md) and the DH forward product 0T6(q)."""

from __future__ import annotations

import numpy as np

D = np.array([0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823])
"""d_i [m]."""
A = np.array([0.0, -0.425, -0.39225, 0.0, 0.0, 0.0])
"""a_i [m]."""
ALPHA = np.array([np.pi / 2, 0.0, 0.0, np.pi / 2, -np.pi / 2, 0.0])
"""alpha_i [rad]."""


def dh_transform(theta, d, a, alpha) -> np.ndarray:
    """Standard DH link transform Rz(theta) Tz(d) Tx(a) Rx(alpha); theta (...,) -> (..., 4, 4)."""
    theta = np.asarray(theta, dtype=float)
    ct, st = np.cos(theta), np.sin(theta)
    ca, sa = np.cos(alpha), np.sin(alpha)
    T = np.zeros((*theta.shape, 4, 4))
    T[..., 0, :] = np.stack([ct, -st * ca, st * sa, a * ct], axis=-1)
    T[..., 1, :] = np.stack([st, ct * ca, -ct * sa, a * st], axis=-1)
    T[..., 2, 1] = sa
    T[..., 2, 2] = ca
    T[..., 2, 3] = d
    T[..., 3, 3] = 1.0
    return T


def forward(q: np.ndarray) -> np.ndarray:
    """0T6 of joint angles q (..., 6) [rad] -> (..., 4, 4), the flange (tool0) pose."""
    q = np.asarray(q, dtype=float)
    T = dh_transform(q[..., 0], D[0], A[0], ALPHA[0])
    for i in range(1, 6):
        T = T @ dh_transform(q[..., i], D[i], A[i], ALPHA[i])
    return T
