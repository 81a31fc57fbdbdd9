"""The compiled link kernels (``physics.skewer_links``) against the laws written out in
numpy (the arithmetic ``Skewer`` ran before it was compiled), on random link states; and
the probe's vectorised contact reading against MuJoCo's ``mj_contactForce`` per contact."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from rotclone_sim.constants import TINE_LENGTH
from rotclone_sim.models.tomato import SLICE_CELLS, get_preset
from rotclone_sim.physics import rig
from rotclone_sim.physics.skewer_links import (
    along_bounds,
    damping_forces,
    damping_share,
    link_bounds,
    link_forces,
    link_step,
    node_damping,
    node_stiffness,
    place_velocities,
    saturated_rate,
    tine_velocity_at_nodes,
    trial_links,
)
from rotclone_sim.physics.skewer_step import TineMotion

N_NODES, N_LINKS = 72, 57


def _rotation(rng) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    return q * np.sign(np.diag(r))


@pytest.fixture(params=[0, 1, 2])
def state(request):
    """A random skewer state: nodes, links on 4 tines each within ~30 um of its place (the
    scale of the caps: 0.25 mm of channel at 100 N/m holds 10-20 um), a tip frame and its
    last step."""
    rng = np.random.default_rng(request.param)
    w = rng.uniform(0, 1, (N_LINKS, 8))
    w /= w.sum(axis=1, keepdims=True)
    nodes = rng.normal(0, 0.02, (N_NODES, 3))
    idx = rng.integers(0, N_NODES, (N_LINKS, 8))
    tips = rng.normal(0, 0.02, (4, 3))
    tine = rng.integers(0, 4, N_LINKS)
    R_tip = _rotation(rng)
    flesh = np.einsum("nk,nkj->nj", w, nodes[idx])
    return {
        "nodes": nodes,
        "idx": idx,
        "w": w,
        "tips": tips,
        "tine": tine,
        "anchor": (flesh - tips[tine]) @ R_tip + rng.normal(0, 3e-5, (N_LINKS, 3)),
        "R_tip": R_tip,
        "k": rng.uniform(50, 150, N_LINKS),
        "length": np.full(N_LINKS, 0.00025),
        "grip": rng.uniform(5, 15),  # N/m
        "cut": rng.uniform(5, 20),  # N/m
        "fork_com": rng.normal(0, 0.05, 3),
        # each link's share of its nodes' damping along the tine [N], up to twice its grip
        "damping": rng.uniform(-2, 2, N_LINKS) * 15 * 0.00025,
    }


def _numpy_laws(s):
    """The laws as numpy array expressions: trial springs, slide, slip and cut measures,
    then spring forces clipped to the caps, node forces and the fork's wrench."""
    axis = s["R_tip"][:, 2]
    anchor = s["anchor"].copy()
    p = np.einsum("nk,nkj->nj", s["w"], s["nodes"][s["idx"]])
    tips = s["tips"][s["tine"]]
    r = tips + anchor @ s["R_tip"].T - p
    r_along = r @ axis
    r_across = r - r_along[:, None] * axis
    grip, cap_across = s["grip"] * s["length"], s["cut"] * s["length"]
    damping = np.clip(s["damping"], -grip, grip)  # spring and damping within the grip
    lo, hi = -grip - damping, grip - damping
    k = s["k"]
    stretch = np.clip(r_along, lo / k, hi / k)
    slid = anchor[:, 2] - (r_along - stretch)
    anchor[:, 2] = np.clip(slid, -TINE_LENGTH, 0.0)
    r_along = (tips - p) @ axis + anchor[:, 2]
    across_per_m = k * np.linalg.norm(r_across, axis=1) / s["length"]
    slipped = (slid > 0.0) & ((tips - p) @ axis < 0.0)
    force = k[:, None] * (r_along[:, None] * axis + r_across)
    places = tips + anchor @ s["R_tip"].T
    along = np.clip(force @ axis, lo, hi)
    across = force - (force @ axis)[:, None] * axis
    scale = np.minimum(1.0, cap_across / np.maximum(np.linalg.norm(across, axis=1), 1e-300))
    force = along[:, None] * axis + across * scale[:, None]
    node_force = np.zeros((N_NODES, 3))
    np.add.at(node_force, s["idx"], s["w"][:, :, None] * force[:, None, :])
    wrench = np.concatenate(
        [-force.sum(axis=0), -np.cross(places - s["fork_com"], force).sum(axis=0)]
    )
    return anchor, r_along, r_across, across_per_m, slipped, force, node_force, wrench


