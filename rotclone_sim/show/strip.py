"""A frame strip of a pickup: N moments in columns, the ``pickup`` view above ``side``.

``PickupRecorder`` is an ``on_frame`` callback that copies the simulation state at every
frame (``mj_getState``, cheap) instead of rendering it; ``render_strip`` then renders only
the N chosen moments, evenly spaced over the run from the first frame to the last, and
``tile`` lays them out as one picture (``rotclone strip``, the README's pickup strip).
"""

from __future__ import annotations

import mujoco
import numpy as np

from rotclone_sim.errors import RenderError
from rotclone_sim.show.render import FrameRenderer

_STATE = mujoco.mjtState.mjSTATE_INTEGRATION


class PickupRecorder:
    """A frame callback for ``rotclone_sim.physics.pickup`` that keeps the states it sees."""

    def __init__(self) -> None:
        self.model: mujoco.MjModel | None = None
        self.times: list[float] = []
        self.states: list[np.ndarray] = []

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self.model = model
        state = np.empty(mujoco.mj_stateSize(model, _STATE))
        mujoco.mj_getState(model, data, state, _STATE)
        self.times.append(float(data.time))
        self.states.append(state)


def strip_indices(count: int, columns: int) -> list[int]:
    """``columns`` frame indices evenly spaced from the first of ``count`` to the last."""
    if count < 1 or columns < 1:
        raise RenderError(f"strip: {count} frames recorded, {columns} columns asked; need >= 1")
    return [int(round(i)) for i in np.linspace(0, count - 1, min(columns, count))]


def render_strip(
    recorder: PickupRecorder,
    columns: int = 6,
    width: int = 320,
    height: int = 240,
    cameras: tuple[str, ...] = ("pickup", "side"),
    shadows: bool = True,
    label: bool = True,
) -> np.ndarray:
    """The strip (len(cameras) x height, columns x width, 3) uint8 of a recorded pickup;
    each column is one moment, labelled with its simulated time when ``label``."""
    model = recorder.model
    if model is None:
        raise RenderError("strip: the pickup recorded no frame")
    data = mujoco.MjData(model)
    rows: list[list[np.ndarray]] = [[] for _ in cameras]
    with FrameRenderer(model, width, height, shadows) as renderer:
        for i in strip_indices(len(recorder.states), columns):
            mujoco.mj_setState(model, data, recorder.states[i], _STATE)
            mujoco.mj_forward(model, data)
            for row, camera in zip(rows, cameras, strict=True):
                row.append(renderer.render(data, camera))
            if label:
                rows[0][-1] = _label(rows[0][-1], f"t = {recorder.times[i]:.1f} s")
    return tile(rows)


def tile(rows: list[list[np.ndarray]]) -> np.ndarray:
    """Frames (each (H, W, 3), all one size) laid out row by row into one image."""
    return np.concatenate([np.concatenate(row, axis=1) for row in rows], axis=0)


def _label(frame: np.ndarray, text: str) -> np.ndarray:
    from PIL import Image, ImageDraw

    image = Image.fromarray(frame)
    size = max(8, image.height // 14)
    draw = ImageDraw.Draw(image)
    draw.rectangle((0, 0, int(4.6 * size), int(1.5 * size)), fill=(20, 20, 20))
    draw.text((size // 3, size // 4), text, fill=(240, 240, 240), font_size=size)
    return np.asarray(image)
