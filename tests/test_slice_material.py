"""Material coordinates of the slice against MuJoCo's own trilinear interpolation."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from rotclone_sim.errors import SceneError
from rotclone_sim.models import tomato
from rotclone_sim.physics.slice_material import SliceMaterial
from tests.conftest import board_and_slice_root


@pytest.fixture(scope="module")
def deformed():
    """The slice with every node moved by 1.5 mm (sd): strains beyond a pickup's."""
    preset = tomato.get_preset("firm")
    root = board_and_slice_root(preset, slice_yaw=0.3)
    model = mujoco.MjModel.from_xml_string(root.to_xml_string())
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    material = SliceMaterial(model, data)
    rng = np.random.default_rng(0)
    for body in material.nodes:
        adr = model.jnt_qposadr[model.body_jntadr[body]]
        data.qpos[adr : adr + 3] += rng.normal(0.0, 0.0015, 3)
    mujoco.mj_forward(model, data)
    return model, data, material


def test_positions_are_mujocos_vertices(deformed):
    """The flex's vertices are material points: ``positions`` of their rest coordinates
    is MuJoCo's ``flexvert_xpos``."""
    model, data, material = deformed
    got = material.positions(model.flex_vert0, material.node_positions(data))
    np.testing.assert_allclose(got, data.flexvert_xpos, atol=1e-12)


def test_locate_inverts_positions_inside_the_slice(deformed):
    model, data, material = deformed
    u = np.random.default_rng(1).uniform(0.0, 1.0, (300, 3))
    nodes = material.node_positions(data)
    np.testing.assert_allclose(material.locate(material.positions(u, nodes), nodes), u, atol=1e-9)


def test_the_rigid_fit_is_kabsch(deformed):
    """The compiled fit recovers a rigid motion of the rest grid, and on the deformed slice
    it is the Kabsch fit written out in numpy."""
    _, data, material = deformed
    q, r = np.linalg.qr(np.random.default_rng(4).normal(size=(3, 3)))
    R = q * np.sign(np.diag(r))
    R *= np.sign(np.linalg.det(R))
    t = np.array([0.3, -0.1, 0.05])
    got_R, got_t = material.rigid_fit(material.rest @ R.T + t)
    np.testing.assert_allclose(got_R, R, atol=1e-12)
    np.testing.assert_allclose(got_t, t, atol=1e-12)
    nodes = material.node_positions(data)
    centred = material.rest - material.rest.mean(axis=0)
    U, _, Vt = np.linalg.svd(centred.T @ (nodes - nodes.mean(axis=0)))
    want = Vt.T @ np.diag([1.0, 1.0, np.sign(np.linalg.det(Vt.T @ U.T))]) @ U.T
    np.testing.assert_allclose(material.rigid_fit(nodes)[0], want, atol=1e-12)


def test_the_depth_bound_is_never_below_the_located_depth(deformed):
    """``depth_bound`` (no Newton) against the depth of the located point, for world points
    in and around the deformed slice: never below it where the point is in the flesh,
    within a few node displacements of it, and negative for points well outside (what lets
    the probe skip them)."""
    model, data, material = deformed
    nodes = material.node_positions(data)
    rng = np.random.default_rng(2)
    inside = material.positions(rng.uniform(0.0, 1.0, (300, 3)), nodes)
    around = nodes.mean(axis=0) + rng.uniform(-0.06, 0.06, (600, 3))
    points = np.vstack([inside, around])
    fit = material.rigid_fit(nodes)
    bound = material.depth_bound(points, nodes, fit)
    R, t = fit  # the bound in numpy: the rigid guess's depth plus the nodes' reach
    reach = np.sqrt(((nodes - (material.rest @ R.T + t)) ** 2).sum(axis=1).max())
    guess = ((points - t) @ R - material.lo) / material.size
    np.testing.assert_allclose(bound, material.depth(guess) + reach, rtol=0, atol=1e-15)
    depth = material.depth(material.locate(points, nodes, fit))
    found = np.isfinite(depth)
    assert found.sum() > 600 and (depth[found] > 0).sum() > 100
    flesh = found & (depth > 0)  # only there is it a bound (outside, the map extrapolates)
    assert np.all(bound[flesh] >= depth[flesh])
    assert np.all(bound[flesh] - depth[flesh] < 0.02)  # 1.5 mm sd moves: a loose bound
    assert (bound < 0).sum() > 200


def test_depth_of_the_rest_cylinder():
    """Inside: the nearer of rim and face; the centre lies half a thickness deep."""
    root = board_and_slice_root(tomato.get_preset("ripe"))
    model = mujoco.MjModel.from_xml_string(root.to_xml_string())
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    m = SliceMaterial(model, data)
    centre, rim, corner = [0.5, 0.5, 0.5], [1.0, 0.5, 0.5], [1.0, 1.0, 0.5]
    depth = m.depth(np.array([centre, rim, corner]))
    assert depth[0] == pytest.approx(m.half_thickness)
    assert depth[1] == pytest.approx(0.0, abs=1e-12)
    assert depth[2] < 0  # the grid's corner is outside the disc
    u = np.random.default_rng(7).uniform(-0.2, 1.2, (500, 3))
    xi = (u - 0.5) * m.size  # the depth in numpy, the compiled one's oracle
    want = np.minimum(m.radius - np.hypot(xi[:, 0], xi[:, 1]), m.half_thickness - np.abs(xi[:, 2]))
    np.testing.assert_array_equal(m.depth(u), want)


def test_needs_a_trilinear_flex():
    root = board_and_slice_root(tomato.get_preset("firm"))
    model = mujoco.MjModel.from_xml_string(root.to_xml_string())
    data = mujoco.MjData(model)
    with pytest.raises(SceneError, match="add_slice"):
        SliceMaterial(model, data, "no_such_flex")


def test_outside_the_nodes_box_by_a_margin(deformed):
    """``outside``: every point beyond the nodes' box plus the margin along some axis; one
    point within it (or inside the slice) is enough to say no."""
    _, data, material = deformed
    nodes = material.node_positions(data)
    lo, hi = nodes.min(axis=0), nodes.max(axis=0)
    centre = (lo + hi) / 2
    beyond = np.array([[hi[0] + 0.011, centre[1], centre[2]], [centre[0], lo[1] - 0.012, hi[2]]])
    assert material.outside(beyond, nodes, 0.010)
    assert not material.outside(beyond, nodes, 0.0115)  # the first lies within that margin
    assert not material.outside(np.vstack([beyond, centre]), nodes, 0.010)
    assert not material.outside(np.array([[hi[0] + 0.009, hi[1] + 0.009, hi[2]]]), nodes, 0.010)
