"""The skewer's per-step arithmetic on its links, compiled: the trial springs against the
grip and cut laws, then the kept links' forces (springs and damping) on the flesh's nodes
and on the fork, over the fork's motion in the step (``skewer_step.TineMotion``).

``physics.skewer`` keeps the channels (which links exist, where they sit) and calls
``trial_step`` (``link_bounds``, ``trial_links``) and ``link_step`` once a step; the laws
and their figures are documented there; the numpy functions here are the compiled ones'
oracles. Each link ``l`` joins the flesh point ``sum_c w[l, c] nodes[idx[l, c]]`` (its
cell's 8 nodes, trilinear weights) to its place on tine ``tine[l]``: ``tips[tine[l]] +
R_tip @ anchor[l]``. Lengths in metres, forces in newtons, world frame; ``n`` links, ``N``
nodes.
"""

from __future__ import annotations

import math

import numba
import numpy as np


@numba.njit(cache=True, error_model="numpy")
def trial_links(
    nodes, idx, w, tips, tine, anchor, R_tip, k, along_lo, along_hi, length, tine_length
):
    """Trial springs: where the grip along a tine would be passed the flesh slides (the
    link's place on the tine, ``anchor[:, 2]``, moves in place, within the tine), and the
    measures of the cut and slip laws.

    Args:
        nodes: (N, 3) node positions; idx, w: (n, 8) cell corners and weights; tips: (4, 3)
            tine tips; tine: (n,) each link's tine; anchor: (n, 3) places in the tip frame
            (z updated in place); R_tip: (3, 3) tip frame (z along the tines); k: (n,)
            stiffness [N/m]; along_lo, along_hi: (n,) the least and most spring force of
            each link along the tine that its grip allows [N]; length: (n,) channel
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
        t = tine[link]
        along = 0.0  # r . axis, r = place - flesh point
        tip_along = 0.0  # (tip - flesh point) . axis
        for a in range(3):
            p_a = 0.0
            for c in range(8):
                p_a += w[link, c] * nodes[idx[link, c], a]
            r_a = _place(tips, t, anchor, link, R_tip, a) - p_a
            r_across[link, a] = r_a
            along += r_a * R_tip[a, 2]
            tip_along += (tips[t, a] - p_a) * R_tip[a, 2]
        stretch = min(max(along, along_lo[link] / k[link]), along_hi[link] / k[link])
        slid = anchor[link, 2] - (along - stretch)
        anchor[link, 2] = min(max(slid, -tine_length), 0.0)
        r_along[link] = tip_along + anchor[link, 2]
        norm2 = 0.0
        for a in range(3):
            r_across[link, a] -= along * R_tip[a, 2]
            norm2 += r_across[link, a] ** 2
        across_per_m[link] = k[link] * math.sqrt(norm2) / length[link]
        slipped[link] = slid > 0.0 and tip_along < 0.0
    return r_along, r_across, across_per_m, slipped


@numba.njit(cache=True, error_model="numpy")
def trial_step(
    nodes, idx, w, tips, tine, anchor, R_tip, k, stiffness, grip, node_damping_force, length,
    tine_length, cut_per_length,
):  # fmt: skip
    """``link_bounds`` then ``trial_links`` in one call, and the links the laws drop: those
    whose across force per metre passes ``cut_per_length`` [N/m] (torn) and those slipped.
    The arguments as those two take them.

    Returns:
        lo, hi (n,), (n,); r_along (n,), r_across (n, 3), across_per_m (n,), slipped (n,)
        as ``trial_links``; torn (n,) bool; and how many links are dropped (torn or
        slipped).
    """
    lo, hi = link_bounds(k, idx, w, stiffness, grip, node_damping_force, R_tip[:, 2])
    r_along, r_across, across_per_m, slipped = trial_links(
        nodes, idx, w, tips, tine, anchor, R_tip, k, lo, hi, length, tine_length
    )
    torn = across_per_m > cut_per_length
    dropped = 0
    for link in range(len(torn)):
        dropped += torn[link] or slipped[link]
    return lo, hi, r_along, r_across, across_per_m, slipped, torn, dropped


def node_stiffness(k, idx, w, n_nodes: int) -> np.ndarray:
    """(N,) the stiffness the links put on each node [N/m]: ``sum w k`` over the links on
    it, ``k`` (n,) [N/m], ``idx`` / ``w`` (n, 8) their trilinear nodes and weights."""
    stiffness = np.zeros(n_nodes)
    np.add.at(stiffness, idx, w * k[:, None])
    return stiffness


def node_damping(stiffness, node_mass, ratio: float) -> np.ndarray:
    """(N,) each node's damping against the tines [N s/m]: ``ratio`` of its critical rate
    ``2 sqrt(K m)``, ``K`` the stiffness its links put on it (``node_stiffness`` (N,)
    [N/m]), ``m`` its mass (``node_mass`` (N,) [kg], inf for a pinned node: 0). MuJoCo
    applies it as the node's dof damping, implicitly (``link_damping``)."""
    moving = np.isfinite(node_mass)
    rate = np.zeros(len(node_mass))
    rate[moving] = 2.0 * ratio * np.sqrt(node_mass[moving] * stiffness[moving])
    return rate


