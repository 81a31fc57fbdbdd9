"""The one writer: whole-file replaces, the appender, links and special files refused, a
full disk in one line, and a kill at each of its checkpoints leaving the old file or the
new one."""

from __future__ import annotations

import errno
import os
import subprocess
import sys
from pathlib import Path

import pytest

from rotclone_sim import writer
from rotclone_sim.errors import OutputError
from rotclone_sim.writer import (
    Appender,
    atomic_path,
    check_output_folder,
    remove_stale_temps,
    truncate_tail,
    write_text,
)
from tests.conftest import HANG_S

ROOT = Path(__file__).resolve().parents[1]


def _python(code: str, *args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    cmd = [sys.executable, "-c", code, *args]
    return subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=HANG_S)


def test_a_link_in_place_of_a_file_is_refused_and_its_target_untouched(tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text("keep")
    out = tmp_path / "out"
    out.mkdir()
    (out / "cells.csv").symlink_to(secret)
    (out / "manifest.json").symlink_to(tmp_path / "created_outside.json")  # dangling
    for name in ("cells.csv", "manifest.json"):
        with pytest.raises(OutputError, match=f"{name}: is a symbolic link .*never writes"):
            write_text(out / name, "new")
    with pytest.raises(OutputError, match="rows.jsonl: is a symbolic link"):
        (out / "rows.jsonl").symlink_to(secret)
        Appender(out / "rows.jsonl")
    assert secret.read_text() == "keep" and not (tmp_path / "created_outside.json").exists()


def test_an_output_folder_holding_a_link_or_a_fifo_is_refused(tmp_path):
    out = tmp_path / "out"
    (out / "plans").mkdir(parents=True)
    check_output_folder(out)  # a clean folder
    (out / "plans" / "lock").symlink_to(tmp_path / "elsewhere")
    with pytest.raises(OutputError, match=r"plans/lock: is a symbolic link"):
        check_output_folder(out)
    (out / "plans" / "lock").unlink()
    os.mkfifo(out / "summary.txt")
    with pytest.raises(OutputError, match=r"summary.txt: is a FIFO, not a regular file"):
        check_output_folder(out)


def test_a_full_disk_is_one_line_naming_the_file_and_bytes(tmp_path, monkeypatch):
    target = tmp_path / "rates.csv"
    target.write_text("old")
    rows = tmp_path / "rows.jsonl"
    rows.write_bytes(b'{"a": 1}\n')

    def full(fd, data):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(writer.os, "write", full)
    with pytest.raises(OutputError) as caught:
        write_text(target, "x" * 1234)
    message = str(caught.value)
    assert "\n" not in message and f"{target}: the disk is full writing 1234 bytes" in message
    assert target.read_text() == "old" and sorted(os.listdir(tmp_path)) == [
        "rates.csv",
        "rows.jsonl",
    ]
    with Appender(rows) as f, pytest.raises(OutputError, match=r"rows.jsonl: the disk is full"):
        f.append(b'{"b": 2}\n')
    assert rows.read_bytes() == b'{"a": 1}\n'


EFBIG = """
import resource, signal, sys
from pathlib import Path
from rotclone_sim.errors import OutputError
from rotclone_sim.writer import Appender, write_bytes
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # EFBIG, not a signal, past the limit
out = Path(sys.argv[1])
(out / "rows.jsonl").write_bytes(b"x" * 500 + b"\\n")
resource.setrlimit(resource.RLIMIT_FSIZE, (1000, 1000))
for label, write in (
    ("whole", lambda: write_bytes(out / "figure.png", b"y" * 5000)),
    ("append", lambda: Appender(out / "rows.jsonl").append(b"z" * 5000 + b"\\n")),
):
    try:
        write()
    except OutputError as exc:
        print(label, exc)
"""


def test_a_file_size_limit_is_one_line_and_tears_nothing(tmp_path):
    (tmp_path / "figure.png").write_bytes(b"old")
    done = _python(EFBIG, str(tmp_path))
    assert done.returncode == 0, done.stderr
    whole, append = done.stdout.splitlines()
    assert whole.startswith(f"whole {tmp_path / 'figure.png'}: the file size limit is hit")
    assert "5000 bytes" in whole
    assert append.startswith(f"append {tmp_path / 'rows.jsonl'}: the file size limit is hit")
    assert (tmp_path / "figure.png").read_bytes() == b"old"
    assert (tmp_path / "rows.jsonl").read_bytes() == b"x" * 500 + b"\n"  # the batch cut off
    assert sorted(os.listdir(tmp_path)) == ["figure.png", "rows.jsonl"]


KILL = """
import os, sys
from pathlib import Path
from rotclone_sim import writer
point, path = sys.argv[1], Path(sys.argv[2])
writer.on_checkpoint = lambda name, where: os._exit(9) if name == point else None
if point.startswith("append"):
    with writer.Appender(path) as f:
        f.append(b'{"new": 2}\\n')
elif point.startswith("rows"):
    writer.truncate_tail(path, len(b'{"old": 1}\\n'))
else:
    writer.write_text(path, "new")
"""


@pytest.mark.parametrize(
    "point, olds, news",
    [
        ("write.temp", ["old"], []),
        ("write.synced", ["old"], []),
        ("write.replaced", [], ["new"]),
        ("append.written", [], ['{"old": 1}\n{"new": 2}\n']),
        ("append.synced", [], ['{"old": 1}\n{"new": 2}\n']),
        ("rows.truncate", ['{"old": 1}\n{"to'], []),
        ("rows.truncated", [], ['{"old": 1}\n']),
    ],
)
def test_a_kill_at_each_checkpoint_leaves_the_old_file_or_the_new_one(tmp_path, point, olds, news):
    target = tmp_path / ("rows.jsonl" if point.startswith(("append", "rows")) else "cells.csv")
    target.write_text('{"old": 1}\n' if point.startswith("append") else "old")
    if point.startswith("rows"):
        target.write_text('{"old": 1}\n{"to')  # a torn last line
    done = _python(KILL, point, str(target))
    assert done.returncode == 9, done.stderr  # killed at that point
    assert target.read_text() in olds + news
    stale = remove_stale_temps(tmp_path)
    assert all(writer.TEMP_MARK in p.name for p in stale)
    assert os.listdir(tmp_path) == [target.name]


def test_truncate_tail_cuts_only_the_torn_line(tmp_path):
    rows = tmp_path / "rows.jsonl"
    rows.write_bytes(b'{"a": 1}\n{"b": 2}\n{"c"')
    from rotclone_sim.rowfile import torn_tail

    cut = torn_tail(rows)
    assert cut == len(b'{"a": 1}\n{"b": 2}\n')
    truncate_tail(rows, cut)
    assert rows.read_bytes() == b'{"a": 1}\n{"b": 2}\n' and torn_tail(rows) is None


def test_stale_temps_are_the_writers_only(tmp_path):
    with pytest.raises(RuntimeError), atomic_path(tmp_path / "x.json") as tmp:
        tmp.write_text("half")
        assert writer.TEMP_MARK in tmp.name
        (tmp_path / ".x.tmp-abcdefgh.json").write_text("a killed writer's")
        raise RuntimeError
    (tmp_path / ".hidden.json").write_text("a user's")
    assert [p.name for p in remove_stale_temps(tmp_path)] == [".x.tmp-abcdefgh.json"]
    assert os.listdir(tmp_path) == [".hidden.json"]


def test_figures_images_and_scenes_go_through_the_writer(tmp_path):
    import matplotlib.pyplot as plt
    import numpy as np

    from rotclone_sim.show.plots import save
    from rotclone_sim.show.render import write_image

    secret = tmp_path / "secret.png"
    secret.write_bytes(b"keep")
    for name in ("figure.png", "frame.png"):
        (tmp_path / name).symlink_to(secret)
    fig = plt.figure()
    with pytest.raises(OutputError, match="figure.png: is a symbolic link"):
        save(fig, tmp_path / "figure.png")
    assert not plt.fignum_exists(fig.number)  # closed all the same
    with pytest.raises(OutputError, match="frame.png: is a symbolic link"):
        write_image(tmp_path / "frame.png", np.zeros((4, 4, 3), np.uint8))
    assert secret.read_bytes() == b"keep"
    save(plt.figure(), tmp_path / "real.png")
    assert (tmp_path / "real.png").read_bytes().startswith(b"\x89PNG")
    assert not [n for n in os.listdir(tmp_path) if writer.TEMP_MARK in n]
