"""The compiled link kernels (``physics.skewer_links``) against the laws written out in
numpy (the arithmetic ``Skewer`` ran before it was compiled), on random link states; and
the probe's vectorised contact reading against MuJoCo's ``mj_contactForce`` per contact."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from rotclone_sim.constants import TINE_LENGTH
from rotclone_sim.physics import skewer
from rotclone_sim.physics.skewer import TineMotion
from rotclone_sim.physics.skewer_links import (
    link_damping,
    link_forces,
    step_growth,
    trial_links,
)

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
        "v_nodes": rng.normal(0, 0.05, (N_NODES, 3)),
        "idx": idx,
        "w": w,
        "tips": tips,
        "tine": tine,
        "anchor": (flesh - tips[tine]) @ R_tip + rng.normal(0, 3e-5, (N_LINKS, 3)),
        "R_tip": R_tip,
        "k": rng.uniform(50, 150, N_LINKS),
        "rate": rng.uniform(0.0, 0.1, N_LINKS),  # N s/m
        "length": np.full(N_LINKS, 0.00025),
        "motion": TineMotion(rng.normal(0, 0.02, 3), _rotation(rng), rng.normal(0, 0.02, 3), 2e-3),
        "grip": rng.uniform(5, 15),  # N/m
        "cut": rng.uniform(5, 20),  # N/m
        "fork_com": rng.normal(0, 0.05, 3),
    }


def _numpy_laws(s):
    """The laws as numpy array expressions: trial springs, slide, slip and cut measures,
    then spring + damping forces clipped to the caps, node forces and the fork's wrench."""
    axis = s["R_tip"][:, 2]
    anchor = s["anchor"].copy()
    p = np.einsum("nk,nkj->nj", s["w"], s["nodes"][s["idx"]])
    tips = s["tips"][s["tine"]]
    r = tips + anchor @ s["R_tip"].T - p
    r_along = r @ axis
    r_across = r - r_along[:, None] * axis
    cap_along, cap_across = s["grip"] * s["length"], s["cut"] * s["length"]
    k = s["k"]
    stretch = np.clip(r_along, -cap_along / k, cap_along / k)
    slid = anchor[:, 2] - (r_along - stretch)
    anchor[:, 2] = np.clip(slid, -TINE_LENGTH, 0.0)
    r_along = (tips - p) @ axis + anchor[:, 2]
    across_per_m = k * np.linalg.norm(r_across, axis=1) / s["length"]
    slipped = (slid > 0.0) & ((tips - p) @ axis < 0.0)
    force = k[:, None] * (r_along[:, None] * axis + r_across)
    places = tips + anchor @ s["R_tip"].T
    v_flesh = np.einsum("nk,nkj->nj", s["w"], s["v_nodes"][s["idx"]])
    force += s["rate"][:, None] * (s["motion"].velocity(places) - v_flesh)
    along = np.clip(force @ axis, -cap_along, cap_along)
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
    cap_along, cap_across = s["grip"] * s["length"], s["cut"] * s["length"]
    common = (s["idx"], s["w"])
    r_along, r_across, across_per_m, slipped = trial_links(
        s["nodes"], *common, s["tips"], s["tine"], anchor, s["R_tip"], s["k"], cap_along,
        s["length"], TINE_LENGTH,
    )  # fmt: skip
    force, node_force, wrench = link_forces(
        r_along, r_across, s["k"], s["rate"], *common, s["v_nodes"], s["tips"], s["tine"],
        anchor, s["R_tip"], *s["motion"], cap_along, cap_across, s["fork_com"],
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
    along = np.abs(force @ state["R_tip"][:, 2])
    assert np.isclose(along, state["grip"] * state["length"]).any()


def test_a_fork_at_rest_gives_no_tine_velocity(state):
    """dt 0 (no step yet): the damping sees the flesh moving against still tines."""
    state["motion"] = TineMotion(np.zeros(3), np.eye(3), np.ones(3), 0.0)
    np.testing.assert_allclose(_kernels(state)[5], _numpy_laws(state)[5], rtol=1e-10, atol=1e-13)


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
        readings.append((probe.contact_forces(model, data), _contact_loop(probe, model, data)))
    (down, worst), _ = readings[-1]
    assert down > 0.01 and worst > 0.0  # the palm presses on the slice
    for got, want in readings:
        assert got == pytest.approx(want, rel=1e-12, abs=1e-15)


def _node_with_links(count: int, total_k: float):
    """``count`` links of equal stiffness, ``total_k`` [N/m] together, all at node 0."""
    w = np.zeros((count, 8))
    w[:, 0] = 1.0
    return np.full(count, total_k / count), np.zeros((count, 8), int), w


@pytest.mark.parametrize("count", [1, 4, 24])
def test_the_links_on_a_node_damp_it_at_the_ratio_however_many(count):
    mass, h, ratio = 3.5e-4, 2e-3, 0.3
    total_k = mass / h**2  # the links' stability limit on the node
    k, idx, w = _node_with_links(count, total_k)
    rate = link_damping(k, idx, w, np.array([mass, np.inf]), ratio)
    assert rate.sum() == pytest.approx(2 * ratio * np.sqrt(total_k * mass), rel=1e-12)
    # per stiffness alike; one link at a node is damped as a link alone at its critical rate
    np.testing.assert_allclose(rate / k, rate[0] / k[0], rtol=1e-12)


def _ringing(rate_sum: float, total_k: float, mass: float, h: float) -> float:
    """Growth of a node's displacement over 200 steps: springs and dampers on it applied
    explicitly, a step late (as the skewer's forces: written after a step, applied in the
    next), the node moved by semi-implicit Euler."""
    x, v = 1e-5, 0.0
    for _ in range(200):
        a = (-total_k * x - rate_sum * v) / mass
        v += h * a
        x += h * v
    return abs(x) / 1e-5


def test_damping_sized_per_node_is_stable_where_per_link_damping_rings():
    """Negative control: each of 24 links damped at 0.3 of its own critical rate (the rule
    before) sums to sqrt(24) times that of their total, and the node rings."""
    mass, h, ratio, count = 3.5e-4, 2e-3, 0.3, 24
    total_k = mass / h**2
    k, idx, w = _node_with_links(count, total_k)
    per_node = link_damping(k, idx, w, np.array([mass, np.inf]), ratio).sum()
    per_link = (2 * ratio * np.sqrt(k * mass)).sum()
    assert per_link == pytest.approx(np.sqrt(count) * per_node)
    assert _ringing(per_node, total_k, mass, h) < 1e-3
    assert _ringing(per_link, total_k, mass, h) > 1e3


@pytest.mark.parametrize(
    "stiffness, largest",
    [(0.0625, 3.93), (0.25, 1.87), (0.49, 1.25), (0.5, 1.24), (1.0, 0.75), (1.96, 0.36)],
)
def test_the_stability_table_beside_the_constants(stiffness, largest):
    """skewer.STABLE_STIFFNESS's table: stable just below the largest ratio, ringing just
    above it; and the step map agrees with the stepped node of ``_ringing``."""
    assert step_growth(stiffness, largest - 0.01) < 1.0 < step_growth(stiffness, largest + 0.01)
    mass, h = 3.5e-4, 2e-3
    total_k = stiffness * mass / h**2
    for ratio in (largest - 0.05, largest + 0.05):
        rate = 2 * ratio * np.sqrt(total_k * mass)
        assert (_ringing(rate, total_k, mass, h) > 1.0) == (step_growth(stiffness, ratio) > 1.0)


def test_the_models_links_are_deadbeat_at_the_limit_and_stable_below_it():
    """LINK_DAMPING_RATIO is the explicit step's critical damping at STABLE_STIFFNESS."""
    assert step_growth(skewer.STABLE_STIFFNESS, skewer.LINK_DAMPING_RATIO) < 1e-6
    for stiffness in (0.1, 0.25, 0.5, 0.75):
        assert step_growth(stiffness, skewer.LINK_DAMPING_RATIO) <= 0.83
    # negative control: the continuous critical damping (1.0) at the limit rings
    assert step_growth(skewer.STABLE_STIFFNESS, 1.0) > 1.0
