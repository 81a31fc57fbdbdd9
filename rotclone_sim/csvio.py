"""Strict reading of numeric CSV files (recordings, pose files) with one clear error."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from rotclone_sim.errors import DemoError


def read_numeric_csv(path: Path, columns: tuple[str, ...]) -> np.ndarray:
    """The ``columns`` of a numeric CSV as (N, len(columns)) floats, the first column a time
    that must strictly increase. Raises one DemoError naming the file, row and field."""
    path = Path(path)
    if not path.is_file():
        raise DemoError(f"{path}: no such file; give the path of a {','.join(columns)} CSV")
    with path.open(newline="") as f:
        reader = csv.reader(f)
        header = [h.strip() for h in next(reader, [])]
        missing = [c for c in columns if c not in header]
        if missing:
            raise DemoError(
                f"{path}: header lacks column(s) {missing}; the header must be {','.join(columns)}"
            )
        index = [header.index(c) for c in columns]
        rows = []
        for n, raw in enumerate(reader, start=1):
            if len(raw) != len(header):
                raise DemoError(
                    f"{path}: row {n} has {len(raw)} fields, the header "
                    f"{len(header)}; give one value per column"
                )
            row = []
            for c, i in zip(columns, index, strict=True):
                try:
                    v = float(raw[i])
                except ValueError:
                    raise DemoError(
                        f"{path}: row {n}, field {c}: {raw[i]!r} is not a number"
                    ) from None
                if not math.isfinite(v):
                    raise DemoError(
                        f"{path}: row {n}, field {c}: {raw[i]} is not finite; "
                        f"replace it with a measured value"
                    )
                row.append(v)
            rows.append(row)
    if len(rows) < 2:
        raise DemoError(f"{path}: {len(rows)} data row(s); a trajectory needs at least 2")
    t = np.array([r[0] for r in rows])
    bad = np.flatnonzero(np.diff(t) <= 0)
    if bad.size:
        raise DemoError(
            f"{path}: row {bad[0] + 2}, field t: time {t[bad[0] + 1]} does not "
            f"increase (previous {t[bad[0]]}); times must strictly increase"
        )
    return np.array(rows)
