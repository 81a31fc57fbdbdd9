"""The ladder graph's forward DP pass, compiled (numba): per node and 2 pi variant the
cheapest cost to reach it and its predecessor, by min-sum or min-max (``ladder.PathMeasure``),
with the joint-limit lifts of the variants (``ladder`` explains the states).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from rotclone_sim.kinematics.ur5_ik import N_BRANCHES

_TWO_PI = 2 * math.pi


@numba.njit(cache=True, error_model="numpy")
def forward_pass(
    angles, valid, pairs, step_max, forbid_node, forbid_edge, lower, upper, vary, measure,
    first, cost, back,
):  # fmt: skip
    """Forward DP. cost (L, S, 8, V) and back (L, S, 8, V, 2) (the predecessor's sample
    and variant) are filled in; V = 2 ** len(vary) variants (vary: the joints whose lifts are
    states; none: the relaxation, limits unchecked). measure: (aggregate, step_norm,
    step_weights, node_cost) of ``PathMeasure``. first: the first relaxation (layer i into
    i + 1) to run, the layers up to ``first`` kept as they are in cost and back (a solve
    again after forbidding nodes or edges from there on); -1 fills layer 0 first. Returns
    the number of feasible edges of the relaxations run."""
    aggregate, step_norm, weights, node_cost = measure
    L = valid.shape[0]
    V = cost.shape[3]
    n_vary = vary.shape[0]
    if first < 0:
        cost[:] = np.inf
        _first_layer(angles, valid, forbid_node, lower, upper, vary, aggregate, node_cost, cost)
        first = 0
    else:
        cost[first + 1 :] = np.inf
    d = np.empty(6)
    edges = 0
    for i in range(first, L - 1):
        for p in range(pairs.shape[0]):
            s, s2 = pairs[p, 0], pairs[p, 1]
            for b in range(N_BRANCHES):
                if not (valid[i, s, b] and valid[i + 1, s2, b]) or forbid_edge[i, p, b]:
                    continue
                if forbid_node[i + 1, s2, b]:
                    continue
                a, a2 = angles[i, s, b], angles[i + 1, s2, b]
                ok = True
                step = 0.0
                for j in range(6):
                    dj = a2[j] - a[j]
                    dj -= _TWO_PI * np.floor((dj + math.pi) / _TWO_PI)
                    if abs(dj) > step_max[i, j]:
                        ok = False
                        break
                    d[j] = dj
                    if step_norm == 0:
                        step += dj * dj
                    else:
                        step = max(step, abs(dj) * weights[j])
                if not ok:
                    continue
                edges += 1
                if aggregate == 1:
                    step = node_cost[i + 1, s2, b]
                elif step_norm == 0:
                    step = math.sqrt(step)
                for v in range(V):
                    c = cost[i, s, b, v]
                    if c == np.inf:
                        continue
                    v2 = _next_variant(a, a2, d, v, vary, n_vary, lower, upper)
                    total = max(c, step) if aggregate == 1 else c + step
                    if v2 >= 0 and total < cost[i + 1, s2, b, v2]:
                        cost[i + 1, s2, b, v2] = total
                        back[i + 1, s2, b, v2, 0] = s
                        back[i + 1, s2, b, v2, 1] = v
    return edges


@numba.njit(cache=True)
def _first_layer(angles, valid, forbid_node, lower, upper, vary, aggregate, node_cost, cost):
    """Layer 0 of cost: each allowed node's start (0, or its node cost for a maximum) in
    every variant inside the limits."""
    lift = np.empty(6)
    for s in range(valid.shape[1]):
        for b in range(N_BRANCHES):
            if not valid[0, s, b] or forbid_node[0, s, b]:
                continue
            start = node_cost[0, s, b] if aggregate == 1 else 0.0
            for v in range(cost.shape[3]):
                if _lift(angles[0, s, b], v, vary, vary.shape[0], lift, lower, upper):
                    cost[0, s, b, v] = start


@numba.njit(cache=True, inline="always")
def _lifted(a, bit):
    """Lift 0 of a wrapped angle is itself, lift 1 the 2 pi-equivalent of the other sign."""
    if bit == 0:
        return a
    return a - _TWO_PI if a >= 0 else a + _TWO_PI


@numba.njit(cache=True)
def _lift(a, v, vary, n_vary, out, lower, upper):
    """Joint angles of variant v of wrapped angles a (6,) into out; False if outside the
    limits (the relaxation, n_vary = 0, checks no limits)."""
    out[:] = a
    for k in range(n_vary):
        out[vary[k]] = _lifted(a[vary[k]], (v >> k) & 1)
    if n_vary == 0:
        return True
    for j in range(6):
        if out[j] < lower[j] or out[j] > upper[j]:
            return False
    return True


@numba.njit(cache=True)
def _next_variant(a, a2, d, v, vary, n_vary, lower, upper):
    """The variant at the next layer reached from variant v by the step d, or -1 if the
    step leaves the limits or reaches no enumerated lift."""
    if n_vary == 0:
        return 0
    v2 = 0
    for j in range(6):
        bit = -1
        for k in range(n_vary):
            if vary[k] == j:
                bit = k
        x = (_lifted(a[j], (v >> bit) & 1) if bit >= 0 else a[j]) + d[j]
        if x < lower[j] or x > upper[j]:
            return -1
        if bit < 0:
            continue
        if abs(x - a2[j]) < 1e-6:
            continue
        if abs(x - _lifted(a2[j], 1)) < 1e-6:
            v2 |= 1 << bit
        else:
            return -1
    return v2
