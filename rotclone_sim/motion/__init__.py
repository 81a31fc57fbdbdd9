"""Motion data: the demonstration file format and the task trajectory made from it."""

from __future__ import annotations

from rotclone_sim.motion.demonstration import Demonstration
from rotclone_sim.motion.trajectory import TaskTrajectory

__all__ = ["Demonstration", "TaskTrajectory"]
