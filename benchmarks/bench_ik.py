"""Closed-form UR5 IK throughput: the numpy reference against the compiled (numba) kernel.

Poses come from FK of random configurations. Each figure is the best of several repeats
(the machine is shared). Run on one core:

    NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1 python benchmarks/bench_ik.py
"""

from __future__ import annotations

import time

import numpy as np

from rotclone_sim.kinematics.ur5_dh import forward
from rotclone_sim.kinematics.ur5_ik import ur5_ik
from rotclone_sim.kinematics.ur5_ik_numba import ur5_ik_numba

BATCHES = (1000, 10_000)
REPEATS = 7
POSES_PER_REPEAT = 100_000


def poses_per_second(solve, T: np.ndarray) -> float:
    """Best-of-``REPEATS`` throughput [poses/s] of ``solve`` on batches T (B, 4, 4)."""
    calls = max(1, POSES_PER_REPEAT // len(T))
    best = np.inf
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        for _ in range(calls):
            solve(T)
        best = min(best, time.perf_counter() - t0)
    return calls * len(T) / best


def main() -> None:
    rng = np.random.default_rng(0)
    ur5_ik_numba(forward(np.zeros((1, 6))))  # compile (or load the cache) before timing
    for batch in BATCHES:
        T = forward(rng.uniform(-np.pi, np.pi, (batch, 6)))
        ref, kernel = poses_per_second(ur5_ik, T), poses_per_second(ur5_ik_numba, T)
        print(
            f"batch {batch:6d}: numpy {ref / 1e6:6.3f} M poses/s, numba {kernel / 1e6:6.3f} "
            f"M poses/s, ratio {kernel / ref:5.1f}x"
        )


if __name__ == "__main__":
    main()
