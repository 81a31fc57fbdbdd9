"""The closed-form UR5 IK of ``ur5_ik`` as a compiled (numba) per-pose kernel: the IK the
planners and the closed-form tracker call (``ur5_ik``, numpy, is the reference the tests
compare it with).

Same formulas, branch order, wrapping, validity rules and edge FK check as the numpy
reference ``rotclone_sim.kinematics.ur5_ik.ur5_ik``; it differs only in rounding (about
1e-13 rad on the planner's poses, 2e-10 at most on 100,000 random ones; near a wrist or
elbow singularity the formulas amplify it, and within about 1e-7 rad of one rounding
decides the FK edge check: tests/test_ik_numba.py). Faster because each pose is solved in
registers: no (..., 8, 4, 4) temporaries, only the T14 entries the formulas read, cos/sin
of theta6 taken from the atan2 arguments instead of recomputed, and a tool transform
multiplied in the kernel. Rigid transforms are 12-tuples (the top 3 x 4 rows, row-major).
Any arm of the UR family with ``dh``: its DH numbers are the kernel's constants
(``kernel_constants``), so one compiled kernel serves every arm.
"""

from __future__ import annotations

import functools
import math

import numba
import numpy as np

from rotclone_sim.kinematics.ur5_dh import dh_arrays
from rotclone_sim.kinematics.ur5_ik import _EDGE, _SINGULAR_SIN5, N_BRANCHES
from rotclone_sim.models.ur_arms import UrDh


@functools.cache
def kernel_constants(dh: UrDh | None = None) -> tuple[float, ...]:
    """The kernel's 26 constants for the arm ``dh`` (None: the UR5's ``ur5_dh`` arrays):
    d (6), a (6), cos alpha (6), sin alpha (6), then ``ur5_ik``'s ``_EDGE`` and
    ``_SINGULAR_SIN5``. Passed as an argument (not read as globals, which numba would
    freeze into its disk cache, keyed by this file alone)."""
    D, A, ALPHA = dh_arrays(dh)
    k = (
        *(float(d) for d in D),
        *(float(a) for a in A),
        *(float(np.cos(a)) for a in ALPHA),
        *(float(np.sin(a)) for a in ALPHA),
        float(_EDGE),
        float(_SINGULAR_SIN5),
    )
    assert len(k) == 26
    return k


_K = kernel_constants()
"""The UR5's kernel constants (``kernel_constants``)."""
_TWO_PI = 2 * math.pi
_IDENTITY = np.eye(4)


def _jit(fn=None, **options):
    """numba.njit, cached on disk where numba finds a writable cache folder (next to this
    file, else the user's cache folder or ``NUMBA_CACHE_DIR``; with none, compiled in each
    process, quietly), with numpy's float semantics (x / 0 gives inf or NaN, as in the
    reference, instead of raising)."""
    options = {"error_model": "numpy", **options}
    if fn is None:
        return lambda f: _jit(f, **options)
    try:
        return numba.njit(fn, cache=True, **options)
    except RuntimeError:  # "cannot cache function ...: no locator available"
        return numba.njit(fn, cache=False, **options)


@_jit(inline="always")
def _dh(ct, st, d, a, ca, sa):
    """DH link transform Rz Tz(d) Tx(a) Rx from cos, sin of theta (see ``dh_transform``)."""
    return (ct, -st * ca, st * sa, a * ct, st, ct * ca, -ct * sa, a * st, 0.0, sa, ca, d)


@_jit(inline="always")
def _mul(P, Q):
    """Product of two rigid transforms (12-tuples)."""
    return (
        P[0] * Q[0] + P[1] * Q[4] + P[2] * Q[8],
        P[0] * Q[1] + P[1] * Q[5] + P[2] * Q[9],
        P[0] * Q[2] + P[1] * Q[6] + P[2] * Q[10],
        P[0] * Q[3] + P[1] * Q[7] + P[2] * Q[11] + P[3],
        P[4] * Q[0] + P[5] * Q[4] + P[6] * Q[8],
        P[4] * Q[1] + P[5] * Q[5] + P[6] * Q[9],
        P[4] * Q[2] + P[5] * Q[6] + P[6] * Q[10],
        P[4] * Q[3] + P[5] * Q[7] + P[6] * Q[11] + P[7],
        P[8] * Q[0] + P[9] * Q[4] + P[10] * Q[8],
        P[8] * Q[1] + P[9] * Q[5] + P[10] * Q[9],
        P[8] * Q[2] + P[9] * Q[6] + P[10] * Q[10],
        P[8] * Q[3] + P[9] * Q[7] + P[10] * Q[11] + P[11],
    )


@_jit(inline="always")
def _rows(M):
    """The top 3 x 4 rows of a rigid transform M (4, 4) as a 12-tuple."""
    return (
        M[0, 0], M[0, 1], M[0, 2], M[0, 3], M[1, 0], M[1, 1],
        M[1, 2], M[1, 3], M[2, 0], M[2, 1], M[2, 2], M[2, 3],
    )  # fmt: skip


