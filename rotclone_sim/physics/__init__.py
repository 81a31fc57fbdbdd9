"""Physics: the UR5 running a plan on the soft slice, the skewer model, comparisons and
the regression set."""

from __future__ import annotations

from rotclone_sim.physics.pickup import PickupResult, pickup, replay_demo, run_pickup
from rotclone_sim.physics.rotation_comparison import RotationOutcome, compare_rotations
from rotclone_sim.physics.skewer import Skewer, add_skewer

__all__ = [
    "Skewer",
    "add_skewer",
    "PickupResult",
    "pickup",
    "replay_demo",
    "run_pickup",
    "RotationOutcome",
    "compare_rotations",
]