def _kernels(s):
    anchor = s["anchor"].copy()
    lo, hi = along_bounds(s["grip"] * s["length"], s["damping"])
    cap_across = s["cut"] * s["length"]
    common = (s["idx"], s["w"])
    r_along, r_across, across_per_m, slipped = trial_links(
        s["nodes"], *common, s["tips"], s["tine"], anchor, s["R_tip"], s["k"], lo, hi,
        s["length"], TINE_LENGTH,
    )  # fmt: skip
    force, node_force, wrench = link_forces(
        r_along, r_across, s["k"], *common, s["tips"], s["tine"], anchor, s["R_tip"],
        lo, hi, cap_across, s["fork_com"], N_NODES,
    )  # fmt: skip
    return anchor, r_along, r_across, across_per_m, slipped, force, node_force, wrench


def test_the_kernels_compute_the_laws(state):
    want, got = _numpy_laws(state), _kernels(state)
    names = "anchor r_along r_across across_per_m slipped force node_force wrench".split()
    for name, a, b in zip(names, want, got, strict=True):
        np.testing.assert_allclose(b, a, rtol=1e-10, atol=1e-13, err_msg=name)


def test_the_random_states_reach_every_law(state):
    """The states exercise what the kernels decide: some links slide along (their place
    moves), some are past the cut, some slipped, and some forces are clipped."""
    anchor, _, _, across_per_m, slipped, force, _, _ = _numpy_laws(state)
    moved = anchor[:, 2] != state["anchor"][:, 2]
    assert moved.any() and not moved.all()
    assert (across_per_m > state["cut"]).any() and (across_per_m <= state["cut"]).any()
    assert slipped.any() and not slipped.all()
    grip = state["grip"] * state["length"]
    lo, hi = along_bounds(grip, state["damping"])
    along = force @ state["R_tip"][:, 2]
    assert (np.isclose(along, lo) | np.isclose(along, hi)).any()
    # spring and damping together at the grip where the spring is clipped
    clipped = np.isclose(along, lo) | np.isclose(along, hi)
    total = along + np.clip(state["damping"], -grip, grip)
    assert np.allclose(np.abs(total[clipped]), grip[clipped])


def _contact_loop(probe, model, data) -> tuple[float, float]:
    """The fork body's downward contact force and the largest normal force on the slice,
    contact by contact with ``mj_contactForce`` (the probe's reading before it was
    vectorised)."""
    force, down, worst = np.zeros(6), 0.0, 0.0
    for i in range(data.ncon):
        c = data.contact[i]
        if probe.flex not in c.flex:
            continue
        mujoco.mj_contactForce(model, data, i, force)
        worst = max(worst, abs(force[0]))
        fork_geom = next((g for g in c.geom if g in probe._body_geoms), None)
        if fork_geom is not None:
            world = c.frame.reshape(3, 3).T @ force[:3]
            down += max(0.0, -(world if c.geom[0] == fork_geom else -world)[2])
    return down, worst


@pytest.mark.physics
def test_contact_forces_match_mujoco_per_contact():
    """The palm pressed flat into a slice on the board: board and palm contacts both."""
    from rotclone_sim.models.fork import T_MOUNT_TIP
    from rotclone_sim.models.tomato import get_preset
    from rotclone_sim.physics.rig import BOARD_TOP, build_rig_model
    from rotclone_sim.physics.slice_probe import SliceProbe
    from rotclone_sim.transforms import invert, make_transform, quat_wxyz

    model = build_rig_model(get_preset("firm"), 0.002, (5, 5, 1))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    probe = SliceProbe(model, data)
    flat = np.column_stack([(0, -1, 0), (0, 0, 1), (-1, 0, 0)]).astype(float)
    T = make_transform(flat, np.array([-0.030, 0.0, BOARD_TOP + 0.0085])) @ invert(T_MOUNT_TIP)
    mocap = model.body_mocapid[model.body("fork/").id]
    data.mocap_pos[mocap], data.mocap_quat[mocap] = T[:3, 3], quat_wxyz(T[:3, :3])
    readings = []
    for _ in range(100):
        mujoco.mj_step(model, data)
        readings.append((probe.contact_forces(data), _contact_loop(probe, model, data)))
    (down, worst), _ = readings[-1]
    assert down > 0.01 and worst > 0.0  # the palm presses on the slice
    for got, want in readings:
        assert got == pytest.approx(want, rel=1e-12, abs=1e-15)


