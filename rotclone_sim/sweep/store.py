"""A sweep folder on disk: ``rows.jsonl``, ``cells.csv`` and ``manifest.json``.

``rows.jsonl`` holds one JSON object per cell x rotation, appended and flushed as tasks
finish; ``cells.csv`` the best over rotations per cell; ``manifest.json`` the config
identity and one entry per session (start, end, wall time, cells/s and the environment it
ran in: versions, git sha, CPU).
"""

from __future__ import annotations

import csv
import json
import os
import platform
import subprocess
import sys
from pathlib import Path

from rotclone_sim.constants import DATA_DIR, VERSION
from rotclone_sim.sweep.records import CELL_COLUMNS, Cell, SweepRow


def environment() -> dict:
    """Versions, git sha (None outside a git checkout, e.g. a wheel install), CPU, host."""
    import mink
    import mujoco
    import numpy

    try:
        sha = (
            subprocess.run(
                ["git", "rev-parse", "HEAD"],
                cwd=DATA_DIR,
                text=True,
                capture_output=True,
                check=False,
            ).stdout.strip()
            or None
        )
    except OSError:
        sha = None
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {
        "python": sys.version.split()[0],
        "mujoco": mujoco.__version__,
        "numpy": numpy.__version__,
        "mink": getattr(mink, "__version__", "unknown"),
        "rotclone_sim": VERSION,
        "git_sha": sha,
        "cpu": cpu,
        "cpu_count": os.cpu_count(),
        "host": platform.node(),
    }


def load_rows(out_dir: Path, rotations: int) -> list[SweepRow]:
    """Rows of complete cells in ``rows.jsonl``; a torn last line and rows of cells that
    lack some rotation are dropped (the file is rewritten without them)."""
    path = Path(out_dir) / "rows.jsonl"
    if not path.exists():
        return []
    rows = []
    for line in path.read_text().splitlines():
        try:
            rows.append(SweepRow(**json.loads(line)))
        except json.JSONDecodeError:
            continue  # a line torn by a kill
    per_cell: dict[tuple[int, int], set[int]] = {}
    for r in rows:
        per_cell.setdefault((r.ix, r.iy), set()).add(r.rotation_index)
    complete = {c for c, ks in per_cell.items() if len(ks) == rotations}
    seen, unique = set(), []
    for r in rows:
        key = (r.ix, r.iy, r.rotation_index)
        if (r.ix, r.iy) in complete and key not in seen:
            seen.add(key)
            unique.append(r)
    if len(unique) != len(rows):
        path.write_text("".join(json.dumps(r.to_json()) + "\n" for r in unique))
    return unique


def append_rows(f, rows: list[SweepRow]) -> None:
    """Append rows to an open ``rows.jsonl`` and flush them to disk."""
    f.write("".join(json.dumps(r.to_json()) + "\n" for r in rows))
    f.flush()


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
