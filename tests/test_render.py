"""Offscreen rendering: backend choice, frames, captions, video files."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from rotclone_sim import glbackend
from rotclone_sim.errors import RenderError
from rotclone_sim.show import render
from tests.conftest import HANG_S


def test_backend_choice_keeps_an_explicit_setting(monkeypatch):
    monkeypatch.setenv("MUJOCO_GL", "egl")
    assert glbackend.ensure_gl_backend() == "egl"


def test_backend_probe_finds_egl_when_unset(monkeypatch):
    monkeypatch.delenv("MUJOCO_GL", raising=False)
    assert glbackend.ensure_gl_backend() in ("egl", "osmesa")


@pytest.mark.render
def test_cli_renders_with_mujoco_gl_unset(tmp_path):
    """A fresh process with no MUJOCO_GL: the CLI picks the backend before mujoco loads."""
    import os
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "rotclone_sim.cli.main",
            "stills",
            "--out",
            str(tmp_path),
            "--width",
            "64",
            "--height",
            "48",
        ],
        env=env,
        capture_output=True,
        text=True,
        timeout=HANG_S,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert len(list(tmp_path.glob("*.png"))) == 4


def test_no_backend_is_one_clear_error(monkeypatch):
    """With neither backend able to start (a bogus interpreter), RenderError names the fix."""
    monkeypatch.delenv("MUJOCO_GL", raising=False)
    monkeypatch.setattr(glbackend.sys, "executable", "/bin/false")
    with pytest.raises(RenderError, match="libegl1"):
        glbackend.ensure_gl_backend()


def test_frames_captions_and_video(tmp_path):
    model = mujoco.MjModel.from_xml_string(
        '<mujoco><worldbody><light pos="0 0 2"/><geom type="sphere" size=".1" rgba="1 0 0 1"/>'
        '<camera name="c" pos="0 -1 0" xyaxes="1 0 0 0 0 1"/></worldbody></mujoco>'
    )
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    with render.FrameRenderer(model, 64, 48) as r:
        frame = r.render(data, "c")
    assert frame.shape == (48, 64, 3) and frame[24, 32, 0] > 100  # the red sphere
    captioned = render.with_caption([frame] * 3, "rotation 0 deg")
    assert captioned[0].shape == frame.shape and not np.array_equal(captioned[0], frame)
    path = render.write_video(tmp_path / "v.mp4", captioned, fps=10)
    import imageio

    reader = imageio.get_reader(path)
    assert reader.count_frames() == 3 and reader.get_data(0).shape == (48, 64, 3)


_OSMESA_FRAME = """
import mujoco, numpy as np
from rotclone_sim.show.render import FrameRenderer
xml = ("<mujoco><worldbody><light pos='0 0 2'/>"
       "<geom type='box' size='0.2 0.2 0.2' rgba='1 0 0 1'/></worldbody></mujoco>")
model = mujoco.MjModel.from_xml_string(xml)
data = mujoco.MjData(model)
mujoco.mj_forward(model, data)
with FrameRenderer(model, 64, 48, shadows=False) as renderer:
    frame = renderer.render(data)
assert frame.shape == (48, 64, 3) and frame.std() > 0, frame.std()
print("frame", frame.shape)
"""


def _has_osmesa() -> bool:
    import ctypes.util

    return ctypes.util.find_library("OSMesa") is not None


@pytest.mark.render
@pytest.mark.skipif(
    not _has_osmesa(), reason="libOSMesa is not installed (apt-get install -y libosmesa6)"
)
def test_osmesa_fallback_renders_a_frame():
    """The software fallback: a fresh process with MUJOCO_GL=osmesa renders a real frame."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    env = dict(os.environ, MUJOCO_GL="osmesa", PYTHONPATH=str(root))
    env.pop("PYOPENGL_PLATFORM", None)
    done = subprocess.run(
        [sys.executable, "-c", _OSMESA_FRAME],
        env=env,
        capture_output=True,
        text=True,
        timeout=HANG_S,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert "frame (48, 64, 3)" in done.stdout
