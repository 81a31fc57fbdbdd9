"""The strategies of the fork-skewering study behind SPANet as fork-tip trajectories in the
slice frame (the tip frame: z along the tines toward the tips, y the face normal; the tip
ends 2.5 mm above the board and ``START_X`` = 20 mm off the slice centre, as in the shipped
takes): VS, TV, TA and the seed paper's pierce-tilt-lift (``studies.strategies``).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from rotclone_sim.constants import DEFAULT_DEMO
from rotclone_sim.errors import ConfigError
from rotclone_sim.motion.takes import (
    APPROACH_HEIGHT,
    DEMO_RATE_HZ,
    LIFT_HEIGHT,
    PIERCE_HEIGHT,
    R_TINES_DOWN,
    START_HEIGHT,
    START_X,
    min_jerk,
)
from rotclone_sim.transforms import make_transform, rot_y

TILT_DEG = 45.0
"""Tilt of the TV and TA forks from vertical [deg] (the study: about 45 deg)."""
ENTRY_M = APPROACH_HEIGHT - PIERCE_HEIGHT
"""Length of the pierce stroke [m]: the vertical take's, 22 mm (TA: along the tines)."""


def keyframe_trajectory(
    durations: list[float], positions: list[tuple[float, float]], tilts_deg: list[float]
) -> tuple[np.ndarray, np.ndarray]:
    """Tip poses through keyframes, minimum-jerk between them, at ``DEMO_RATE_HZ``.

    Args:
        durations: (K-1,) segment durations [s].
        positions: (K,) tip (x, z) in the slice frame [m] (y = 0).
        tilts_deg: (K,) tilt from vertical about the slice frame's y axis [deg]
            (orientation ``rot_y(tilt) @ R_TINES_DOWN``).

    Returns:
        t (T,) [s] and T_slice_tip (T, 4, 4).
    """
    times = np.concatenate([[0.0], np.cumsum(durations)])
    xz = np.asarray(positions, float)
    phi = np.radians(np.asarray(tilts_deg, float))
    t = np.arange(round(times[-1] * DEMO_RATE_HZ) + 1) / DEMO_RATE_HZ
    seg = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2)
    s = min_jerk(np.clip((t - times[seg]) / (times[seg + 1] - times[seg]), 0.0, 1.0))
    p_xz = xz[seg] + s[:, None] * (xz[seg + 1] - xz[seg])
    angle = phi[seg] + s * (phi[seg + 1] - phi[seg])
    p = np.stack([p_xz[:, 0], np.zeros_like(t), p_xz[:, 1]], axis=-1)
    return t, make_transform(rot_y(angle) @ R_TINES_DOWN, p)


def _tines_direction(tilt_deg: float) -> np.ndarray:
    """(x, z) of the tines' direction (toward the tips) at a tilt, slice frame."""
    d = rot_y(math.radians(tilt_deg)) @ R_TINES_DOWN[:, 2]
    return np.array([d[0], d[2]])


def vertical_skewer() -> tuple[np.ndarray, np.ndarray]:
    """VS: tines vertical; hold, approach, pierce (along the tines), hold, lift, hold."""
    end = (START_X, PIERCE_HEIGHT)
    return keyframe_trajectory(
        [0.5, 1.2, 1.0, 0.5, 1.5, 0.5],
        [(START_X, START_HEIGHT), (START_X, START_HEIGHT), (START_X, APPROACH_HEIGHT), end,
         end, (START_X, PIERCE_HEIGHT + LIFT_HEIGHT), (START_X, PIERCE_HEIGHT + LIFT_HEIGHT)],
        [0.0] * 7,
    )  # fmt: skip


def tilted(entry: str, tilt_deg: float = TILT_DEG) -> tuple[np.ndarray, np.ndarray]:
    """TV (``entry='vertical'``) or TA (``entry='axial'``): tilted ``tilt_deg`` from the
    start, approach to ``ENTRY_M`` before the end pose (straight above it, or back along
    the tines), pierce, hold, lift straight up, hold."""
    end = np.array([START_X, PIERCE_HEIGHT])
    if entry == "vertical":
        start_pierce = end + np.array([0.0, ENTRY_M])
    elif entry == "axial":
        start_pierce = end - ENTRY_M * _tines_direction(tilt_deg)
    else:
        raise ConfigError(f"entry: {entry!r}; use 'vertical' or 'axial'")
    top = (float(start_pierce[0]), START_HEIGHT)
    up = (START_X, PIERCE_HEIGHT + LIFT_HEIGHT)
    return keyframe_trajectory(
        [0.5, 1.2, 1.0, 0.5, 1.5, 0.5],
        [top, top, tuple(start_pierce), tuple(end), tuple(end), up, up],
        [tilt_deg] * 7,
    )


def _shipped_demo() -> tuple[np.ndarray, np.ndarray]:
    from rotclone_sim.motion.trajectory import TaskTrajectory

    trajectory = TaskTrajectory.from_file(DEFAULT_DEMO)
    return trajectory.t, trajectory.T_slice_tip


@dataclass(frozen=True)
class Strategy:
    """A named approach: a description and its tip trajectory (t, T_slice_tip)."""

    name: str
    description: str
    trajectory: Callable[[], tuple[np.ndarray, np.ndarray]]


STRATEGIES: dict[str, Strategy] = {
    s.name: s
    for s in (
        Strategy("VS", "vertical skewer: tines vertical, pierce along them, lift", vertical_skewer),
        Strategy(
            "TV",
            f"tilted-vertical: tines {TILT_DEG:g} deg from vertical, moved straight down, lift",
            functools.partial(tilted, "vertical"),
        ),
        Strategy(
            "TA",
            f"tilted-angled: tines {TILT_DEG:g} deg from vertical, moved along them, lift",
            functools.partial(tilted, "axial"),
        ),
        Strategy(
            "PTL",
            "the seed paper's pierce-tilt-lift (the shipped demonstration)",
            _shipped_demo,
        ),
    )
}
"""The strategies, in table order."""


def get_strategy(name: str) -> Strategy:
    try:
        return STRATEGIES[name]
    except KeyError:
        raise ConfigError(f"strategy: unknown {name!r}; use one of {list(STRATEGIES)}") from None
