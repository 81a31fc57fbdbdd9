"""Task-space trajectories of the fork tip relative to the slice, and their placements.

The slice frame S has its origin at the slice centre (mid-thickness) and axes parallel to
the robot base (z up). A ``TaskTrajectory`` holds tip poses ``T_slice_tip`` (T, 4, 4) with
times ``t`` (T,) [s]; ``placed`` moves it to a slice on the UR5 table and turns it by theta
about the vertical axis through the slice centre: ``T_world_tip = Trans(c) Rz(theta) T_S_tip``.

A pick-and-place take (a recording whose sidecar holds ``place_center``, the demo's place
target, and whose phases hold a ``carry``) also moves the slice to that target after the
lift. ``with_place_target`` names a target on the UR5 table; then ``placed`` turns the take
about the slice by theta and its place part about the target by the same theta, the carry
blending the two (``slice_frame_poses``): the tip's position in S gains
``carry(t) (Rz(-theta) (P - c) - d)``, with ``d`` the demo's target from its slice and
``carry(t)`` the carry's progress (0 up to the carry, 1 after it, along the recorded carry
in between).

Phases (``rotclone_sim.motion.phases``) travel with the trajectory: they come from the
sidecar's optional ``phases`` field (a recording's, or a pose file's optional sidecar
``<name>.json`` that holds only ``phases``), are defined on the time axis, and so hold
unchanged for any subsequence of the samples (``sparsified``); ``Phases.caps_at`` resamples
them to waypoint times.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, replace
from pathlib import Path

import mujoco
import numpy as np

from rotclone_sim.constants import SLICE_DIAMETER
from rotclone_sim.errors import DemoError
from rotclone_sim.motion.csvio import read_json_object, read_numeric_csv
from rotclone_sim.motion.phases import PHASES_KEY, Phases
from rotclone_sim.transforms import make_transform, rot_z, rotation_angle_between

POSE_COLUMNS = ("t", "x", "y", "z", "qw", "qx", "qy", "qz")
"""Columns of a task-space pose file: time [s], tip position in S [m], unit quaternion."""
SLICE_REACH_XY = SLICE_DIAMETER / 2
"""A recording's lowest tip point must lie this close to the sidecar's slice centre,
horizontally [m]: the tines pierce the slice, so they go down inside its outline."""
SLICE_REACH_Z = 0.02
"""... and this close vertically [m]: the tip dips to the slice (a few mm thick), not a
hand's width above or below it. A sidecar failing either disagrees with its CSV (wrong
units, another take's sidecar, a mistyped slice_center) and is refused."""


