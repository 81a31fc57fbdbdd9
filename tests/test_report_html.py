"""The report trusts nothing in the folder: payloads in every field of every kind of folder
come out escaped, links out and FIFOs are not read, each malformed input is one line
naming the file and the field, and ``--anonymous`` leaves out the host."""

from __future__ import annotations

import copy
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from rotclone_sim.cli.main import main
from rotclone_sim.errors import ConfigError
from rotclone_sim.show.report import build_report
from rotclone_sim.sweep.records import CELL_COLUMNS
from tests.conftest import HANG_S

ROOT = Path(__file__).resolve().parents[1]
PAYLOADS = ("<script>alert(1)</script>", '"><img src=x onerror=alert(1)>', "'><svg onload=x>")
PNG = b"\x89PNG\r\n\x1a\n" + b"\0" * 32
SESSION = {
    "started": "2026-01-01T00:00:00+00:00",
    "finished": "2026-01-01T00:01:00+00:00",
    "backend": "inline",
    "workers": 1,
    "computed": 25,
    "wall_s": 60.0,
    "per_s": 0.4,
    "environment": {"host": "myhost", "cpu": "mycpu", "git_sha": "abc123", "python": "3.12"},
}
MANIFEST = {
    "config": {"kind": "sweep", "step": 0.3, "planner": "grid", "rotations": 4},
    "sessions": [SESSION],
    "finished": "2026-01-01T00:01:00+00:00",
    "wall_s": 60.0,
    "unit": "cell",
}
RUN = {"rotation_rad": 0.39, "start_index": 0, "cost": 2.75, "success": True, "tears": 0}
RUN.update(slice_height_m=0.05, slice_to_tip_m=0.004, slips=0, planner="grid", outcome="held")
COMPARE = {"target_xy": [0.45, 0.1], "tomato": "firm", "rotations": [RUN]}
PLAN = {"planner": "grid", "best": {"rotation_rad": 0.1, "start_index": 0, "cost": 2.0, "t": [0]}}
REGRESS = {
    "rows": [dict(index=3, x=0.4, y=0.1, tomato="firm", success=True, slice_height_m=0.05, cost=2)],
    "rates": [
        dict(tomato="firm", successes=1, n=1, rate=1.0, low=0.2, high=1.0, baseline=0.9)
        | {"regressed": False}
    ],
}
RATES = {
    "rates": [
        dict(factor="sigma_mm", level=1.0, preset="firm", successes=1, n=2, rate=0.5, low=0.1)
        | {"high": 0.9, "outcomes": {"held": 1, "dropped": 1}}
    ]
}
PREDICTIONS = {
    "thresholds": [
        dict(variant="v", preset="firm", take="t", predicted_mm=1.0, shallowest_held_mm=2.0)
        | {"deepest_not_held_mm": 0.5}
    ]
}
CELLS = [
    ",".join(CELL_COLUMNS),
    "0.0,0.0,1,2.5,0.39,1,0,",
    "0.3,0.0,0,,,,,reach",
]
FOLDERS: dict[str, dict[str, object]] = {
    "sweep": {"manifest.json": MANIFEST, "cells.csv": "\n".join(CELLS) + "\n"},
    "regress": {"regress.json": REGRESS},
    "demo": {"compare.json": COMPARE, "plan.json": PLAN},
    "compare": {"compare.json": COMPARE},
    "planners": {
        "plans/manifest.json": {},
        "table.csv": "part,spec,feasible,median_cost\nmap,grid,216,2.596\n",
        "pickups.csv": "spec,tomato,successes,n\ngrid,firm,19,20\n",
    },
    "robustness": {"rates.json": RATES, "manifest.json": dict(MANIFEST, unit="run")},
    "strategies": {"comparison.md": "| VS | 0.9 |\n"},
    "predictions": {"predictions.json": PREDICTIONS, "predictions.md": "| a | b |\n"},
}
"""A minimal folder of each kind: file name -> JSON document or text."""


def _write(folder: Path, files: dict[str, object]) -> Path:
    for name, content in files.items():
        path = folder / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(content if isinstance(content, str) else json.dumps(content))
    return folder


