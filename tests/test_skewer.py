"""The skewer model on a standalone scene: board, slice and a fork driven by a mocap weld.

The fork hangs on a free joint with gravity compensation; a weld to a mocap body moves it
along the demo tip path (slice frame, origin at the slice centre): tines down at x = -0.020,
descend until the tips are 2.5 mm above the board, then either tilt +90 deg about world Y
through the tips over 2 s and lift 0.15 m (``tilt``), or lift 0.15 m at once (``vertical``);
then hold 1 s. The whole path can be turned about the vertical through the slice centre
(the planner's rotations) and shifted sideways (a miss).
"""

from __future__ import annotations

import functools
import time
from collections import Counter
from dataclasses import dataclass

import mujoco
import numpy as np
import pytest
from dm_control import mjcf

from rotclone_sim.constants import MESH_DIR, TINE_LENGTH
from rotclone_sim.errors import SceneError
from rotclone_sim.models import tomato
from rotclone_sim.models.fork import T_MOUNT_TIP, build_fork_mjcf
from rotclone_sim.physics import skewer
from rotclone_sim.transforms import invert, make_transform, quat_wxyz, rot_y, rot_z
from tests.conftest import BOARD_TOP, board_and_slice_root

SLICE_CENTER = np.array([0.0, 0.0, BOARD_TOP + 0.004])
R_TINES_DOWN = np.column_stack([(0, -1, 0), (-1, 0, 0), (0, 0, -1)]).astype(float)
"""Tip frame with the tines down; +90 deg about Y turns it to tines along -X, face up."""
T_SETTLE, T_DESCEND, T_PAUSE, T_TILT, T_LIFT, T_HOLD = 0.3, 1.0, 0.2, 2.0, 1.5, 1.0
LIFT = 0.15


def build_scene(preset: tomato.TomatoPreset) -> mujoco.MjModel:
    """Board, slice, and the fork on a free joint welded to the mocap body ``target``."""
    root = board_and_slice_root(preset, "skewer_test")
    # conaffinity 3: the tines (contype 2) touch the board and table, the slice does not.
    root.worldbody.add("geom", name="table", type="plane", size=(0.5, 0.5, 0.01), conaffinity=3)
    fork = build_fork_mjcf(str(MESH_DIR))
    fork_body = fork.find("body", "fork")
    fork_body.gravcomp = 1
    root.worldbody.attach(fork).add("freejoint")
    target = root.worldbody.add("body", name="target", mocap="true")
    root.equality.add(
        "weld",
        name="drive",
        body1=target,
        body2=fork_body,
        relpose=(0, 0, 0, 1, 0, 0, 0),
        solref=(0.004, 1.0),
        solimp=(0.99, 0.999, 0.001, 0.5, 2.0),
    )
    skewer.add_skewer_constraints(root, preset)
    return mujoco.MjModel.from_xml_string(root.to_xml_string(), root.get_assets())


def _ease(u: float) -> float:
    """Smooth 0 -> 1 over u in [0, 1] (zero speed at both ends)."""
    return 0.5 - 0.5 * np.cos(np.pi * np.clip(u, 0.0, 1.0))


def tip_pose(t: float, variant: str, theta: float, shift: np.ndarray):
    """World position (3,) and rotation (3, 3) of the fork tip at time t [s]."""
    above = np.array([-0.020, 0.0, 0.030]) + shift
    bottom = np.array([-0.020, 0.0, -0.0015]) + shift
    p = above + (bottom - above) * _ease((t - T_SETTLE) / T_DESCEND)
    R = R_TINES_DOWN
    t_lift = T_SETTLE + T_DESCEND + T_PAUSE
    if variant == "tilt":
        R = rot_y(0.5 * np.pi * _ease((t - t_lift) / T_TILT)) @ R
        t_lift += T_TILT
    p = p + np.array([0.0, 0.0, LIFT]) * _ease((t - t_lift) / T_LIFT)
    Rz = rot_z(theta)
    return SLICE_CENTER + Rz @ p, Rz @ R


def duration(variant: str) -> float:
    """Length of the run [s]."""
    tilt = T_TILT if variant == "tilt" else 0.0
    return T_SETTLE + T_DESCEND + T_PAUSE + tilt + T_LIFT + T_HOLD


@dataclass(frozen=True)
class Run:
    """Outcome of one scripted pickup."""

    com: np.ndarray
    tip: np.ndarray
    tine_root: np.ndarray
    events: Counter
    held: int
    finite: bool
    warnings: list[int]
    min_volume_ratio: float
    max_capture_error: float
    real_time_factor: float


