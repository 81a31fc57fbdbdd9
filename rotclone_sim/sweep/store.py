"""A sweep folder on disk: ``rows.jsonl``, ``cells.csv``, ``manifest.json`` and ``lock``.

``rows.jsonl`` holds one JSON object per cell x rotation, appended and flushed as tasks
finish, each with the short hash of its config (``config_hash``); ``cells.csv`` the best
over rotations per cell; ``manifest.json`` the config identity and one entry per session
(start, end, wall time, cells/s and the environment it ran in: versions, git sha, CPU);
``lock`` the pid of the sweep writing the folder, which holds an exclusive ``flock`` on it.
"""

from __future__ import annotations

import csv
import fcntl
import hashlib
import json
import os
import platform
import subprocess
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from rotclone_sim.constants import DATA_DIR, VERSION
from rotclone_sim.errors import ConfigError
from rotclone_sim.sweep.records import CELL_COLUMNS, Cell, SweepRow

CONFIG_KEY = "config"
"""The field of a ``rows.jsonl`` line holding its ``config_hash``."""


@contextmanager
def folder_lock(out_dir: Path) -> Iterator[None]:
    """Hold an exclusive, non-blocking ``flock`` on ``out_dir/lock`` (which records the
    holder's pid) while the block runs; ConfigError when another process holds it."""
    path = Path(out_dir) / "lock"
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            pid = os.pread(fd, 32, 0).decode(errors="replace").strip() or "?"
            raise ConfigError(
                f"{out_dir}: another sweep (pid {pid}) is writing here; wait for it or use "
                "another --out"
            ) from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        yield
    finally:
        os.close(fd)  # releases the lock


def config_hash(identity: dict) -> str:
    """Short hash of a config identity (``SweepConfig.identity``), stored in every row."""
    return hashlib.sha256(json.dumps(identity, sort_keys=True).encode()).hexdigest()[:16]


def read_manifest(path: Path) -> dict | None:
    """``manifest.json`` (None when absent), checked for its shape: ``config`` an object
    with an integer ``rotations``, ``sessions`` a list of objects."""
    path = Path(path)
    if not path.exists():
        return None
    try:
        doc = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        problem = "empty" if not path.read_bytes().strip() else f"not JSON ({exc})"
    else:
        problem = _manifest_problem(doc)
    if problem:
        raise ConfigError(
            f"{path}: {problem}; delete it (the rows stay, checked by their config hash) "
            "or use another --out"
        )
    return doc


def _manifest_problem(doc: object) -> str:
    if not isinstance(doc, dict):
        return "not a JSON object"
    config, sessions = doc.get("config"), doc.get("sessions")
    if not isinstance(config, dict):
        return "no 'config' object"
    rotations = config.get("rotations")
    if not isinstance(rotations, int) or isinstance(rotations, bool) or rotations < 1:
        return f"config.rotations: {rotations!r} is not an integer >= 1"
    if not isinstance(sessions, list) or not all(isinstance(x, dict) for x in sessions):
        return "no 'sessions' list of objects"
    return ""


def environment() -> dict:
    """Versions, git sha (None outside a git checkout, e.g. a wheel install), CPU, host, and
    ``ur5_visuals``: what the UR5's pictures on this machine wear (the real ur_description
    meshes of ``make meshes`` or the procedural shells); collision geometry, and so every
    planned figure, is the same either way."""
    import mink
    import mujoco
    import numpy

    from rotclone_sim.models.ur5_visuals import visual_source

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
        "ur5_visuals": visual_source("ur5"),
    }


def load_rows(out_dir: Path, rotations: int, config: str) -> list[SweepRow]:
    """Rows of complete cells in ``rows.jsonl``, all of config hash ``config``.

    A torn last line and rows of cells that lack some rotation are dropped (the file is
    rewritten without them); any other line that is not a row of this config raises
    ConfigError naming the file and line.
    """
    path = Path(out_dir) / "rows.jsonl"
    if not path.exists():
        return []
    lines = path.read_text().splitlines()
    parsed = [_parse_row(path, n, line, config, n == len(lines)) for n, line in enumerate(lines, 1)]
    torn = None in parsed
    rows = [r for r in parsed if r is not None]
    per_cell: dict[tuple[int, int], set[int]] = {}
    for r in rows:
        per_cell.setdefault((r.ix, r.iy), set()).add(r.rotation_index)
    complete = {c for c, ks in per_cell.items() if len(ks) == rotations}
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


def _parse_row(path: Path, n: int, line: str, config: str, last: bool) -> SweepRow | None:
    """The row of line ``n``, or None for a torn last line."""
    try:
        doc = json.loads(line)
    except json.JSONDecodeError:
        if last:
            return None  # a line torn by a kill
        problem = "not JSON"
    else:
        row_config = doc.pop(CONFIG_KEY, None) if isinstance(doc, dict) else None
        if row_config != config:
            found = f"config hash {row_config!r}" if row_config else "no config hash"
            raise ConfigError(
                f"{path}:{n}: a row of another config ({found}, this sweep's is {config!r}); "
                "use another --out folder or delete this one"
            )
        try:
            return SweepRow.from_json(doc)
        except ValueError as exc:
            problem = str(exc)
    raise ConfigError(
        f"{path}:{n}: not a sweep row ({problem}); delete this line (its cell is recomputed) "
        "or the folder"
    )


def append_rows(f, rows: list[SweepRow], config: str) -> None:
    """Append rows, each tagged with config hash ``config``, to an open ``rows.jsonl`` and
    flush them to disk."""
    f.write("".join(json.dumps({**r.to_json(), CONFIG_KEY: config}) + "\n" for r in rows))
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
