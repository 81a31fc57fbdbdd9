"""The static model of a fork pickup: which tines bear what, where the slice's weight acts,
and so at which depth and mass the laws (``physics.tissue``) hold or release the slice.

Written out in docs/physics.md ("The static model"). Each of the four tines holds the flesh
of its channel, ``L`` long (the pierce depth); the tines share a load in proportion to
their channel lengths (equal links per metre, the slice's weight over the row's centre),
and a row gives way when the load beats the row's total capacity (links that yield or cut
hand their load to the others). With ``f_l`` the grip and ``G_c`` the cut law per metre,
``n = 4``, ``m`` the slice's mass and ``a_z`` the lift's peak upward acceleration:

- **vertical lift** (tines vertical): the slice hangs along the tines, so its weight and
  inertia pull along them: it holds while ``n f_l L >= m (g + a_z)``; the shallowest depth
  that holds is ``d_vert = m (g + a_z) / (n f_l)``.
- **tilt, then lift** (tines turned flat about their tips, the tips rising as they come
  flat, a slow peel, the lift): the channels turn with the tines and the slice comes to
  hang below them; its weight and inertia now load the channels across, so the hold needs
  ``d_hang = m (g + a_z) / (n G_c)``. As the tilt begins, the flap of the slice beyond the
  tine row (the share ``phi`` of it, its centroid ``c`` past the row) turns up with the
  channels; its moment ``phi m g c`` is carried by the channels as a couple (the plastic
  couple of a channel, ``G_c L^2 / 4``) and by the slice's crease to the board, in shares
  the statics do not fix. With the channels carrying all of it the tilt needs
  ``d_flap = sqrt(phi m g c / G_c)``; so the shallowest tilt that holds lies between
  ``d_hang`` and ``max(d_hang, d_flap)``: the lower end for a crease that carries the
  moment, the upper for one that carries none.
- **mass**: a tilted hold with channels ``L`` long gives way above
  ``m* = n G_c L / (g + a_z)`` (the slice raised once it hangs).

Lengths in metres, masses in kilograms.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rotclone_sim.constants import TINE_OFFSETS
from rotclone_sim.models.tomato import TomatoPreset
from rotclone_sim.physics.tissue import STANDARD_GRAVITY, cut_per_length, friction_per_length

N_TINES = len(TINE_OFFSETS)


def flap(pierce_x: float, radius: float) -> tuple[float, float]:
    """The flap of a disc beyond the chord at ``pierce_x`` on its near side: its share of
    the disc's area and its centroid's distance past the chord [m].

    Args:
        pierce_x: the tine row's offset from the centre, towards the near rim negative [m].
        radius: the disc's radius [m].
    """
    alpha = math.acos(min(max(-pierce_x / radius, -1.0), 1.0))  # half the segment's angle
    area = 2 * alpha - math.sin(2 * alpha)  # times R^2 / 2
    if area <= 0.0:
        return 0.0, 0.0
    centroid = 4 * radius * math.sin(alpha) ** 3 / (3 * area)  # from the disc's centre
    return area / (2 * math.pi), centroid + pierce_x


def lift_acceleration(t: np.ndarray, tip_z: np.ndarray) -> float:
    """Peak upward acceleration of a tip path [m/s^2] (second differences of its height).

    Args:
        t: (T,) times [s]; tip_z: (T,) tip heights [m].
    """
    return float(max(0.0, np.gradient(np.gradient(tip_z, t), t).max()))


@dataclass(frozen=True)
class Predictions:
    """What the static model predicts for a slice and a take's lift.

    Attributes:
        grip_n_per_m, cut_n_per_m: the laws per metre of channel [N/m].
        lift_accel: the lift's peak upward acceleration [m/s^2].
        flap_share, flap_arm_m: the flap beyond the tine row: its share of the slice and its
            centroid's distance past the row [m].
        d_vert_m: channel length per tine at which a vertical lift holds [m].
        d_hang_m: what the flat hang needs [m]: the shallowest tilt that can hold.
        d_flap_m: what the channels need to turn the flap up alone [m].
    """

    grip_n_per_m: float
    cut_n_per_m: float
    lift_accel: float
    flap_share: float
    flap_arm_m: float
    d_vert_m: float
    d_hang_m: float
    d_flap_m: float

    @property
    def d_tilt_range_m(self) -> tuple[float, float]:
        """(low, high) [m]: the shallowest tilt that holds lies in between."""
        return self.d_hang_m, max(self.d_hang_m, self.d_flap_m)

    def failing_mass(self, depth: float) -> float:
        """m* [kg]: the slice mass above which a tilted hold on channels ``depth`` [m]
        long gives way (the cut law, with the lift's inertia)."""
        return N_TINES * self.cut_n_per_m * depth / (STANDARD_GRAVITY + self.lift_accel)


def predict(preset: TomatoPreset, lift_accel: float, pierce_x: float) -> Predictions:
    """The static model's predictions for a slice (its mass, size and flesh), a lift and
    where the tine row pierces it (``pierce_x`` from the centre towards the near rim)."""
    grip = friction_per_length(preset.tissue_modulus, preset.steel_friction)
    cut = cut_per_length(preset.toughness)
    loaded = preset.mass * (STANDARD_GRAVITY + lift_accel)
    share, arm = flap(pierce_x, preset.diameter / 2)
    return Predictions(
        grip_n_per_m=grip,
        cut_n_per_m=cut,
        lift_accel=lift_accel,
        flap_share=share,
        flap_arm_m=arm,
        d_vert_m=loaded / (N_TINES * grip),
        d_hang_m=loaded / (N_TINES * cut),
        d_flap_m=math.sqrt(share * preset.mass * STANDARD_GRAVITY * arm / cut),
    )
