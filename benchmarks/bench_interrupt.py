"""How long a sweep takes to exit after Ctrl-C, per backend.

Starts ``rotclone sweep`` on the full default grid in its own process group, waits until
rows are stored, sends SIGINT to the whole group (as a terminal's Ctrl-C does) and prints
the time to exit, the exit status and the number of stderr lines.

Run: .venv/bin/python benchmarks/bench_interrupt.py [--root CHECKOUT]
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def interrupt_latency(root: Path, backend: str, workers: int) -> tuple[float, int, int]:
    """(seconds from SIGINT to exit, exit status, stderr lines) of one interrupted sweep."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "sweep"
        proc = subprocess.Popen(
            [sys.executable, "-m", "rotclone_sim.cli", "sweep", "--out", str(out)]
            + ["--backend", backend, "--workers", str(workers), "--no-progress"],
            cwd=root,
            env={**os.environ, "PYTHONPATH": str(root)},
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
            start_new_session=True,
        )
        rows = out / "rows.jsonl"
        while not (rows.exists() and rows.stat().st_size):
            time.sleep(0.05)
        time.sleep(1.0)  # mid-sweep
        t0 = time.perf_counter()
        os.killpg(proc.pid, signal.SIGINT)
        err = proc.communicate()[1]
        return time.perf_counter() - t0, proc.returncode, len(err.splitlines())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", default=str(Path(__file__).resolve().parents[1]))
    args = parser.parse_args()
    print(f"Ctrl-C to exit, default grid, {args.root}:")
    for backend, workers in (("process", 2), ("inline", 1)):
        latency, rc, lines = interrupt_latency(Path(args.root), backend, workers)
        print(
            f"  {backend:8s} {workers} worker(s): {latency:5.2f} s, exit {rc}, {lines} stderr lines"
        )


if __name__ == "__main__":
    main()
