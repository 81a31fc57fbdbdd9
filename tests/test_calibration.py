"""The flex slice pressed on the board: the modulus it stands for, against elasticity."""

from __future__ import annotations

import dataclasses

import pytest

from rotclone_sim.models.tomato import get_preset
from rotclone_sim.physics.calibration import compress


@pytest.mark.parametrize("name", ["firm", "ripe"])
def test_the_flex_compresses_as_a_slab_of_its_young(name):
    preset = get_preset(name)
    c = compress(preset)
    # a slab free to bulge gives E A / t exactly; the grid's discretisation and the
    # mass-shared load leave a few per cent (measured 0.99-1.00); confinement would raise it
    # towards the fully confined factor (2.14 at nu 0.4)
    assert c.modulus_pa == pytest.approx(preset.young, rel=0.05)
    assert c.modulus_pa < c.confined_factor * preset.young
    # negative control: a measurement dominated by contacts or by the grid's loose corner
    # nodes would not follow the material; a quarter of the modulus must read a quarter
    soft = compress(dataclasses.replace(preset, young=preset.young / 4))
    assert soft.modulus_pa == pytest.approx(c.modulus_pa / 4, rel=0.03)
    assert soft.compression_m == pytest.approx(4 * c.compression_m, rel=0.05)