def damping_share(k, idx, w, stiffness, node_along) -> np.ndarray:
    """(n,) each link's share of its nodes' damping along the tine [N]: a node's
    ``node_along`` (N,) split among the links on it by the stiffness each puts there
    (``stiffness`` (N,): ``node_stiffness``)."""
    per_stiffness = np.divide(
        node_along, stiffness, out=np.zeros(len(node_along)), where=stiffness > 0.0
    )
    return k * (w * per_stiffness[idx]).sum(axis=1)


def along_bounds(grip, damping) -> tuple[np.ndarray, np.ndarray]:
    """(n,), (n,) the least and most spring force along the tine [N] that each link's grip
    ``grip`` (n,) [N] leaves beside its share of the damping there ``damping`` (n,) [N]
    (``damping_share``): spring and damping together stay within the grip."""
    damping = np.clip(damping, -grip, grip)
    return -grip - damping, grip - damping


def saturated_rate(rate, relative, axis, node_grip) -> np.ndarray:
    """(N,) the nodes' damping rates ``rate`` (N,) [N s/m] lowered where the damping along
    the tine ``axis`` (3,) at the velocity against the tines ``relative`` (N, 3) [m/s] would
    pass the node's grip ``node_grip`` (N,) [N] (the links' grips on it by their trilinear
    weights): viscous while the flesh creeps along a tine, at the grip while it slides."""
    along = np.abs(rate * (relative @ axis))
    return rate * np.minimum(1.0, node_grip / np.maximum(along, 1e-300))


def tine_velocity_at_nodes(k, idx, w, stiffness, v_place) -> np.ndarray:
    """(N, 3) the tines' velocity at each node [m/s]: its links' places' velocities
    ``v_place`` (n, 3), weighted by the stiffness each puts on it (``stiffness`` (N,):
    ``node_stiffness``, their sum); 0 on a node without links."""
    moved = np.zeros((len(stiffness), 3))
    np.add.at(moved, idx, (w * k[:, None])[:, :, None] * v_place[:, None, :])
    out = np.zeros((len(stiffness), 3))
    linked = stiffness > 0.0
    out[linked] = moved[linked] / stiffness[linked, None]
    return out


@numba.njit(cache=True, error_model="numpy")
def link_bounds(k, idx, w, stiffness, grip, node_damping_force, axis):
    """``damping_share`` of the nodes' damping along the tine ``axis`` (3,), then
    ``along_bounds``, in one pass (those two in numpy are this kernel's oracle).

    Args:
        k, idx, w: (n,), (n, 8), (n, 8) the links' stiffness [N/m], trilinear nodes and
            weights; stiffness: (N,) what they put on each node [N/m]; grip: (n,) their
            grips [N]; node_damping_force: (N, 3) the damping on each node at the last
            step [N].

    Returns:
        lo, hi (n,), (n,): the least and most spring force along the tine [N].
    """
    per_stiffness = np.zeros(len(stiffness))
    for j in range(len(stiffness)):
        if stiffness[j] > 0.0:
            along = 0.0
            for a in range(3):
                along += node_damping_force[j, a] * axis[a]
            per_stiffness[j] = along / stiffness[j]
    lo = np.empty(len(k))
    hi = np.empty(len(k))
    for link in range(len(k)):
        share = 0.0
        for c in range(8):
            share += w[link, c] * per_stiffness[idx[link, c]]
        damping = min(max(k[link] * share, -grip[link]), grip[link])
        lo[link] = -grip[link] - damping
        hi[link] = grip[link] - damping
    return lo, hi


