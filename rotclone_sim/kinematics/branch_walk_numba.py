"""The closed-form tracker's walk as a compiled (numba) kernel: from each start, at every
waypoint the valid IK solution (2 pi-unwrapped) nearest the previous configuration, the
path ended where no solution is valid or the step jumps. The numpy walk
``tracking.walk_reference`` is the reference the tests compare it with (same rule, same
floating-point operations per joint; only the sum of the six squared steps may round
differently, which can matter only between two equally near solutions).

Faster because each path is walked in registers, one waypoint after another, with no
(paths, 8, 6) temporaries per waypoint (``benchmarks/bench_ik.py`` prints the two).
"""

from __future__ import annotations

import math

import numba
import numpy as np

UNREACHABLE, JUMP = 1, 2
"""``walk`` codes of a lost path (0: reached every waypoint)."""
_TWO_PI = 2 * math.pi


@numba.njit(cache=True, error_model="numpy")
def walk(solutions, valid, row, starts, max_joint_step, q, failed_at, code):
    """Walk paths p from ``starts[p]`` (P, 6) [rad] over the solutions (R, T, 8, 6) [rad]
    and validity (R, T, 8) of trajectory ``row[p]``; writes q (P, T, 6) [rad] (after a
    loss the last reached row repeats), failed_at (P,) (the first waypoint not reached,
    -1: none; 0: the start has a NaN) and code (P,) (0, ``UNREACHABLE``, ``JUMP``)."""
    T = solutions.shape[1]
    chosen = np.empty(6)
    for p in range(starts.shape[0]):
        r = row[p]
        q[p, 0] = starts[p]
        failed_at[p], code[p] = -1, 0
        if np.isnan(starts[p]).any():
            failed_at[p], code[p] = 0, UNREACHABLE
        t = 1
        while failed_at[p] < 0 and t < T:
            best, best_d2 = -1, np.inf
            for b in range(solutions.shape[2]):
                if not valid[r, t, b]:
                    continue
                d2 = 0.0
                for j in range(6):
                    s = solutions[r, t, b, j]
                    u = s + _TWO_PI * np.rint((q[p, t - 1, j] - s) / _TWO_PI)
                    d2 += (u - q[p, t - 1, j]) ** 2
                if d2 < best_d2:
                    best, best_d2 = b, d2
            if best < 0 or not math.isfinite(best_d2):
                failed_at[p], code[p] = t, UNREACHABLE
                break
            step = 0.0
            for j in range(6):
                s = solutions[r, t, best, j]
                chosen[j] = s + _TWO_PI * np.rint((q[p, t - 1, j] - s) / _TWO_PI)
                step = max(step, abs(chosen[j] - q[p, t - 1, j]))
            if step > max_joint_step:
                failed_at[p], code[p] = t, JUMP
                break
            q[p, t] = chosen
            t += 1
        last = max(t - 1, 0)
        for later in range(last + 1, T):
            q[p, later] = q[p, last]
