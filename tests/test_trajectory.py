"""Task trajectories: FK of the recording, placement, rotation, pose files."""

from __future__ import annotations

import numpy as np
import pytest

from rotclone_sim.constants import SHIPPED_DEMOS
from rotclone_sim.errors import DemoError
from rotclone_sim.motion.trajectory import TaskTrajectory
from rotclone_sim.transforms import rotation_angle_between


def test_from_demo_matches_the_numpy_urdf_chain(pickup_trajectory):
    """MuJoCo FK on the composed Niryo scene against the independent numpy chain."""
    from rotclone_sim.kinematics import niryo_one as niryo_kinematics
    from rotclone_sim.motion.demonstration import Demonstration
    from tests.conftest import PICKUP_DEMO

    demo = Demonstration.from_csv(PICKUP_DEMO)
    T = niryo_kinematics.tip_pose(demo.q)
    T[:, :3, 3] -= demo.slice_center
    assert np.abs(pickup_trajectory.T_slice_tip[:, :3, 3] - T[:, :3, 3]).max() < 1e-9
    assert (
        rotation_angle_between(pickup_trajectory.T_slice_tip[:, :3, :3], T[:, :3, :3]).max() < 1e-9
    )


def test_demo_shape_pierce_tilt_lift(pickup_trajectory):
    """Tines start down above the slice, end horizontal pointing -X, about 15 cm up."""
    T = pickup_trajectory.T_slice_tip
    assert T[0, :3, 2] @ [0, 0, -1] > 0.999
    assert T[-1, :3, 2] @ [-1, 0, 0] > 0.999
    assert T[:, 2, 3].min() < -0.001  # below the slice's mid-plane: pierced
    assert T[-1, 2, 3] - T[:, 2, 3].min() == pytest.approx(0.15, abs=0.01)


def test_rotation_is_about_the_vertical_axis_through_the_slice(pickup_trajectory):
    c = np.array([0.4, -0.2, 0.016])
    a = pickup_trajectory.placed(c, 0.0)
    b = pickup_trajectory.placed(c, 1.1)
    ra = np.linalg.norm(a[:, :2, 3] - c[:2], axis=1)
    rb = np.linalg.norm(b[:, :2, 3] - c[:2], axis=1)
    np.testing.assert_allclose(ra, rb, atol=1e-12)
    np.testing.assert_allclose(a[:, 2, 3], b[:, 2, 3], atol=1e-12)
    # Orientation turned by the same angle about z: z-components of the axes unchanged.
    np.testing.assert_allclose(a[:, 2, :3], b[:, 2, :3], atol=1e-12)
    np.testing.assert_allclose(pickup_trajectory.placed(c, 2 * np.pi), a, atol=1e-12)


def test_sparsified_keeps_steps_small_and_ends(pickup_trajectory):
    sparse = pickup_trajectory.sparsified(0.01, np.radians(5))
    assert len(sparse) < len(pickup_trajectory)
    P = sparse.T_slice_tip[:, :3, 3]
    assert np.linalg.norm(np.diff(P, axis=0), axis=1).max() <= 0.01 + 1e-9
    angles = rotation_angle_between(sparse.T_slice_tip[1:, :3, :3], sparse.T_slice_tip[:-1, :3, :3])
    assert angles.max() <= np.radians(5) + 1e-9
    np.testing.assert_array_equal(
        sparse.T_slice_tip[[0, -1]], pickup_trajectory.T_slice_tip[[0, -1]]
    )


def test_pose_file_round_trip(pickup_trajectory, tmp_path):
    path = pickup_trajectory.to_pose_csv(tmp_path / "poses.csv")
    back = TaskTrajectory.from_pose_csv(path)
    np.testing.assert_allclose(back.T_slice_tip, pickup_trajectory.T_slice_tip, atol=1e-12)
    np.testing.assert_array_equal(back.t, pickup_trajectory.t)


@pytest.mark.parametrize(
    "content, match",
    [
        ("t,x,y,z,qw,qx,qy\n0,0,0,0,1,0,0\n1,0,0,0,1,0,0\n", "column missing"),
        ("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n0,0,0,0,1,0,0,0\n", "row 2 .*field 't'"),
        ("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,nan,0,0,1,0,0,0\n", "row 2 .*field 'x'"),
        ("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,0,0,0,2,0,0,0\n", "row 2, field qw"),
        ("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n", "at least 2"),
        ("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,0,0,0,1,0,0\n", "row 2 .*7 fields"),
    ],
)
def test_malformed_pose_files_raise_one_clear_error(tmp_path, content, match):
    path = tmp_path / "bad.csv"
    path.write_text(content)
    with pytest.raises(DemoError, match=match) as err:
        TaskTrajectory.from_pose_csv(path)
    assert str(path) in str(err.value)


@pytest.mark.parametrize("place_xy", [None, (0.3, -0.2)])
def test_placed_each_is_placed_at_each_angle(place_xy):
    """The (N, T, 4, 4) batch equals ``placed`` one angle at a time, to the bit (without a
    place target it is one array job; with one, the place part turns with each angle)."""
    take = TaskTrajectory.from_file(SHIPPED_DEMOS["place" if place_xy else "tilt"])
    take = take if place_xy is None else take.with_place_target(place_xy)
    center = np.array([0.45, 0.1, 0.03])
    thetas = np.linspace(0, 2 * np.pi, 7, endpoint=False)
    each = take.placed_each(center, thetas)
    np.testing.assert_array_equal(each, np.stack([take.placed(center, th) for th in thetas]))