def _leaves(doc, path=()):
    """The paths of every leaf value (and of every object, for a payload key) of a doc."""
    if isinstance(doc, dict):
        yield path + ("<key>",)
        for k, v in doc.items():
            yield from _leaves(v, path + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from _leaves(v, path + (i,))
    else:
        yield path


def _with_payload(doc, path, payload):
    doc = copy.deepcopy(doc)
    if not path or path == ("<key>",):
        return {**doc, payload: payload} if path else payload
    inner = doc
    for k in path[:-1]:
        inner = inner[k]
    if path[-1] == "<key>":
        inner[payload] = payload
    else:
        inner[path[-1]] = payload
    return doc


def _csv_variants(text: str, payload: str):
    lines = text.splitlines()
    for r, line in enumerate(lines):
        cells = line.split(",")
        for c in range(len(cells)):
            changed = [*cells[:c], payload.replace(",", ";"), *cells[c + 1 :]]
            text = "\n".join([*lines[:r], ",".join(changed), *lines[r + 1 :]])
            yield f"line {r + 1} column {c + 1}", text


def _variants(files: dict[str, object]):
    """(where, files) with one payload in one field of one file, for each field."""
    for name, content in files.items():
        for payload in PAYLOADS:
            if isinstance(content, str) and name.endswith(".csv"):
                for where, text in _csv_variants(content, payload):
                    yield f"{name} {where}", {**files, name: text}
            elif isinstance(content, str):
                yield name, {**files, name: content + payload}
            else:
                for path in _leaves(content):
                    yield f"{name} {path}", {**files, name: _with_payload(content, path, payload)}


def _assert_clean(page: str, where: str) -> None:
    for payload in PAYLOADS:
        assert payload not in page, where
    assert "<script>alert" not in page and "<img src=x" not in page and "<svg" not in page, where


@pytest.mark.parametrize("kind", FOLDERS)
def test_payloads_in_every_field_come_out_escaped(tmp_path, kind):
    assert "<!DOCTYPE html>" in build_report(_write(tmp_path / "clean", FOLDERS[kind]))
    shown = refused = 0
    for n, (where, files) in enumerate(_variants(FOLDERS[kind])):
        folder = _write(tmp_path / f"v{n}", files)
        try:
            page = build_report(folder)
        except ConfigError as exc:  # a payload where a number belongs: named, not shown
            message = str(exc)
            assert "\n" not in message and str(folder) in message, where
            refused += 1
            continue
        _assert_clean(page, where)
        shown += "&lt;script&gt;" in page or "&quot;&gt;&lt;img" in page or "&#x27;&gt;" in page
    assert shown > 0  # the payloads were printed, escaped, not only refused
    assert shown + refused > 0


def test_payloads_in_names_come_out_escaped(tmp_path):
    folder = _write(tmp_path / "<img src=x onerror=alert(1)>", FOLDERS["compare"])
    (folder / "<svg onload=x>.png").write_bytes(PNG)
    (folder / "'><svg onload=x>").write_text("other")
    page = build_report(folder)
    _assert_clean(page, "names")
    assert "&lt;svg onload=x&gt;.png" in page and "data:image/png;base64," in page


def test_links_out_of_the_folder_and_fifos_are_not_read(tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text("TOP-SECRET")
    outside_png = tmp_path / "outside.png"
    outside_png.write_bytes(PNG + b"SECRET-IMAGE")
    folder = _write(tmp_path / "compare", FOLDERS["compare"])
    (folder / "summary.txt").symlink_to(secret)
    (folder / "figure.png").symlink_to(outside_png)
    os.mkfifo(folder / "notes.txt")
    (folder / "x.png").mkdir()  # a folder named like a figure
    cmd = [sys.executable, "-m", "rotclone_sim.cli", "report", str(folder)]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    done = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=HANG_S)  # no hang
    assert done.returncode == 0, done.stderr
    page = (folder / "report.html").read_text()
    assert "TOP-SECRET" not in page and "data:image/png" not in page
    assert "<li>summary.txt: a symbolic link</li>" in page
    assert "<li>figure.png: a symbolic link</li>" in page
    assert "<li>notes.txt: a FIFO</li>" in page


def test_a_parts_folder_that_is_a_link_is_not_read(tmp_path):
    elsewhere = _write(tmp_path / "elsewhere", {"manifest.json": {}})
    folder = _write(tmp_path / "planners", {"table.csv": "a,b\n1,2\n"})
    (folder / "plans").symlink_to(elsewhere)
    assert main(["report", str(folder)]) == 2  # not a planners folder through the link


def test_anonymous_leaves_out_host_cpu_and_git_sha(tmp_path):
    folder = _write(tmp_path / "sweep", FOLDERS["sweep"])
    page = build_report(folder)
    assert "myhost" in page and "mycpu" in page and "abc123" in page
    anonymous = build_report(folder, anonymous=True)
    assert "myhost" not in anonymous and "mycpu" not in anonymous and "abc123" not in anonymous
    assert main(["report", str(folder), "--anonymous"]) == 0
    assert "myhost" not in (folder / "report.html").read_text()


def _sweep(**changes) -> dict[str, object]:
    return {**FOLDERS["sweep"], **changes}


MALFORMED = {
    "torn manifest": (_sweep(**{"manifest.json": '{"config": {"st'}), "manifest.json: not JSON"),
    "list manifest": (_sweep(**{"manifest.json": "[]"}), "manifest.json: the file: [] is not"),
    "step abc": (
        _sweep(**{"manifest.json": dict(MANIFEST, config={"step": "abc"})}),
        'manifest.json: field config.step: "abc" is not a number',
    ),
    "cells.csv without a column": (
        _sweep(**{"cells.csv": "x,y,feasible\n0,0,1\n"}),
        "cells.csv: column best_cost missing",
    ),
    "feasible=True": (
        _sweep(**{"cells.csv": CELLS[0] + "\n0.0,0.0,True,2.5,0.39,1,0,\n"}),
        "cells.csv:2: column feasible: 'True' is not an integer",
    ),
    "regress.json without keys": (
        {"regress.json": {"rows": [{"index": 1}], "rates": []}},
        "regress.json: field rows[0].x: missing",
    ),
    "regress rate of a string": (
        {"regress.json": {"rows": [], "rates": [dict(REGRESS["rates"][0], successes="1")]}},
        'regress.json: field rates[0].successes: "1" is not an integer',
    ),
    "compare target_xy not a list": (
        {"compare.json": dict(COMPARE, target_xy="0.4")},
        'compare.json: field target_xy: "0.4" is not a list',
    ),
    "deep sidecar": (
        {"compare.json": "[" * 100000 + "]" * 100000},
        "compare.json: nested 100000 levels deep",
    ),
    "long number": (
        {"compare.json": json.dumps(dict(COMPARE, tomato=12345)).replace("12345", "1" * 5000)},
        "compare.json: field tomato: a number of 5000 characters",
    ),
}


@pytest.mark.parametrize("case", MALFORMED)
def test_each_malformed_input_is_one_line_naming_file_and_field(tmp_path, capsys, case):
    files, needle = MALFORMED[case]
    folder = _write(tmp_path / "f", files)
    assert main(["report", str(folder)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and needle in err and str(folder) in err, err
    assert not (folder / "report.html").exists()


def test_non_utf8_compare_json_is_one_line(tmp_path, capsys):
    folder = tmp_path / "f"
    folder.mkdir()
    (folder / "compare.json").write_bytes(b'{"tomato": "\xff"}')
    assert main(["report", str(folder)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "compare.json: not UTF-8 text (byte 0xff at offset 12)" in err


def test_an_out_that_cannot_be_written_is_one_line(tmp_path, capsys, monkeypatch):
    folder = _write(tmp_path / "f", FOLDERS["compare"])
    from rotclone_sim.studies import outputs

    def refused(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(outputs.tempfile, "mkstemp", refused)  # as a read-only folder for root
    assert main(["report", str(folder), "--out", str(tmp_path / "ro" / "page.html")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--out" in err and "cannot write in" in err
