"""Physics: the UR5 running a plan on the soft slice (servo, skewer, tissue laws, pickup),
the fork rig and the static model's predictions, the slice population and the flex
calibration."""

from __future__ import annotations

from rotclone_sim.models.fork import add_skewer
from rotclone_sim.physics.pickup import PickupResult, pickup, replay_demo, run_pickup
from rotclone_sim.physics.skewer import Skewer

__all__ = [
    "Skewer",
    "add_skewer",
    "PickupResult",
    "pickup",
    "replay_demo",
    "run_pickup",
]
