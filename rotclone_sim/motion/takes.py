"""The shape of the scripted fork takes, shared by the shipped demonstrations and the
skewering strategies: their figures in the slice frame (origin at the slice centre,
mid-thickness) and the minimum-jerk time law between keyframes."""

from __future__ import annotations

import numpy as np

from rotclone_sim.constants import SLICE_THICKNESS

DEMO_RATE_HZ = 50.0
"""Sample rate of the scripted recordings [Hz]."""
START_X = -0.020
"""Tip x in the slice frame throughout [m] (the tines end up centred under the slice)."""
START_HEIGHT = 0.10
"""Tip start height above the slice centre [m]."""
APPROACH_HEIGHT = 0.020
"""Tip height at the end of the approach [m]."""
PIERCE_HEIGHT = -SLICE_THICKNESS / 2 + 0.0025
"""Tip height at the end of the pierce: 2.5 mm above the board [m]."""
LIFT_HEIGHT = 0.15
"""Lift at the end [m]."""
TILT_RISE = 0.010
"""How far the tips rise as the tines come flat in the tilt take [m]. The tips move along
the tines' normal (``tilt_offset``), from ``TILT_RISE_FROM_DEG`` on, their travel growing
with the square of the angle beyond it, so that at the end of the tilt the palm (1.5 mm half
thick, at the tines' roots, over the slice) passes above the slice's top for pierces up to
7 mm; while the tines are steeper a rise would pull them out of their channels."""
PEEL_S = 2.0
"""Duration of the slow peel [s] (``PEEL_HEIGHT``)."""
TILT_RISE_FROM_DEG = 60.0
"""Tilt angle at which the tips begin to rise [deg]."""
PEEL_HEIGHT = 0.060
"""The first, slow part of the lift in both takes [m]: the slice peels off the board and
comes to hang from the tines without swinging (a 15 cm lift in 1.5 s swung it and slid
shallow channels off the tips, measured). 6 cm: the slice, pierced 13 mm from its rim,
hangs up to 53 mm below the tines, so it is clear of the board before the faster lift."""
R_TINES_DOWN = np.array([[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]).T
"""Start tip orientation (columns x, y, z): tines straight down, face normal -X."""


def tilt_offset(phi: np.ndarray) -> np.ndarray:
    """Offset of the tips from the tilt's pivot at tilt angle ``phi`` [rad], (...,) -> (..., 3)
    in the slice frame [m].

    The tips travel along the tines' normal n = (-cos phi, 0, sin phi) (in the plane of the
    tilt, up as the tines come flat), so that they never move along the tines: a rise
    straight up would draw the tines back out of their channels by ``TILT_RISE`` times the
    mean cosine (1.7 mm). The travel r grows as u^2, u = (phi - a) / (pi/2 - a) clipped to
    [0, 1], a = ``TILT_RISE_FROM_DEG``; integrated in closed form, with r scaled so that the
    tips rise ``TILT_RISE`` at phi = pi/2 (where they end 1.76 mm along -x).
    """
    a = np.radians(TILT_RISE_FROM_DEG)
    span = np.pi / 2 - a
    u = np.clip((np.asarray(phi, dtype=float) - a) / span, 0.0, 1.0)
    angle = a + span * u
    scale = TILT_RISE / (1.0 - np.sin(a))
    x = -scale * (u * span * np.sin(angle) + np.cos(angle) - np.cos(a))
    z = scale * (np.sin(angle) - np.sin(a) - u * span * np.cos(angle))
    return np.stack([x, np.zeros_like(x), z], axis=-1)


def min_jerk(s: np.ndarray) -> np.ndarray:
    """Minimum-jerk (quintic) time law 10 s^3 - 15 s^4 + 6 s^5 on s in [0, 1]."""
    return s**3 * (10.0 - 15.0 * s + 6.0 * s**2)
