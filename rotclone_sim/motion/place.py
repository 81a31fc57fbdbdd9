"""The place phase of a pick-and-place take: after the lift the fork carries the slice to a
target, turns the prongs vertical above it (tips down) so that the slice slides off, holds,
and draws back up (the paper's deposit: vertical prongs release the slice).

The tip path is written in the take's slice frame (``motion.takes``), the target at
``offset`` (dx, dy) from the slice centre, at the same height (the plate's top is level with
the board's, ``models.plate``). From the take's last pose, each segment on its own
minimum-jerk time law:

- **carry** (``carry_s``): the tip moves straight to ``lead_m`` short of the target along the
  flat tines, the tines as they were (flat, the slice hanging below them from its channels);
- **lower** (``lower_s``): down to ``height_m`` above the target's centre height;
- **turn** (``turn_s``): the tines turn by ``turn_deg`` about the horizontal through the tip
  that is square to them, back the way the tilt came (at 90 deg the tips point down), the
  tip still;
- **hold** (``hold_s``): still; the slice slides off the tips and lands;
- **retreat** (``retreat_s``): the tip draws back ``retreat_m`` straight up.

What the fork rig shows (``physics.rig_place``): the links do not turn the hanging slice
with the tines (the channels carry little of its moment about the tine row; its face turns
13 deg while the tines turn 56 deg, docs/physics.md), so it keeps hanging while the tines
turn inside it, and the weight's share along the tines grows as
``sin(beta)`` with the turn ``beta``; it comes unstuck once that share beats the grip (firm:
at 59 deg, ripe at 15 deg for a 5.5 mm channel), slides off the tips (by 66 and 21 deg:
``physics.place.sliding_release_turn_deg``), falls over them and lands face up beyond them.
Hence the tips stop short of the target and stay high enough for the hanging slice.

"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rotclone_sim.errors import ConfigError
from rotclone_sim.motion.takes import DEMO_RATE_HZ, min_jerk

PLACE_PHASES = ("carry", "turn", "release")
"""The place phase's parts as phases of a take: carry (the carry and the lowering), turn,
release (the hold and the retreat)."""
PLACE_HEIGHT = 0.064
"""The tips above the target's centre height while they turn and hold [m]. The slice hangs
below the flat tines as far as its far rim, 53 mm from a tine row 13 mm from its near rim
(measured on the fork rig while carried: the lowest vertex 53-54 mm below the tips, firm and
ripe), so its lowest rim passes about 10 mm above the target's centre height, 14 mm above
the plate's top for an 8 mm slice."""
PLACE_LEAD = 0.031
"""How far short of the target the tips stop, along the flat tines' direction [m]: a slice
released by the turn slides off the tips and falls over them, its centre landing 31.6 mm
(firm) and 31.1 mm (ripe) beyond them; the lead is their mean (measured on the fork rig,
physics model 6 with its saturated implicit link damping, with a 36 mm lead;
``tests/test_place.py``; model 5's: 29-30 mm)."""


@dataclass(frozen=True)
class PlaceMotion:
    """The place phase's figures (module docstring).

    Attributes:
        turn_deg: how far the tines turn from flat [deg] (90: tips straight down).
        height_m: the tips above the target's centre height while they turn [m].
        lead_m: how far short of the target the tips stop along the flat tines [m].
        carry_s, lower_s, turn_s, hold_s, retreat_s: the segments' durations [s].
        retreat_m: how far the tip draws back up [m].
    """

    turn_deg: float = 90.0
    height_m: float = PLACE_HEIGHT
    lead_m: float = PLACE_LEAD
    carry_s: float = 3.0
    lower_s: float = 1.0
    turn_s: float = 3.0
    hold_s: float = 1.5
    retreat_s: float = 1.0
    retreat_m: float = 0.05

    def __post_init__(self) -> None:
        if not (math.isfinite(self.turn_deg) and 0.0 <= self.turn_deg <= 90.0):
            raise ConfigError(f"turn_deg: {self.turn_deg!r}; give an angle in 0..90 [deg]")
        for name in ("carry_s", "lower_s", "turn_s", "hold_s", "retreat_s"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ConfigError(f"{name}: {value!r}; give a duration > 0 [s]")
        for name in ("height_m", "lead_m", "retreat_m"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ConfigError(f"{name}: {value!r}; give a distance >= 0 [m]")

    @property
    def ends_s(self) -> np.ndarray:
        """(5,) when carry, lower, turn, hold and retreat end, after the take's end [s]."""
        return np.cumsum(
            [self.carry_s, self.lower_s, self.turn_s, self.hold_s, self.retreat_s], dtype=float
        )

    @property
    def phase_ends_s(self) -> tuple[float, float, float]:
        """When the phases ``PLACE_PHASES`` end, after the take's end [s]."""
        ends = self.ends_s
        return float(ends[1]), float(ends[2]), float(ends[4])


def place_path(
    T_end: np.ndarray, offset: tuple[float, float], motion: PlaceMotion = PlaceMotion()
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The place phase after a take ending at the tip pose ``T_end`` (4, 4), slice frame.

    Args:
        T_end: the take's last tip pose (tines flat, the slice hanging below them).
        offset: the target's centre from the slice's centre (dx, dy) [m].
        motion: the place phase's figures.

    Returns:
        t (K,) [s] after the take's end (``DEMO_RATE_HZ``, the first sample one period
        after it), tip poses T_slice_tip (K, 4, 4) and the carry's progress (K,) in [0, 1].
    """
    ends = motion.ends_s
    t = np.arange(1, int(round(ends[-1] * DEMO_RATE_HZ)) + 1) / DEMO_RATE_HZ
    starts = np.concatenate([[0.0], ends[:-1]])

    def progress(k: int) -> np.ndarray:
        return min_jerk(np.clip((t - starts[k]) / (ends[k] - starts[k]), 0.0, 1.0))

    carry, lower, turn, _, retreat = (progress(k) for k in range(5))
    T_end = np.asarray(T_end, float)
    p_end = T_end[:3, 3]
    along = T_end[:2, 2] / max(float(np.linalg.norm(T_end[:2, 2])), 1e-12)  # the tines, flat
    stop = np.asarray(offset, float) - motion.lead_m * along  # the tips over the plate
    beta = np.radians(motion.turn_deg) * turn
    z = p_end[2] + lower * (motion.height_m - p_end[2]) + retreat * motion.retreat_m
    poses = np.tile(np.eye(4), (len(t), 1, 1))
    poses[:, :2, 3] = p_end[:2] + carry[:, None] * (stop - p_end[:2])
    poses[:, 2, 3] = z
    axis = np.array([-along[1], along[0], 0.0])  # tines x down: they turn towards down
    poses[:, :3, :3] = _about(axis, beta) @ T_end[:3, :3]
    return t, poses, carry


def _about(axis: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """(K, 3, 3) rotations by ``angles`` (K,) [rad] about the unit ``axis`` (3,) (Rodrigues)."""
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    s, c = np.sin(angles)[:, None, None], np.cos(angles)[:, None, None]
    return np.eye(3) + s * K + (1 - c) * (K @ K)
