"""How far a path's hinges can move geoms: the bound that carries a proof along a path.

Turning hinge i alone moves no point of a geom further than R_i |dq_i|, R_i a bound on
the distance of the geom's points from that axis over every configuration
(``joint_reach``), and a hinge that moves both geoms of a pair moves them as one. So
between two configurations a pair's distance changes by at most sum_i c_i |dq_i|, c_i the
R_i of the one geom hinge i moves (0 if it moves both or neither: ``pair_reach``); along
a path, by at most that sum over its steps (``first_reaching``).
"""

from __future__ import annotations

import mujoco
import numba
import numpy as np

from rotclone_sim.planning.gap_bounds import BOX, CAPSULE, CYLINDER, ELLIPSOID, SPHERE


def joint_reach(
    model: mujoco.MjModel, body_column: np.ndarray, n_columns: int, shapes: tuple
) -> tuple[np.ndarray, np.ndarray]:
    """How far the geoms of ``shapes`` reach from the path's hinges, over every
    configuration: a bound (G, n) [m] on the distance of any point of geom g from path
    column i's hinge axis, and whether that hinge moves the geom (G, n). The bound runs from
    the hinge's anchor through the body offsets down the chain (each at most |body_pos| +
    2 |jnt_pos| from its parent's origin) to the geom's centre, plus its shape's bounding
    radius (0 for an unbounded shape: none of its pairs is ever proven)."""
    geom_body, centre, _, shape, size, _ = shapes
    radius = np.select(
        [shape == BOX, shape == CAPSULE, shape == CYLINDER, shape == SPHERE, shape == ELLIPSOID],
        [np.linalg.norm(size, axis=1), size[:, 0] + size[:, 1], np.hypot(size[:, 0], size[:, 1]),
         size[:, 0], size.max(axis=1)],
        0.0,
    )  # fmt: skip
    joint = np.maximum(model.body_jntadr, 0)
    anchor = np.where(model.body_jntadr >= 0, np.linalg.norm(model.jnt_pos[joint], axis=1), 0.0)
    reach = np.zeros((len(geom_body), n_columns))
    moves = np.zeros((len(geom_body), n_columns), dtype=bool)
    for g, body in enumerate(geom_body):
        offset = np.linalg.norm(centre[g]) + radius[g]  # from the body's origin [m]
        while body > 0:
            if body_column[body] >= 0:
                reach[g, body_column[body]] = offset + anchor[body]
                moves[g, body_column[body]] = True
            offset += np.linalg.norm(model.body_pos[body]) + 2.0 * anchor[body]
            body = model.body_parentid[body]
    return reach, moves


def pair_reach(
    model: mujoco.MjModel, body_column: np.ndarray, n_columns: int, shapes: tuple,
    pairs: np.ndarray,
) -> np.ndarray:  # fmt: skip
    """(P, n) [m/rad] a bound on the change of each pair's distance (``pairs`` (P, 2) into
    ``shapes``) per radian of path column i: the ``joint_reach`` of the geom hinge i moves
    where it moves one of the two, 0 where it moves both (rigidly together) or neither."""
    reach, moves = joint_reach(model, body_column, n_columns, shapes)
    a, b = pairs[:, 0], pairs[:, 1]
    return np.where(moves[a] != moves[b], reach[a] + reach[b], 0.0)


@numba.njit(cache=True, inline="always")
def _moved(travelled, rate, k, base):
    """``rate`` (n,) [m/rad] . ``travelled[k]`` (S, n) [rad], less ``base`` [m]."""
    moved = -base
    for i in range(rate.shape[0]):
        moved += rate[i] * travelled[k, i]
    return moved


@numba.njit(cache=True, inline="always")
def first_reaching(travelled, rate, r, slack):
    """The first sample k > r at which ``rate`` (n,) [m/rad] . (``travelled[k]`` -
    ``travelled[r]``) reaches ``slack`` [m] (``travelled`` (S, n) [rad] grows along the
    samples); S if none does. Found by doubling the step from r, then bisection: a window
    of w samples costs about 2 log2(w) tries."""
    n_sample = travelled.shape[0]
    base = _moved(travelled, rate, r, 0.0)
    lo, hi, step = r + 1, n_sample, 1  # every sample before lo is inside the window
    while lo < n_sample:
        k = min(r + step, n_sample - 1)
        if _moved(travelled, rate, k, base) >= slack:
            hi = k
            break
        lo, step = k + 1, 2 * step
    while lo < hi:
        mid = (lo + hi) // 2
        if _moved(travelled, rate, mid, base) >= slack:
            hi = mid
        else:
            lo = mid + 1
    return lo
