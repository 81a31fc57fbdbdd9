"""The job runner's folder: a sweep killed inside each critical section (an instrumented
checkpoint of the writer, not a kill at a random time) loses no row and resumes to a
byte-equal result; a folder holding links is refused in one line."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from rotclone_sim.cli.main import main
from rotclone_sim.studies.workload import PARTS
from rotclone_sim.writer import TEMP_MARK
from tests.conftest import HANG_S

ROOT = Path(__file__).resolve().parents[1]
SWEEP = ["sweep", "--xmin=-0.6", "--xmax=0.6", "--ymin=-0.6", "--ymax=0.6", "--step=0.3"]
SWEEP += ["--rotations=4", "--backend=inline", "--workers=1", "--no-progress"]  # 25 cells, 3 tasks

KILL = """
import os, sys
from pathlib import Path
from rotclone_sim import writer
point, name, nth = sys.argv[1], sys.argv[2], int(sys.argv[3])
seen = []
def kill(at, path):
    if at == point and Path(path).name == name:
        seen.append(at)
        if len(seen) == nth:
            os._exit(9)
writer.on_checkpoint = kill
from rotclone_sim.cli.main import main
from rotclone_sim.studies.workload import PARTS
sys.exit(main(sys.argv[4:]))
"""


def _killed(out: Path, point: str, name: str, nth: int) -> None:
    """``rotclone sweep`` into ``out`` in a process killed at the ``nth`` checkpoint
    ``point`` of file ``name``."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    cmd = [sys.executable, "-c", KILL, point, name, str(nth), *SWEEP, "--out", str(out)]
    done = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=HANG_S)
    assert done.returncode == 9, done.stderr  # it reached the point and died there


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """(cells.csv bytes, the set of row lines) of an uninterrupted sweep."""
    out = tmp_path_factory.mktemp("ref") / "sweep"
    assert main([*SWEEP, "--out", str(out)]) == 0
    return (out / "cells.csv").read_bytes(), set((out / "rows.jsonl").read_text().splitlines())


def _complete_lines(path: Path) -> bytes:
    data = path.read_bytes() if path.exists() else b""
    return data[: data.rfind(b"\n") + 1]


def _resumes_byte_equal(out: Path, before: bytes, reference) -> None:
    """Rerun the sweep: the rows stored before stay as they were (never rewritten, no row
    lost), the result is byte-equal and no temporary file is left."""
    assert main([*SWEEP, "--out", str(out)]) == 0
    rows = (out / "rows.jsonl").read_bytes()
    assert rows.startswith(before)
    cells, lines = reference
    assert (out / "cells.csv").read_bytes() == cells
    assert set(rows.decode().splitlines()) == lines
    assert not [n for n in os.listdir(out) if TEMP_MARK in n]


@pytest.mark.study
@pytest.mark.parametrize(
    "point, name, nth",
    [
        ("write.temp", "study.json", 1),
        ("write.temp", "manifest.json", 1),
        ("write.synced", "manifest.json", 1),
        ("append.written", "rows.jsonl", 2),
        ("append.synced", "rows.jsonl", 1),
        ("append.synced", "rows.jsonl", 3),
        ("write.replaced", "manifest.json", 2),
        ("write.temp", "cells.csv", 1),
        ("write.synced", "cost_map.png", 1),
    ],
)
def test_a_kill_in_each_critical_section_loses_no_row(reference, tmp_path, point, name, nth):
    out = tmp_path / "sweep"
    _killed(out, point, name, nth)
    _resumes_byte_equal(out, _complete_lines(out / "rows.jsonl"), reference)


@pytest.mark.study
@pytest.mark.parametrize("point", ["rows.truncate", "rows.truncated"])
def test_a_kill_while_a_torn_line_is_cut_loses_no_row(reference, tmp_path, point):
    out = tmp_path / "sweep"
    _killed(out, "append.synced", "rows.jsonl", 2)
    rows = out / "rows.jsonl"
    complete = rows.read_bytes()
    with rows.open("ab") as f:
        f.write(complete.splitlines(keepends=True)[-1][:40])  # what a kill mid-line leaves
    _killed(out, point, "rows.jsonl", 1)
    assert rows.read_bytes().startswith(complete)
    _resumes_byte_equal(out, complete, reference)


@pytest.mark.parametrize("name", ["lock", "cells.csv", "rows.jsonl", "manifest.json"])
def test_a_folder_holding_a_link_is_refused_in_one_line(tmp_path, capsys, name):
    secret = tmp_path / "secret"
    secret.write_text("keep")
    out = tmp_path / "sweep"
    out.mkdir()
    target = tmp_path / "made_outside" if name == "manifest.json" else secret  # dangling
    (out / name).symlink_to(target)
    assert main([*SWEEP, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{out / name}: is a symbolic link" in err
    assert secret.read_text() == "keep" and not (tmp_path / "made_outside").exists()
    assert sorted(os.listdir(out)) == [name]  # nothing was written


def test_a_full_disk_is_one_line_and_the_folder_resumes(reference, tmp_path, capsys, monkeypatch):
    import errno

    from rotclone_sim import writer

    write = os.write

    def full_for_cells(fd, data):
        if "cells" in os.readlink(f"/proc/self/fd/{fd}"):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return write(fd, data)

    out = tmp_path / "sweep"
    monkeypatch.setattr(writer.os, "write", full_for_cells)
    assert main([*SWEEP, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert f"{out / 'cells.csv'}: the disk is full writing " in err and " bytes (" in err
    assert not (out / "cells.csv").exists() and not [n for n in os.listdir(out) if TEMP_MARK in n]
    monkeypatch.setattr(writer.os, "write", write)  # space freed
    _resumes_byte_equal(out, (out / "rows.jsonl").read_bytes(), reference)


@pytest.mark.study
def test_dry_run_reads_only_and_fresh_starts_over(reference, tmp_path, capsys):
    out = tmp_path / "sweep"
    _killed(out, "append.synced", "rows.jsonl", 2)  # 18 of 25 cells stored
    before = {n: (out / n).read_bytes() for n in os.listdir(out)}
    assert main([*SWEEP, "--dry-run", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "25 cells, 18 stored, 7 to run" in text and "nothing was run" in text
    assert {n: (out / n).read_bytes() for n in os.listdir(out)} == before
    assert main([*SWEEP, "--fresh", "--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert f"removed {out / 'rows.jsonl'}" in err and f"removed {out / 'manifest.json'}" in err
    manifest = json.loads((out / "manifest.json").read_text())
    assert [s["computed"] for s in manifest["sessions"]] == [25]  # all of it again
    _resumes_byte_equal(out, (out / "rows.jsonl").read_bytes(), reference)


@pytest.mark.parametrize("command", sorted(PARTS))
def test_every_long_study_has_a_dry_run(command, tmp_path, capsys):
    """``--dry-run`` of each long study (``workload.PARTS``) into an empty folder: its
    estimate, nothing written (the planners' dry run once raised on a renamed field)."""
    out = tmp_path / command
    assert main([command, "--dry-run", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "nothing was run" in text and " to run (about " in text
    assert not out.exists() or not any(out.iterdir())