def _node_with_links(count: int, total_k: float):
    """``count`` links of equal stiffness, ``total_k`` [N/m] together, all at node 0."""
    w = np.zeros((count, 8))
    w[:, 0] = 1.0
    return np.full(count, total_k / count), np.zeros((count, 8), int), w


def test_the_stiffness_on_each_node_is_the_sum_over_its_links_corners():
    rng = np.random.default_rng(3)
    k = rng.uniform(1.0, 5.0, N_LINKS)
    idx = rng.integers(0, N_NODES, (N_LINKS, 8))
    w = rng.dirichlet(np.ones(8), N_LINKS)
    want = np.zeros(N_NODES)
    for link in range(N_LINKS):
        for corner in range(8):
            want[idx[link, corner]] += w[link, corner] * k[link]
    np.testing.assert_allclose(node_stiffness(k, idx, w, N_NODES), want, rtol=1e-12)


@pytest.mark.parametrize("count", [1, 4, 24])
def test_a_node_is_damped_at_the_ratio_however_many_links_it_carries(count):
    mass, ratio = 3.5e-4, 1.0
    k, idx, w = _node_with_links(count, 100.0)
    rate = node_damping(node_stiffness(k, idx, w, 2), np.array([mass, np.inf]), ratio)
    assert rate[0] == pytest.approx(2 * ratio * np.sqrt(100.0 * mass), rel=1e-12)
    assert rate[1] == 0.0  # pinned


def test_a_nodes_damping_is_shared_among_its_links_by_stiffness():
    """The grip caps spring and damping together: each link's share of the damping along
    the tine is its nodes' damping split by the stiffness the link puts on each."""
    k = np.array([1.0, 3.0, 2.0])
    idx = np.zeros((3, 8), int)
    w = np.zeros((3, 8))
    w[:2, 0] = 1.0  # links 0 and 1 on node 0
    idx[2, :2], w[2, :2] = (0, 1), (0.5, 0.5)  # link 2 half on node 0, half on node 1
    along = np.array([0.6, 0.2])  # [N] on nodes 0 and 1
    got = damping_share(k, idx, w, node_stiffness(k, idx, w, 2), along)
    on_0 = 1.0 + 3.0 + 0.5 * 2.0  # stiffness on node 0
    want = [0.6 / on_0, 3 * 0.6 / on_0, 2 * (0.5 * 0.6 / on_0 + 0.5 * 0.2 / (0.5 * 2.0))]
    np.testing.assert_allclose(got, want, rtol=1e-12)
    assert got.sum() == pytest.approx(along.sum())


def test_spring_and_damping_together_stay_within_the_grip():
    grip = np.array([1.0, 1.0, 1.0, 1.0])
    damping = np.array([0.0, 0.4, -0.4, 1.5])  # the last beyond the grip on its own
    lo, hi = along_bounds(grip, damping)
    np.testing.assert_allclose(lo, [-1.0, -1.4, -0.6, -2.0])
    np.testing.assert_allclose(hi, [1.0, 0.6, 1.4, 0.0])
    # the spring may take the total to the grip either way, never past it
    np.testing.assert_allclose(lo + np.clip(damping, -grip, grip), -grip)
    np.testing.assert_allclose(hi + np.clip(damping, -grip, grip), grip)


def test_the_damping_along_a_tine_saturates_at_the_grip():
    """Viscous while the flesh creeps along the tine, the grip while it slides; across
    the tine the rate is what the along part leaves."""
    rate = np.array([2.0, 2.0, 2.0, 0.0])
    axis = np.array([0.0, 0.0, 1.0])
    relative = np.array([[0.0, 0.0, 0.1], [0.0, 0.0, -2.0], [3.0, 0.0, 0.0], [0.0, 0.0, 5.0]])
    node_grip = np.array([1.0, 1.0, 1.0, 1.0])
    got = saturated_rate(rate, relative, axis, node_grip)
    np.testing.assert_allclose(got, [2.0, 0.5, 2.0, 0.0])
    along = np.abs(got * (relative @ axis))
    assert np.all(along <= node_grip + 1e-12) and along[1] == pytest.approx(1.0)


