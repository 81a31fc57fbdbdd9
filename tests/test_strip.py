"""The pickup frame strip: recorder, layout, and a tiny `rotclone strip`."""

from __future__ import annotations

import imageio.v3 as iio
import mujoco
import numpy as np
import pytest

from rotclone_sim.cli.main import main
from rotclone_sim.errors import RenderError
from rotclone_sim.models.scenes import build_scene, compile_scene
from rotclone_sim.show.strip import PickupRecorder, render_strip, strip_indices, tile


def test_indices_span_the_run():
    assert strip_indices(240, 6) == [0, 48, 96, 143, 191, 239]
    assert strip_indices(2, 6) == [0, 1]
    with pytest.raises(RenderError):
        strip_indices(0, 6)


def test_tile_lays_rows_under_each_other():
    a, b = np.zeros((2, 3, 3), np.uint8), np.full((2, 3, 3), 9, np.uint8)
    out = tile([[a, b], [b, a]])
    assert out.shape == (4, 6, 3) and out[0, 3, 0] == 9 and out[2, 0, 0] == 9


def test_recorded_states_render_as_a_strip():
    model = compile_scene(build_scene("ur5", tomato="ripe"))
    data = mujoco.MjData(model)
    recorder = PickupRecorder()
    for _ in range(3):
        for _ in range(10):
            mujoco.mj_step(model, data)
        recorder(model, data)
    strip = render_strip(recorder, columns=3, width=40, height=30, shadows=False)
    assert strip.shape == (60, 120, 3) and strip.std() > 0
    with pytest.raises(RenderError, match="no frame"):
        render_strip(PickupRecorder())


@pytest.mark.physics
@pytest.mark.render
def test_cli_writes_a_tiny_strip(tmp_path):
    out = tmp_path / "strip.png"
    argv = ["strip", "--tomato", "ripe", "--rotations", "4", "--frames", "3"]
    assert main([*argv, "--width", "48", "--height", "32", "--out", str(out)]) == 0
    assert iio.imread(out).shape == (64, 144, 3)
    assert main([*argv, "--out", str(tmp_path / "strip.jpg")]) == 2  # PNG only
