"""What a planner returns: each candidate's verdict, the per-rotation summary, the plan.

A candidate is one rotation of the cloned trajectory tracked from one IK start branch. Its
verdict says whether it passed every check and, if not, the first check it failed
(``REASONS``, in check order).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Protocol, TypeVar

import numpy as np

from rotclone_sim.planning.costs import get_cost

REASONS = (
    "unreachable",
    "joint_limit",
    "speed",
    "self_collision",
    "table_collision",
    "slice_collision",
)
"""Failure reasons, in the order the checks run."""
_STAGE = {
    "unreachable": 0,
    "joint_limit": 1,
    "speed": 2,
    "self_collision": 3,
    "table_collision": 3,
    "slice_collision": 3,
    "": 4,
}


@dataclass(frozen=True)
class Verdict:
    """One candidate: a rotation and a start branch.

    Attributes:
        rotation_index: k.
        rotation_rad: theta_k [rad].
        start_index: IK branch of the start (0..7).
        feasible: passed every check.
        reason: '' or one of ``REASONS``.
        waypoint: where the failing check failed (None if feasible).
        detail: a human-readable account of the failure.
        cost: cost of the tracked path (in the plan's ``cost_unit``), None when it was not
            tracked to the end.
        q: (T, 6) the tracked path [rad], None when it was not tracked to the end.
    """

    rotation_index: int
    rotation_rad: float
    start_index: int
    feasible: bool
    reason: str
    waypoint: int | None
    detail: str
    cost: float | None
    q: np.ndarray | None = field(default=None, repr=False, compare=False)

    @classmethod
    def failed(
        cls,
        reason: str,
        waypoint: int | None,
        detail: str,
        cost: float | None = None,
        q: np.ndarray | None = None,
        *,
        rotation_index: int,
        rotation_rad: float,
        start_index: int,
    ) -> Verdict:
        """A candidate that failed ``reason`` at ``waypoint`` (or, with reason 'pending',
        one still to be checked for contacts)."""
        return cls(
            rotation_index=rotation_index,
            rotation_rad=rotation_rad,
            start_index=start_index,
            feasible=False,
            reason=reason,
            waypoint=waypoint,
            detail=detail,
            cost=cost,
            q=q,
        )

    def touching(self, waypoint: int, kind: str, geoms: tuple[str, str]) -> Verdict:
        """This candidate failed at a contact of ``kind`` (a contact reason) between the
        named ``geoms`` at ``waypoint``."""
        return replace(
            self, reason=kind, waypoint=waypoint, detail=f"{geoms[0]} touches {geoms[1]}"
        )


@dataclass(frozen=True)
class RotationSummary:
    """The best of one rotation: feasible or not, why not, best cost and start."""

    rotation_index: int
    rotation_rad: float
    feasible: bool
    reason: str
    cost: float | None
    start_index: int | None


@dataclass(frozen=True)
class Plan:
    """Every candidate's verdict and the cheapest feasible one.

    Attributes:
        target_xy: slice centre (x, y) [m] on the table of the arm (``config["robot"]``,
            absent for the UR5).
        t: (T,) waypoint times [s].
        candidates: one Verdict per rotation and branch.
        best: the cheapest feasible candidate, None if none is feasible.
        tip_pos: (T, 3) world fork-tip positions along ``best`` (MuJoCo FK), or None.
        path_t, path_q: ``best`` at every sample of the task trajectory, (S,) [s] and
            (S, 6) [rad] (``Planner.dense_path``): what the arm executes; None if no best.
        config: the planner's ``PlannerConfig`` fields (``robot`` left out for the UR5).
    The class attribute ``planner_name`` is the planner's name in ``PLANNERS``.
    """

    target_xy: tuple[float, float]
    t: np.ndarray
    candidates: tuple[Verdict, ...]
    best: Verdict | None
    tip_pos: np.ndarray | None
    path_t: np.ndarray | None = field(default=None, repr=False)
    path_q: np.ndarray | None = field(default=None, repr=False)
    config: dict = field(default_factory=dict)
    planner_name = "grid"

    def rotation_summaries(self) -> list[RotationSummary]:
        return summarize_rotations(self.candidates)

    @property
    def cost_unit(self) -> str:
        """The unit of every cost of the plan (``planning.costs``: 'rad', 's' or '-')."""
        return get_cost(self.config.get("cost", "path_length")).unit

    def to_json(self) -> dict:
        """The JSON document of ``rotclone plan --out``."""
        doc: dict = {
            "planner": self.planner_name,
            "config": self.config,
            "cost_unit": self.cost_unit,
            "settings": {},
            "target_xy": list(self.target_xy),
            "candidates": [
                {
                    "rotation_rad": v.rotation_rad,
                    "rotation_index": v.rotation_index,
                    "start_index": v.start_index,
                    "feasible": v.feasible,
                    "reason": v.reason,
                    "waypoint": v.waypoint,
                    "detail": v.detail,
                    "cost": v.cost,
                }
                for v in self.candidates
            ],
            "best": None,
        }
        if self.best is not None:
            assert self.best.q is not None and self.tip_pos is not None
            doc["best"] = {
                "rotation_rad": self.best.rotation_rad,
                "rotation_index": self.best.rotation_index,
                "start_index": self.best.start_index,
                "cost": self.best.cost,
                "t": self.t.tolist(),
                "q": self.best.q.tolist(),
                "tip_pos": self.tip_pos.tolist(),
            }
            assert self.path_t is not None and self.path_q is not None
            doc["path"] = {"t": self.path_t.tolist(), "q": self.path_q.tolist()}
        return doc


def cost_key(cost: float | None) -> float:
    """Cost for ordering candidates: rounded to 1e-6 rad, so that paths of equal length tie
    and the lower index wins whichever tracker ran (a wrist flip of the start gives a path
    of exactly the same length; the trackers agree to about 1e-8). None sorts last."""
    return math.inf if cost is None else round(cost, 6)


def selection_key(reason: str, cost: float | None, index: int) -> tuple[int, float, int]:
    """The one order in which candidates compete, in a plan's rotation summary and in a
    sweep's cell table: more checks passed first, then cheaper, then the lower ``index``
    (the start branch within a rotation, the rotation within a cell)."""
    return (-_STAGE[reason], cost_key(cost), index)


def summarize_rotations(candidates: tuple[Verdict, ...] | list[Verdict]) -> list[RotationSummary]:
    """Per rotation: the cheapest feasible candidate; if none, the reason of the candidate
    that passed the most checks (ties: the cheaper, then the lower branch)."""
    by_rotation: dict[int, list[Verdict]] = {}
    for v in candidates:
        by_rotation.setdefault(v.rotation_index, []).append(v)
    out = []
    for k in sorted(by_rotation):
        group = by_rotation[k]
        top = min(group, key=lambda v: selection_key(v.reason, v.cost, v.start_index))
        out.append(
            RotationSummary(
                rotation_index=k,
                rotation_rad=top.rotation_rad,
                feasible=top.feasible,
                reason=top.reason,
                cost=top.cost if top.feasible else None,
                start_index=top.start_index if top.feasible else None,
            )
        )
    return out


class _Ranked(Protocol):
    @property
    def reason(self) -> str: ...
    @property
    def cost(self) -> float | None: ...
    @property
    def rotation_index(self) -> int: ...


R = TypeVar("R", bound=_Ranked)


def best_rotation(rows: Sequence[R]) -> R:
    """The row (a sweep's ``SweepRow`` or a ``RotationSummary``) a cell keeps: the
    cheapest feasible rotation, else the furthest failure (``selection_key``, ties to the
    lower rotation index)."""
    return min(rows, key=lambda r: selection_key(r.reason, r.cost, r.rotation_index))
