"""The fork rig: the skewer physics without an arm, for the static model's predictions.

A board, the flex slice on it and the fork as a mocap body (driven kinematically, as stiff as
an arm that does not yield) that follows a take's tip path (``TaskTrajectory`` of a shipped
recording, in the slice frame). The path can be moved up or down so that the tips end at
any depth below the slice's top, the slice can be another preset (mass, thickness,
toughness), the step and the flex's cells can change (the convergence check), and the
slice's mass can be raised while it hangs from the tines (``RigRun.load``: the load test of
the hang). The measurements and the outcome are the pickup's (``physics.outcome``).
"""

from __future__ import annotations

import functools
import time
from dataclasses import dataclass, replace

import mujoco
import numpy as np

from rotclone_sim.constants import MESH_DIR, SHIPPED_DEMOS
from rotclone_sim.errors import ConfigError
from rotclone_sim.models.board import add_board_geoms
from rotclone_sim.models.fork import T_MOUNT_TIP, build_fork_mjcf
from rotclone_sim.models.plate import add_plate
from rotclone_sim.models.tomato import PHYSICS_OPTIONS, SLICE_CELLS, TomatoPreset, add_slice
from rotclone_sim.motion.takes import PIERCE_HEIGHT, tilt_offset
from rotclone_sim.physics.outcome import Measurements, PickupResult, add_fork_physics
from rotclone_sim.physics.skewer import Skewer
from rotclone_sim.physics.slice_material import SliceMaterial
from rotclone_sim.transforms import continuous_signs, invert, make_transform, quat_wxyz

BOARD_TOP = 0.012
"""The board's top above the rig's floor [m] (the pickup scene's figure)."""
SETTLE_S = 0.3
"""The slice settles on the board before the take starts [s]."""
HOLD_S = 1.0
"""The fork holds the take's last pose this long [s]."""
LOAD_RAMP_S = 2.0
"""A load test raises the slice's mass over this long [s], the fork holding still: about four
periods of the hanging slice's swing (2 pi sqrt(L / g) = 0.46 s, L = 53 mm from the tines to
its far rim, measured: ``motion.place.PLACE_HEIGHT``), so a static load. (Model 6's first
0.5 s ramp, in the peel's last 0.5 s, slipped the ripe slice 2 mm where a ramp 0.2 s
earlier or later did not.)"""
LOAD_HOLD_S = 3.0
"""The fork holds still this long at ``RigRun.load_at_s`` for a load test [s]: the ramp, then
a second for the loaded slice to settle before the take goes on."""
TAKE_DEPTH = PIERCE_HEIGHT
"""The shipped takes' lowest tip height in the slice frame [m]: 1.5 mm below the centre
of the 8 mm slice, 5.5 mm below its top."""


@dataclass(frozen=True)
class RigRun:
    """One run of the rig.

    Attributes:
        preset: the slice.
        take: 'tilt' or 'vertical' (``SHIPPED_DEMOS``).
        depth_m: where the tips end below the slice's top as it rests [m] (the path moved
            up or down once the slice has settled: ``rest_top_offset``).
        timestep: the physics step [s].
        cells: the flex's trilinear cells.
        load: factor on the slice's mass, raised over ``LOAD_RAMP_S`` from ``load_at_s``.
        load_at_s: when the take stops for ``LOAD_HOLD_S`` while the load is raised, in its
            own time [s] (None: no load, no stop).
        link_stiffness: the flesh around a tine per metre [N/m / m] (None: its modulus).
        offset_m: the path moved in the slice's plane (x, y) [m] (a pierce beside it).
        slice_yaw: the slice's node grid turned about the vertical [rad].
        rise: False takes the tilt's rise out of the path (model 2's take, whose palm
            comes down into the slice: a negative control).
        skewer: the skewer class (a negative control may pass a wrong one).
        stiffness_step: the step of the links' stability limit [s] (``Skewer``): the
            model's 2 ms unless the flex is refined.
        board_tiles: False makes the board one box, whose contacts with the slice MuJoCo
            caps at 50 (model 5's board: a negative control of the convergence check).
    """

    preset: TomatoPreset
    take: str = "tilt"
    depth_m: float = 0.0055
    timestep: float = float(PHYSICS_OPTIONS["timestep"])  # type: ignore[arg-type]
    cells: tuple[int, int, int] = SLICE_CELLS
    load: float = 1.0
    load_at_s: float | None = None
    link_stiffness: float | None = None
    offset_m: tuple[float, float] = (0.0, 0.0)
    slice_yaw: float = 0.0
    rise: bool = True
    skewer: type[Skewer] = Skewer
    stiffness_step: float = float(PHYSICS_OPTIONS["timestep"])  # type: ignore[arg-type]
    board_tiles: bool = True

    def __post_init__(self) -> None:
        if self.take not in SHIPPED_DEMOS:
            raise ConfigError(f"RigRun.take: {self.take!r}; use one of {sorted(SHIPPED_DEMOS)}")
        if not (np.isfinite(self.depth_m) and -0.05 < self.depth_m < self.preset.thickness):
            raise ConfigError(
                f"RigRun.depth_m: {self.depth_m!r}; give a depth below the slice's top inside "
                f"it, under {self.preset.thickness} m"
            )
        if not (np.isfinite(self.load) and self.load > 0):
            raise ConfigError(f"RigRun.load: {self.load!r}; give a factor > 0")


