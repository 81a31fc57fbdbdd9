"""The typed records of a sweep: one row per cell, its best (``SweepConfig.every_rotation``:
one per cell x rotation for ``grid``), one cell per grid point."""

from __future__ import annotations

from dataclasses import asdict, dataclass

from rotclone_sim.planning.plan import Plan, RotationSummary, best_rotation


def plan_summary(plan: Plan) -> RotationSummary:
    """The one row of a cell for a planner other than ``grid``: the plan's best candidate
    (``rotation_rad`` its continuous angle, ``rotation_index`` the grid index the plan
    reports), or without one the furthest failure of its grid rotations, as a grid cell's
    reason is found."""
    best = plan.best
    if best is None:
        top = best_rotation(plan.rotation_summaries())
        if top.feasible:
            raise RuntimeError(f"plan at {plan.target_xy}: a feasible rotation but no best")
        return top
    return RotationSummary(
        rotation_index=best.rotation_index,
        rotation_rad=best.rotation_rad,
        feasible=True,
        reason="",
        cost=best.cost,
        start_index=best.start_index,
    )


@dataclass(frozen=True, kw_only=True)
class SweepRow(RotationSummary):
    """A ``RotationSummary`` at one cell (a line of ``rows.jsonl``): the best candidate of
    one rotation; for a planner other than ``grid``, the plan's best at the cell
    (``plan_summary``).

    Attributes:
        ix, iy: grid indices of the cell.
        x, y: slice centre [m].
    """

    ix: int
    iy: int
    x: float
    y: float

    def to_json(self) -> dict:
        """The row's fields, the cell first (the order of ``rows.jsonl``)."""
        return {name: getattr(self, name) for name in _ROW_TYPES}

    @classmethod
    def from_json(cls, doc: object) -> SweepRow:
        """A row back from its JSON object; ValueError names the first missing, extra or
        mistyped field."""
        if not isinstance(doc, dict):
            raise ValueError(f"a JSON {type(doc).__name__}, not an object")
        fields = set(_ROW_TYPES)
        if set(doc) != fields:
            missing, extra = sorted(fields - set(doc)), sorted(set(doc) - fields)
            raise ValueError(f"missing fields {missing}" if missing else f"extra fields {extra}")
        for name, types in _ROW_TYPES.items():
            value = doc[name]
            if isinstance(value, bool) != (bool in types) or not isinstance(value, types):
                raise ValueError(f"{name}: {value!r} is not {' or '.join(_type_names(types))}")
        return cls(**doc)

    @classmethod
    def at(cls, ix: int, iy: int, x: float, y: float, summary: RotationSummary) -> SweepRow:
        """The row of ``summary`` at cell (ix, iy), slice centre (x, y) [m]."""
        return cls(ix=ix, iy=iy, x=x, y=y, **asdict(summary))


@dataclass(frozen=True)
class Cell:
    """The best rotation of one cell (a line of ``cells.csv``); the best_* fields are None
    when no rotation is feasible, and ``reason`` is then the furthest failure's."""

    x: float
    y: float
    feasible: int
    best_cost: float | None
    best_rotation_rad: float | None
    best_rotation_index: int | None
    best_start: int | None
    reason: str

    @classmethod
    def best_of(cls, rows: list[SweepRow]) -> Cell:
        """The cell of one grid point's rows: cheapest feasible rotation, else the furthest
        failure (``selection_key``, ties to the lower rotation index)."""
        best = best_rotation(rows)
        ok = best.feasible
        return cls(
            x=best.x,
            y=best.y,
            feasible=int(ok),
            best_cost=best.cost if ok else None,
            best_rotation_rad=best.rotation_rad if ok else None,
            best_rotation_index=best.rotation_index if ok else None,
            best_start=best.start_index if ok else None,
            reason=best.reason,
        )


_NONE = type(None)
_ROW_TYPES: dict[str, tuple[type, ...]] = {
    "ix": (int,),
    "iy": (int,),
    "x": (float, int),
    "y": (float, int),
    "rotation_index": (int,),
    "rotation_rad": (float, int),
    "feasible": (bool,),
    "reason": (str,),
    "cost": (float, int, _NONE),
    "start_index": (int, _NONE),
}
"""JSON types accepted per ``SweepRow`` field (a bool is never taken for an int)."""


def _type_names(types: tuple[type, ...]) -> list[str]:
    return ["null" if t is _NONE else t.__name__ for t in types]


CELL_COLUMNS = tuple(Cell.__dataclass_fields__)
"""Columns of ``cells.csv``, in order."""
