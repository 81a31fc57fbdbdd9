"""A sweep folder on disk: ``rows.jsonl``, ``cells.csv``, ``manifest.json`` and ``lock``.

``rows.jsonl`` holds one JSON object per cell x rotation (per cell for planners other than
``grid``), appended and flushed as tasks
finish, each with the short hash of its config (``config_hash``); ``cells.csv`` the best
over rotations per cell; ``manifest.json`` the config identity and one entry per session
(start, end, wall time, cells/s and the environment it ran in: versions, git sha, CPU);
``lock`` the pid of the sweep writing the folder, which holds an exclusive ``flock`` on it.
"""

from __future__ import annotations

import csv
from pathlib import Path

from rotclone_sim.models.ur5_visuals import visual_source
from rotclone_sim.runfolder import append_tagged, read_manifest, read_tagged_lines
from rotclone_sim.runfolder import environment as run_environment
from rotclone_sim.sweep.records import CELL_COLUMNS, Cell, SweepRow


def read_sweep_manifest(path: Path) -> dict | None:
    """A sweep folder's ``manifest.json`` (``runfolder.read_manifest``): its config must
    have an integer ``rotations``."""
    return read_manifest(path, _sweep_config_problem)


def environment() -> dict:
    """``runfolder.environment`` plus ``ur5_visuals``: what the UR5's pictures on this
    machine wear (the real ur_description meshes of ``make meshes`` or the procedural
    shells); collision geometry, and so every planned figure, is the same either way."""
    return run_environment(ur5_visuals=visual_source("ur5"))


def _sweep_config_problem(config: dict) -> str:
    rotations = config.get("rotations")
    if not isinstance(rotations, int) or isinstance(rotations, bool) or rotations < 1:
        return f"config.rotations: {rotations!r} is not an integer >= 1"
    planner = config.get("planner", "grid")
    if not isinstance(planner, str):
        return f"config.planner: {planner!r} is not a planner name"
    return ""


def load_rows(out_dir: Path, rows_per_cell: int, config: str) -> list[SweepRow]:
    """Rows of complete cells in ``rows.jsonl``, all of config hash ``config``.

    A cell is complete with ``rows_per_cell`` distinct rotations (``SweepConfig
    .rows_per_cell``: the rotations for ``grid``, else 1). A torn last line and rows of
    cells that lack some rotation are dropped (the file is rewritten without them); any
    other line that is not a row of this config raises ConfigError naming the file and
    line.
    """
    path = Path(out_dir) / "rows.jsonl"
    rows, torn = read_tagged_lines(path, config, SweepRow.from_json, "sweep")
    per_cell: dict[tuple[int, int], set[int]] = {}
    for r in rows:
        per_cell.setdefault((r.ix, r.iy), set()).add(r.rotation_index)
    complete = {c for c, ks in per_cell.items() if len(ks) == rows_per_cell}
    seen: set[tuple[int, int, int]] = set()
    unique: list[SweepRow] = []
    for r in rows:
        key = (r.ix, r.iy, r.rotation_index)
        if (r.ix, r.iy) in complete and key not in seen:
            seen.add(key)
            unique.append(r)
    if torn or len(unique) != len(rows):
        with path.open("w") as f:
            append_rows(f, unique, config)
    return unique


def append_rows(f, rows: list[SweepRow], config: str) -> None:
    """Append rows, each tagged with config hash ``config``, to an open ``rows.jsonl`` and
    flush them to disk."""
    append_tagged(f, [r.to_json() for r in rows], config)


def cell_table(rows: list[SweepRow]) -> list[Cell]:
    """Per cell (row by row), the best rotation (``Cell.best_of``)."""
    per_cell: dict[tuple[int, int], list[SweepRow]] = {}
    for r in rows:
        per_cell.setdefault((r.iy, r.ix), []).append(r)
    return [Cell.best_of(per_cell[key]) for key in sorted(per_cell)]


def write_cells_csv(path: Path, cells: list[Cell]) -> Path:
    """Write ``cells.csv`` (floats at full precision, None as empty)."""
    with Path(path).open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(CELL_COLUMNS)
        for c in cells:
            values = [getattr(c, k) for k in CELL_COLUMNS]
            writer.writerow(
                ["" if v is None else (repr(v) if isinstance(v, float) else v) for v in values]
            )
    return Path(path)


def read_cells_csv(path: Path) -> list[Cell]:
    """Cells back from ``cells.csv`` (numbers as floats/ints, empty as None)."""
    out = []
    with Path(path).open(newline="") as f:
        for row in csv.DictReader(f):
            values: dict = {}
            for k in CELL_COLUMNS:
                v = row[k]
                if k == "reason":
                    values[k] = v
                elif v == "":
                    values[k] = None
                elif k in ("feasible", "best_rotation_index", "best_start"):
                    values[k] = int(v)
                else:
                    values[k] = float(v)
            out.append(Cell(**values))
    return out