@numba.njit(cache=True, error_model="numpy")
def damping_forces(
    k, idx, w, grip, v_place, stiffness, node_mass, ratio, node_vel, axis, node_pos, fork_com
):
    """The links' damping of the nodes in one pass: ``node_damping`` at ``ratio``, lowered
    by ``saturated_rate`` at the links' grips on each node, against the tines' velocity at the
    node (``tine_velocity_at_nodes``); those functions in numpy are this kernel's oracle.

    Args:
        k, idx, w: (n,), (n, 8), (n, 8) the links' stiffness [N/m] and trilinear nodes and
            weights; grip: (n,) their grips [N]; v_place: (n, 3) their places' velocities
            [m/s]; stiffness: (N,) what they put on each node (``node_stiffness``) [N/m];
            node_mass: (N,) [kg], inf for a pinned node; node_vel: (N, 3) the nodes'
            velocities [m/s]; axis: (3,) the tines' axis; node_pos: (N, 3) the nodes'
            positions [m]; fork_com: (3,) the fork's centre of mass [m].

    Returns:
        rate (N,) the nodes' damping [N s/m], force (N, 3) the damping at the nodes'
        velocities against the tines [N], drive (N, 3) its part ``rate v_tine`` [N], and
        reaction (6,) the opposite of ``force`` on the fork, force and moment about
        ``fork_com``.
    """
    n_nodes = len(stiffness)
    moved = np.zeros((n_nodes, 3))
    node_grip = np.zeros(n_nodes)
    for link in range(len(k)):
        for c in range(8):
            j = idx[link, c]
            node_grip[j] += w[link, c] * grip[link]
            wk = w[link, c] * k[link]
            for a in range(3):
                moved[j, a] += wk * v_place[link, a]
    rate = np.zeros(n_nodes)
    force = np.zeros((n_nodes, 3))
    drive = np.zeros((n_nodes, 3))
    reaction = np.zeros(6)
    for j in range(n_nodes):
        if stiffness[j] > 0.0:
            for a in range(3):
                moved[j, a] /= stiffness[j]  # now the tines' velocity at the node
        else:
            moved[j] = 0.0
        if np.isfinite(node_mass[j]):
            rate[j] = 2.0 * ratio * math.sqrt(node_mass[j] * stiffness[j])
        along_v = 0.0
        for a in range(3):
            along_v += (moved[j, a] - node_vel[j, a]) * axis[a]
        rate[j] *= min(1.0, node_grip[j] / max(abs(rate[j] * along_v), 1e-300))
        for a in range(3):
            force[j, a] = rate[j] * (moved[j, a] - node_vel[j, a])
            drive[j, a] = rate[j] * moved[j, a]
            reaction[a] -= force[j, a]
        _subtract_moment(reaction, node_pos[j], fork_com, force[j])
    return rate, force, drive, reaction


@numba.njit(cache=True, error_model="numpy")
def link_forces(
    r_along, r_across, k_spring, idx, w, tips, tine, anchor, R_tip, along_lo, along_hi,
    cap_across, fork_com, n_nodes,
):  # fmt: skip
    """The links' spring forces, each within its caps, scattered onto the nodes by the
    trilinear weights; the opposite force and its moment on the fork. (Their damping is
    the nodes' dof damping: ``node_damping``.)

    Args:
        r_along, r_across: the stretches of ``trial_links`` (of the links kept); k_spring:
            (n,) the springs' stiffness [N/m]; along_lo, along_hi: (n,) the bounds of the
            force along the tine [N]; cap_across: (n,) the cap across it [N];
            fork_com: (3,) the fork body's centre of mass; n_nodes: N. The rest as
            ``trial_links``.

    Returns:
        force (n, 3) on the flesh, node_force (N, 3), fork_wrench (6,) force and moment on
        the fork about its centre of mass.
    """
    n = len(tine)
    force = np.empty((n, 3))
    node_force = np.zeros((n_nodes, 3))
    fork_wrench = np.zeros(6)
    place = np.empty(3)
    for link in range(n):
        along = 0.0
        for a in range(3):
            force[link, a] = k_spring[link] * (r_along[link] * R_tip[a, 2] + r_across[link, a])
            along += force[link, a] * R_tip[a, 2]
        norm2 = 0.0
        for a in range(3):
            force[link, a] -= along * R_tip[a, 2]  # the part across the tine
            norm2 += force[link, a] ** 2
        along = min(max(along, along_lo[link]), along_hi[link])
        scale = min(1.0, cap_across[link] / max(math.sqrt(norm2), 1e-300))
        for a in range(3):
            force[link, a] = along * R_tip[a, 2] + force[link, a] * scale
            for c in range(8):
                node_force[idx[link, c], a] += w[link, c] * force[link, a]
            fork_wrench[a] -= force[link, a]
            place[a] = _place(tips, tine[link], anchor, link, R_tip, a)
        _subtract_moment(fork_wrench, place, fork_com, force[link])
    return force, node_force, fork_wrench