@_jit(inline="always")
def _inv(P):
    """Inverse of a rigid transform (12-tuple)."""
    tx = -(P[0] * P[3] + P[4] * P[7] + P[8] * P[11])
    ty = -(P[1] * P[3] + P[5] * P[7] + P[9] * P[11])
    tz = -(P[2] * P[3] + P[6] * P[7] + P[10] * P[11])
    return (P[0], P[4], P[8], tx, P[1], P[5], P[9], ty, P[2], P[6], P[10], tz)


@_jit(inline="always")
def _wrap(x):
    """Angle [rad] wrapped to (-pi, pi], as ``wrap_angle`` (the same floating-point
    result; the modulo, slow, only for angles outside (-pi, pi])."""
    y = math.pi - x
    return math.pi - (y if 0.0 <= y < _TWO_PI else y % _TWO_PI)


@_jit(inline="always")
def _sin_of_acos(c):
    """sin(acos(c)) for c in [-1, 1], without the two transcendental calls."""
    return math.sqrt((1.0 - c) * (1.0 + c))


@_jit
def _fk_residual(q, T, k):
    """Largest |entry| of the top 3 x 4 rows of FK(q) - T, for q (6,), T a 12-tuple, the
    constants k (``_K``)."""
    P = _dh(math.cos(q[0]), math.sin(q[0]), k[0], k[6], k[12], k[18])
    for i in range(1, 6):
        P = _mul(P, _dh(math.cos(q[i]), math.sin(q[i]), k[i], k[6 + i], k[12 + i], k[18 + i]))
    worst = 0.0
    for j in range(12):
        worst = max(worst, abs(P[j] - T[j]))
    return worst


@_jit
def _ik_kernel(T, tool, has_tool, residual_tol, k, only, q, valid):
    """Fill q (n, 8, 6) and valid (n, 8) for poses T (n, 4, 4), times ``tool`` (4, 4) on
    the right if ``has_tool``, with the constants k (``_K``); see ``ur5_ik``. ``only`` a
    branch (0-7, not -1): that branch alone into q (n, 1, 6), valid (n, 1), the same bits."""
    d1, d4, d5, d6, a2, a3 = k[0], k[3], k[4], k[5], k[7], k[8]
    edge, singular_sin5 = k[24], k[25]
    abs_d4 = abs(d4)
    X = _rows(tool)
    for n in range(T.shape[0]):
        Tn = _mul(_rows(T[n]), X) if has_tool else _rows(T[n])
        x05 = Tn[3] - d6 * Tn[2]
        y05 = Tn[7] - d6 * Tn[6]
        r = math.hypot(x05, y05)
        ok1 = r >= abs_d4
        cphi = min(max(d4 / r, -1.0), 1.0) if r > 0 else 1.0
        sphi = _sin_of_acos(cphi)
        phi = math.acos(cphi)
        psi = math.atan2(y05, x05)
        cpsi, spsi = (x05 / r, y05 / r) if r > 0 else (1.0, 0.0)
        near1 = r - abs_d4 < edge
        for i1 in range(2):
            if only >= 0 and i1 != only // 4:
                continue
            sign1 = 1.0 if i1 == 0 else -1.0
            th1 = (psi + sign1 * phi) + math.pi / 2
            # sin, cos of psi +- phi + pi/2 by the angle-sum identities
            s1 = cpsi * cphi - sign1 * spsi * sphi
            c1 = -(spsi * cphi + sign1 * cpsi * sphi)
            arg5 = (Tn[3] * s1 - Tn[7] * c1 - d4) / d6
            ok5 = abs(arg5) <= 1.0
            near5 = near1 or abs(arg5) > 1 - edge
            c5 = min(max(arg5, -1.0), 1.0)
            acos5 = math.acos(c5)
            # 0T1^-1 T, shared by both theta5 signs.
            M = _mul(_inv(_dh(c1, s1, d1, k[6], k[12], k[18])), Tn)
            s5_pos = _sin_of_acos(c5)
            for i5 in range(2):
                if only >= 0 and i5 != only // 2 % 2:
                    continue
                th5 = acos5 if i5 == 0 else -acos5
                s5 = s5_pos if i5 == 0 else -s5_pos
                y6 = (-Tn[1] * s1 + Tn[5] * c1) / s5
                x6 = (Tn[0] * s1 - Tn[4] * c1) / s5
                th6 = math.atan2(y6, x6)
                h6 = math.sqrt(x6 * x6 + y6 * y6)
                ok56 = ok1 and ok5 and abs(s5) > singular_sin5
                near56 = near5 or abs(s5) < edge
                T46 = _mul(
                    _dh(c5, s5, d5, k[10], k[16], k[22]),
                    _dh(x6 / h6, y6 / h6, d6, k[11], k[17], k[23]),
                )
                T14 = _mul(M, _inv(T46))
                px, py = T14[3], T14[7]
                L2 = px * px + py * py
                c3 = (L2 - a2 * a2 - a3 * a3) / (2 * a2 * a3)
                ok = ok56 and abs(c3) <= 1.0
                near3 = near56 or abs(c3) > 1 - edge
                c3 = min(max(c3, -1.0), 1.0)  # clipped for acos once checked
                acos3 = math.acos(c3)
                L = math.sqrt(L2)
                base2 = math.atan2(-py, -px)
                base4 = math.atan2(T14[4], T14[0])
                # asin is odd: one call serves both theta3 signs
                arg2_pos = -a3 * _sin_of_acos(c3) / L
                asin2_pos = math.asin(min(max(arg2_pos, -1.0), 1.0))
                near2 = near3 or abs(arg2_pos) > 1 - edge
                for i3 in range(2):
                    if only >= 0 and i3 != only % 2:
                        continue
                    b = 4 * i1 + 2 * i5 + i3 if only < 0 else 0
                    th3 = acos3 if i3 == 0 else -acos3
                    th2 = base2 - (asin2_pos if i3 == 0 else -asin2_pos)
                    th4 = base4 - th2 - th3
                    qb = q[n, b]
                    qb[0], qb[1], qb[2] = _wrap(th1), _wrap(th2), _wrap(th3)
                    qb[3], qb[4], qb[5] = _wrap(th4), _wrap(th5), _wrap(th6)
                    good = ok and (not near2 or _fk_residual(qb, Tn, k) < residual_tol)
                    valid[n, b] = good
                    if not good:
                        qb[:] = np.nan