@dataclass(frozen=True)
class TaskTrajectory:
    """Fork-tip poses in the slice frame.

    Attributes:
        t: (T,) strictly increasing times [s].
        T_slice_tip: (T, 4, 4) tip poses in the slice frame S.
        phases: the demo file's phases (``Phases``: names, until_s [s], max_eps_m [m] and
            max_delta_deg [deg], each (P,)) on the clock of ``t``, None where it has none.
        carry: (T,) the carry's progress of a pick-and-place take (module docstring), None
            for a pickup.
        place_offset: (3,) the demo's place target from its slice centre, in S [m], None
            for a pickup.
        place_xy: the place target on the UR5 table (x, y) [m] (``with_place_target``), None
            where the take's place part keeps its recorded offset from the slice.
    """

    t: np.ndarray
    T_slice_tip: np.ndarray
    phases: Phases | None = None
    carry: np.ndarray | None = None
    place_offset: np.ndarray | None = None
    place_xy: tuple[float, float] | None = None

    def __len__(self) -> int:
        return len(self.t)

    @classmethod
    def from_demo(cls, demo) -> TaskTrajectory:
        """FK of a recording on its robot's composed scene (site ``fork/tip``).

        Args:
            demo: a ``Demonstration`` (t (T,), q (T, 6), robot, slice_center).
        """
        from rotclone_sim.models.scenes import build_scene, compile_scene

        model = compile_scene(build_scene(demo.robot, slice_kind=None, visuals="procedural"))
        data = mujoco.MjData(model)
        site = model.site("fork/tip").id
        qadr = [model.jnt_qposadr[model.joint(n).id] for n in _joint_names(demo.robot)]
        poses = np.empty((len(demo.t), 4, 4))
        for k, q in enumerate(demo.q):
            data.qpos[qadr] = q
            mujoco.mj_kinematics(model, data)
            poses[k] = make_transform(data.site_xmat[site].reshape(3, 3), data.site_xpos[site])
        poses[:, :3, 3] -= np.asarray(demo.slice_center, dtype=float)
        _check_reaches_slice(demo, poses[:, :3, 3])
        t = np.asarray(demo.t, dtype=float).copy()
        if getattr(demo, "place_center", None) is None:
            return cls(t, poses, demo.phases)
        offset = np.asarray(demo.place_center, float) - np.asarray(demo.slice_center, float)
        carry = carry_progress(t, poses[:, :3, 3], demo.phases, _sidecar_name(demo))
        return cls(t, poses, demo.phases, carry, offset)

    def with_place_target(self, place_xy: tuple[float, float]) -> TaskTrajectory:
        """This take with its place part at ``place_xy`` (x, y) [m] on the UR5 table.

        Raises DemoError when the take has no place part (no ``place_center``)."""
        if self.carry is None or self.place_offset is None:
            raise DemoError(
                "place target: the demo has no place phase (its sidecar has no "
                "'place_center'); plan with a pick-and-place recording such as "
                "assets/demos/niryo_tomato_place.csv"
            )
        xy = (float(place_xy[0]), float(place_xy[1]))
        if not all(math.isfinite(v) for v in xy):
            raise DemoError(f"place target: {place_xy!r}; give finite x, y [m]")
        return replace(self, place_xy=xy)

    def slice_frame_poses(self, slice_xy, theta: float | np.ndarray = 0.0) -> np.ndarray:
        """(T, 4, 4) the tip poses in S for a slice at ``slice_xy`` turned by ``theta``
        [rad] (a number, or (T,) one per sample): ``T_slice_tip`` itself unless a place
        target is set, else with the carry's shift (module docstring)."""
        if self._turn_free():
            return self.T_slice_tip
        assert self.place_xy is not None and self.carry is not None  # not _turn_free
        assert self.place_offset is not None
        theta = np.broadcast_to(np.asarray(theta, float), self.t.shape)
        d = np.array(self.place_xy) - np.asarray(slice_xy, float)[:2]
        c, s = np.cos(theta), np.sin(theta)
        local = np.stack([c * d[0] + s * d[1], -s * d[0] + c * d[1]], axis=-1)  # Rz(-theta) d
        out = self.T_slice_tip.copy()
        out[:, :2, 3] += self.carry[:, None] * (local - self.place_offset[:2])
        return out

    def placed(self, slice_center: np.ndarray, theta: float = 0.0) -> np.ndarray:
        """World tip poses (T, 4, 4) for a slice centred at ``slice_center`` (3,), turned by
        ``theta`` [rad] about the vertical axis through it (a pick-and-place take with a
        place target: its place part about the target, ``slice_frame_poses``)."""
        center = np.asarray(slice_center, float)
        return make_transform(rot_z(theta), center) @ self.slice_frame_poses(center, theta)

    def placed_each(self, slice_center: np.ndarray, thetas: np.ndarray) -> np.ndarray:
        """``placed`` at each angle of ``thetas`` (N,) [rad]: (N, T, 4, 4); one array job
        where the slice-frame poses do not depend on the turn (no place target)."""
        center = np.asarray(slice_center, float)
        if self._turn_free():
            return make_transform(rot_z(np.asarray(thetas, float)), center)[:, None] @ (
                self.T_slice_tip
            )
        return np.stack([self.placed(center, theta) for theta in thetas])

    def _turn_free(self) -> bool:
        """Whether the tip poses in the slice frame are the same at every turn: no place
        target (``slice_frame_poses``)."""
        return self.place_xy is None or self.carry is None or self.place_offset is None

    def sparsified(self, max_step_m: float = 0.01, max_step_rad: float = math.radians(5)):
        """The subsequence of waypoints in which consecutive kept poses differ by at most
        ``max_step_m`` in tip position and ``max_step_rad`` in orientation, where the
        recording allows (first and last always kept). Times (and phases) are kept as
        recorded."""
        P, R = self.T_slice_tip[:, :3, 3], self.T_slice_tip[:, :3, :3]

        def apart(a: int, b: int) -> bool:
            return bool(
                np.linalg.norm(P[b] - P[a]) > max_step_m
                or rotation_angle_between(R[a], R[b]) > max_step_rad
            )

        def same(a: int, b: int) -> bool:
            return bool(np.abs(self.T_slice_tip[a] - self.T_slice_tip[b]).max() < 1e-12)

        keep = [0]
        for k in range(1, len(self.t) - 1):
            if apart(keep[-1], k + 1) and not same(keep[-1], k):
                keep.append(k)
        keep.append(len(self.t) - 1)
        idx = np.array(keep)
        carry = None if self.carry is None else self.carry[idx]
        return replace(self, t=self.t[idx], T_slice_tip=self.T_slice_tip[idx], carry=carry)

    @classmethod
    def from_file(cls, path: str | Path) -> TaskTrajectory:
        """The task trajectory of a demo file: a joint recording (``t,joint_1..``, with its
        JSON sidecar) through FK, or a pose file (``POSE_COLUMNS``) as it is.

        Raises DemoError naming the file and the fix on bad content, a recording without
        its sidecar included.
        """
        from rotclone_sim.motion.demonstration import Demonstration

        path = Path(path)
        if Demonstration.is_recording(path):
            return cls.from_demo(Demonstration.from_csv(path))
        return cls.from_pose_csv(path)

    @classmethod
    def from_pose_csv(cls, path: Path) -> TaskTrajectory:
        """Read a pose file (columns ``POSE_COLUMNS``) and its optional sidecar
        ``<name>.json``, a JSON object whose key ``phases`` (optional too) is read as a
        recording's; raises DemoError on bad content."""
        path = Path(path)
        values = read_numeric_csv(path, POSE_COLUMNS)
        t = values[:, 0]
        quat = values[:, 4:8]
        norms = np.linalg.norm(quat, axis=1)
        bad = np.flatnonzero(np.abs(norms - 1.0) > 1e-6)
        if bad.size:
            raise DemoError(
                f"{path}: row {bad[0] + 1}, field qw..qz: quaternion norm "
                f"{norms[bad[0]]:.6g}; write unit quaternions (w, x, y, z)"
            )
        poses = np.empty((len(t), 4, 4))
        for k in range(len(t)):
            R = np.zeros(9)
            mujoco.mju_quat2Mat(R, quat[k])
            poses[k] = make_transform(R.reshape(3, 3), values[k, 1:4])
        return cls(t, poses, _pose_phases(path, t))

    def to_pose_csv(self, path: Path) -> Path:
        """Write the poses in the ``POSE_COLUMNS`` format (17 significant digits), and the
        phases, if any, to the sidecar ``<name>.json``."""
        from rotclone_sim.transforms import quat_wxyz
        from rotclone_sim.writer import write_text

        path = Path(path)
        text = io.StringIO(newline="")
        rows = csv.writer(text)
        rows.writerow(POSE_COLUMNS)
        for t, T in zip(self.t, self.T_slice_tip, strict=True):
            rows.writerow([f"{v:.17g}" for v in (t, *T[:3, 3], *quat_wxyz(T[:3, :3]))])
        write_text(path, text.getvalue())
        if self.phases is not None:
            write_text(path.with_suffix(".json"), "{\n" + self.phases.sidecar_entry() + "\n}\n")
        return path


