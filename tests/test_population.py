"""The slice population: seeded draws inside the stated ranges."""

from __future__ import annotations

import numpy as np
import pytest

from rotclone_sim.errors import ConfigError
from rotclone_sim.models.tomato import PRESETS
from rotclone_sim.physics import population as pop


def test_same_seed_same_draws():
    assert pop.draw("firm", 7) == pop.draw("firm", 7)
    assert pop.draw("firm", 7) != pop.draw("firm", 8)


def test_draws_inside_their_ranges():
    c = pop.POPULATION
    for name in ("firm", "ripe"):
        lo_mod, hi_mod = pop.MODULUS_RANGES[name]
        for seed in range(200):
            d = pop.draw(name, seed).preset
            assert c.thickness_m[0] <= d.thickness <= c.thickness_m[1]
            assert c.diameter_m[0] <= d.diameter <= c.diameter_m[1]
            assert c.toughness_n_per_m[0] <= d.toughness <= c.toughness_n_per_m[1]
            assert lo_mod <= d.tissue_modulus <= hi_mod
            lo, hi = pop.mass_band(d.thickness)
            area = (d.diameter / pop.REFERENCE_DIAMETER) ** 2
            assert lo * area <= d.mass <= hi * area
            assert (d.young, d.steel_friction) == (PRESETS[name].young, 0.18)


def test_mass_band_follows_the_facts_and_holds_the_nominal_slice():
    assert pop.mass_band(0.0064) == pytest.approx((0.020, 0.025))
    assert pop.mass_band(0.012) == pytest.approx((0.027, 0.035))
    lo, hi = pop.mass_band(0.008)
    assert lo < PRESETS["firm"].mass < hi


def test_firm_and_ripe_draws_are_paired():
    firm, ripe = pop.draw("firm", 3), pop.draw("ripe", 3)
    assert firm.offset_m == ripe.offset_m
    assert (firm.preset.mass, firm.preset.thickness) == (ripe.preset.mass, ripe.preset.thickness)


def test_position_error_scales_with_sigma():
    offsets = np.array([pop.position_offset(s, 0.003) for s in range(2000)])
    assert offsets.std(axis=0) == pytest.approx([0.003, 0.003], rel=0.1)
    assert pop.position_offset(5, 0.0) == (0.0, 0.0)
    assert np.allclose(pop.position_offset(5, 0.006), 2 * np.array(pop.position_offset(5, 0.003)))


def test_bad_seed_and_ranges_are_refused():
    with pytest.raises(ConfigError, match="seed"):
        pop.draw("firm", -1)
    with pytest.raises(ConfigError, match="thickness_m"):
        pop.PopulationConfig(thickness_m=(0.012, 0.006))
