"""The slice texture and its flex material: the picture, its coordinates, no physics change."""

from __future__ import annotations

import imageio.v3 as iio
import mujoco
import numpy as np
import pytest

from rotclone_sim.authoring.textures import LOCULE_INNER, LOCULE_OUTER, LOCULES, slice_texture
from rotclone_sim.errors import SceneError
from rotclone_sim.models import slice_look, tomato
from rotclone_sim.show.render import FrameRenderer
from tests.conftest import BOARD_TOP, board_and_slice_root


def _pixel(image: np.ndarray, radius: float, angle: float) -> np.ndarray:
    """Colour (3,) in [0, 1] at (radius, angle) of the slice disc (radius 1 = the rim)."""
    n = image.shape[0]
    col = int((0.5 + 0.5 * radius * np.cos(angle)) * n)
    row = int((0.5 - 0.5 * radius * np.sin(angle)) * n)
    return image[row, col] / 255.0


def test_committed_texture_is_what_make_assets_writes():
    assert np.array_equal(iio.imread(slice_look.SLICE_TEXTURE), slice_texture())


def test_texture_has_skin_flesh_and_chambers():
    image = slice_texture(256)
    assert image.shape == (256, 256, 3) and image.dtype == np.uint8
    chamber_r = (LOCULE_INNER + LOCULE_OUTER) / 2 + 0.1  # between the seed rows and the wall
    for k in range(LOCULES):
        centre = (k + 0.5) * 2 * np.pi / LOCULES
        skin, flesh = _pixel(image, 0.99, centre), _pixel(image, 0.85, centre + 0.2)
        gel, septum = _pixel(image, chamber_r, centre), _pixel(image, chamber_r, centre + np.pi / 4)
        assert skin[0] > 0.5 and skin[1] < 0.1 and skin[0] < flesh[0]  # dark red rim
        assert flesh[0] > 0.8 and flesh[1] < 0.4  # red-orange wall
        assert gel[1] > 0.55 and gel[1] > 2 * gel[2]  # yellow-green gel
        assert septum[1] < 0.45  # a flesh wall between two chambers


def _dressed_model() -> mujoco.MjModel:
    root = board_and_slice_root(tomato.get_preset("ripe"))
    slice_look.dress_slice(root)
    return mujoco.MjModel.from_xml_string(root.to_xml_string(), root.get_assets())


def test_every_element_wears_the_material_at_rest_coordinates():
    m = _dressed_model()
    assert m.nflextexcoord == m.nflexvert and (m.flex_matid == m.material("tomato_slice").id).all()
    assert m.mat_texid[m.material("tomato_slice").id].max() == m.texture("tomato_slice").id
    xy = m.flex_vert[:, :2]  # the slice is centred at the origin
    expected = 0.5 + 0.5 * xy / np.hypot(*xy.T).max()
    assert np.abs(m.flex_texcoord - expected).max() < 1e-6


def test_the_look_leaves_the_physics_bit_for_bit():
    plain = board_and_slice_root(tomato.get_preset("ripe"))
    models = [mujoco.MjModel.from_xml_string(plain.to_xml_string()), _dressed_model()]
    states = []
    for m in models:
        d = mujoco.MjData(m)
        for _ in range(150):
            mujoco.mj_step(m, d)
        states.append(np.concatenate([d.qpos, d.qvel, d.flexvert_xpos.ravel()]))
    assert np.array_equal(states[0], states[1])


def test_a_render_from_above_shows_the_cut():
    m = _dressed_model()
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    camera = mujoco.MjvCamera()
    camera.lookat[:] = (0.0, 0.0, BOARD_TOP)
    camera.distance, camera.elevation, camera.azimuth = 0.12, -90.0, 90.0
    with FrameRenderer(m, 96, 96, shadows=False) as renderer:
        frame = renderer.render(d, camera)
    h, w = frame.shape[:2]
    pixels = frame.reshape(-1, 3).astype(float) / 255
    r, g, b = pixels.T  # the test scene has only the headlight: judge hues, not levels
    red = (r > 0.3) & (r > 2.5 * g)
    yellow = (g > 0.25) & (g > 0.7 * r) & (g > 1.5 * b)
    assert red.sum() > 0.05 * h * w and yellow.sum() > 0.03 * h * w


def test_dress_slice_needs_the_flexcomp():
    from dm_control import mjcf

    with pytest.raises(SceneError, match="no flexcomp"):
        slice_look.dress_slice(mjcf.RootElement())
