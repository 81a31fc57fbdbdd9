"""The Ray backend stops like the process pool: Ctrl-C and SIGTERM end the sweep with the
resume line and exit 130 / 143, and no process it started (Ray's workers, raylet, GCS)
outlives it."""

from __future__ import annotations

import signal
import time

import pytest
from test_pool import alive, descendants, none_alive
from test_sweep_safety import _cli, _wait_for_a_row

from tests.conftest import HANG_S

pytest.importorskip("ray")

pytestmark = [pytest.mark.study, pytest.mark.slow]  # Ray's start-up alone is seconds


@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_ray_sweep_stops_and_leaves_no_process(tmp_path, sig, code):
    out = tmp_path / "ray"
    proc = _cli(out, "--workers=2", "--backend=ray")
    rows = out / "rows.jsonl"
    _wait_for_a_row(proc, rows)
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
    # Ray's processes may take a moment to see the exit
    assert none_alive(started, within_s=60), f"outlived the sweep: {sorted(filter(alive, started))}"
    print(f"ray stop after {sig.name}: exited in {stopped_s:.1f} s")
