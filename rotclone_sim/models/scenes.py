"""Scene composition with dm_control.mjcf: arm + fork + table + cutting board + slice.

World frame: the arm's base frame (z up), the table top at z = 0 with the arm mounted on
it at the origin. The board (``BOARD_SIZE``) lies on the table under the slice, whose
centre is at ``(x, y, SLICE_CENTER_Z)``. The fork is attached at the arm's ``flange`` site
through ``RobotSpec.T_flange_mount``; its names get the prefix ``fork/``.

Slice kinds: ``"flex"`` (the soft flexcomp of ``rotclone_sim.models.tomato``, for physics,
wearing the tomato texture of ``rotclone_sim.models.slice_look``),
``"rigid"`` (a cylinder geom ``slice_proxy`` of the same size on the board body, for fast
planning contacts),
``None`` (no slice).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Literal

import mujoco
import numpy as np
from dm_control import mjcf

from rotclone_sim.constants import (
    BOARD_SIZE,
    BOARD_TOP_Z,
    DEFAULT_SLICE_XY,
    MESH_DIR,
    SCENES_DIR,
    SLICE_DIAMETER,
    SLICE_THICKNESS,
    TABLE_HALF_EXTENT,
    TABLE_THICKNESS,
    TEXTURE_DIR,
)
from rotclone_sim.errors import SceneError
from rotclone_sim.models.board import add_board_geoms
from rotclone_sim.models.fork import build_fork_mjcf
from rotclone_sim.models.plate import PLATE_RADIUS, add_plate
from rotclone_sim.models.robots import RobotSpec, get_robot
from rotclone_sim.models.slice_look import dress_slice
from rotclone_sim.models.tomato import PHYSICS_OPTIONS, TomatoPreset, add_slice, resolve_preset
from rotclone_sim.models.ur5_visuals import Visuals, use_real_visuals
from rotclone_sim.transforms import make_transform, quat_wxyz

SliceKind = Literal["flex", "rigid"] | None

ENVIRONMENT_CONAFFINITY = 3
"""Table and board accept contype bits 1 and 2: bit 2 is the tines' in the physics scene
(``rotclone_sim.physics.skewer``), which pass through the slice but not through the board."""


def _attach_fork(root: mjcf.RootElement, spec: RobotSpec) -> None:
    """Attach the fork model at the flange site, through the mounting transform."""
    flange = root.find("site", "flange")
    if flange is None:
        raise SceneError(f"{spec.mjcf_path}: no site named 'flange'; add it to the robot model")
    T_body_flange = make_transform(_quat_to_mat(flange.quat), flange.pos)
    T_body_mount = T_body_flange @ spec.T_flange_mount
    mount = flange.parent.add(
        "site",
        name="fork_mount",
        pos=T_body_mount[:3, 3],
        quat=quat_wxyz(T_body_mount[:3, :3]),
        group=5,
    )
    mount.attach(build_fork_mjcf(str(MESH_DIR)))


def _quat_to_mat(quat) -> np.ndarray:
    """(3, 3) rotation of an MJCF quat attribute (w x y z); identity when unset."""
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, np.asarray((1, 0, 0, 0) if quat is None else quat, float))
    return R.reshape(3, 3)


def _add_table_and_board(
    root: mjcf.RootElement, slice_xy: tuple[float, float], tiled: bool
) -> None:
    """Table, legs, lights and the board centred at ``slice_xy`` (tiled: ``models.board``)."""
    root.asset.add(
        "texture",
        name="grid",
        type="2d",
        builtin="checker",
        width=512,
        height=512,
        rgb1=(0.25, 0.27, 0.30),
        rgb2=(0.20, 0.22, 0.25),
    )
    root.asset.add("material", name="floor", texture="grid", texrepeat=(8, 8), reflectance=0.1)
    root.asset.add("material", name="table", rgba=(0.55, 0.45, 0.35, 1))
    root.asset.add("material", name="board", rgba=(0.35, 0.55, 0.85, 1))
    world = root.worldbody
    world.add("light", name="key", pos=(0.3, -0.6, 2.0), dir=(-0.1, 0.3, -1), castshadow=True)
    world.add("light", name="fill", pos=(-1.0, 1.0, 1.5), dir=(0.5, -0.5, -1), diffuse=(0.3,) * 3)
    world.add(
        "geom",
        name="floor",
        type="plane",
        size=(3, 3, 0.1),
        pos=(0, 0, -0.75),
        material="floor",
        contype=0,
        conaffinity=0,
    )
    world.add(
        "geom",
        name="table",
        type="box",
        material="table",
        size=(TABLE_HALF_EXTENT, TABLE_HALF_EXTENT, TABLE_THICKNESS / 2),
        pos=(0, 0, -TABLE_THICKNESS / 2),
        conaffinity=ENVIRONMENT_CONAFFINITY,
    )
    leg = TABLE_HALF_EXTENT - 0.06
    for i, (sx, sy) in enumerate([(1, 1), (1, -1), (-1, 1), (-1, -1)]):
        world.add(
            "geom",
            name=f"table_leg_{i}",
            type="box",
            size=(0.03, 0.03, 0.355),
            pos=(sx * leg, sy * leg, -0.395),
            material="table",
            contype=0,
            conaffinity=0,
        )
    board = world.add("body", name="board", pos=(slice_xy[0], slice_xy[1], BOARD_TOP_Z / 2))
    add_board_geoms(board, BOARD_SIZE, tiled, material="board", conaffinity=ENVIRONMENT_CONAFFINITY)


def _add_cameras(root: mjcf.RootElement, slice_xy: tuple[float, float]) -> None:
    """Cameras: ``pickup`` (close, three-quarter view of the board), ``side`` (low, from
    beyond the slice and to its right, looking back at the robot) and ``overview`` (robot
    and slice)."""
    x, y = slice_xy
    heading = np.arctan2(y, x)
    away = np.array([np.cos(heading), np.sin(heading)])  # from the base towards the slice
    left = np.array([-away[1], away[0]])
    center = np.array([x, y])
    p = center + 0.45 * away + 0.35 * left
    root.worldbody.add(
        "camera", name="pickup", pos=(p[0], p[1], 0.40), mode="targetbody", target="board"
    )
    s = center + 0.55 * away - 0.45 * left
    root.worldbody.add(
        "camera", name="side", pos=(s[0], s[1], 0.12), mode="targetbody", target="board"
    )
    mid = root.worldbody.add("body", name="overview_target", pos=(x / 2, y / 2, 0.25))
    o = center / 2 - 1.6 * left + 0.5 * away
    root.worldbody.add(
        "camera", name="overview", pos=(o[0], o[1], 0.9), mode="targetbody", target=mid.name
    )


def _add_plate_cameras(root, slice_xy, plate_xy) -> None:
    """Cameras of a pick-and-place: ``plate`` (close, three-quarter view of the plate, from
    outside the arm's reach) and ``pick_place`` (board and plate, from the side of the line
    between them that is away from the arm)."""
    board, plate = np.asarray(slice_xy, float), np.asarray(plate_xy, float)
    out = plate / max(float(np.linalg.norm(plate)), 1e-9)  # from the base towards the plate
    p = plate + 0.35 * out + 0.2 * np.array([-out[1], out[0]])
    root.worldbody.add(
        "camera", name="plate", pos=(p[0], p[1], 0.30), mode="targetbody", target="plate"
    )
    mid = (board + plate) / 2
    line = plate - board
    side = np.array([-line[1], line[0]]) / max(float(np.linalg.norm(line)), 1e-9)
    if side @ mid < 0:  # look from the side away from the arm's base
        side = -side
    target = root.worldbody.add("body", name="pick_place_target", pos=(mid[0], mid[1], 0.05))
    c = mid + 0.75 * side
    root.worldbody.add(
        "camera", name="pick_place", pos=(c[0], c[1], 0.35), mode="targetbody",
        target=target.name,
    )  # fmt: skip


def build_scene(
    robot: str = "ur5",
    slice_xy: tuple[float, float] | None = None,
    slice_kind: SliceKind = "flex",
    tomato: str | TomatoPreset = "firm",
    visuals: Visuals = "auto",
    slice_size: tuple[float, float] = (SLICE_DIAMETER, SLICE_THICKNESS),
    plate_xy: tuple[float, float] | None = None,
    plate_radius: float = PLATE_RADIUS,
) -> mjcf.RootElement:
    """Compose the scene of one arm picking a slice at ``slice_xy`` (x, y) [m].

    Args:
        robot: a name of ``models.robots.ROBOTS`` or a path to an MJCF arm (``models.user_arm``).
        slice_xy: slice centre on the table; ``DEFAULT_SLICE_XY[robot]`` when None.
        slice_kind: 'flex', 'rigid' or None (see the module docstring).
        tomato: preset (or its name in ``rotclone_sim.models.tomato.PRESETS``) of a 'flex'
            slice; it rests on the board, its centre at half its thickness above it.
        visuals: the UR5's visual meshes (``rotclone_sim.models.ur5_visuals``): 'auto'
            (the real ones when ``make meshes`` has run), 'real' or 'procedural'. Collision
            geoms are the same whichever.
        slice_size: diameter and thickness [m] of a 'rigid' slice (a 'flex' one takes the
            preset's).
        plate_xy: where a plate stands on the table (``models.plate``), None: no plate.
        plate_radius: its radius [m].
    Returns:
        The mjcf root (model name ``<robot>_tomato``); compile with ``compile_scene``.
    """
    spec = get_robot(robot)
    # an MJCF arm of the user's (no default location): the UR5's
    x, y = DEFAULT_SLICE_XY.get(robot, DEFAULT_SLICE_XY["ur5"]) if slice_xy is None else slice_xy
    xy = (float(x), float(y))
    if not all(np.isfinite(xy)) or max(abs(v) for v in xy) > TABLE_HALF_EXTENT - 0.1:
        raise SceneError(
            f"slice_xy: {xy} is off the table; use |x|, |y| <= {TABLE_HALF_EXTENT - 0.1} m"
        )
    root = mjcf.from_path(str(spec.mjcf_path))
    root.model = f"{Path(robot).stem if robot.endswith('.xml') else robot}_tomato"
    if robot == "ur5" and visuals != "procedural":
        if not use_real_visuals(root) and visuals == "real":
            raise SceneError("visuals='real': no UR5 mesh cache; run `make meshes`")
    elif visuals not in ("auto", "real", "procedural"):
        raise SceneError(f"visuals: {visuals!r}; use 'auto', 'real' or 'procedural'")
    root.visual.headlight.set_attributes(ambient=(0.3,) * 3, diffuse=(0.4,) * 3)
    getattr(root.visual, "global").set_attributes(offwidth=1280, offheight=960)
    _attach_fork(root, spec)
    _add_table_and_board(root, xy, tiled=slice_kind == "flex")
    _add_cameras(root, xy)
    if plate_xy is not None:
        add_plate(root, plate_xy, radius=plate_radius)
        _add_plate_cameras(root, xy, plate_xy)
    if slice_kind == "rigid":
        diameter, thickness = slice_size
        root.find("body", "board").add(
            "geom",
            name="slice_proxy",
            type="cylinder",
            pos=(0, 0, BOARD_TOP_Z + thickness / 2 - BOARD_TOP_Z / 2),
            size=(diameter / 2, thickness / 2),
            rgba=(0.85, 0.2, 0.15, 1),
        )
    elif slice_kind == "flex":
        root.option.set_attributes(**PHYSICS_OPTIONS)
        preset = resolve_preset(tomato)
        add_slice(root, (xy[0], xy[1], BOARD_TOP_Z + preset.thickness / 2), preset)
        dress_slice(root)
    elif slice_kind is not None:
        raise SceneError(f"slice_kind: {slice_kind!r}; use 'flex', 'rigid' or None")
    return root


def compile_scene(root: mjcf.RootElement) -> mujoco.MjModel:
    """Compile an mjcf root into an MjModel (assets passed in memory)."""
    return mujoco.MjModel.from_xml_string(root.to_xml_string(), root.get_assets())


def scene_xml(root: mjcf.RootElement, out_dir: Path = SCENES_DIR) -> str:
    """The MJCF text of ``root`` for a file in ``out_dir``, its meshes and textures referenced
    in place in ``assets/meshes`` and ``assets/textures`` (relative paths). Raises SceneError
    when an asset file of the model is not among the files of ``make assets``."""
    xml = root.to_xml_string(precision=17)
    for filename, payload in root.get_assets().items():
        stem = filename.split("-")[0]
        matches = [
            p
            for folder in (MESH_DIR, TEXTURE_DIR)
            for p in folder.rglob(f"{stem}.*")
            if p.read_bytes() == payload
        ]
        if not matches:
            raise SceneError(
                f"{filename}: not found in {MESH_DIR} or {TEXTURE_DIR}; run `make assets`"
            )
        rel = Path(os.path.relpath(matches[0], out_dir)).as_posix()
        xml = xml.replace(f'file="{filename}"', f'file="{rel}"')
    return xml


def export_scene(root: mjcf.RootElement, out_dir: Path = SCENES_DIR) -> Path:
    """Write ``<out_dir>/<model>.xml`` (see ``scene_xml``)."""
    path = Path(out_dir) / f"{root.model}.xml"
    from rotclone_sim.writer import write_text

    return write_text(path, scene_xml(root, Path(out_dir)))
