"""Choice of MuJoCo's offscreen OpenGL backend, made before mujoco is first imported.

MuJoCo binds its GL backend (``MUJOCO_GL``) once per process, when it is imported, so this
module imports nothing of MuJoCo's: the CLI calls it first, the renderer calls it again.
"""

from __future__ import annotations

import os
import subprocess
import sys

from rotclone_sim.errors import RenderError


def ensure_gl_backend() -> str:
    """Pick the offscreen GL backend before this process's first GL context; its name.

    Keeps ``MUJOCO_GL`` when set. Otherwise tries EGL, then OSMesa, each in a short
    subprocess (MuJoCo binds the backend once per process), and sets ``MUJOCO_GL``. Raises
    RenderError naming the packages to install when neither can create a context.
    """
    if os.environ.get("MUJOCO_GL"):
        return os.environ["MUJOCO_GL"]
    probe = "import mujoco; mujoco.Renderer(mujoco.MjModel.from_xml_string('<mujoco/>'), 8, 8)"
    for backend in ("egl", "osmesa"):
        env = dict(os.environ, MUJOCO_GL=backend)
        done = subprocess.run(
            [sys.executable, "-c", probe], env=env, capture_output=True, timeout=60, check=False
        )
        if done.returncode == 0:
            os.environ["MUJOCO_GL"] = backend
            return backend
    raise RenderError(
        "no offscreen OpenGL: install Mesa EGL (apt-get install libegl1 libegl-mesa0 "
        "libgl1-mesa-dri) or OSMesa (libosmesa6), or set MUJOCO_GL"
    )
