"""The Ray backend stops like the process pool: Ctrl-C and SIGTERM end the sweep with the
resume line and exit 130 / 143, and no process it started (Ray's workers, raylet, GCS)
outlives it."""

from __future__ import annotations

import signal
import time

import pytest
from test_pool import alive, descendants
from test_sweep_safety import _cli

from tests.conftest import HANG_S

pytest.importorskip("ray")

pytestmark = [pytest.mark.study, pytest.mark.slow]  # Ray's start-up alone is seconds


@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_ray_sweep_stops_and_leaves_no_process(tmp_path, sig, code):
    out = tmp_path / "ray"
    proc = _cli(out, "--workers=2", "--backend=ray")
    rows = out / "rows.jsonl"
    while not (rows.exists() and rows.stat().st_size):
        assert proc.poll() is None, proc.stderr.read()
        time.sleep(0.05)
    started = descendants(proc.pid)
    assert started  # Ray's processes run below the sweep
    t0 = time.monotonic()
    proc.send_signal(sig)
    returncode = proc.wait(timeout=HANG_S)  # a hang guard only
    stopped_s = time.monotonic() - t0
    err = proc.stderr.read()
    assert returncode == code, err
    last = err.splitlines()[-1]  # Ray logs its start above
    assert last.startswith("interrupted: ") and "resume with: rotclone sweep --config" in last
    deadline = time.monotonic() + 60  # Ray's processes may take a moment to see the exit
    while any(alive(p) for p in started) and time.monotonic() < deadline:
        time.sleep(0.2)
    left = sorted(p for p in started if alive(p))
    assert not left, f"processes outlived the sweep: {left}"
    print(f"ray stop after {sig.name}: exited in {stopped_s:.1f} s")