def test_the_tines_velocity_at_a_node_is_its_links_mean_by_stiffness():
    k = np.array([1.0, 3.0])
    idx = np.zeros((2, 8), int)
    w = np.zeros((2, 8))
    w[:, 0] = 1.0
    v = np.array([[1.0, 0.0, 0.0], [0.0, 2.0, 0.0]])
    got = tine_velocity_at_nodes(k, idx, w, node_stiffness(k, idx, w, 2), v)
    np.testing.assert_allclose(got, [[0.25, 1.5, 0.0], [0.0, 0.0, 0.0]])


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_damping_kernel_is_the_numpy_laws_composed(seed):
    """``damping_forces`` against ``node_damping``, ``tine_velocity_at_nodes`` and
    ``saturated_rate`` in numpy, and its reaction on the fork against the sums, on random
    states with pinned nodes, nodes without links, and nodes on both sides of their grip
    (each case checked present)."""
    rng = np.random.default_rng(seed)
    k = rng.uniform(50, 150, N_LINKS)
    idx = rng.integers(0, N_NODES - 12, (N_LINKS, 8))  # the last 12 nodes without links
    w = rng.dirichlet(np.ones(8), N_LINKS)
    grip = rng.uniform(0.5, 4, N_LINKS) * 1e-3  # [N], 0.25 mm of channel at 2-16 N/m
    v_place = rng.normal(0, 0.02, (N_LINKS, 3))
    mass = rng.uniform(2e-4, 5e-4, N_NODES)
    mass[rng.choice(N_NODES - 12, 5, replace=False)] = np.inf
    node_vel = rng.normal(0, 0.02, (N_NODES, 3))
    axis = _rotation(rng)[:, 2]
    stiffness = node_stiffness(k, idx, w, N_NODES)
    node_pos, fork_com = rng.normal(0, 0.02, (N_NODES, 3)), rng.normal(0, 0.05, 3)
    rate, force, drive, reaction = damping_forces(
        k, idx, w, grip, v_place, stiffness, mass, 1.0, node_vel, axis, node_pos, fork_com
    )  # fmt: skip
    v_tine = tine_velocity_at_nodes(k, idx, w, stiffness, v_place)
    relative = v_tine - node_vel
    unsaturated = node_damping(stiffness, mass, 1.0)
    want = saturated_rate(unsaturated, relative, axis, node_stiffness(grip, idx, w, N_NODES))
    np.testing.assert_allclose(rate, want, rtol=1e-12, atol=0)
    np.testing.assert_allclose(force, want[:, None] * relative, rtol=1e-12, atol=1e-300)
    np.testing.assert_allclose(drive, want[:, None] * v_tine, rtol=1e-12, atol=1e-300)
    moment = np.cross(node_pos - fork_com, force).sum(axis=0)
    np.testing.assert_allclose(reaction, -np.concatenate([force.sum(axis=0), moment]), rtol=1e-10)
    linked = stiffness > 0
    saturated = linked & (want < unsaturated)
    assert (~linked).any() and (~np.isfinite(mass) & linked).any()
    assert saturated.any() and (linked & np.isfinite(mass) & ~saturated).any()


def _kicked_node(explicit: bool, rate_per_mass_step: float) -> float:
    """A slice node on the fork rig kicked at 10 mm/s with damping ``rate_per_mass_step``
    times m / h: as MuJoCo's dof damping (implicit under the discrete integrator) or as an
    explicit force written each step. Its speed after 5 steps [m/s]."""
    model = rig.build_rig_model(get_preset("firm"), 0.002, SLICE_CELLS)
    data = mujoco.MjData(model)
    data.mocap_pos[:] = (0.0, 0.0, 0.3)  # the fork away
    body = model.body("slice_0_2_1").id
    dof = model.body_dofadr[body] + 2
    c = rate_per_mass_step * model.body_mass[body] / model.opt.timestep
    for _ in range(300):
        mujoco.mj_step(model, data)
    if not explicit:
        model.dof_damping[dof] = c
    data.qvel[dof] = 0.01
    for _ in range(5):
        if explicit:
            data.qfrc_applied[dof] = -c * data.qvel[dof]
        mujoco.mj_step(model, data)
    return abs(float(data.qvel[dof]))


