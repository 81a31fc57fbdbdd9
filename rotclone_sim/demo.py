"""The demonstration: a Niryo One joint recording, its validation, and the scripted takes.

A demonstration is two files side by side: ``<name>.csv`` with the header
``t,joint_1,...,joint_6`` (time [s], joint angles [rad], one row a sample) and the sidecar
``<name>.json`` with the keys ``robot``, ``slice_center`` (the slice centre in the demo
robot's base frame [m]), ``T_flange_mount`` (the fork mount in the flange frame, 4x4),
``rate_hz``, ``description`` and ``kind``.

The shipped recordings were made by ``write_shipped_demos``: the fork-tip motion is
scripted in the slice frame (origin at the slice centre, mid-thickness; axes parallel to
the Niryo base frame) and turned into joint angles by the Niryo IK
(``rotclone_sim.niryo_kinematics``). Tip frame convention: ``rotclone_sim.fork``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotclone_sim import niryo_kinematics
from rotclone_sim.csvio import read_numeric_csv
from rotclone_sim.errors import ConfigError, DemoError
from rotclone_sim.robots import ASSETS_DIR, NIRYO_ONE, ROBOTS, get_robot
from rotclone_sim.scenes import DEFAULT_SLICE_XY, SLICE_CENTER_Z, SLICE_THICKNESS
from rotclone_sim.transforms import make_transform, rot_y

SIDECAR_KEYS = ("robot", "slice_center", "T_flange_mount", "rate_hz", "description", "kind")
"""Keys every sidecar JSON must hold."""

DEMO_RATE_HZ = 50.0
"""Sample rate of the scripted recordings [Hz]."""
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
R_TINES_DOWN = np.array([[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]).T
"""Start tip orientation (columns x, y, z): tines straight down, face normal -X."""

KINDS = ("tilt", "vertical")
"""Scripted takes: the paper's pierce-tilt-lift, and a pierce-lift with tines vertical."""
SHIPPED_DEMOS = {
    "tilt": ASSETS_DIR / "demos" / "niryo_tomato_pickup.csv",
    "vertical": ASSETS_DIR / "demos" / "niryo_tomato_vertical.csv",
}
"""Shipped recording of each kind (the sidecar is the same name with ``.json``)."""
_DESCRIPTIONS = {
    "tilt": "Scripted Niryo One fork pickup: approach, pierce, tilt the tines flat "
    "(+90 deg about world Y through the tip), lift 0.15 m.",
    "vertical": "Scripted Niryo One fork pickup: approach, pierce, lift 0.15 m with the "
    "tines vertical.",
}


