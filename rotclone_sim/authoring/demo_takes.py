"""The scripted demonstration takes: fork-tip motions in the slice frame, recorded as Niryo
One joint angles by its numerical IK (what ``rotclone record-demos`` writes).

The fork-tip motion is scripted in the slice frame (origin at the slice centre,
mid-thickness; axes parallel to the Niryo base frame) and turned into joint angles by the
Niryo IK (``rotclone_sim.kinematics.niryo_one``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rotclone_sim.constants import (
    DEFAULT_SLICE_XY,
    SHIPPED_DEMOS,
    SLICE_CENTER_Z,
)
from rotclone_sim.errors import ConfigError
from rotclone_sim.kinematics import niryo_one as niryo_kinematics
from rotclone_sim.models.robots import NIRYO_ONE
from rotclone_sim.motion.demonstration import Demonstration
from rotclone_sim.motion.phases import Phases
from rotclone_sim.motion.place import PlaceMotion, place_path
from rotclone_sim.motion.takes import (
    APPROACH_HEIGHT,
    DEMO_RATE_HZ,
    LIFT_HEIGHT,
    PEEL_HEIGHT,
    PEEL_S,
    PIERCE_HEIGHT,
    R_TINES_DOWN,
    START_HEIGHT,
    START_X,
    min_jerk,
    tilt_offset,
)
from rotclone_sim.planning.tube import TubeSettings
from rotclone_sim.transforms import make_transform, rot_y

DEFAULT_SLICE_CENTER = np.array([*DEFAULT_SLICE_XY["niryo_one"], SLICE_CENTER_Z])
"""Slice centre of the shipped recordings, Niryo base frame [m].

Chosen by a grid search (x, y in -0.35..0.35 in 25 mm steps, then 10 mm steps near the
best; every IK branch of the first pose tracked through both takes; score = the smaller
of the joint speed margin and the joint limit margin). Only slices to the arm's +y side
(x in -0.225..0.05, y in 0.05..0.35) can be picked with the tines ending along -X at all,
and the joint speed falls with the distance while joint_5 nears its lower limit. Here the
tilt take peaks at 0.93 of joint_4's speed limit (in mid-tilt; every other joint <= 0.67),
joint_5 stays 0.077 rad above its lower limit, and the vertical take stays below 0.26 of
every speed limit. Start pose: base turned to +y, elbow up, wrist bent down (``DEMO_Q_SEED``).
A 2.5 s tilt instead of 2.0 s would scale the speed peak to 0.74.
"""
DEMO_Q_SEED = np.array([1.9, -0.7, 0.37, -0.5, -1.45, 0.44])
"""IK seed of the first pose at ``DEFAULT_SLICE_CENTER`` (elbow up, wrist bent down) [rad]."""


KINDS = ("tilt", "vertical", "place")
"""Scripted takes: the paper's pierce-tilt-lift, a pierce-lift with tines vertical, and the
pierce-tilt-lift followed by the place phase (``motion.place``: carry to a plate, turn the
prongs vertical, hold, retreat)."""
DEMO_PLACE_OFFSET = (-0.16, -0.16)
"""The place take's target from its slice centre (dx, dy) [m]: 22.6 cm, so that a 20 cm
plate stands clear of the 20 cm board. Searched on a ring of 20-25 cm (every 15 deg): the
carry in +-x or +-y, and towards the base's side, drives joint_5 past its lower limit; here
the place phase peaks at 0.77 of joint_4's speed limit (3 s carry, 3 s turn; a 2 s turn
passed it)."""
_DESCRIPTIONS = {
    "tilt": "Scripted Niryo One fork pickup: approach, pierce, tilt the tines flat "
    "(+90 deg about world Y through the tip, the tips rising 10 mm along the tines' normal "
    "at the end), peel 6 cm slowly, lift to 0.15 m.",
    "vertical": "Scripted Niryo One fork pickup: approach, pierce, peel 6 cm slowly and "
    "lift to 0.15 m with the tines vertical.",
    "place": "Scripted Niryo One fork pick-and-place: the tilt take, then carry the slice "
    "23 cm to a plate, turn the tines vertical (tips down) 64 mm above it, hold while the "
    "slice slides off, draw back 5 cm.",
}


def _keyframes(kind: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Segment ends of a take: times [s], tip heights [m], tilt angles [rad], each (K,)
    (the place take's pick: the tilt take's)."""
    kind = _keyframes_kind(kind)
    top, near, low, lift = START_HEIGHT, APPROACH_HEIGHT, PIERCE_HEIGHT, LIFT_HEIGHT
    flat = np.pi / 2
    if kind == "tilt":
        # hold, approach, pierce, tilt (rising at its end: tilt_offset), pause, peel, lift, hold
        durations = [0.5, 1.2, 1.0, 2.0, 0.5, PEEL_S, 1.5, 0.5]
        peel = low + PEEL_HEIGHT
        heights = [top, top, near, low, low, low, peel, low + lift, low + lift]
        angles = [0.0, 0.0, 0.0, 0.0, flat, flat, flat, flat, flat]
    elif kind == "vertical":
        # hold, approach, pierce, hold, peel, lift, hold (the tilt take's lift)
        durations = [0.5, 1.2, 1.0, 0.5, PEEL_S, 1.5, 0.5]
        heights = [top, top, near, low, low, low + PEEL_HEIGHT, low + lift, low + lift]
        angles = [0.0] * 8
    else:
        raise ConfigError(f"demo kind: unknown {kind!r}; use one of {list(KINDS)}")
    return np.concatenate([[0.0], np.cumsum(durations)]), np.array(heights), np.array(angles)


