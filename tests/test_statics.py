"""The static model against hand calculations (docs/physics.md, "The static model")."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from rotclone_sim.models.tomato import get_preset
from rotclone_sim.physics import statics, tissue
from rotclone_sim.physics.rig import take_lift_acceleration

G = tissue.STANDARD_GRAVITY


@pytest.mark.parametrize("name", ["firm", "ripe"])
def test_thresholds_by_hand(name):
    p = get_preset(name)
    f_l = 0.18 * 2 * math.pi * 0.0015 * tissue.GRIP_STRAIN * p.tissue_modulus
    got = statics.predict(p, 0.3, -0.020)
    assert got.d_vert_m == pytest.approx(p.mass * (G + 0.3) / (4 * f_l))
    assert got.d_hang_m == pytest.approx(p.mass * (G + 0.3) / (4 * 130.0))
    assert got.failing_mass(got.d_hang_m) == pytest.approx(p.mass)  # m* inverts d_hang
    share, arm = got.flap_share, got.flap_arm_m
    assert got.d_flap_m == pytest.approx(math.sqrt(share * p.mass * G * arm / 130.0))
    assert got.d_tilt_range_m == (got.d_hang_m, max(got.d_hang_m, got.d_flap_m))


def test_the_flap_by_numerical_integration():
    """The disc's segment beyond the chord 20 mm from the centre: its area share and its
    centroid's distance past the chord, against a fine grid over the disc."""
    r, chord = 0.033, -0.020
    x, y = np.meshgrid(*(np.linspace(-r, r, 2001),) * 2, indexing="ij")
    disc = x**2 + y**2 <= r**2
    flap = disc & (x < chord)
    share, arm = statics.flap(chord, r)
    assert share == pytest.approx(flap.sum() / disc.sum(), rel=2e-3)
    assert arm == pytest.approx(chord - x[flap].mean(), rel=2e-3)
    assert statics.flap(0.0, r) == pytest.approx((0.5, 4 * r / (3 * math.pi)))


def test_thresholds_follow_the_constants():
    """No depth is fixed: toughness x2 halves d_hang, cuts d_flap by sqrt(2) and leaves
    d_vert; mass x1.5 scales d_hang and d_vert by 1.5, d_flap by its root; a stiffer flesh
    lowers d_vert only."""
    p = get_preset("firm")
    base = statics.predict(p, 0.0, -0.020)
    tough = statics.predict(dataclasses.replace(p, toughness=2 * p.toughness), 0.0, -0.020)
    heavy = statics.predict(dataclasses.replace(p, mass=1.5 * p.mass), 0.0, -0.020)
    assert tough.d_hang_m == pytest.approx(base.d_hang_m / 2) and tough.d_vert_m == base.d_vert_m
    assert tough.d_flap_m == pytest.approx(base.d_flap_m / math.sqrt(2))
    assert heavy.d_hang_m == pytest.approx(1.5 * base.d_hang_m)
    assert heavy.d_flap_m == pytest.approx(math.sqrt(1.5) * base.d_flap_m)
    assert heavy.d_vert_m == pytest.approx(1.5 * base.d_vert_m)
    ripe = statics.predict(get_preset("ripe"), 0.0, -0.020)
    assert ripe.d_vert_m == pytest.approx(base.d_vert_m * 0.5 / 0.15)
    assert ripe.d_hang_m == pytest.approx(base.d_hang_m)


def test_lift_acceleration_of_a_minimum_jerk_move():
    """The peak of 10 sqrt(3)/3 h / T^2, against the sampled profile."""
    t = np.linspace(0.0, 1.5, 3001)
    s = t / 1.5
    z = 0.15 * s**3 * (10 - 15 * s + 6 * s**2)
    expected = 10 * math.sqrt(3) / 3 * 0.15 / 1.5**2
    assert statics.lift_acceleration(t, z) == pytest.approx(expected, rel=1e-3)


def test_the_takes_lift_accelerations_are_their_keyframes():
    """Both takes peel 6 cm in 2 s, then lift 9 cm in 1.5 s: the peak is the lift's
    (recorded at 50 Hz: within 2 %)."""
    a = 10 * math.sqrt(3) / 3 / 1.5**2
    assert take_lift_acceleration("vertical") == pytest.approx(0.09 * a, rel=0.02)
    assert take_lift_acceleration("tilt") == pytest.approx(0.09 * a, rel=0.02)
