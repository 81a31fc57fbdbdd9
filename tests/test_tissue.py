"""The tissue laws and the geometry behind them, against hand calculations."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotclone_sim.constants import SLICE_THICKNESS
from rotclone_sim.physics import tissue
from rotclone_sim.transforms import rot_x, rot_y, rot_z

R_SLICE, H = 0.033, 0.004  # slab radius and half thickness [m]


def test_calibration_holds_the_weight_at_full_depth():
    """The fitted grip: four tines through 8 mm at 0.4 MPa hold exactly 25 g."""
    f_l = tissue.friction_per_length(tissue.NOMINAL_MODULUS, tissue.CALIBRATION_FRICTION)
    assert 4 * f_l * SLICE_THICKNESS == pytest.approx(0.025 * 9.81)
    assert 0.005 < tissue.GRIP_STRAIN < 0.02  # a grip pressure of about 1 % of E


def test_friction_per_length_scales_with_modulus_and_friction():
    base = tissue.friction_per_length(0.4e6, 0.18)
    assert tissue.friction_per_length(0.8e6, 0.18) == pytest.approx(2 * base)
    assert tissue.friction_per_length(0.4e6, 0.36) == pytest.approx(2 * base)


def test_vertical_tine_depth():
    roots = np.array([[0, 0, 0.05], [0.0, 0.0, 0.05], [0.0, 0.0, 0.05]])
    tips = np.array([[0, 0, -0.0015], [0.0, 0.0, 0.0035], [0.0, 0.0, 0.01]])
    np.testing.assert_allclose(
        tissue.embedded_lengths(roots, tips, R_SLICE, H), [0.0055, 0.0005, 0.0]
    )


def test_tilted_tine_crosses_the_slab_at_1_over_cos():
    """A tine 30 deg from the slab's normal, right through it: 8 mm / cos 30 deg."""
    axis = rot_y(math.radians(30)) @ np.array([0.0, 0.0, -1.0])
    roots, tips = -0.02 * axis[None], 0.02 * axis[None]
    length = tissue.embedded_lengths(roots, tips, R_SLICE, H)
    assert length[0] == pytest.approx(2 * H / math.cos(math.radians(30)))


def test_a_tilted_slice_is_measured_in_its_own_frame():
    """The slice tilted 25 deg about x: a vertical tine 5.5 mm below its top face along the
    slice normal is inside by the frame's measure, not by world z."""
    R = rot_x(math.radians(25))
    rest = np.random.default_rng(1).uniform(-0.03, 0.03, (72, 3)) * [1, 1, 0.1]
    rest -= rest.mean(axis=0)
    origin = np.array([0.2, -0.1, 0.05])
    R_fit, t_fit = tissue.fit_rigid(rest, rest @ R.T + origin)
    np.testing.assert_allclose(R_fit, R, atol=1e-12)
    np.testing.assert_allclose(t_fit, origin, atol=1e-12)
    normal = R[:, 2]
    tip = origin + (H - 0.0055) * normal
    root = tip + 0.045 * normal
    frame = lambda p: (p - t_fit) @ R_fit  # noqa: E731
    inside = tissue.embedded_lengths(frame(root)[None], frame(tip)[None], R_SLICE, H)
    assert inside[0] == pytest.approx(0.0055)
    # what a test of the tip's depth along world z would see: 5.5 mm / cos 25 deg
    world_depth = ((origin + H * normal - tip) @ normal) / normal[2]
    assert world_depth == pytest.approx(0.0055 / math.cos(math.radians(25)))
    assert abs(world_depth - inside[0]) > 0.0005


def test_chord_through_the_rim():
    """A horizontal tine 20 mm from the axis: inside over the chord 2 sqrt(R^2 - d^2)."""
    roots, tips = np.array([[-0.05, 0.02, 0.0]]), np.array([[0.05, 0.02, 0.0]])
    chord = 2 * math.sqrt(R_SLICE**2 - 0.02**2)
    assert tissue.embedded_lengths(roots, tips, R_SLICE, H)[0] == pytest.approx(chord)


def test_boxes_and_their_union():
    roots, tips = np.array([[-0.05, 0.0, 0.0]] * 2), np.array([[0.05, 0.0, 0.0]] * 2)
    centres = np.array([[-0.01, 0.0, 0.0], [0.005, 0.0, 0.0]])
    axes = np.stack([rot_z(0.0), rot_z(0.0)])
    lo, hi = tissue.segment_box_intervals(roots, tips, centres, axes, np.array([0.01, 0.01, 0.01]))
    np.testing.assert_allclose(lo, [0.3, 0.45])  # boxes [-0.02, 0] and [-0.005, 0.015]
    np.testing.assert_allclose(hi, [0.5, 0.65])
    assert tissue.union_length(lo, hi) == pytest.approx(0.35)  # [-0.02, 0.015] of 0.1 m
    assert tissue.union_length(np.array([0.5]), np.array([0.4])) == 0.0


def test_rigid_fit_of_a_fixed_rest_is_fit_rigid():
    rng = np.random.default_rng(3)
    rest = rng.normal(size=(72, 3)) * 0.02
    fit = tissue.RigidFit(rest)
    for _ in range(5):
        now = rest @ tissue.fit_rigid(rest, rng.normal(size=(72, 3)))[0].T + rng.normal(size=3)
        now += rng.normal(size=now.shape) * 1e-4
        R1, t1 = fit(now)
        R2, t2 = tissue.fit_rigid(rest, now)
        assert np.array_equal(R1, R2) and np.array_equal(t1, t2)
