"""Physics: the UR5 running a plan on the soft slice (servo, skewer, tissue laws, pickup),
the slice population and the flex calibration."""

from __future__ import annotations

from rotclone_sim.physics.pickup import PickupResult, pickup, replay_demo, run_pickup
from rotclone_sim.physics.skewer import Skewer, add_skewer_constraints

__all__ = [
    "Skewer",
    "add_skewer_constraints",
    "PickupResult",
    "pickup",
    "replay_demo",
    "run_pickup",
]
