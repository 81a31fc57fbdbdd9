"""The skewer's per-step arithmetic on its links, compiled: the trial springs against the
grip and cut laws, then the kept links' forces on the flesh's nodes and on the fork.

``physics.skewer`` keeps the channels (which links exist, where they sit) and calls these
two kernels once a step; the laws and their figures are documented there. Each link ``l``
joins the flesh point ``sum_c w[l, c] nodes[idx[l, c]]`` (its cell's 8 nodes, trilinear
weights) to its place on tine ``tine[l]``: ``tips[tine[l]] + R_tip @ anchor[l]``. Lengths
in metres, forces in newtons, world frame; ``n`` links, ``N`` nodes.
"""

from __future__ import annotations

import math

import numba
import numpy as np


@numba.njit(cache=True, error_model="numpy")
def trial_links(nodes, idx, w, tips, tine, anchor, R_tip, k, cap_along, length, tine_length):
    """Trial springs: where the grip along a tine would be passed the flesh slides (the
    link's place on the tine, ``anchor[:, 2]``, moves in place, within the tine), and the
    measures of the cut and slip laws.

    Args:
        nodes: (N, 3) node positions; idx, w: (n, 8) cell corners and weights; tips: (4, 3)
            tine tips; tine: (n,) each link's tine; anchor: (n, 3) places in the tip frame
            (z updated in place); R_tip: (3, 3) tip frame (z along the tines); k: (n,)
            stiffness [N/m]; cap_along: (n,) grip of each link [N]; length: (n,) channel
            length each link stands for; tine_length: how far a place may lie from the tip.

    Returns:
        r_along (n,) the spring's stretch along the tine after sliding, r_across (n, 3) its
        stretch across, across_per_m (n,) the across force per metre of channel [N/m], and
        slipped (n,) bool: the flesh slid off the tine: the flesh point lies past the tip
        and the link's place slides past it too (a point the link's compliance stretches
        past the tip while it holds stays; so does one the tip pushes ahead).
    """
    n = len(tine)
    r_along = np.empty(n)
    r_across = np.empty((n, 3))
    across_per_m = np.empty(n)
    slipped = np.empty(n, np.bool_)
    for link in range(n):
        p = _interpolate(idx[link], w[link], nodes)
        tip = tips[tine[link]]
        r = _place(tip, anchor[link], R_tip) - p
        along = 0.0  # r . axis
        tip_along = 0.0  # (tip - p) . axis
        for a in range(3):
            along += r[a] * R_tip[a, 2]
            tip_along += (tip[a] - p[a]) * R_tip[a, 2]
        bound = cap_along[link] / k[link]
        stretch = min(max(along, -bound), bound)
        slid = anchor[link, 2] - (along - stretch)
        anchor[link, 2] = min(max(slid, -tine_length), 0.0)
        r_along[link] = tip_along + anchor[link, 2]
        norm2 = 0.0
        for a in range(3):
            r_across[link, a] = r[a] - along * R_tip[a, 2]
            norm2 += r_across[link, a] ** 2
        across_per_m[link] = k[link] * math.sqrt(norm2) / length[link]
        slipped[link] = slid > 0.0 and tip_along < 0.0
    return r_along, r_across, across_per_m, slipped


def step_growth(stiffness: float, ratio: float) -> float:
    """Spectral radius of one semi-implicit Euler step of a node held by a spring ``K`` and a
    damper at ``ratio`` of its critical rate, both applied explicitly (the skewer's links):
    ``stiffness`` is h^2 K / m. Below 1 the node's motion decays; above, it rings."""
    w = math.sqrt(stiffness)  # h omega
    keep = 1.0 - 2.0 * ratio * w  # what a step keeps of h v
    step = np.array([[1.0 - stiffness, keep], [-stiffness, keep]])  # (x, h v) -> next
    return float(np.abs(np.linalg.eigvals(step)).max())


def link_damping(k, idx, w, node_mass, ratio: float) -> np.ndarray:
    """(n,) the links' damping [N s/m]: proportional to their stiffness ``k`` (n,) [N/m],
    sized so that on every node the links it carries damp it at ``ratio`` of its critical
    rate, ``2 ratio sqrt(K m)`` with ``K`` the stiffness they put on it (``sum w k``) and
    ``m`` its mass (``node_mass`` (N,) [kg], inf for a pinned node); a link takes the least
    of its nodes' rates per stiffness. (Each link damped at ``ratio`` of its own critical
    rate instead sums, on N links sharing a node, to about sqrt(N) times the critical
    damping of their total: with a tine's ~24 links the explicit damping rang.)"""
    if not len(k):
        return np.zeros(0)
    load = np.zeros(len(node_mass))
    np.add.at(load, idx, w * k[:, None])
    with np.errstate(divide="ignore", invalid="ignore"):
        per_stiffness = 2.0 * ratio * np.sqrt(node_mass / load)  # [s]; inf where unloaded
    share = np.where(w > 0.0, per_stiffness[idx], np.inf)
    beta = share.min(axis=1)
    return np.where(np.isfinite(beta), beta, 0.0) * k


