"""rotclone_sim: a MuJoCo benchmark of rotating a cloned fork-pickup trajectory.

The public API is re-exported here and imported on first use, so that ``import
rotclone_sim`` stays cheap (MuJoCo, dm_control and mink load only when needed).
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

_EXPORTS = {
    "RotcloneError": "errors",
    "DemoError": "errors",
    "SceneError": "errors",
    "ConfigError": "errors",
    "RenderError": "errors",
    "RobotSpec": "robots",
    "UR5": "robots",
    "NIRYO_ONE": "robots",
    "get_robot": "robots",
    "build_scene": "scenes",
    "compile_scene": "scenes",
    "export_scene": "scenes",
    "TomatoPreset": "tomato",
    "PRESETS": "tomato",
    "get_preset": "tomato",
    "Demonstration": "demo",
    "TaskTrajectory": "trajectory",
    "ur5_ik": "ik.ur",
    "ClosedFormTracker": "ik.tracking",
    "MinkTracker": "ik.tracking",
    "CollisionChecker": "collision",
    "COSTS": "costs",
    "get_cost": "costs",
    "Planner": "planner",
    "PlannerConfig": "planner",
    "Plan": "planner",
    "Verdict": "planner",
    "SweepConfig": "sweep",
    "run_sweep": "sweep",
    "Skewer": "skewer",
    "add_skewer_constraints": "skewer",
    "PickupResult": "pickup",
    "pickup": "pickup",
    "run_pickup": "pickup",
    "replay_demo": "pickup",
    "compare_rotations": "compare",
    "FrameRenderer": "render",
    "PickupFilm": "render",
    "write_video": "render",
}
__all__ = ["__version__", *_EXPORTS]


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        return getattr(importlib.import_module(f"rotclone_sim.{_EXPORTS[name]}"), name)
    raise AttributeError(f"module 'rotclone_sim' has no attribute {name!r}")
