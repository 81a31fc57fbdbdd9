"""Strict reading of numeric CSV files (recordings, pose files) with one clear error."""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path

import numpy as np

from rotclone_sim.errors import DemoError

MAX_DEMO_BYTES = 16 << 20
"""The largest demo file (CSV or sidecar) read [bytes]: a 100 000-row take is about 10 MB."""
MAX_DEMO_ROWS = 100_000
"""The most samples a demonstration holds (about 17 min at 100 Hz); more is refused before
any work."""


def read_text_file(path: Path) -> str:
    """The content of a text file, or a DemoError naming it when it is binary, not UTF-8
    or more than ``MAX_DEMO_BYTES`` long (checked before reading)."""
    size = Path(path).stat().st_size
    if size > MAX_DEMO_BYTES:
        raise DemoError(
            f"{path}: {size} bytes, more than the {MAX_DEMO_BYTES} a demo file may have; "
            "resample the take to fewer rows"
        )
    data = Path(path).read_bytes()
    if b"\0" in data:
        raise DemoError(
            f"{path}: binary file (NUL byte at offset {data.index(0)}); give the CSV/JSON text"
        )
    try:
        return data.decode("utf-8-sig")  # a byte-order mark is fine
    except UnicodeDecodeError as err:
        raise DemoError(
            f"{path}: not UTF-8 text (byte {data[err.start]:#04x} at offset {err.start}); "
            "save it as UTF-8"
        ) from None


def read_numeric_csv(path: Path, columns: tuple[str, ...], min_rows: int = 2) -> np.ndarray:
    """The ``columns`` of a numeric CSV as (N, len(columns)) floats, validated row by row.

    The header must hold exactly ``columns`` (any order); the first column is a time [s]
    that must strictly increase. Raises one DemoError naming the file, row and field.
    """
    path = Path(path)
    if not path.is_file():
        raise DemoError(f"{path}: file not found; pass a CSV with the header {','.join(columns)}")
    text = read_text_file(path)
    if text and not text.endswith("\n"):
        raise DemoError(
            f"{path}: file ends without a newline: the last row may be cut; re-export it"
        )
    try:
        reader = csv.reader(io.StringIO(text, newline=""))
        lines = [(n, row) for n, row in enumerate(reader, start=1) if row]
    except csv.Error as err:
        raise DemoError(f"{path}: not a CSV file ({err}); export the data as CSV text") from None
    if not lines:
        raise DemoError(f"{path}: empty; the first line must be the header {','.join(columns)}")
    header = [name.strip() for name in lines[0][1]]
    expected = ",".join(columns)
    for name in columns:
        if name not in header:
            raise DemoError(
                f"{path}: header, field '{name}': column missing; the header must be {expected}"
            )
    extra = [name for name in header if name not in columns or header.count(name) > 1]
    if extra:
        prefix = extra[0].rsplit("_", 1)[0]
        have = sum(name.startswith(prefix) for name in header)
        want = sum(name.startswith(prefix) for name in columns)
        count = f" ({have} {prefix} columns, {want} expected)" if have != want else ""
        raise DemoError(
            f"{path}: header, field '{extra[0]}': unexpected column{count}; the header must "
            f"be {expected}"
        )
    rows = lines[1:]
    if len(rows) > MAX_DEMO_ROWS:
        raise DemoError(
            f"{path}: {len(rows)} data rows, more than {MAX_DEMO_ROWS}; resample the take "
            "(the planner needs tens of samples a second, not thousands)"
        )
    if len(rows) < min_rows:
        raise DemoError(
            f"{path}: {len(rows)} data row(s); at least {min_rows} samples are needed "
            "(record a longer take)"
        )
    index = [header.index(name) for name in columns]
    data = np.empty((len(rows), len(columns)))
    for r, (line, row) in enumerate(rows, start=1):
        where = f"{path}: row {r} (line {line})"
        if len(row) != len(header):
            raise DemoError(
                f"{where}: {len(row)} fields, the header has {len(header)}; give "
                f"one value for each of {','.join(header)}"
            )
        for c, (name, i) in enumerate(zip(columns, index, strict=True)):
            text = row[i].strip()
            try:
                value = float(text)
            except ValueError:
                raise DemoError(
                    f"{where}, field '{name}': {text!r} is not a number; write a "
                    "decimal number (seconds or radians)"
                ) from None
            if not math.isfinite(value):
                raise DemoError(
                    f"{where}, field '{name}': {text!r} is not finite; replace it "
                    "with the recorded value or drop the row"
                )
            data[r - 1, c] = value
        if r > 1 and data[r - 1, 0] <= data[r - 2, 0]:
            raise DemoError(
                f"{where}, field 't': {float(data[r - 1, 0])!r} s does not come after the "
                f"previous row's {float(data[r - 2, 0])!r} s; times must strictly increase "
                "(sort the rows or drop duplicates)"
            )
    return data


def read_json_object(sidecar: Path, expected: str) -> dict:
    """The JSON object in ``sidecar``; DemoError names the file and the fix when it is not
    JSON or not an object (``expected``: what to write instead, e.g. 'one with the keys
    ...')."""
    from rotclone_sim.jsonio import parse_json

    # capped nesting and number lengths: one line, never a RecursionError
    meta = parse_json(read_text_file(sidecar), str(sidecar), "fix the syntax", DemoError)
    if not isinstance(meta, dict):
        raise DemoError(f"{sidecar}: not a JSON object; write {expected}")
    return meta
