"""The demonstration file format: a joint recording of the demo arm, read and validated.

A demonstration is two files side by side: ``<name>.csv`` with the header
``t,joint_1,...,joint_6`` (time [s], joint angles [rad], one row a sample) and the sidecar
``<name>.json`` with the keys ``robot``, ``slice_center`` (the slice centre in the demo
robot's base frame [m]), ``T_flange_mount`` (the fork mount in the flange frame, 4x4),
``rate_hz``, ``description`` and ``kind``, and optionally ``phases``: named spans of the
time axis, each optionally capping the tube planner's radii (``rotclone_sim.motion.phases``),
and ``place_center``: a pick-and-place take's place target (where the slice's centre is to
land) in the same frame [m]; such a take needs a phase ``carry`` (``motion.trajectory``).

The shipped recordings are made by ``rotclone_sim.authoring.demo_takes``. Tip frame
convention: ``rotclone_sim.models.fork``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotclone_sim.errors import DemoError
from rotclone_sim.models.robots import ROBOTS, get_robot
from rotclone_sim.motion.csvio import read_json_object, read_numeric_csv
from rotclone_sim.motion.phases import PHASES_KEY, Phases
from rotclone_sim.writer import write_text

SIDECAR_KEYS = ("robot", "slice_center", "T_flange_mount", "rate_hz", "description", "kind")
"""Keys every sidecar JSON must hold."""
PLACE_KEY = "place_center"
"""The optional sidecar key of a pick-and-place take's place target."""


@dataclass(frozen=True, eq=False)
class Demonstration:
    """A joint-space recording of the demonstration arm.

    Attributes:
        t: (T,) sample times, strictly increasing [s].
        q: (T, 6) joint angles [rad].
        robot: name of the demonstration arm in ``rotclone_sim.models.robots``.
        slice_center: (3,) slice centre in the demo robot's base frame [m].
        T_flange_mount: (4, 4) fork mount frame in the flange frame.
        source: the CSV it was read from, or None.
        kind: what the take does ('tilt', 'vertical' or a user label).
        description: free text.
        phases: the recording's phases (``Phases``: names, until_s, max_eps_m and
            max_delta_deg, each (P,)), covering ``t``; None where the sidecar has none.
        place_center: (3,) a pick-and-place take's place target in the demo robot's base
            frame [m]; None for a pickup.
    """

    t: np.ndarray
    q: np.ndarray
    robot: str
    slice_center: np.ndarray
    T_flange_mount: np.ndarray
    source: Path | None = None
    kind: str = "tilt"
    description: str = ""
    phases: Phases | None = None
    place_center: np.ndarray | None = None

    def __post_init__(self) -> None:
        names = ("t", "q", "slice_center", "T_flange_mount")
        for name in names + (("place_center",) if self.place_center is not None else ()):
            value = np.array(getattr(self, name), dtype=float)
            value.flags.writeable = False
            object.__setattr__(self, name, value)
        T = len(self.t)
        if self.t.shape != (T,) or self.q.shape != (T, 6) or T < 2:
            raise DemoError(
                f"Demonstration: t {self.t.shape} and q {self.q.shape} must be (T,) and "
                "(T, 6) with T >= 2"
            )
        if self.phases is not None:
            where = _sidecar_path(self.source) if self.source is not None else "Demonstration"
            self.phases.check_covers(self.t, where)

    @property
    def rate_hz(self) -> float:
        """Mean sample rate [Hz]."""
        return float((len(self.t) - 1) / (self.t[-1] - self.t[0]))

    @staticmethod
    def is_recording(path: Path) -> bool:
        """Whether ``path`` is meant as a joint recording: its header names joint columns
        (then a missing sidecar is reported as such), or it has a sidecar and its header
        is not a pose file's (whose optional sidecar holds only ``phases``)."""
        try:
            with Path(path).open("rb") as f:
                header = f.readline(4096)
        except OSError:
            header = b""  # the reader reports the unreadable file
        if b"joint_" in header:
            return True
        if b"qw" in header:
            return False
        return _sidecar_path(path).exists()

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
            phases=meta.get(PHASES_KEY),
            place_center=meta.get(PLACE_KEY),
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
        write_text(path, "\n".join(lines) + "\n")
        meta = {
            "robot": self.robot,
            "kind": self.kind,
            "description": self.description,
            "rate_hz": self.rate_hz,
            "slice_center": self.slice_center.tolist(),
            "T_flange_mount": self.T_flange_mount.tolist(),
        }
        if self.place_center is not None:
            meta[PLACE_KEY] = self.place_center.tolist()
        sidecar = _sidecar_path(path)
        items = [f"  {json.dumps(key)}: {json.dumps(value)}" for key, value in meta.items()]
        if self.phases is not None:
            items.append(self.phases.sidecar_entry())
        write_text(sidecar, "{\n" + ",\n".join(items) + "\n}\n")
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
    meta = read_json_object(sidecar, f"one with the keys {', '.join(SIDECAR_KEYS)}")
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
    if PHASES_KEY in meta:
        meta[PHASES_KEY] = Phases.from_json(meta[PHASES_KEY], sidecar)
    if PLACE_KEY in meta:
        meta[PLACE_KEY] = _number_array(sidecar, PLACE_KEY, meta[PLACE_KEY], (3,))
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
