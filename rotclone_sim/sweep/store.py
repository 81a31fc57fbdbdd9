"""A sweep folder on disk: ``rows.jsonl``, ``cells.csv``, ``manifest.json`` and ``lock``.

``rows.jsonl`` holds one JSON object per cell x rotation (per cell for planners other than
``grid``), appended and fsynced as tasks finish, each with the short hash of its config
(``config_hash``), never rewritten (``SWEEP_FORMAT``, ``runfolder.run_jobs``);
``cells.csv`` the best over rotations per cell; ``manifest.json`` the config identity and
one entry per session (start, end, wall time, cells/s and the environment it ran in:
versions, git sha, CPU);
``lock`` the pid of the sweep writing the folder, which holds an exclusive ``flock`` on it.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Iterable
from pathlib import Path

from rotclone_sim.errors import ConfigError
from rotclone_sim.planning.plan import best_rotation
from rotclone_sim.rowfile import RunFormat, scan_rows
from rotclone_sim.runfolder import read_manifest
from rotclone_sim.sweep.config import IDENTITY_DEFAULTS, rows_per_cell
from rotclone_sim.sweep.records import CELL_COLUMNS, Cell, SweepRow
from rotclone_sim.writer import write_text


def read_sweep_manifest(path: Path) -> dict | None:
    """A sweep folder's ``manifest.json`` (``runfolder.read_manifest``): its config must
    have an integer ``rotations``."""
    return read_manifest(path, _sweep_config_problem)


def _sweep_config_problem(config: dict) -> str:
    rotations = config.get("rotations")
    if not isinstance(rotations, int) or isinstance(rotations, bool) or rotations < 1:
        return f"config.rotations: {rotations!r} is not an integer >= 1"
    planner = config.get("planner", "grid")
    if not isinstance(planner, str):
        return f"config.planner: {planner!r} is not a planner name"
    return ""


def _job(row: SweepRow) -> tuple[int, int, float, float]:
    """A row's cell, as ``SweepConfig.cells`` names it: (ix, iy, x, y)."""
    return (row.ix, row.iy, row.x, row.y)


def _rotation(row: SweepRow) -> int:
    return row.rotation_index


SWEEP_FORMAT = RunFormat(
    what="sweep",
    parse=SweepRow.from_json,
    job_of=_job,
    to_json=SweepRow.to_json,
    part_of=_rotation,
    parts=rows_per_cell,
    config_problem=_sweep_config_problem,
    defaults=IDENTITY_DEFAULTS,
)
"""A sweep's rows (``runfolder.run_jobs``): one per cell and rotation for ``grid`` with
``every_rotation`` (a cell complete with ``rows_per_cell`` distinct rotations), one per
cell otherwise."""


def load_rows(out_dir: Path, rows_per_cell: int, config: str) -> list[SweepRow]:
    """Rows of complete cells in ``rows.jsonl``, all of config hash ``config``
    (``rowfile.scan_rows``: a torn last line, the rows of cells that lack some rotation and
    second copies are left out; the file is never changed); any other line that is not a
    row of this config raises ConfigError naming the file and line."""
    return list(scan_rows(Path(out_dir) / SWEEP_FORMAT.file, SWEEP_FORMAT, config, rows_per_cell))


def cell_table(rows: Iterable[SweepRow]) -> list[Cell]:
    """Per cell (row by row), the best rotation (``Cell.best_of``), folded as the rows
    stream by: only the best row of each cell so far is held."""
    best: dict[tuple[int, int], SweepRow] = {}
    for r in rows:
        key = (r.iy, r.ix)
        best[key] = best_rotation([best[key], r]) if key in best else r
    return [Cell.best_of([best[key]]) for key in sorted(best)]


def write_cells_csv(path: Path, cells: list[Cell]) -> Path:
    """Write ``cells.csv`` atomically (floats at full precision, None as empty)."""
    text = io.StringIO(newline="")
    writer = csv.writer(text)
    writer.writerow(CELL_COLUMNS)
    for c in cells:
        values = [getattr(c, k) for k in CELL_COLUMNS]
        writer.writerow(
            ["" if v is None else (repr(v) if isinstance(v, float) else v) for v in values]
        )
    return write_text(path, text.getvalue())


INT_COLUMNS = ("feasible", "best_rotation_index", "best_start")


def read_cells_csv(path: Path) -> list[Cell]:
    """Cells back from ``cells.csv`` (``parse_cells_csv``)."""
    from rotclone_sim.jsonio import read_text

    path = Path(path)
    return parse_cells_csv(read_text(path, str(path), "give a sweep's cells.csv"), str(path))


def parse_cells_csv(text: str, label: str) -> list[Cell]:
    """Cells of the text of a ``cells.csv`` (numbers as floats/ints, empty as None);
    ConfigError naming ``label`` (the file), the line and the column for a missing column
    or a bad value."""
    reader = csv.DictReader(io.StringIO(text, newline=""))
    missing = [k for k in CELL_COLUMNS if k not in (reader.fieldnames or ())]
    if missing:
        raise ConfigError(
            f"{label}: column {missing[0]} missing; a sweep's cells.csv has the columns "
            f"{','.join(CELL_COLUMNS)}"
        )
    try:
        return [_cell(label, n, row) for n, row in enumerate(reader, 2)]
    except csv.Error as exc:
        fix = "regenerate it with rotclone sweep"
        raise ConfigError(f"{label}: not a CSV file ({exc}); {fix}") from None


def _cell(label: str, line: int, row: dict) -> Cell:
    """The cell of line ``line`` of ``cells.csv``."""
    values: dict = {}
    for k in CELL_COLUMNS:
        v = row[k]
        if k == "reason" and v is not None:
            values[k] = v
        elif v == "" and k != "feasible":
            values[k] = None
        else:
            try:
                values[k] = int(v) if k in INT_COLUMNS else float(v)
            except (TypeError, ValueError):
                kind = "an integer" if k in INT_COLUMNS else "a number"
                raise ConfigError(
                    f"{label}:{line}: column {k}: {v!r} is not {kind}; regenerate the file "
                    "with rotclone sweep"
                ) from None
    return Cell(**values)
