"""The tissue laws against hand calculations."""

from __future__ import annotations

import math

import pytest

from rotclone_sim.constants import SLICE_THICKNESS, TINE_RADIUS
from rotclone_sim.physics import tissue


def test_calibration_holds_the_weight_at_full_depth():
    """The fitted grip: four tines through 8 mm at 0.4 MPa hold exactly 25 g."""
    f_l = tissue.friction_per_length(tissue.NOMINAL_MODULUS, tissue.CALIBRATION_FRICTION)
    assert 4 * f_l * SLICE_THICKNESS == pytest.approx(0.025 * 9.81)
    assert 0.005 < tissue.GRIP_STRAIN < 0.02  # a grip pressure of about 1 % of E


def test_grip_is_friction_times_perimeter_times_pressure():
    """f_l = mu * (2 pi r) * GRIP_STRAIN * E, by hand, and linear in E and mu."""
    by_hand = 0.18 * 2 * math.pi * TINE_RADIUS * tissue.GRIP_STRAIN * 0.5e6
    assert tissue.friction_per_length(0.5e6, 0.18) == pytest.approx(by_hand)
    base = tissue.friction_per_length(0.4e6, 0.18)
    assert tissue.friction_per_length(0.8e6, 0.18) == pytest.approx(2 * base)
    assert tissue.friction_per_length(0.4e6, 0.36) == pytest.approx(2 * base)


def test_cut_law_is_the_toughness_per_metre():
    assert tissue.cut_per_length(130.0) == 130.0
    # across is the stronger law: 13x the firm grip, 45x the ripe one
    assert tissue.cut_per_length(130.0) > 10 * tissue.friction_per_length(0.5e6, 0.18)