@numba.njit(cache=True, error_model="numpy")
def link_step(
    r_along, r_across, k, idx, w, tips, tine, anchor, R_tip, along_lo, along_hi, cap_across,
    fork_com, grip, stiffness, node_mass, ratio, node_vel, node_pos, tip, R_step, tip_before,
    dt,
):  # fmt: skip
    """One step's forces of the kept links in one call: ``link_forces``, then
    ``damping_forces`` at ``ratio`` against the places' velocities over the fork's last
    step (``place_velocities``: its ``tip``, ``R_step``, ``tip_before``, ``dt``). The
    arguments as those three take them.

    Returns:
        force (n, 3) of each spring on the flesh; node_force (N, 3) springs and damping on
        each node; node_applied (N, 3) what to apply at the nodes explicitly (springs and
        the damping's part ``rate v_tine``); fork_applied (6,) the opposite on the fork
        about its centre of mass; rate (N,) the nodes' damping [N s/m]; damping (N, 3) the
        damping at the nodes' velocities (``damping_forces``' force) [N].
    """
    force, springs, wrench = link_forces(
        r_along, r_across, k, idx, w, tips, tine, anchor, R_tip, along_lo, along_hi,
        cap_across, fork_com, len(stiffness),
    )  # fmt: skip
    v_place = place_velocities(tips, tine, anchor, R_tip, tip, R_step, tip_before, dt)
    rate, damping, drive, reaction = damping_forces(
        k, idx, w, grip, v_place, stiffness, node_mass, ratio, node_vel, R_tip[:, 2], node_pos,
        fork_com,
    )  # fmt: skip
    return force, springs + damping, springs + drive, wrench + reaction, rate, damping


@numba.njit(cache=True, error_model="numpy")
def place_velocities(tips, tine, anchor, R_tip, tip, R_step, tip_before, dt):
    """(n, 3) velocities [m/s] of the links' places on the tines (``tips[tine] + R_tip @
    anchor``) over the fork's last step (``TineMotion``: its fields; dt 0: at
    rest, zero), ``TineMotion.velocity`` in one pass (its oracle)."""
    n = len(tine)
    out = np.zeros((n, 3))
    if dt <= 0.0:
        return out
    place = np.empty(3)
    for link in range(n):
        for a in range(3):
            place[a] = _place(tips, tine[link], anchor, link, R_tip, a)
        for a in range(3):
            before = tip_before[a]
            for b in range(3):
                before += (place[b] - tip[b]) * R_step[b, a]
            out[link, a] = (place[a] - before) / dt
    return out


@numba.njit(cache=True, error_model="numpy")
def _place(tips, tine, anchor, link, R_tip, a):
    """Coordinate ``a`` of link ``link``'s place on its tine ``tine`` in the world:
    ``tips[tine] + R_tip @ anchor[link]``."""
    place = tips[tine, a]
    for b in range(3):
        place += anchor[link, b] * R_tip[a, b]
    return place


@numba.njit(cache=True, error_model="numpy")
def _subtract_moment(wrench, point, about, force):
    """Subtract the moment of ``force`` (3,) at ``point`` (3,) about ``about`` (3,) from
    ``wrench[3:]`` (6,)."""
    x, y, z = point[0] - about[0], point[1] - about[1], point[2] - about[2]
    wrench[3] -= y * force[2] - z * force[1]
    wrench[4] -= z * force[0] - x * force[2]
    wrench[5] -= x * force[1] - y * force[0]
