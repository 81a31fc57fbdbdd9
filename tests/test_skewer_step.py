"""``skewer_step.hold_step``, the skewer's step in one call, against its parts called one by
one (``trial_step``, ``link_step``, ``place_velocities``), where the laws drop links and
where they drop none."""

from __future__ import annotations

import numpy as np
import pytest

from rotclone_sim.constants import TINE_LENGTH, TINE_OFFSETS
from rotclone_sim.physics.skewer_links import (
    link_step,
    node_stiffness,
    place_velocities,
    trial_step,
)
from rotclone_sim.physics.skewer_step import HoldStep, TineMotion, hold_step

N_NODES, N_LINKS = 72, 57


def _state(seed: int, cut: float):
    """Random links on the 4 tines of a tip frame ``0.1 m`` ahead of their flesh (so none
    slides off a tip) and the fork's last step: the arguments of ``hold_step``."""
    rng = np.random.default_rng(seed)
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    R_tip = q * np.sign(np.diag(r))
    w = rng.uniform(0, 1, (N_LINKS, 8))
    w /= w.sum(axis=1, keepdims=True)
    nodes = rng.normal(0, 0.02, (N_NODES, 3))
    idx = rng.integers(0, N_NODES, (N_LINKS, 8))
    tine = rng.integers(0, 4, N_LINKS)
    flesh = np.einsum("nk,nkj->nj", w, nodes[idx])
    tip = flesh.mean(axis=0) + 0.1 * R_tip[:, 2]
    tine_x = np.array(TINE_OFFSETS, float)
    tips = tip + tine_x[:, None] * R_tip[:, 0]
    anchor = (flesh - tips[tine]) @ R_tip + rng.normal(0, 3e-5, (N_LINKS, 3))
    k = rng.uniform(50, 150, N_LINKS)
    turn = np.linalg.qr(np.eye(3) + np.cross(np.eye(3), rng.normal(0, 0.003, 3)))[0]
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    return dict(
        tip=tip, R_tip=R_tip, tine_x=tine_x, nodes=nodes, idx=idx, w=w, tine=tine,
        anchor=anchor, k=k, stiffness=node_stiffness(k, idx, w, N_NODES),
        grip_per_length=rng.uniform(5, 15), cut_per_length=cut,
        length=np.full(N_LINKS, 0.00025), tine_length=TINE_LENGTH,
        node_damping_force=rng.normal(0, 1e-3, (N_NODES, 3)),
        fork_com=rng.normal(0, 0.05, 3), node_mass=rng.uniform(2e-4, 5e-4, N_NODES),
        ratio=1.0, grid_vel=rng.normal(0, 0.02, (N_NODES, 3)),
        R_grid=q * np.sign(np.diag(r)),
        tip_before=tip - rng.choice([-1.0, 1.0]) * 2e-5 * R_tip[:, 2],
        R_before=turn @ R_tip, dt=0.002, tip_now=np.zeros(3), R_now=np.zeros((3, 3)),
        drive_speed=2e-3,
    )  # fmt: skip


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("cut", [1e9, 2.0])
def test_the_step_in_one_call_is_its_parts_composed(seed, cut):
    s = _state(seed, cut)
    mine = s["anchor"].copy()
    got = HoldStep(*hold_step(*(mine if k == "anchor" else v for k, v in s.items())))
    anchor = s["anchor"].copy()
    tips = s["tip"] + s["tine_x"][:, None] * s["R_tip"][:, 0]
    grip = s["grip_per_length"] * s["length"]
    links = (s["nodes"], s["idx"], s["w"], tips, s["tine"], anchor, s["R_tip"], s["k"])
    lo, hi, r_along, r_across, per_m, slipped, torn, dropped = trial_step(
        *links, s["stiffness"], grip, s["node_damping_force"], s["length"], TINE_LENGTH, cut
    )  # fmt: skip
    np.testing.assert_array_equal(got.tips, tips)
    np.testing.assert_array_equal(mine, anchor)  # the same slides, written in place
    assert got.dropped == dropped and not slipped.any()  # the flesh lies behind the tips
    trial = (lo, hi, r_along, r_across, per_m, slipped, torn)
    for name, want in zip(HoldStep._fields[3:10], trial, strict=True):
        np.testing.assert_array_equal(getattr(got, name), want)
    R_step = s["R_tip"] @ s["R_before"].T
    np.testing.assert_allclose(got.R_step, R_step, rtol=0, atol=1e-15)
    motion = TineMotion(s["tip"], got.R_step, s["tip_before"], s["dt"])
    if dropped:  # the caller drops the links and calls link_step: nothing computed here
        assert cut == 2.0 and len(got.force) == 0 and len(got.rate) == 0
    else:
        assert cut == 1e9
        want = link_step(
            r_along, r_across, s["k"], s["idx"], s["w"], tips, s["tine"], anchor, s["R_tip"],
            lo, hi, cut * s["length"], s["fork_com"], grip, s["stiffness"], s["node_mass"],
            1.0, s["grid_vel"] @ s["R_grid"].T, s["nodes"], *motion,
        )  # fmt: skip
        for name, value in zip(HoldStep._fields[10:16], want, strict=True):
            np.testing.assert_allclose(getattr(got, name), value, rtol=1e-12, atol=1e-15)
            assert np.abs(value).max() > 0
    v_tips = place_velocities(tips, np.arange(4), np.zeros((4, 3)), s["R_tip"], *motion)
    driven = v_tips @ s["R_tip"][:, 2] > s["drive_speed"]
    np.testing.assert_array_equal(got.driven, driven)
    assert np.abs(v_tips @ s["R_tip"][:, 2]).min() > 2 * s["drive_speed"]  # not at the edge
    np.testing.assert_array_equal(s["tip_now"], s["tip"])  # this frame, for the next step
    np.testing.assert_array_equal(s["R_now"], s["R_tip"])


def test_a_first_step_is_at_rest():
    """dt 0 (no frame before): no turn, no tip driven, the damping against tines at rest."""
    s = _state(0, 1e9)
    s["dt"] = 0.0
    got = HoldStep(*hold_step(*s.values()))
    np.testing.assert_array_equal(got.R_step, np.eye(3))
    assert not got.driven.any()