def _pose_phases(path: Path, t: np.ndarray) -> Phases | None:
    """The phases of a pose file's optional sidecar, checked against its times t (T,)."""
    sidecar = path.with_suffix(".json")
    if not sidecar.is_file():
        return None
    meta = read_json_object(sidecar, 'one such as {"phases": [...]}')
    if PHASES_KEY not in meta:
        return None
    phases = Phases.from_json(meta[PHASES_KEY], sidecar)
    phases.check_covers(t, sidecar)
    return phases


def carry_progress(t: np.ndarray, tips: np.ndarray, phases: Phases | None, where) -> np.ndarray:
    """(T,) the carry's progress of a pick-and-place take: 0 up to its phase ``carry``, 1
    after it, in between the tip's horizontal advance along the recorded carry (its first
    to its last sample) over the carry's length. ``tips`` (T, 3) [m], ``where`` names the
    file in errors."""
    if phases is None or "carry" not in phases.names:
        raise DemoError(
            f"{where}: field 'phases': a take with 'place_center' needs a phase named "
            "'carry' (the fork carrying the slice to the place target)"
        )
    k = phases.names.index("carry")
    index = phases.index(t)
    during = np.flatnonzero(index == k)
    before = np.flatnonzero(index < k)
    if not len(during) or not len(before):
        raise DemoError(f"{where}: field 'phases[{k}]': the carry holds no sample; lengthen it")
    p0, p1 = tips[before[-1], :2], tips[during[-1], :2]
    step = p1 - p0
    length2 = float(step @ step)
    if length2 < 1e-6:
        raise DemoError(f"{where}: field 'phases[{k}]': the carry moves the tip under 1 mm")
    progress = np.clip((tips[:, :2] - p0) @ step / length2, 0.0, 1.0)
    return np.where(index < k, 0.0, np.where(index > k, 1.0, progress))


def _sidecar_name(demo) -> object:
    return demo.source.with_suffix(".json") if demo.source is not None else "Demonstration"


def _check_reaches_slice(demo, tip_in_slice: np.ndarray) -> None:
    """DemoError unless the lowest tip point (tip positions (T, 3) in the slice frame) lies
    within ``SLICE_REACH_XY`` / ``SLICE_REACH_Z`` of the slice centre."""
    low = tip_in_slice[np.argmin(tip_in_slice[:, 2])]
    horizontal, vertical = float(np.hypot(low[0], low[1])), float(abs(low[2]))
    if horizontal <= SLICE_REACH_XY and vertical <= SLICE_REACH_Z:
        return
    where = demo.source.with_suffix(".json") if demo.source is not None else "Demonstration"
    raise DemoError(
        f"{where}: field 'slice_center': the recorded tip's lowest point is "
        f"{1000 * horizontal:.0f} mm horizontally and {1000 * vertical:.0f} mm vertically from it "
        f"(at most {1000 * SLICE_REACH_XY:.0f} mm and {1000 * SLICE_REACH_Z:.0f} mm allowed); "
        "give the slice centre of this recording in the demo robot's base frame [m]"
    )


def _joint_names(robot: str) -> tuple[str, ...]:
    from rotclone_sim.models.robots import get_robot

    return get_robot(robot).joint_names
