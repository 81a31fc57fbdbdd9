"""The skewer model on a standalone scene: board, slice and a fork driven by a mocap weld.

The fork hangs on a free joint with gravity compensation; a weld to a mocap body moves it
along the demo tip path (slice frame, origin at the slice centre): tines down at x = -0.020,
descend until the tips are ``depth`` below the slice's top (5.5 mm: 2.5 mm above the board,
as the shipped demo), then either tilt +90 deg about world Y through the tips over 2 s and
lift 0.15 m (``tilt``), or lift 0.15 m at once (``vertical``); then hold 1 s. The whole path
can be turned about the vertical through the slice centre (the planner's rotations) and
shifted sideways (a miss); the slice's node grid can be turned under it; the lift can run at
a constant acceleration instead of the smooth profile.
"""

from __future__ import annotations

import functools
import time
from collections import Counter
from dataclasses import dataclass, replace

import mujoco
import numpy as np
import pytest
from dm_control import mjcf

from rotclone_sim.constants import MESH_DIR, TINE_LENGTH
from rotclone_sim.errors import SceneError
from rotclone_sim.models import tomato
from rotclone_sim.models.fork import T_MOUNT_TIP, build_fork_mjcf
from rotclone_sim.physics import skewer, tissue
from rotclone_sim.transforms import invert, make_transform, quat_wxyz, rot_y, rot_z
from tests.conftest import BOARD_TOP, board_and_slice_root

SLICE_CENTER = np.array([0.0, 0.0, BOARD_TOP + 0.004])
R_TINES_DOWN = np.column_stack([(0, -1, 0), (-1, 0, 0), (0, 0, -1)]).astype(float)
"""Tip frame with the tines down; +90 deg about Y turns it to tines along -X, face up."""
T_SETTLE, T_DESCEND, T_PAUSE, T_TILT, T_LIFT, T_HOLD = 0.3, 1.0, 0.2, 2.0, 1.5, 1.0
LIFT = 0.15
DEMO_DEPTH = 0.0055
"""Depth of the tips below the slice's top at the bottom of the shipped demo's pierce [m]."""
ACCEL_LIFT = 0.08
"""Height of a constant-acceleration lift: accelerate over half, brake over half [m]."""


def build_scene(preset: tomato.TomatoPreset, slice_yaw: float = 0.0) -> mujoco.MjModel:
    """Board, slice, and the fork on a free joint welded to the mocap body ``target``."""
    root = board_and_slice_root(preset, "skewer_test", slice_yaw)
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


def _lift_height(t: float, accel: float | None) -> float:
    """Lift height [m] at t [s] after the lift starts: the smooth ``LIFT`` profile, or
    ``ACCEL_LIFT`` at a constant acceleration ``accel`` [m/s^2] then the same braking."""
    if accel is None:
        return LIFT * _ease(t / T_LIFT)
    half = np.sqrt(ACCEL_LIFT / accel)  # time to cover half the lift from rest
    t = np.clip(t, 0.0, 2 * half)
    if t <= half:
        return 0.5 * accel * t**2
    return ACCEL_LIFT - 0.5 * accel * (2 * half - t) ** 2


def tip_pose(
    t: float,
    variant: str,
    theta: float,
    shift: np.ndarray,
    depth: float = DEMO_DEPTH,
    accel: float | None = None,
):
    """World position (3,) and rotation (3, 3) of the fork tip at time t [s]."""
    above = np.array([-0.020, 0.0, 0.030]) + shift
    bottom = np.array([-0.020, 0.0, 0.004 - depth]) + shift
    p = above + (bottom - above) * _ease((t - T_SETTLE) / T_DESCEND)
    R = R_TINES_DOWN
    t_lift = T_SETTLE + T_DESCEND + T_PAUSE
    if variant == "tilt":
        R = rot_y(0.5 * np.pi * _ease((t - t_lift) / T_TILT)) @ R
        t_lift += T_TILT
    p = p + np.array([0.0, 0.0, _lift_height(t - t_lift, accel)])
    Rz = rot_z(theta)
    return SLICE_CENTER + Rz @ p, Rz @ R


def duration(variant: str) -> float:
    """Length of the run [s] (a constant-acceleration lift ends within ``T_LIFT``)."""
    tilt = T_TILT if variant == "tilt" else 0.0
    return T_SETTLE + T_DESCEND + T_PAUSE + tilt + T_LIFT + T_HOLD


