"""The success-rate regression set: Wilson intervals, the verdict rule, a CI subset."""

from __future__ import annotations

import math

import pytest

from rotclone_sim.errors import ConfigError
from rotclone_sim.physics import regression as regress


def test_wilson_interval_against_the_closed_form_by_hand():
    # 8 of 10, z = 1.96: centre (0.8 + 0.19208) / 1.38416, half 1.96 sqrt(0.016 + 0.009604)
    # / 1.38416 (Wilson 1927).
    low, high = regress.wilson_interval(8, 10)
    centre = (0.8 + regress.Z_95**2 / 20) / (1 + regress.Z_95**2 / 10)
    half = (
        regress.Z_95
        * math.sqrt(0.8 * 0.2 / 10 + regress.Z_95**2 / 400)
        / (1 + regress.Z_95**2 / 10)
    )
    assert (low, high) == pytest.approx((centre - half, centre + half))
    assert (low, high) == pytest.approx((0.4902, 0.9433), abs=1e-4)
    assert regress.wilson_interval(40, 40)[1] == 1.0
    assert regress.wilson_interval(0, 40)[0] == 0.0


def test_verdict_flags_a_real_drop_only():
    rows = [regress.RegressionRow(i, 0, 0, "firm", i < 30, 0, None, None) for i in range(40)]
    rows += [regress.RegressionRow(i, 0, 0, "ripe", i < 38, 0, None, None) for i in range(40)]
    firm, ripe = regress.rates(rows, {"firm": 0.95, "ripe": 0.95})
    assert firm.regressed  # 30/40: upper bound 0.86 < 0.95
    assert not ripe.regressed  # 38/40: upper bound 0.99 >= 0.95


def test_the_set_is_fixed_and_spread():
    assert len(regress.LOCATIONS) == 40 and len(set(regress.LOCATIONS)) == 40
    radii = {round(math.hypot(x, y), 6) for x, y in regress.LOCATIONS}
    assert radii == set(regress.RADII)
    assert regress.subset_indices(3) == [0, 20, 39]
    with pytest.raises(ConfigError):
        regress.subset_indices(0)


def test_ci_subset_holds_the_baseline():
    """A few locations of the set, both presets, against the committed baseline."""
    rows = regress.run_set(regress.subset_indices(3), workers=1)
    again = regress.run_case((rows[0].index, rows[0].tomato))
    assert again == rows[0]  # re-running gives the same numbers
    for rate in regress.rates(rows, regress.load_baseline()):
        assert not rate.regressed, rate.line()
