"""Offscreen rendering: frames as arrays from named cameras; MP4 writing.

Uses ``MUJOCO_GL`` when set; otherwise EGL, or OSMesa when EGL is missing. Library
functions return frames (H, W, 3) uint8; only ``write_image`` and ``write_video`` write
files, when the caller asks.
"""

from __future__ import annotations

import os
from pathlib import Path

import mujoco
import numpy as np

from rotclone_sim.errors import RenderError
from rotclone_sim.glbackend import ensure_gl_backend


class FrameRenderer:
    """Renders named cameras of one model; use as a context manager (closes the GL context).

    Args:
        model: the compiled scene.
        width, height: frame size [px].
        shadows: shadows and reflections (about 8x slower in software rendering).
    """

    def __init__(
        self, model: mujoco.MjModel, width: int = 640, height: int = 480, shadows: bool = True
    ):
        ensure_gl_backend()
        self._model = model
        self.shadows = shadows
        try:
            self._renderer = mujoco.Renderer(model, height, width)
        except Exception as exc:
            raise RenderError(
                f"MUJOCO_GL={os.environ.get('MUJOCO_GL')}: {exc}; set MUJOCO_GL=egl (or "
                "osmesa) before mujoco is imported"
            ) from exc

    def render(self, data: mujoco.MjData, camera: str | int = -1) -> np.ndarray:
        """Frame (H, W, 3) uint8 of ``data`` (after mj_forward) from ``camera``."""
        self._renderer.update_scene(data, camera=camera)
        flags = self._renderer.scene.flags
        flags[mujoco.mjtRndFlag.mjRND_SHADOW] = self.shadows
        flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = self.shadows
        return self._renderer.render().copy()

    def close(self) -> None:
        self._renderer.close()

    def __enter__(self) -> FrameRenderer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def write_image(path: Path, frame: np.ndarray) -> Path:
    """Write one frame as PNG/JPEG (by suffix), atomically (``writer.atomic_path``)."""
    import imageio.v3 as iio

    from rotclone_sim.writer import atomic_path

    path = Path(path)
    with atomic_path(path) as tmp:
        iio.imwrite(tmp, frame)
    return path


def write_video(path: Path, frames: list[np.ndarray], fps: int = 30) -> Path:
    """Write frames (each (H, W, 3) uint8) as an H.264 MP4 with imageio-ffmpeg, atomically
    (``writer.atomic_path``)."""
    import imageio

    from rotclone_sim.writer import atomic_path

    path = Path(path)
    with (
        atomic_path(path) as tmp,
        imageio.get_writer(tmp, fps=fps, codec="libx264", quality=7, macro_block_size=8) as video,
    ):
        for frame in frames:
            video.append_data(frame)  # type: ignore[attr-defined]
    return path


class PickupFilm:
    """A frame callback for ``rotclone_sim.physics.pickup``: renders two views side by side.

    Use as ``on_frame``; it only reads the simulation state. Frames are (H, 2W, 3) uint8.

    Args:
        cameras: the two named cameras (default: the close ``pickup`` view and ``side``).
        width, height: size of each view [px].
        shadows: see ``FrameRenderer`` (off by default: videos render 8x faster).
    """

    def __init__(
        self,
        cameras: tuple[str, str] = ("pickup", "side"),
        width: int = 640,
        height: int = 480,
        shadows: bool = False,
    ):
        self.cameras = cameras
        self.shadows = shadows
        self.width, self.height = width, height
        self.frames: list[np.ndarray] = []
        self._renderer: FrameRenderer | None = None

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        if self._renderer is None:
            self._renderer = FrameRenderer(model, self.width, self.height, self.shadows)
        self.frames.append(
            np.concatenate([self._renderer.render(data, camera) for camera in self.cameras], axis=1)
        )

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


def with_caption(frames: list[np.ndarray], text: str) -> list[np.ndarray]:
    """Copies of the frames with one line of text on a dark band at the bottom."""
    from PIL import Image, ImageDraw

    out = []
    for frame in frames:
        image = Image.fromarray(frame)
        draw = ImageDraw.Draw(image)
        h = image.height
        draw.rectangle((0, h - 26, image.width, h), fill=(20, 20, 20))
        draw.text((10, h - 21), text, fill=(240, 240, 240), font_size=16)
        out.append(np.asarray(image))
    return out