@dataclass(frozen=True, eq=False)
class Demonstration:
    """A joint-space recording of the demonstration arm.

    Attributes:
        t: (T,) sample times, strictly increasing [s].
        q: (T, 6) joint angles [rad].
        robot: name of the demonstration arm in ``rotclone_sim.robots``.
        slice_center: (3,) slice centre in the demo robot's base frame [m].
        T_flange_mount: (4, 4) fork mount frame in the flange frame.
        source: the CSV it was read from, or None.
        kind: what the take does ('tilt', 'vertical' or a user label).
        description: free text.
    """

    t: np.ndarray
    q: np.ndarray
    robot: str
    slice_center: np.ndarray
    T_flange_mount: np.ndarray
    source: Path | None = None
    kind: str = "tilt"
    description: str = ""

    def __post_init__(self) -> None:
        for name in ("t", "q", "slice_center", "T_flange_mount"):
            value = np.array(getattr(self, name), dtype=float)
            value.flags.writeable = False
            object.__setattr__(self, name, value)
        T = len(self.t)
        if self.t.shape != (T,) or self.q.shape != (T, 6) or T < 2:
            raise DemoError(
                f"Demonstration: t {self.t.shape} and q {self.q.shape} must be (T,) and "
                "(T, 6) with T >= 2"
            )

    @property
    def rate_hz(self) -> float:
        """Mean sample rate [Hz]."""
        return float((len(self.t) - 1) / (self.t[-1] - self.t[0]))

    @classmethod
    def from_csv(cls, path: str | Path) -> Demonstration:
        """Read and validate ``<name>.csv`` and its sidecar ``<name>.json``.

        Raises:
            DemoError: one per problem found, naming the file, the data row (1-based) and
                the field, and how to fix it.
        """
        path = Path(path)
        meta = _read_sidecar(path)
        spec = get_robot(meta["robot"])
        t, q = _read_rows(path, ("t", *spec.joint_names), spec.lower, spec.upper)
        rate = (len(t) - 1) / (t[-1] - t[0])
        if abs(rate - meta["rate_hz"]) > 0.01 * meta["rate_hz"]:
            raise DemoError(
                f"{_sidecar_path(path)}: field 'rate_hz': {meta['rate_hz']} Hz does not match "
                f"the mean rate {rate:.4g} Hz of the 't' column in {path}; fix one of them"
            )
        return cls(
            t=t,
            q=q,
            robot=meta["robot"],
            slice_center=meta["slice_center"],
            T_flange_mount=meta["T_flange_mount"],
            source=path,
            kind=meta["kind"],
            description=meta["description"],
        )

    def to_csv(self, path: str | Path) -> tuple[Path, Path]:
        """Write ``path`` (CSV) and its sidecar (same name, ``.json``); returns both paths.

        Numbers are written as the shortest decimal that reads back to the same double.
        """
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        spec = get_robot(self.robot)
        lines = [",".join(("t", *spec.joint_names))]
        for ti, qi in zip(self.t, self.q, strict=True):
            lines.append(",".join(repr(float(v)) for v in (ti, *qi)))
        path.write_text("\n".join(lines) + "\n")
        meta = {
            "robot": self.robot,
            "kind": self.kind,
            "description": self.description,
            "rate_hz": self.rate_hz,
            "slice_center": self.slice_center.tolist(),
            "T_flange_mount": self.T_flange_mount.tolist(),
        }
        sidecar = _sidecar_path(path)
        items = (f"  {json.dumps(key)}: {json.dumps(value)}" for key, value in meta.items())
        sidecar.write_text("{\n" + ",\n".join(items) + "\n}\n")
        return path, sidecar


def _sidecar_path(path: Path) -> Path:
    return path.with_suffix(".json")


def _read_sidecar(path: Path) -> dict:
    """Sidecar of ``path`` with validated values (numbers as numpy arrays)."""
    sidecar = _sidecar_path(path)
    if not sidecar.is_file():
        raise DemoError(
            f"{sidecar}: sidecar of {path.name} not found; write it next to the CSV with the "
            f"keys {', '.join(SIDECAR_KEYS)}"
        )
    try:
        meta = json.loads(sidecar.read_text())
    except json.JSONDecodeError as err:
        raise DemoError(
            f"{sidecar}: not valid JSON (line {err.lineno}, column {err.colno}: {err.msg}); "
            "fix the syntax"
        ) from None
    if not isinstance(meta, dict):
        raise DemoError(
            f"{sidecar}: not a JSON object; write one with the keys {', '.join(SIDECAR_KEYS)}"
        )
    for key in SIDECAR_KEYS:
        if key not in meta:
            raise DemoError(
                f"{sidecar}: field '{key}' missing; add it (keys: {', '.join(SIDECAR_KEYS)})"
            )
    for key in ("robot", "description", "kind"):
        if not isinstance(meta[key], str):
            raise DemoError(f"{sidecar}: field '{key}': got {meta[key]!r}; give a string")
    if meta["robot"] not in ROBOTS:
        raise DemoError(
            f"{sidecar}: field 'robot': unknown robot {meta['robot']!r}; use one "
            f"of {sorted(ROBOTS)}"
        )
    meta["slice_center"] = _number_array(sidecar, "slice_center", meta["slice_center"], (3,))
    T = _number_array(sidecar, "T_flange_mount", meta["T_flange_mount"], (4, 4))
    R = T[:3, :3]
    if (
        np.abs(R.T @ R - np.eye(3)).max() > 1e-6
        or np.linalg.det(R) < 0
        or np.abs(T[3] - [0, 0, 0, 1]).max() > 0
    ):
        raise DemoError(
            f"{sidecar}: field 'T_flange_mount': not a rigid transform; give a 4x4 matrix "
            "with an orthonormal right-handed rotation and last row [0, 0, 0, 1]"
        )
    meta["T_flange_mount"] = T
    rate = _number_array(sidecar, "rate_hz", meta["rate_hz"], ())
    if rate <= 0:
        raise DemoError(
            f"{sidecar}: field 'rate_hz': {rate} is not positive; give the sample rate in Hz"
        )
    meta["rate_hz"] = float(rate)
    return meta