def take_phases(kind: str = "tilt") -> Phases:
    """The phases of a scripted take, ended at its own segment ends (``_keyframes``).

    tilt: approach (the first hold and the approach), pierce, tilt (with the pause), lift
    (the peel, the lift and the last hold); vertical: approach, pierce (with the hold at
    depth), lift. The tines are in the
    slice during the pierce and the tilt: position offsets there are capped at the tube's
    default pierce cap (``TubeSettings.pierce_eps_m``, 2 mm) and tilt offsets at 0; the lift
    (the slice on the tines) caps the tilt at 0.
    """
    times = _keyframes(kind)[0]
    pierce = {"max_eps_m": TubeSettings().pierce_eps_m, "max_delta_deg": 0.0}
    ends = {  # phase: (index of its last segment end in times, caps)
        "tilt": [("approach", 2, {}), ("pierce", 3, pierce), ("tilt", 5, pierce)]
        + [("lift", 8, {"max_delta_deg": 0.0})],
        "vertical": [("approach", 2, {}), ("pierce", 4, pierce)]
        + [("lift", 7, {"max_delta_deg": 0.0})],
    }[_keyframes_kind(kind)]
    phases = [{"name": name, "until_s": float(times[i]), **caps} for name, i, caps in ends]
    if kind == "place":
        carry, turn, release = PlaceMotion().phase_ends_s
        phases += [
            {"name": "carry", "until_s": float(times[-1] + carry), "max_delta_deg": 0.0},
            {"name": "turn", "until_s": float(times[-1] + turn), **pierce},
            {"name": "release", "until_s": float(times[-1] + release), **pierce},
        ]
    return Phases.from_json(phases, f"take {kind!r}")


def _keyframes_kind(kind: str) -> str:
    return "tilt" if kind == "place" else kind


def scripted_tip_trajectory(kind: str = "tilt") -> tuple[np.ndarray, np.ndarray]:
    """Fork tip motion of a scripted take, in the slice frame, sampled at ``DEMO_RATE_HZ``
    (the place take: the tilt take, then ``motion.place.place_path`` to
    ``DEMO_PLACE_OFFSET``).

    The tip starts at x = ``START_X``, y = 0; its height and the tilt angle phi follow
    minimum-jerk segments, and the tilt take's tips rise along the tines' normal as the
    tines come flat (``takes.tilt_offset``). Orientation R = Ry(phi) @ ``R_TINES_DOWN``
    (tilt about the slice frame's Y axis through the tip: at phi = pi/2 the tines point -X,
    face up).

    Args:
        kind: 'tilt', 'vertical' or 'place'.

    Returns:
        t (T,) [s] and T_slice_tip (T, 4, 4).
    """
    if kind == "place":
        t, T = scripted_tip_trajectory("tilt")
        t_place, T_place, _ = place_path(T[-1], DEMO_PLACE_OFFSET)
        return np.concatenate([t, t[-1] + t_place]), np.concatenate([T, T_place])
    times, heights, angles = _keyframes(kind)
    t = np.arange(round(times[-1] * DEMO_RATE_HZ) + 1) / DEMO_RATE_HZ
    seg = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2)
    s = min_jerk(np.clip((t - times[seg]) / (times[seg + 1] - times[seg]), 0.0, 1.0))
    z = heights[seg] + s * (heights[seg + 1] - heights[seg])
    phi = angles[seg] + s * (angles[seg + 1] - angles[seg])
    p = np.stack([np.full_like(t, START_X), np.zeros_like(t), z], axis=-1) + tilt_offset(phi)
    return t, make_transform(rot_y(phi) @ R_TINES_DOWN, p)


def record_scripted_demo(
    kind: str = "tilt",
    slice_center: np.ndarray = DEFAULT_SLICE_CENTER,
    q_seed: np.ndarray = DEMO_Q_SEED,
) -> Demonstration:
    """Joint recording of a scripted take on the Niryo One (continuous tip IK).

    Args:
        kind: 'tilt' or 'vertical'.
        slice_center: (3,) slice centre in the Niryo base frame [m].
        q_seed: (6,) IK seed of the first pose [rad].

    Raises:
        DemoError: a pose is out of the arm's reach or joint limits.
    """
    t, T_slice_tip = scripted_tip_trajectory(kind)
    slice_center = np.asarray(slice_center, dtype=float)
    T_base_tip = make_transform(np.eye(3), slice_center) @ T_slice_tip
    q = niryo_kinematics.solve_tip_ik(T_base_tip, q_seed)
    place = None
    if kind == "place":
        place = slice_center + np.array([*DEMO_PLACE_OFFSET, 0.0])
    return Demonstration(
        t=t,
        q=q,
        robot=NIRYO_ONE.name,
        slice_center=slice_center,
        T_flange_mount=NIRYO_ONE.T_flange_mount,
        kind=kind,
        description=_DESCRIPTIONS[kind],
        phases=take_phases(kind),
        place_center=place,
    )


def write_shipped_demos(out_dir: Path) -> list[Path]:
    """Record both scripted takes and write them (CSV + sidecar) to ``out_dir``.

    Returns:
        The written paths: CSV and JSON of the tilt take, then of the vertical take.
    """
    paths: list[Path] = []
    for kind in KINDS:
        demo = record_scripted_demo(kind)
        paths.extend(demo.to_csv(Path(out_dir) / SHIPPED_DEMOS[kind].name))
    return paths
