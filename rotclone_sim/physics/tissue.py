"""How the flesh holds a tine: grip friction along it and fracture across it, both per metre
of the tine's channel (the flesh it moved into along its axis).

The laws follow needle-insertion models (Okamura, Simone & O'Leary 2004: friction along the
shaft grows with the inserted length) and fracture mechanics (a tine driven sideways through
flesh opens a crack along its embedded length ``L``; the energy per unit advance is
``G_c L``, so the force it takes is ``G_c L``):

- along a tine: ``hold = f_l * L`` with ``f_l = mu * perimeter * p_grip`` [N/m], where the
  grip pressure ``p_grip = GRIP_STRAIN * E`` of the flesh pressed open by the tine;
- across a tine: ``cut = G_c * L``.

``GRIP_STRAIN`` is the one fitted constant (docs/physics.md): the seed paper's observation
that tines held vertical release the slice is taken at its limit, for the nominal flesh
modulus ``NOMINAL_MODULUS``: four tines through the whole 8 mm of a 25 g slice hold exactly
its weight. That control is its fitting point, not a prediction; every other outcome is.

Lengths in metres, forces in newtons.
"""

from __future__ import annotations

import math

from rotclone_sim.constants import SLICE_THICKNESS, TINE_OFFSETS, TINE_RADIUS

STANDARD_GRAVITY = 9.81
"""[m/s^2]."""
NOMINAL_MODULUS = 0.4e6
"""Flesh Young's modulus of the calibration [Pa]: the model value of Mu, Xue & Jia 2019."""
CALIBRATION_MASS = 0.025
"""Slice mass of the calibration [kg] (the benchmark's 25 g slice)."""
CALIBRATION_FRICTION = 0.18
"""Steel-flesh friction of the calibration (knife-tomato, Mu, Xue & Jia 2019)."""
TINE_PERIMETER = 2 * math.pi * TINE_RADIUS
"""Perimeter of a tine's cross-section [m]: the fork model's tines are 3 mm round."""
GRIP_STRAIN = (CALIBRATION_MASS * STANDARD_GRAVITY) / (
    len(TINE_OFFSETS) * SLICE_THICKNESS * CALIBRATION_FRICTION * TINE_PERIMETER * NOMINAL_MODULUS
)
"""Grip pressure over flesh modulus (about 0.011), fitted: at ``NOMINAL_MODULUS`` the four
tines through the whole ``SLICE_THICKNESS`` hold exactly the weight of ``CALIBRATION_MASS``
(the paper: vertical tines release the slice; any shallower pierce holds less)."""


def friction_per_length(modulus: float, friction: float) -> float:
    """Axial hold of one tine per metre of channel [N/m]: ``mu * perimeter * GRIP_STRAIN * E``.

    Args:
        modulus: flesh Young's modulus [Pa].
        friction: steel-flesh friction coefficient.
    """
    return friction * TINE_PERIMETER * GRIP_STRAIN * modulus


def cut_per_length(toughness: float) -> float:
    """Across hold of one tine per metre of channel [N/m]: the fracture toughness ``G_c``
    (a crack of the channel's length opened per unit advance).

    Args:
        toughness: the flesh's fracture toughness [N/m] (J/m^2).
    """
    return float(toughness)