def _number_array(file: Path, key: str, value, shape: tuple[int, ...]) -> np.ndarray:
    """``value`` as a finite float array of ``shape``, or a DemoError naming the field."""
    try:
        if isinstance(value, bool) or "str" in type(value).__name__:
            raise TypeError
        array = np.array(value, dtype=float)
    except (TypeError, ValueError):
        array = None
    if array is None or array.shape != shape or not np.all(np.isfinite(array)):
        what = "a number" if shape == () else f"a list of finite numbers of shape {shape}"
        raise DemoError(f"{file}: field '{key}': got {value!r}; give {what}")
    return array


def _read_rows(
    path: Path, columns: tuple[str, ...], lower: np.ndarray, upper: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Time (T,) and joint angles (T, 6) of the CSV, validated row by row."""
    data = read_numeric_csv(path, columns, min_rows=2)
    outside = (data[:, 1:] < lower) | (data[:, 1:] > upper)
    if outside.any():
        r, j = np.argwhere(outside)[0]
        value = float(data[r, j + 1])
        raise DemoError(
            f"{path}: row {r + 1} (line {r + 2}), field '{columns[j + 1]}': {value!r} rad is "
            f"outside the joint range [{lower[j]}, {upper[j]}]; check the units (radians) "
            "and the joint order"
        )
    return data[:, 0], data[:, 1:]


def _min_jerk(s: np.ndarray) -> np.ndarray:
    """Minimum-jerk (quintic) time law 10 s^3 - 15 s^4 + 6 s^5 on s in [0, 1]."""
    return s**3 * (10.0 - 15.0 * s + 6.0 * s**2)


def _keyframes(kind: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Segment ends of a take: times [s], tip heights [m], tilt angles [rad], each (K,)."""
    top, near, low, lift = START_HEIGHT, APPROACH_HEIGHT, PIERCE_HEIGHT, LIFT_HEIGHT
    flat = np.pi / 2
    if kind == "tilt":
        # hold, approach, pierce, tilt, lift, hold
        durations = [0.5, 1.2, 1.0, 2.0, 1.5, 0.5]
        heights = [top, top, near, low, low, low + lift, low + lift]
        angles = [0.0, 0.0, 0.0, 0.0, flat, flat, flat]
    elif kind == "vertical":
        # hold, approach, pierce, hold, lift, hold
        durations = [0.5, 1.2, 1.0, 0.5, 1.5, 0.5]
        heights = [top, top, near, low, low, low + lift, low + lift]
        angles = [0.0] * 7
    else:
        raise ConfigError(f"demo kind: unknown {kind!r}; use one of {list(KINDS)}")
    return np.concatenate([[0.0], np.cumsum(durations)]), np.array(heights), np.array(angles)


def scripted_tip_trajectory(kind: str = "tilt") -> tuple[np.ndarray, np.ndarray]:
    """Fork tip motion of a scripted take, in the slice frame, sampled at ``DEMO_RATE_HZ``.

    The tip stays at x = ``START_X``, y = 0; its height and the tilt angle phi follow
    minimum-jerk segments. Orientation R = Ry(phi) @ ``R_TINES_DOWN`` (tilt about the
    slice frame's Y axis through the tip: at phi = pi/2 the tines point -X, face up).

    Args:
        kind: 'tilt' or 'vertical'.

    Returns:
        t (T,) [s] and T_slice_tip (T, 4, 4).
    """
    times, heights, angles = _keyframes(kind)
    t = np.arange(round(times[-1] * DEMO_RATE_HZ) + 1) / DEMO_RATE_HZ
    seg = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2)
    s = _min_jerk(np.clip((t - times[seg]) / (times[seg + 1] - times[seg]), 0.0, 1.0))
    z = heights[seg] + s * (heights[seg + 1] - heights[seg])
    phi = angles[seg] + s * (angles[seg + 1] - angles[seg])
    p = np.stack([np.full_like(t, START_X), np.zeros_like(t), z], axis=-1)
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
    return Demonstration(
        t=t,
        q=q,
        robot=NIRYO_ONE.name,
        slice_center=slice_center,
        T_flange_mount=NIRYO_ONE.T_flange_mount,
        kind=kind,
        description=_DESCRIPTIONS[kind],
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
