"""The planner's settings: the rotations, the tracker, the cost, the waypoint spacing, the
slice planned for and the target arm (``PlannerConfig``)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from rotclone_sim.constants import BOARD_TOP_Z, MAX_ROTATIONS, SLICE_DIAMETER, SLICE_THICKNESS
from rotclone_sim.errors import ConfigError
from rotclone_sim.kinematics.tracking import TRACKERS
from rotclone_sim.models.robots import check_target_robot, get_robot
from rotclone_sim.planning.costs import get_cost


@dataclass(frozen=True)
class PlannerConfig:
    """Planner settings.

    Attributes:
        rotations: N, the number of rotations theta_k = 2 pi k / N (1: the unrotated clone;
            at most ``MAX_ROTATIONS``).
        tracker: a name of ``rotclone_sim.kinematics.TRACKERS``: 'closed-form' (fast) or
            'mink' (differential IK).
        cost: a name registered in ``rotclone_sim.planning.costs.COSTS``.
        max_step_m: largest tip move between planning waypoints [m].
        max_step_deg: largest tip turn between planning waypoints [deg].
        slice_diameter_m, slice_thickness_m: the slice planned for [m]: the demo's tip
            poses are placed at its centre (half its thickness above the board) and its
            rigid stand-in is the slice of the contact checks.
        robot: the target arm: a name of ``models.robots.TARGET_ROBOTS`` or a path to an
            MJCF arm (``models.user_arm``). An arm without a closed-form IK (the Niryo
            One, an MJCF arm) starts from numeric IK and is tracked by mink: its
            ``tracker`` 'closed-form' reads as 'mink'.
    """

    rotations: int = 16
    tracker: str = "closed-form"
    cost: str = "path_length"
    max_step_m: float = 0.01
    max_step_deg: float = 5.0
    slice_diameter_m: float = SLICE_DIAMETER
    slice_thickness_m: float = SLICE_THICKNESS
    robot: str = "ur5"

    def __post_init__(self) -> None:
        check_target_robot(self.robot)
        if self.tracker == "closed-form" and get_robot(self.robot).dh is None:
            object.__setattr__(self, "tracker", "mink")  # no closed form to track with
        if not isinstance(self.rotations, int) or not 1 <= self.rotations <= MAX_ROTATIONS:
            raise ConfigError(
                f"rotations: {self.rotations!r}; give an integer N from 1 to {MAX_ROTATIONS} "
                f"({360 / MAX_ROTATIONS} deg apart)"
            )
        if self.tracker not in TRACKERS:
            raise ConfigError(f"tracker: {self.tracker!r}; use one of {sorted(TRACKERS)}")
        get_cost(self.cost)
        for name in ("max_step_m", "max_step_deg", "slice_diameter_m", "slice_thickness_m"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ConfigError(f"{name}: {value!r}; give a positive number")

    @property
    def slice_center_z(self) -> float:
        """Height of the slice centre resting on the board [m]."""
        return BOARD_TOP_Z + self.slice_thickness_m / 2