@functools.cache
def _take_path(take: str) -> tuple[np.ndarray, np.ndarray, float]:
    """Times (T,) [s], tip poses T_slice_tip (T, 4, 4) of a shipped take and when its
    last phase, the lift, starts [s]."""
    from rotclone_sim.motion.trajectory import TaskTrajectory

    trajectory = TaskTrajectory.from_file(SHIPPED_DEMOS[take])
    t0 = trajectory.t[0]
    lift_from = float(trajectory.phases.until_s[-2]) - t0 if trajectory.phases else 0.0
    return trajectory.t - t0, trajectory.T_slice_tip, lift_from


def take_lift_acceleration(take: str) -> float:
    """Peak upward acceleration of the tips in a shipped take's lift [m/s^2]."""
    from rotclone_sim.physics.statics import lift_acceleration

    t, poses, lift_from = _take_path(take)
    after = t >= lift_from
    return lift_acceleration(t[after], poses[after, 2, 3])


def take_time(take: str, phase: str) -> float:
    """When a shipped take's phase ends, in its own time [s]."""
    from rotclone_sim.motion.trajectory import TaskTrajectory

    trajectory = TaskTrajectory.from_file(SHIPPED_DEMOS[take])
    assert trajectory.phases is not None  # the shipped takes record their phases
    index = trajectory.phases.names.index(phase)
    return float(trajectory.phases.until_s[index] - trajectory.t[0])


def board_root(name: str, timestep: float, tiled: bool = True):
    """An mjcf root with the physics options at ``timestep`` [s] and a 0.20 x 0.20 m board
    ``BOARD_TOP`` thick at the origin (the body ``board``, tiled as the physics scenes'
    board: ``models.board``; ``tiled`` False: one box, model 5's), accepting the tines'
    collision bit (as the composed scenes' table does)."""
    from dm_control import mjcf

    root = mjcf.RootElement(model=name)
    root.compiler.angle = "radian"
    root.option.set_attributes(**{**PHYSICS_OPTIONS, "timestep": timestep})
    board = root.worldbody.add("body", name="board", pos=(0, 0, BOARD_TOP / 2))
    add_board_geoms(board, (0.2, 0.2, BOARD_TOP), tiled=tiled, conaffinity=3)
    return root


def build_rig_model(
    preset: TomatoPreset,
    timestep: float,
    cells: tuple[int, int, int],
    slice_yaw: float = 0.0,
    plate_xy: tuple[float, float] | None = None,
    slice_xy: tuple[float, float] = (0.0, 0.0),
    board_tiles: bool = True,
):
    """Board, slice (its centre at ``slice_xy``, the board's centre at the origin) and the
    fork, a mocap body; the skewer's collision bits and the fork-slice contact sensor added.
    With ``plate_xy`` also a table under them (a plane at z = 0), the plate
    (``models.plate``) centred there and the sensors of ``physics.place``. ``board_tiles``
    False: the board is one box (model 5's, a negative control)."""
    root = board_root("fork_rig", timestep, board_tiles)
    if plate_xy is not None:
        root.worldbody.add("geom", name="table", type="plane", size=(1, 1, 0.1), conaffinity=3)
        add_plate(root, plate_xy)
    centre = (*slice_xy, BOARD_TOP + preset.thickness / 2)
    add_slice(root, centre, preset, yaw=slice_yaw, cells=cells)
    root.worldbody.attach(build_fork_mjcf(str(MESH_DIR))).mocap = "true"
    add_fork_physics(root)
    if plate_xy is not None:
        from rotclone_sim.physics.place import add_support_sensors

        add_support_sensors(root)
    return mujoco.MjModel.from_xml_string(root.to_xml_string(), root.get_assets())