class MaterialJacobian:
    """Determinant of the trilinear map at the slice's vertices (its material points).

    The slice is trilinear: material is turned inside out where the map from the rest grid
    to the current nodes has a non-positive Jacobian determinant, so that is evaluated at
    every flex vertex. (The tetrahedra of the rendered vertex mesh include slivers from the
    centre to the rim whose sign flips under sub-millimetre strain, and the grid corners
    outside the disc hold no material; neither is a useful test.)

    Args:
        rest_nodes: (nx, ny, nz, 3) node positions at rest [m].
        rest_verts: (n, 3) vertex positions at rest [m].
    """

    def __init__(self, rest_nodes: np.ndarray, rest_verts: np.ndarray) -> None:
        cells = np.array(rest_nodes.shape[:3]) - 1
        size = (rest_nodes[-1, -1, -1] - rest_nodes[0, 0, 0]) / cells
        s = (rest_verts - rest_nodes[0, 0, 0]) / size
        self._cell = np.clip(np.floor(s).astype(int), 0, cells - 1)
        self._uvw = s - self._cell
        self._det0 = self.det(rest_nodes)

    def det(self, nodes: np.ndarray) -> np.ndarray:
        """(n,) Jacobian determinant at each vertex for nodes (nx, ny, nz, 3)."""
        i, j, k = self._cell.T
        c = {(a, b, e): nodes[i + a, j + b, k + e] for a in (0, 1) for b in (0, 1) for e in (0, 1)}
        u, v, w = (x[:, None] for x in self._uvw.T)
        wu, wv, ww = (1 - u, u), (1 - v, v), (1 - w, w)
        pairs = [(0, 0), (0, 1), (1, 0), (1, 1)]
        du = sum(wv[b] * ww[e] * (c[1, b, e] - c[0, b, e]) for b, e in pairs)
        dv = sum(wu[a] * ww[e] * (c[a, 1, e] - c[a, 0, e]) for a, e in pairs)
        dw = sum(wu[a] * wv[b] * (c[a, b, 1] - c[a, b, 0]) for a, b in pairs)
        return np.linalg.det(np.stack([du, dv, dw], axis=-1))

    def ratio(self, nodes: np.ndarray) -> np.ndarray:
        """(n,) determinant now over at rest: 1 undeformed in volume, <= 0 inverted."""
        return self.det(nodes) / self._det0


@functools.cache
def run(preset_name: str, variant: str, theta_deg: float = 0.0, shift_y: float = 0.0) -> Run:
    """Simulate one pickup; cached, so each scenario runs once per session."""
    preset = tomato.get_preset(preset_name)
    m = build_scene(preset)
    d = mujoco.MjData(m)
    fork = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "fork/fork")
    mocap = m.body_mocapid[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "target")]
    free_q = m.jnt_qposadr[m.body_jntadr[m.body_parentid[fork]]]
    T_tip_fork = invert(T_MOUNT_TIP)
    theta, shift = np.deg2rad(theta_deg), np.array([0.0, shift_y, 0.0])

    def drive(t: float) -> np.ndarray:
        T = make_transform(*reversed(tip_pose(t, variant, theta, shift))) @ T_tip_fork
        d.mocap_pos[mocap], d.mocap_quat[mocap] = T[:3, 3], quat_wxyz(T[:3, :3])
        return T

    T0 = drive(0.0)
    d.qpos[free_q : free_q + 3], d.qpos[free_q + 3 : free_q + 7] = T0[:3, 3], quat_wxyz(T0[:3, :3])
    mujoco.mj_forward(m, d)
    sk = skewer.Skewer(m, d, preset)
    shape = tomato.node_grid_shape()
    node_ids = [
        mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"slice_{i}_{j}_{k}")
        for i in range(shape[0])
        for j in range(shape[1])
        for k in range(shape[2])
    ]
    jac = MaterialJacobian(d.xpos[node_ids].reshape(*shape, 3), d.flexvert_xpos.copy())
    min_ratio, max_err = np.inf, 0.0
    just_captured: list[int] = []
    n_steps = int(round(duration(variant) / m.opt.timestep))
    start = time.perf_counter()
    for step in range(n_steps):
        drive(d.time)
        mujoco.mj_step(m, d)
        if just_captured:  # constraint error one step after switching on: no snap
            rows = np.isin(d.efc_id[: d.ne], just_captured)
            max_err = max(max_err, float(np.abs(d.efc_pos[: d.ne][rows]).max(initial=0.0)))
        events = sk.step_update(m, d)
        just_captured = [
            mujoco.mj_name2id(
                m, mujoco.mjtObj.mjOBJ_EQUALITY, "skewer_slice_{}_{}_{}".format(*e.node)
            )
            for e in events
            if e.kind == "capture"
        ]
        if step % 10 == 0:
            ratio = jac.ratio(d.xpos[node_ids].reshape(*shape, 3))
            min_ratio = min(min_ratio, float(ratio.min()))
    rtf = n_steps * m.opt.timestep / (time.perf_counter() - start)
    site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "fork/tip")
    tip, R_tip = d.site_xpos[site], d.site_xmat[site].reshape(3, 3)
    com = d.xipos[m.flex_nodebodyid].T @ m.body_mass[m.flex_nodebodyid] / preset.mass
    return Run(
        com=com,
        tip=tip.copy(),
        tine_root=tip - TINE_LENGTH * R_tip[:, 2],
        events=Counter(e.kind for e in sk.events),
        held=sk.captured_count,
        finite=bool(np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.qvel))),
        warnings=[w.number for w in d.warning],
        min_volume_ratio=min_ratio,
        max_capture_error=max_err,
        real_time_factor=rtf,
    )


