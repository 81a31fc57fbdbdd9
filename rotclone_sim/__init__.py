"""rotclone_sim: a MuJoCo benchmark of rotating a cloned fork-pickup trajectory.

The subpackages follow the data flow: ``models`` -> ``kinematics`` -> ``motion`` ->
``planning`` -> ``physics``; ``sweep`` and ``show`` sit on top, ``authoring`` regenerates
the shipped data, ``studies`` runs each study (what the ``rotclone`` commands of ``cli``
call). The names users start from are re-exported here; the studies are in
``rotclone_sim.studies``.

MuJoCo binds its offscreen GL backend when it is first imported, so the backend is chosen
here, before any subpackage imports MuJoCo (``glbackend``); a machine without one can still
plan, and rendering then raises a RenderError that names the packages to install.
"""

from __future__ import annotations

from rotclone_sim.errors import RenderError
from rotclone_sim.glbackend import ensure_gl_backend

try:
    ensure_gl_backend()
except RenderError:
    pass  # no offscreen GL here: everything but rendering works

from rotclone_sim.constants import VERSION as __version__  # noqa: E402
from rotclone_sim.errors import ConfigError, DemoError, RotcloneError, SceneError  # noqa: E402
from rotclone_sim.motion import Demonstration, TaskTrajectory  # noqa: E402
from rotclone_sim.physics import PickupResult, pickup  # noqa: E402
from rotclone_sim.planning import Plan, Planner, PlannerConfig, build_planner  # noqa: E402
from rotclone_sim.sweep import SweepConfig, run_sweep  # noqa: E402

__all__ = [
    "__version__",
    "ConfigError",
    "DemoError",
    "Demonstration",
    "PickupResult",
    "Plan",
    "Planner",
    "PlannerConfig",
    "RenderError",
    "RotcloneError",
    "SceneError",
    "SweepConfig",
    "TaskTrajectory",
    "build_planner",
    "pickup",
    "run_sweep",
]