def run_rig(run: RigRun) -> PickupResult:
    """Drive the fork along the take and measure what happens to the slice."""
    t_path, poses, _ = _take_path(run.take)
    model = build_rig_model(
        run.preset, run.timestep, run.cells, run.slice_yaw, board_tiles=run.board_tiles
    )
    data = mujoco.MjData(model)
    centre = np.array([0.0, 0.0, BOARD_TOP + run.preset.thickness / 2])
    shift = (run.preset.thickness / 2 - TAKE_DEPTH) - run.depth_m  # move the path up
    positions = poses[:, :3, 3] + centre + np.array([*run.offset_m, shift])  # the tip's
    if not run.rise:
        positions -= tilt_offset(np.arccos(np.clip(-poses[:, 2, 2], -1.0, 1.0)))
    drive = TipDriver(model, data, t_path, positions, poses[:, :3, :3])
    drive(0.0)
    mujoco.mj_forward(model, data)
    skewer = run.skewer(model, data, run.preset, run.link_stiffness, run.stiffness_step)
    stop = 0.0 if run.load_at_s is None else LOAD_HOLD_S
    end = SETTLE_S + t_path[-1] + stop + HOLD_S
    measure = Measurements(model, data, skewer, end, SETTLE_S + t_path[-1] + stop)
    nodes = skewer.material.nodes
    base_mass = model.body_mass[nodes].copy()
    wall0 = time.perf_counter()
    for _ in range(int(round(end / run.timestep))):
        drive.after_settle(skewer.material, data, BOARD_TOP + run.preset.thickness)
        t_take = data.time - SETTLE_S
        if run.load_at_s is not None:
            since = t_take - run.load_at_s  # the take stops at load_at_s for LOAD_HOLD_S
            t_take -= np.clip(since, 0.0, LOAD_HOLD_S)
            ramp = np.clip(since / LOAD_RAMP_S, 0.0, 1.0)
            model.body_mass[nodes] = base_mass * (1.0 + (run.load - 1.0) * ramp)
        drive(SETTLE_S + t_take)
        mujoco.mj_step(model, data)
        skewer.step_update(model, data)
        measure.after_step(model, data)
        if not np.isfinite(data.qpos).all():
            break
    return measure.result(data, (0.0, 0.0), time.perf_counter() - wall0)


def rest_top_offset(material: SliceMaterial, data, nominal_top: float) -> float:
    """How far the slice's top face stands above ``nominal_top`` at its centre now [m] (at
    rest its flex vertices' collision radius lifts it 0.42-0.46 mm, measured; its top is
    flat to a few hundredths of a millimetre)."""
    top_centre = np.array([[0.5, 0.5, 1.0]])  # material coordinates
    return float(material.positions(top_centre, material.node_positions(data))[0, 2] - nominal_top)


def with_mass(preset: TomatoPreset, mass: float) -> TomatoPreset:
    """The preset with another mass [kg] (the flex and the laws otherwise the same)."""
    return replace(preset, mass=float(mass))


class TipDriver:
    """Moves the fork's mocap body so that its tip follows a path: at a time ``t`` of the
    run, the path at ``t - SETTLE_S``, the tip's pose linear between the samples (so a tip
    at rest in the path is at rest here); before the path its first pose, after it its last.

    Args:
        model, data: the rig's model (the fork ``fork/``, a mocap body) and data.
        t_path: (T,) the path's times from 0 [s]; positions: (T, 3) tip positions, world
            [m]; rotations: (T, 3, 3) tip orientations.
    """

    def __init__(self, model, data, t_path, positions, rotations) -> None:
        quats = np.array([quat_wxyz(R) for R in rotations])
        quats *= continuous_signs(quats)[:, None]
        self.t, self.positions, self.quats = t_path, positions.copy(), quats
        self.data, self._T_tip_fork = data, invert(T_MOUNT_TIP)
        self._mocap = model.body_mocapid[model.body("fork/").id]
        self.raised_m: float | None = None
        """How far the path was raised onto the settled slice [m] (None: not yet)."""

    def after_settle(self, material: SliceMaterial, data, nominal_top: float) -> None:
        """Once the slice has settled (at ``SETTLE_S``), raise the path by how far the
        slice's top stands above ``nominal_top`` [m], so that a path made for the nominal
        top reaches as deep into the flesh as it rests."""
        if self.raised_m is not None or data.time < SETTLE_S - 1e-9:
            return
        self.raised_m = rest_top_offset(material, data, nominal_top)
        self.positions[:, 2] += self.raised_m

    def __call__(self, t: float) -> None:
        t_path, positions, quats, data = self.t, self.positions, self.quats, self.data
        tau = np.clip(t - SETTLE_S, 0.0, t_path[-1])
        k = int(np.clip(np.searchsorted(t_path, tau, side="right"), 1, len(t_path) - 1))
        w = (tau - t_path[k - 1]) / (t_path[k] - t_path[k - 1])
        q = (1 - w) * quats[k - 1] + w * quats[k]
        R = np.zeros(9)
        mujoco.mju_quat2Mat(R, q / np.linalg.norm(q))
        T_fork = make_transform(R.reshape(3, 3), (1 - w) * positions[k - 1] + w * positions[k])
        T_fork = T_fork @ self._T_tip_fork
        data.mocap_pos[self._mocap] = T_fork[:3, 3]
        data.mocap_quat[self._mocap] = quat_wxyz(T_fork[:3, :3])