@numba.njit(cache=True, error_model="numpy")
def link_forces(
    r_along,
    r_across,
    k_spring,
    rate,
    idx,
    w,
    v_nodes,
    tips,
    tine,
    anchor,
    R_tip,
    tip_now,
    R_step,
    tip_before,
    dt,
    cap_along,
    cap_across,
    fork_com,
):
    """The links' forces: spring plus damping, each within its caps, scattered onto the
    nodes by the trilinear weights; the opposite force and its moment on the fork.

    Args:
        r_along, r_across: the stretches of ``trial_links`` (of the links kept); k_spring:
            (n,) the springs' stiffness [N/m]; rate: (n,) the links' damping [N s/m]
            (``link_damping``); v_nodes: (N, 3) node velocities [m/s]; tip_now (3,), R_step
            (3, 3), tip_before (3,), dt [s]: the tines' rigid motion over the last step (a
            point fixed to the fork was at ``R_step^T (x - tip_now) + tip_before``; dt 0:
            at rest); cap_along, cap_across: (n,) caps [N]; fork_com: (3,) the fork body's
            centre of mass. The rest as ``trial_links``.

    Returns:
        force (n, 3) on the flesh, node_force (N, 3), fork_wrench (6,) force and moment on
        the fork about its centre of mass.
    """
    n = len(tine)
    force = np.empty((n, 3))
    node_force = np.zeros((len(v_nodes), 3))
    fork_wrench = np.zeros(6)
    for link in range(n):
        v_flesh = _interpolate(idx[link], w[link], v_nodes)
        place = _place(tips[tine[link]], anchor[link], R_tip)
        f = np.empty(3)
        for a in range(3):
            v_tine = 0.0
            if dt > 0.0:  # where the place was a step ago
                before = tip_before[a]
                for b in range(3):
                    before += (place[b] - tip_now[b]) * R_step[b, a]
                v_tine = (place[a] - before) / dt
            f[a] = k_spring[link] * (r_along[link] * R_tip[a, 2] + r_across[link, a])
            f[a] += rate[link] * (v_tine - v_flesh[a])
        force[link] = _capped(f, R_tip, cap_along[link], cap_across[link])
        for a in range(3):
            for c in range(8):
                node_force[idx[link, c], a] += w[link, c] * force[link, a]
            fork_wrench[a] -= force[link, a]
        arm = place - fork_com
        fork_wrench[3] -= arm[1] * force[link, 2] - arm[2] * force[link, 1]
        fork_wrench[4] -= arm[2] * force[link, 0] - arm[0] * force[link, 2]
        fork_wrench[5] -= arm[0] * force[link, 1] - arm[1] * force[link, 0]
    return force, node_force, fork_wrench


@numba.njit(cache=True, error_model="numpy")
def _interpolate(idx, w, values):
    """(3,) the trilinear interpolation ``sum_c w[c] values[idx[c]]`` over a cell's 8
    corners (``values`` (N, 3): node positions or velocities)."""
    out = np.zeros(3)
    for c in range(8):
        for a in range(3):
            out[a] += w[c] * values[idx[c], a]
    return out


@numba.njit(cache=True, error_model="numpy")
def _place(tip, anchor, R_tip):
    """(3,) a link's place on its tine in the world: ``tip + R_tip @ anchor``."""
    place = np.empty(3)
    for a in range(3):
        place[a] = tip[a]
        for b in range(3):
            place[a] += anchor[b] * R_tip[a, b]
    return place


@numba.njit(cache=True, error_model="numpy")
def _capped(f, R_tip, cap_along, cap_across):
    """(3,) a force within its caps along the tine (``R_tip``'s z) and across it [N]."""
    along = f[0] * R_tip[0, 2] + f[1] * R_tip[1, 2] + f[2] * R_tip[2, 2]
    across = np.empty(3)
    norm2 = 0.0
    for a in range(3):
        across[a] = f[a] - along * R_tip[a, 2]
        norm2 += across[a] ** 2
    along = min(max(along, -cap_along), cap_along)
    scale = min(1.0, cap_across / max(math.sqrt(norm2), 1e-300))
    out = np.empty(3)
    for a in range(3):
        out[a] = along * R_tip[a, 2] + across[a] * scale
    return out