def distance_to_tines(r: Run) -> float:
    """Distance [m] from the slice's centre of mass to the tine centre line (root to tip)."""
    seg = r.tip - r.tine_root
    u = np.clip((r.com - r.tine_root) @ seg / (seg @ seg), 0.0, 1.0)
    return float(np.linalg.norm(r.com - (r.tine_root + u * seg)))


def assert_clean(r: Run) -> None:
    assert r.finite
    assert r.warnings == [0] * len(r.warnings)
    assert r.min_volume_ratio > 0.0  # no material of the slice turned inside out
    assert r.max_capture_error < 5e-4  # a capture does not snap the node [m]


def test_material_jacobian_sees_scaling_and_mirroring():
    grid = np.stack(
        np.meshgrid(*(np.linspace(-1, 1, n) for n in (6, 6, 2)), indexing="ij"), axis=-1
    )
    points = np.random.default_rng(0).uniform(-0.9, 0.9, (50, 3))
    jac = MaterialJacobian(grid, points)
    assert np.allclose(jac.ratio(2.0 * grid), 8.0)
    assert np.allclose(jac.ratio(grid * np.array([1.0, 1.0, -1.0])), -1.0)


def test_model_has_inactive_connects_per_node_and_a_carrier():
    preset = tomato.get_preset("firm")
    m = build_scene(preset)
    n_nodes = int(np.prod(tomato.node_grid_shape()))
    connects = m.eq_type == mujoco.mjtEq.mjEQ_CONNECT
    assert connects.sum() == n_nodes and not m.eq_active0[connects].any()
    j = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "fork/skewer_carrier_slide")
    assert m.dof_frictionloss[m.jnt_dofadr[j]] == pytest.approx(preset.hold_limit)
    tine = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "fork/tine_0")
    assert m.geom_contype[tine] == skewer.TINE_CONTYPE


def test_add_skewer_constraints_names_the_missing_parts():
    preset = tomato.get_preset("firm")
    root = mjcf.RootElement()
    with pytest.raises(SceneError, match="fork_body"):
        skewer.add_skewer_constraints(root, preset)
    root.worldbody.attach(build_fork_mjcf(str(MESH_DIR)))
    with pytest.raises(SceneError, match="add_slice"):
        skewer.add_skewer_constraints(root, preset)


def test_skewer_needs_the_constraints():
    root = mjcf.RootElement()
    root.option.set_attributes(**tomato.PHYSICS_OPTIONS)
    root.worldbody.attach(build_fork_mjcf(str(MESH_DIR)))
    tomato.add_slice(root, SLICE_CENTER, tomato.get_preset("firm"))
    m = mujoco.MjModel.from_xml_string(root.to_xml_string(), root.get_assets())
    with pytest.raises(SceneError, match="add_skewer_constraints"):
        skewer.Skewer(m, mujoco.MjData(m), tomato.get_preset("firm"))


@pytest.mark.parametrize("preset", ["firm", "ripe"])
def test_tilt_then_lift_carries_the_slice(preset):
    r = run(preset, "tilt")
    assert_clean(r)
    assert r.com[2] >= BOARD_TOP + 0.05
    assert distance_to_tines(r) < 0.03
    assert np.linalg.norm(r.com - r.tip) < 0.04
    assert r.held >= 8  # resting on a row of material along the tines, not a few points
    print(f"\n{preset} tilt: real-time factor {r.real_time_factor:.2f}, events {dict(r.events)}")


def test_vertical_lift_keeps_a_firm_slice():
    r = run("firm", "vertical")
    assert_clean(r)
    assert r.com[2] >= BOARD_TOP + 0.05
    assert r.held > 0


def test_vertical_lift_loses_a_ripe_slice():
    r = run("ripe", "vertical")
    assert_clean(r)
    assert r.events["slip"] > 0 and r.held == 0
    assert r.com[2] < SLICE_CENTER[2] + 0.002  # back on the board
    assert np.linalg.norm(r.com - r.tip) > 0.1


def test_a_pierce_beside_the_slice_captures_nothing():
    r = run("firm", "tilt", shift_y=0.05)
    assert_clean(r)
    assert sum(r.events.values()) == 0
    assert np.linalg.norm(r.com - SLICE_CENTER) < 1e-3


@pytest.mark.slow
@pytest.mark.parametrize("theta_deg", [20.0, 45.0])
@pytest.mark.parametrize("preset", ["firm", "ripe"])
def test_behaviour_holds_for_turned_paths(preset, theta_deg):
    """The node grid is fixed to the world; the planner turns the path about the slice."""
    tilt, vertical = run(preset, "tilt", theta_deg), run(preset, "vertical", theta_deg)
    for r in (tilt, vertical):
        assert_clean(r)
    assert tilt.com[2] >= BOARD_TOP + 0.05 and distance_to_tines(tilt) < 0.03
    if preset == "firm":
        assert vertical.com[2] >= BOARD_TOP + 0.05
    else:
        assert vertical.held == 0 and vertical.com[2] < SLICE_CENTER[2] + 0.002