@dataclass(frozen=True)
class Run:
    """Outcome of one scripted pickup."""

    pierce_embedded: np.ndarray
    pierce_hold: float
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
def run(
    preset_name: str,
    variant: str,
    theta_deg: float = 0.0,
    shift_y: float = 0.0,
    depth: float = DEMO_DEPTH,
    slice_yaw_deg: float = 0.0,
    grip_modulus: float | None = None,
    accel: float | None = None,
) -> Run:
    """Simulate one pickup; cached, so each scenario runs once per session."""
    preset = tomato.get_preset(preset_name)
    if grip_modulus is not None:
        preset = replace(preset, tissue_modulus=grip_modulus)
    m = build_scene(preset, np.deg2rad(slice_yaw_deg))
    d = mujoco.MjData(m)
    fork = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "fork/fork")
    mocap = m.body_mocapid[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "target")]
    free_q = m.jnt_qposadr[m.body_jntadr[m.body_parentid[fork]]]
    T_tip_fork = invert(T_MOUNT_TIP)
    theta, shift = np.deg2rad(theta_deg), np.array([0.0, shift_y, 0.0])

    def drive(t: float) -> np.ndarray:
        pose = tip_pose(t, variant, theta, shift, depth, accel)
        T = make_transform(*reversed(pose)) @ T_tip_fork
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
    to_grid = rot_z(np.deg2rad(slice_yaw_deg))  # world -> the node grid's axes: x @ to_grid
    jac = MaterialJacobian(
        (d.xpos[node_ids] @ to_grid).reshape(*shape, 3), d.flexvert_xpos @ to_grid
    )
    min_ratio, max_err = np.inf, 0.0
    just_captured: list[int] = []
    n_steps = int(round(duration(variant) / m.opt.timestep))
    pierce_step = int(round((T_SETTLE + T_DESCEND + 0.5 * T_PAUSE) / m.opt.timestep))
    start = time.perf_counter()
    for step in range(n_steps):
        drive(d.time)
        mujoco.mj_step(m, d)
        if just_captured:  # constraint error one step after switching on: no snap
            rows = np.isin(d.efc_id[: d.ne], just_captured)
            max_err = max(max_err, float(np.abs(d.efc_pos[: d.ne][rows]).max(initial=0.0)))
        events = sk.step_update(m, d)
        if step == pierce_step:
            pierce_embedded, pierce_hold = sk.embedded.copy(), sk.hold_n
        just_captured = [
            mujoco.mj_name2id(
                m, mujoco.mjtObj.mjOBJ_EQUALITY, "skewer_slice_{}_{}_{}".format(*e.node)
            )
            for e in events
            if e.kind == "capture"
        ]
        if step % 10 == 0:
            ratio = jac.ratio((d.xpos[node_ids] @ to_grid).reshape(*shape, 3))
            min_ratio = min(min_ratio, float(ratio.min()))
    rtf = n_steps * m.opt.timestep / (time.perf_counter() - start)
    site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "fork/tip")
    tip, R_tip = d.site_xpos[site], d.site_xmat[site].reshape(3, 3)
    com = d.xipos[m.flex_nodebodyid].T @ m.body_mass[m.flex_nodebodyid] / preset.mass
    return Run(
        pierce_embedded=pierce_embedded,
        pierce_hold=pierce_hold,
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
    assert m.dof_frictionloss[m.jnt_dofadr[j]] == 0.0  # nothing embedded, no hold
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


@pytest.mark.parametrize("preset", ["firm", "ripe"])
def test_hold_after_the_pierce_is_friction_per_length_times_depth(preset):
    """Hand calculation: four tines 5.5 mm deep hold f_l * 4 * 5.5 mm (docs/physics.md)."""
    p = tomato.get_preset(preset)
    r = run(preset, "tilt")
    # within 0.4 mm: the flesh gives a little under the pierce
    np.testing.assert_allclose(r.pierce_embedded, DEMO_DEPTH, atol=4e-4)
    f_l = tissue.friction_per_length(p.tissue_modulus, p.steel_friction)
    assert r.pierce_hold == pytest.approx(f_l * r.pierce_embedded.sum())
    assert r.pierce_hold == pytest.approx(f_l * 4 * DEMO_DEPTH, rel=0.07)


@pytest.mark.parametrize("preset", ["firm", "ripe"])
def test_vertical_lift_releases_the_slice(preset):
    """The calibration: even a firm slice slides off four tines 5.5 mm deep (their hold,
    f_l * 22 mm, is below its weight; only a pierce through the whole thickness at the
    nominal modulus would hold it)."""
    p = tomato.get_preset(preset)
    f_l = tissue.friction_per_length(p.tissue_modulus, p.steel_friction)
    assert f_l * 4 * DEMO_DEPTH < p.weight
    r = run(preset, "vertical")
    assert_clean(r)
    assert r.events["slip"] > 0 and r.held == 0
    assert r.com[2] < SLICE_CENTER[2] + 0.002  # back on the board
    assert np.linalg.norm(r.com - r.tip) > 0.1


def test_a_prick_then_a_vertical_lift_holds_nothing():
    """Negative control: 0.5 mm deep (0.74 mm measured: the top face sits 0.3 mm high),
    the four tines hold 0.03 N of a 0.245 N slice."""
    r = run("firm", "vertical", depth=0.0005)
    assert_clean(r)
    assert r.held == 0 and r.com[2] < SLICE_CENTER[2] + 0.002
    # the slice's top face sits about 0.3 mm above its nominal height (vertex radius)
    assert np.all(r.pierce_embedded < 0.001)
    assert r.pierce_hold < 0.2 * tomato.get_preset("firm").weight  # under a fifth


def test_hovering_above_the_slice_touches_nothing():
    """Negative control: the whole take 2 cm above the slice's top."""
    r = run("firm", "tilt", depth=-0.02)
    assert_clean(r)
    assert sum(r.events.values()) == 0 and r.pierce_hold == 0.0
    assert np.linalg.norm(r.com - SLICE_CENTER) < 1e-3


GRIPPY_MODULUS = 1.2e6
"""A flesh modulus above the published range [Pa] (grip only: the flex is unchanged), at
which four tines 5.5 mm deep hold a 25 g slice at rest: 0.51 N > 0.245 N."""


def _accel_threshold(preset: tomato.TomatoPreset) -> float:
    """Lift acceleration [m/s^2] at which the inertial load of the slice on vertical tines
    at the demo depth beats the hold computed from docs/physics.md."""
    f_l = tissue.friction_per_length(preset.tissue_modulus, preset.steel_friction)
    return f_l * 4 * DEMO_DEPTH / preset.mass - tissue.STANDARD_GRAVITY


@pytest.mark.parametrize(("factor", "kept"), [(0.3, True), (2.0, False)])
def test_lift_acceleration_above_the_hold_drops_the_slice(factor, kept):
    """With a grip that holds the slice on vertical tines at rest, a lift at 0.3x the
    computed threshold acceleration (10.4 m/s^2) keeps it, one at 2x slides it off."""
    p = replace(tomato.get_preset("firm"), tissue_modulus=GRIPPY_MODULUS)
    a = factor * _accel_threshold(p)
    assert a > 0
    r = run("firm", "vertical", grip_modulus=GRIPPY_MODULUS, accel=a)
    assert_clean(r)
    if kept:
        assert r.held > 0 and r.com[2] >= BOARD_TOP + 0.05
    else:
        assert r.held == 0 and r.com[2] < SLICE_CENTER[2] + 0.002


def test_a_pierce_beside_the_slice_captures_nothing():
    r = run("firm", "tilt", shift_y=0.05)
    assert_clean(r)
    assert sum(r.events.values()) == 0
    assert np.linalg.norm(r.com - SLICE_CENTER) < 1e-3


@pytest.mark.parametrize("yaw_deg", [30.0])
def test_turning_the_slice_grid_leaves_the_outcome(yaw_deg):
    """The skewer works in the slice's own frame: a node grid turned under the same path
    gives the same outcomes and the same hold."""
    for variant in ("tilt", "vertical"):
        straight, turned = run("firm", variant), run("firm", variant, slice_yaw_deg=yaw_deg)
        assert_clean(turned)
        assert (turned.held > 0) == (straight.held > 0)
        assert turned.pierce_hold == pytest.approx(straight.pierce_hold, rel=0.05)
        assert abs(turned.com[2] - straight.com[2]) < 0.01


@pytest.mark.slow
@pytest.mark.parametrize("theta_deg", [20.0, 45.0])
@pytest.mark.parametrize("preset", ["firm", "ripe"])
def test_behaviour_holds_for_turned_paths(preset, theta_deg):
    """The node grid is fixed to the world; the planner turns the path about the slice."""
    tilt, vertical = run(preset, "tilt", theta_deg), run(preset, "vertical", theta_deg)
    for r in (tilt, vertical):
        assert_clean(r)
    assert tilt.com[2] >= BOARD_TOP + 0.05 and distance_to_tines(tilt) < 0.03
    assert vertical.held == 0 and vertical.com[2] < SLICE_CENTER[2] + 0.002
