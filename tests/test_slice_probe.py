"""The fork body's penetration into the slice, against the geometry placed by hand."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from rotclone_sim.models.fork import T_MOUNT_TIP
from rotclone_sim.models.tomato import get_preset
from rotclone_sim.physics.rig import BOARD_TOP, build_rig_model
from rotclone_sim.physics.slice_probe import SliceProbe
from rotclone_sim.transforms import invert, make_transform, quat_wxyz

TOP = BOARD_TOP + 0.008
R_FLAT = np.column_stack([(0, -1, 0), (0, 0, 1), (-1, 0, 0)]).astype(float)
"""Tip frame with the tines flat along -X, face up (the end of the tilt)."""


def _probe_at(tip_xyz) -> float:
    model = build_rig_model(get_preset("firm"), 0.002, (5, 5, 1))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    probe = SliceProbe(model, data)
    T = make_transform(R_FLAT, np.asarray(tip_xyz, float)) @ invert(T_MOUNT_TIP)
    mocap = model.body_mocapid[model.body("fork/").id]
    data.mocap_pos[mocap], data.mocap_quat[mocap] = T[:3, 3], quat_wxyz(T[:3, :3])
    mujoco.mj_kinematics(model, data)
    return probe.fork_penetration(data)


def test_a_palm_laid_into_the_slice_measures_its_depth():
    """The palm (3 mm thick, at the tines' roots) flat with its lower face 2 mm below the
    slice's top, its centre 12 mm from the slice's centre: 2 mm deep (1 mm sampling)."""
    palm_half = 0.0015
    assert _probe_at((-0.030, 0.0, TOP - 0.002 + palm_half)) == pytest.approx(0.002, abs=2e-4)


def test_a_palm_above_the_slice_measures_nothing():
    assert _probe_at((-0.030, 0.0, TOP + 0.003)) == 0.0
    assert _probe_at((0.0, 0.2, TOP)) == 0.0  # far beside it


def test_the_bend_is_the_largest_distance_from_the_least_squares_plane():
    """The compiled bend against the SVD's plane, on points scattered about a tilted,
    curved sheet."""
    from rotclone_sim.physics.slice_probe import _plane_distance

    rng = np.random.default_rng(4)
    xy = rng.uniform(-0.03, 0.03, (400, 2))
    sheet = np.column_stack([xy, 0.002 * np.sin(60 * xy[:, 0]) + rng.normal(0, 1e-4, 400)])
    R = make_transform(np.linalg.qr(rng.normal(size=(3, 3)))[0], np.zeros(3))[:3, :3]
    points = sheet @ R.T + (0.4, 0.1, 0.02)
    centred = points - points.mean(axis=0)
    normal = np.linalg.svd(centred, full_matrices=False)[2][2]
    want = np.abs(centred @ normal).max()
    assert want > 5e-4  # the curve, well above the 0.1 mm scatter
    assert _plane_distance(points) == pytest.approx(want, rel=1e-12)