def ur5_ik_numba(
    T_base_flange: np.ndarray,
    residual_tol: float = 1e-8,
    tool: np.ndarray | None = None,
    dh: UrDh | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """All 8 closed-form solutions for flange poses (the compiled ``ur5_ik``).

    Args:
        T_base_flange: (..., 4, 4) flange (tool0) poses in the DH base frame; with
            ``tool``, poses P (..., 4, 4) whose flange pose is P @ tool.
        residual_tol: FK tolerance for solutions near a formula's domain edge (``ur5_ik``).
        tool: (4, 4) rigid transform multiplied on the right of each pose inside the
            kernel (``ur5_ik_numba(W, tool=T_tip_flange)`` is ``ur5_ik_numba(W @
            T_tip_flange)`` up to rounding, without the (..., 4, 4) product in numpy).
        dh: the arm's DH table (``models.ur_arms``; None: the UR5).
    Returns:
        q: (..., 8, 6) joint angles [rad] wrapped to (-pi, pi], NaN where invalid.
        valid: (..., 8) bool.
    """
    return _solve(T_base_flange, tool, residual_tol, dh, -1)


def ur5_ik_branch(
    T_base_flange: np.ndarray, branch: int, residual_tol: float = 1e-8, dh: UrDh | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """One branch of ``ur5_ik_numba``: ``ur5_ik_branch(T, b)`` is ``q[..., b, :],
    valid[..., b]`` of ``ur5_ik_numba(T)``, bit for bit, 3.5-4.5x the poses a second
    (only that branch's formulas run; ``benchmarks/bench_ik.py``).

    Args:
        T_base_flange: (..., 4, 4) flange poses in the DH base frame.
        branch: 0-7, ``ur5_ik``'s branch order.
    Returns:
        q: (..., 6) joint angles [rad], NaN where invalid; valid: (...) bool.
    """
    if not (isinstance(branch, (int, np.integer)) and 0 <= branch < N_BRANCHES):
        raise ValueError(f"branch: {branch!r}; give an IK branch 0-{N_BRANCHES - 1}")
    return _solve(T_base_flange, None, residual_tol, dh, int(branch))


def _solve(T_base_flange, tool, residual_tol, dh, only):
    """The kernel on poses (..., 4, 4): q (..., 8, 6) and valid (..., 8) for every branch
    (``only`` -1), q (..., 6) and valid (...) for the one branch ``only``."""
    T = np.asarray(T_base_flange, dtype=float)
    batch = T.shape[:-2]
    flat = np.ascontiguousarray(T.reshape(-1, 4, 4))
    X = _IDENTITY if tool is None else np.ascontiguousarray(tool, dtype=float)
    if X.shape != (4, 4):
        raise ValueError(f"tool: shape {X.shape}; give a (4, 4) transform")
    solved = N_BRANCHES if only < 0 else 1
    q = np.empty((len(flat), solved, 6))
    valid = np.empty((len(flat), solved), dtype=bool)
    k = _K if dh is None else kernel_constants(dh)
    _ik_kernel(flat, X, tool is not None, float(residual_tol), k, only, q, valid)
    kept = (N_BRANCHES,) if only < 0 else ()  # one branch: its axis dropped
    return q.reshape(*batch, *kept, 6), valid.reshape(*batch, *kept)
