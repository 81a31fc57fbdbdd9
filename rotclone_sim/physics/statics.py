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
  hang below them; its weight and inertia now load the channels across:
  ``d_tilt = m (g + a_z) / (n G_c)``.
- **mass**: a tilted hold with channels ``L`` long gives way above
  ``m* = n G_c L / (g + a_z)``.

What it leaves out, measured on the rig (docs/physics.md): the flap of the slice beyond
the tine row turns up with the channels at the start of the tilt while the tines are still
steep; if its weight hung on them it would pull along them and need ``phi m g / (n f_l)``
(2.9 mm for the ripe slice), but the slice's crease carries it to the board (the ripe slice
holds at 0.75 mm).

Lengths in metres, masses in kilograms.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotclone_sim.constants import TINE_OFFSETS
from rotclone_sim.models.tomato import TomatoPreset
from rotclone_sim.physics.tissue import STANDARD_GRAVITY, cut_per_length, friction_per_length

N_TINES = len(TINE_OFFSETS)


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
        d_vert_m: channel length per tine at which a vertical lift holds [m].
        d_tilt_m: channel length per tine at which a tilt, then a lift, holds [m].
    """

    grip_n_per_m: float
    cut_n_per_m: float
    lift_accel: float
    d_vert_m: float
    d_tilt_m: float

    def failing_mass(self, depth: float) -> float:
        """m* [kg]: the slice mass above which a tilted hold on channels ``depth`` [m]
        long gives way (the cut law, with the lift's inertia)."""
        return N_TINES * self.cut_n_per_m * depth / (STANDARD_GRAVITY + self.lift_accel)


def predict(preset: TomatoPreset, lift_accel: float) -> Predictions:
    """The static model's predictions for a slice (its mass and flesh) and a lift."""
    grip = friction_per_length(preset.tissue_modulus, preset.steel_friction)
    cut = cut_per_length(preset.toughness)
    loaded = preset.mass * (STANDARD_GRAVITY + lift_accel)
    return Predictions(
        grip_n_per_m=grip,
        cut_n_per_m=cut,
        lift_accel=lift_accel,
        d_vert_m=loaded / (N_TINES * grip),
        d_tilt_m=loaded / (N_TINES * cut),
    )
