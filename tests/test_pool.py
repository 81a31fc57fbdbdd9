"""The worker pool: SIGTERM or Ctrl-C to the parent stops every worker promptly and leaves
no child process alive; a parent killed by SIGKILL takes its workers with it."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from tests.conftest import HANG_S

pytestmark = pytest.mark.study

ROOT = Path(__file__).resolve().parents[1]

SLEEPERS = f"""
import sys, time
from rotclone_sim.interrupts import Interrupts
from rotclone_sim.pool import map_tasks
with Interrupts() as signals:
    try:
        for _ in map_tasks(time.sleep, [{10 * HANG_S}] * 4, 2):
            pass
    except KeyboardInterrupt:
        print("stopped", flush=True)
        sys.exit(signals.exit_code)
"""


def descendants(pid: int) -> set[int]:
    """Every process below ``pid`` (Linux /proc)."""
    found: set[int] = set()
    todo = [pid]
    while todo:
        p = todo.pop()
        for task in Path(f"/proc/{p}/task").glob("*"):
            try:
                kids = {int(k) for k in (task / "children").read_text().split()}
            except OSError:
                continue
            todo += sorted(kids - found)
            found |= kids
    return found


def alive(pid: int) -> bool:
    """Whether ``pid`` runs (a zombie does not)."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return False
    return "\nState:\tZ" not in status


def wait_for_workers(proc: subprocess.Popen, n: int, timeout: float = HANG_S) -> set[int]:
    """The descendants of ``proc`` once it has at least ``n`` and they have started."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        assert proc.poll() is None, proc.communicate()
        kids = descendants(proc.pid)
        if len(kids) >= n:
            time.sleep(3.0)  # the workers import the package and start sleeping
            return descendants(proc.pid)
        time.sleep(0.05)
    raise AssertionError("no workers started")


def none_alive(pids: set[int], within_s: float = HANG_S) -> bool:
    deadline = time.monotonic() + within_s
    while any(alive(p) for p in pids):
        if time.monotonic() > deadline:
            return False
        time.sleep(0.05)
    return True


def _sleepers() -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    cmd = [sys.executable, "-c", SLEEPERS]
    return subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


@pytest.mark.parametrize("signum, code", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_a_signal_stops_every_worker_instead_of_awaiting_them(signum, code):
    """The workers sleep ten times the hang guard: the parent can only exit within it by
    stopping them."""
    proc = _sleepers()
    workers = wait_for_workers(proc, 2)
    proc.send_signal(signum)
    out, err = proc.communicate(timeout=HANG_S)
    assert (proc.returncode, out) == (code, "stopped\n"), err
    assert none_alive(workers), [p for p in workers if alive(p)]


def test_workers_die_with_a_parent_killed_by_sigkill():
    proc = _sleepers()
    workers = wait_for_workers(proc, 2)
    proc.kill()
    proc.communicate(timeout=HANG_S)
    assert none_alive(workers), [p for p in workers if alive(p)]  # PR_SET_PDEATHSIG


def worker_pid(_task: object) -> int:
    return os.getpid()


def fail_on(task: int) -> int:
    if task == 0:
        raise ValueError("the task that fails")
    return os.getpid()


def test_shared_workers_serve_every_map_in_the_block_and_only_there():
    from rotclone_sim.pool import map_tasks, shared_workers

    with shared_workers():
        first = set(map_tasks(worker_pid, range(8), 2))
        second = set(map_tasks(worker_pid, range(8), 2))
        assert second <= first and os.getpid() not in first  # the same spawned workers
        with pytest.raises(ValueError, match="the task that fails"):
            list(map_tasks(fail_on, range(4), 2))
        assert not first & set(map_tasks(worker_pid, range(8), 2))  # stopped: new ones
        assert none_alive(first)
    apart = set(map_tasks(worker_pid, range(8), 2))
    assert not apart & first and none_alive(apart)  # outside: a pool a call, shut down


def blocked_signals(_task: object) -> tuple[int, set[int]]:
    return os.getpid(), set(signal.pthread_sigmask(signal.SIG_BLOCK, []))


def test_workers_start_with_ctrl_c_held_and_the_parent_mask_restored():
    """A worker is spawned with SIGINT blocked (so a Ctrl-C while it imports cannot print a
    traceback from it; before, 7 of 10 Ctrl-Cs 2-3 s into a sweep did), and the parent's
    mask is as it was after the workers started (it receives a held Ctrl-C then:
    ``test_a_signal_stops_every_worker_instead_of_awaiting_them``)."""
    from rotclone_sim.pool import map_tasks

    before = signal.pthread_sigmask(signal.SIG_BLOCK, [])
    masks = dict(map_tasks(blocked_signals, range(6), 2))
    assert os.getpid() not in masks
    assert all(signal.SIGINT in mask for mask in masks.values())
    assert signal.pthread_sigmask(signal.SIG_BLOCK, []) == before


def test_a_stopped_pool_leaves_no_thread_to_race_the_exit():
    """A map stopped by an error joins the executor's manager thread: left alive, it raced
    the interpreter's exit (CPython 3.11's wake-up pipe; an ``OSError: Bad file descriptor``
    traceback after the resume line in 1 exit in 30). The stop before joined nothing and
    left the thread alive after 11 of 20 such maps."""
    from concurrent.futures.process import _ExecutorManagerThread

    from rotclone_sim.pool import map_tasks

    with pytest.raises(ValueError, match="the task that fails"):
        list(map_tasks(fail_on, range(4), 2))
    managers = [t for t in threading.enumerate() if isinstance(t, _ExecutorManagerThread)]
    assert not [t for t in managers if t.is_alive()]