def test_dof_damping_is_implicit_where_an_explicit_damper_diverges():
    """The skewer's damping is safe at any rate: h c / m = 100 stops the kicked node in a
    step as dof damping; the same damper applied explicitly (negative control) blows up."""
    model = rig.build_rig_model(get_preset("firm"), 0.002, SLICE_CELLS)
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_DISCRETE
    assert _kicked_node(False, 100.0) < 1e-4
    assert _kicked_node(True, 100.0) > 1.0


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_compiled_bounds_are_the_damping_share_within_the_grip(seed):
    """``link_bounds`` against ``damping_share`` then ``along_bounds`` in numpy, with nodes
    without links and shares past the grip either way (each case checked present)."""
    rng = np.random.default_rng(seed)
    k = rng.uniform(50, 150, N_LINKS)
    idx = rng.integers(0, N_NODES - 12, (N_LINKS, 8))
    w = rng.dirichlet(np.ones(8), N_LINKS)
    stiffness = node_stiffness(k, idx, w, N_NODES)
    grip = rng.uniform(0.5, 4, N_LINKS) * 1e-3
    node_damping_force = rng.normal(0, 0.01, (N_NODES, 3))
    axis = _rotation(rng)[:, 2]
    share = damping_share(k, idx, w, stiffness, node_damping_force @ axis)
    want = along_bounds(grip, share)
    got = link_bounds(k, idx, w, stiffness, grip, node_damping_force, axis)
    for a, b in zip(got, want, strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-18)
    assert (share > grip).any() and (share < -grip).any() and (np.abs(share) < grip).any()


@pytest.mark.parametrize("dt", [0.0, 0.002])
def test_the_places_velocities_are_the_forks_rigid_motion(state, dt):
    """``place_velocities`` against ``TineMotion.velocity`` of the places written out,
    over a step that turns and moves the fork (and at rest: dt 0)."""
    rng = np.random.default_rng(5)
    motion = TineMotion(state["tips"][0], _rotation(rng), state["tips"][0] - 1e-4, dt)
    places = state["tips"][state["tine"]] + state["anchor"] @ state["R_tip"].T
    got = place_velocities(state["tips"], state["tine"], state["anchor"], state["R_tip"], *motion)
    np.testing.assert_allclose(got, motion.velocity(places), rtol=1e-12, atol=1e-12)
    assert (np.abs(got).max() > 1.0) == (dt > 0)


def test_one_step_of_the_links_is_its_parts_composed(state):
    """``link_step`` against ``link_forces``, ``place_velocities`` and ``damping_forces``
    called one by one: the sums it returns and what it hands on to each part."""
    rng = np.random.default_rng(6)
    s, anchor = state, state["anchor"].copy()
    length = s["length"]
    lo, hi = along_bounds(s["grip"] * length, s["damping"])
    r_along, r_across, _, _ = trial_links(
        s["nodes"], s["idx"], s["w"], s["tips"], s["tine"], anchor, s["R_tip"], s["k"], lo, hi,
        length, TINE_LENGTH,
    )  # fmt: skip
    stiffness = node_stiffness(s["k"], s["idx"], s["w"], N_NODES)
    mass = rng.uniform(2e-4, 5e-4, N_NODES)
    node_vel = rng.normal(0, 0.02, (N_NODES, 3))
    motion = TineMotion(s["tips"][1], _rotation(rng), s["tips"][1] + 2e-5, 0.002)
    links = (s["k"], s["idx"], s["w"], s["tips"], s["tine"], anchor, s["R_tip"], lo, hi)
    cap, grip = s["cut"] * length, s["grip"] * length
    force, node_force, applied, fork, rate, damping = link_step(
        r_along, r_across, *links, cap, s["fork_com"], grip, stiffness, mass, 1.0, node_vel,
        s["nodes"], *motion,
    )  # fmt: skip
    want_force, springs, wrench = link_forces(
        r_along, r_across, *links, cap, s["fork_com"], N_NODES
    )  # fmt: skip
    v_place = place_velocities(s["tips"], s["tine"], anchor, s["R_tip"], *motion)
    want_rate, want_damping, drive, reaction = damping_forces(
        s["k"], s["idx"], s["w"], grip, v_place, stiffness, mass, 1.0, node_vel,
        s["R_tip"][:, 2], s["nodes"], s["fork_com"],
    )  # fmt: skip
    np.testing.assert_array_equal(force, want_force)
    np.testing.assert_array_equal(node_force, springs + want_damping)
    np.testing.assert_array_equal(applied, springs + drive)
    np.testing.assert_array_equal(fork, wrench + reaction)
    np.testing.assert_array_equal(rate, want_rate)
    np.testing.assert_array_equal(damping, want_damping)
    assert np.abs(drive).max() > 0 and np.abs(reaction).max() > 0
