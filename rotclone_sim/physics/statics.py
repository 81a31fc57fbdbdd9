"""The static model of a fork pickup: which tines bear what, where the slice's weight acts,
and so at which depth and mass the laws (``physics.tissue``) hold or release the slice.

Written out in docs/physics.md ("The static model"). The four tines share every load in
proportion to their channel lengths (equal links per metre, the load over the row's
centre); a row fails when the demand beats the row's total capacity (links that yield or cut
hand their load to the others). With ``L`` the channel length of each tine (the pierce
depth), ``f_l`` the grip and ``G_c`` the cut law per metre, ``n = 4``:

- **vertical lift** (tines vertical): the weight and the lift's inertia pull along the
  tines: it holds while ``n f_l L >= m (g + a_z)``, so ``d_vert = m (g + a_z) / (n f_l)``.
- **tilt** (tines turned flat about their tips on the board): the flap (the part of the
  slice beyond the tine row, towards the near rim) turns up with the channels while the rest
  stays on the board. At the start the tines are vertical, so the flap's weight pulls along
  them: ``n f_l L >= m_flap g``. Flat and lifted, the slice hangs from the channels: its
  weight and inertia load them across: ``n G_c L >= m (g + a_z)``. So
  ``d_tilt = max(m_flap g / (n f_l), m (g + a_z) / (n G_c))``.
- **mass**: at a depth ``L`` the tilted pickup fails above
  ``m* = min(n f_l L / (phi_flap g), n G_c L / (g + a_z))`` (``phi_flap`` the flap's share
  of the slice).

Lengths in metres, masses in kilograms.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from rotclone_sim.constants import TINE_OFFSETS
from rotclone_sim.models.tomato import TomatoPreset
from rotclone_sim.physics.tissue import STANDARD_GRAVITY, cut_per_length, friction_per_length

N_TINES = len(TINE_OFFSETS)


def flap_fraction(pierce_x: float, radius: float) -> float:
    """Share of a disc's area beyond the chord at ``pierce_x`` on its near side.

    Args:
        pierce_x: the tine row's offset from the slice centre, towards the near rim
            negative [m] (the shipped take: -0.020).
        radius: the slice radius [m].

    Returns:
        The circular segment ``x < pierce_x`` over the disc's area (0 at the rim, 1/2 at
        the centre).
    """
    c = min(max(-pierce_x / radius, -1.0), 1.0)  # the chord's distance from the centre / R
    segment = math.acos(c) - c * math.sqrt(1.0 - c * c)
    return segment / math.pi


def min_jerk_peak_accel(height: float, duration: float) -> float:
    """Peak acceleration of a minimum-jerk move of ``height`` in ``duration`` [m/s^2]:
    ``10 sqrt(3) / 3 * h / T^2``."""
    return 10.0 * math.sqrt(3.0) / 3.0 * height / duration**2


@dataclass(frozen=True)
class Take:
    """The figures of a take the static model reads.

    Attributes:
        pierce_x: the tine row's offset from the slice centre towards the near rim [m].
        lift_accel: peak upward acceleration of the lift [m/s^2].
    """

    pierce_x: float
    lift_accel: float


@dataclass(frozen=True)
class Predictions:
    """What the static model predicts for a slice and a take.

    Attributes:
        grip_n_per_m, cut_n_per_m: the laws per metre of channel [N/m].
        flap_share: the flap's share of the slice's weight.
        d_vert_m: channel length per tine at which a vertical lift holds [m].
        d_tilt_flap_m, d_tilt_hang_m: what the tilt's flap and the flat hang each need [m].
        d_tilt_m: the larger: the shallowest tilt that holds [m].
    """

    grip_n_per_m: float
    cut_n_per_m: float
    flap_share: float
    d_vert_m: float
    d_tilt_flap_m: float
    d_tilt_hang_m: float

    @property
    def d_tilt_m(self) -> float:
        return max(self.d_tilt_flap_m, self.d_tilt_hang_m)

    def failing_mass(self, depth: float, lift_accel: float) -> float:
        """m* [kg]: the slice mass above which a tilted pickup with channels ``depth`` [m]
        long fails (the flap slides off the vertical tines, or the hang cuts the flesh)."""
        slide = N_TINES * self.grip_n_per_m * depth / (self.flap_share * STANDARD_GRAVITY)
        cut = N_TINES * self.cut_n_per_m * depth / (STANDARD_GRAVITY + lift_accel)
        return min(slide, cut)


def predict(preset: TomatoPreset, take: Take) -> Predictions:
    """The static model's predictions for a slice (its mass, size and flesh) and a take."""
    grip = friction_per_length(preset.tissue_modulus, preset.steel_friction)
    cut = cut_per_length(preset.toughness)
    share = flap_fraction(take.pierce_x, preset.diameter / 2)
    loaded = preset.mass * (STANDARD_GRAVITY + take.lift_accel)
    return Predictions(
        grip_n_per_m=grip,
        cut_n_per_m=cut,
        flap_share=share,
        d_vert_m=loaded / (N_TINES * grip),
        d_tilt_flap_m=share * preset.mass * STANDARD_GRAVITY / (N_TINES * grip),
        d_tilt_hang_m=loaded / (N_TINES * cut),
    )
