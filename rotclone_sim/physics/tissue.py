"""How the flesh holds a tine: grip friction along it, fracture across it, both per unit of
embedded length; and the geometry that measures that length.

The laws follow needle-insertion models (Okamura, Simone & O'Leary 2004: friction along the
shaft grows with the inserted length) and fracture mechanics (a tine pulled sideways out of
flesh opens a crack along its embedded length ``L``; the energy per unit advance is
``G_c L``, so the force it takes is ``G_c L``):

- along a tine: ``hold = f_l * L`` with ``f_l = mu * perimeter * p_grip`` [N/m], where the
  grip pressure ``p_grip = GRIP_STRAIN * E`` of the flesh pressed open by the tine;
- across a tine: ``tear = G_c * L``.

``GRIP_STRAIN`` is the one fitted constant (docs/physics.md): the seed paper's observation
that tines held vertical release the slice is taken at its limit, for the nominal flesh
modulus ``NOMINAL_MODULUS``: four tines through the whole 8 mm of a 25 g slice hold exactly
its weight. Every other outcome (which depths hold, which slices drop, what survives the
tilt) is a prediction.

Lengths in metres, forces in newtons.
"""

from __future__ import annotations

import math

import numpy as np

from rotclone_sim.constants import SLICE_THICKNESS, TINE_OFFSETS, TINE_RADIUS

STANDARD_GRAVITY = 9.81
"""[m/s^2]."""
NOMINAL_MODULUS = 0.4e6
"""Flesh Young's modulus of the calibration [Pa]: the model value of Mu, Xue & Jia 2019."""
CALIBRATION_MASS = 0.025
"""Slice mass of the calibration [kg] (the benchmark's 25 g slice)."""
CALIBRATION_FRICTION = 0.18
"""Steel-flesh friction of the calibration (knife-tomato, Mu, Xue & Jia 2019)."""
TINE_PERIMETER = 2 * math.pi * TINE_RADIUS
"""Perimeter of a tine's cross-section [m]: the fork model's tines are 3 mm round."""
GRIP_STRAIN = (CALIBRATION_MASS * STANDARD_GRAVITY) / (
    len(TINE_OFFSETS) * SLICE_THICKNESS * CALIBRATION_FRICTION * TINE_PERIMETER * NOMINAL_MODULUS
)
"""Grip pressure over flesh modulus (about 0.011), fitted: at ``NOMINAL_MODULUS`` the four
tines through the whole ``SLICE_THICKNESS`` hold exactly the weight of ``CALIBRATION_MASS``
(the paper: vertical tines release the slice; any shallower pierce holds less)."""


def friction_per_length(modulus: float, friction: float) -> float:
    """Axial hold of one tine per metre embedded [N/m]: ``mu * perimeter * GRIP_STRAIN * E``.

    Args:
        modulus: flesh Young's modulus [Pa].
        friction: steel-flesh friction coefficient.
    """
    return friction * TINE_PERIMETER * GRIP_STRAIN * modulus


def _linear_interval(x0: np.ndarray, dx: np.ndarray, bound):
    """Parameter interval (lo, hi) of s where |x0 + s dx| <= bound, elementwise (``bound``
    broadcasts against ``x0``)."""
    moving = np.abs(dx) > 1e-15
    safe = np.where(moving, dx, 1.0)
    s1, s2 = (-bound - x0) / safe, (bound - x0) / safe
    inside = np.abs(x0) <= bound
    lo = np.where(moving, np.minimum(s1, s2), np.where(inside, 0.0, np.inf))
    hi = np.where(moving, np.maximum(s1, s2), np.where(inside, 1.0, -np.inf))
    return lo, hi


def _disc_interval(p0: np.ndarray, dp: np.ndarray, radius: float):
    """Parameter interval (lo, hi) where |p0 + s dp| <= radius in the xy-plane, each (n,)."""
    a = np.einsum("ij,ij->i", dp, dp)
    b = 2 * np.einsum("ij,ij->i", p0, dp)
    c = np.einsum("ij,ij->i", p0, p0) - radius**2
    moving = a > 1e-30
    disc = b * b - 4 * a * c
    root = np.sqrt(np.maximum(disc, 0.0))
    safe = np.where(moving, 2 * a, 1.0)
    hit = moving & (disc >= 0)
    inside = c <= 0
    lo = np.where(hit, (-b - root) / safe, np.where(~moving & inside, 0.0, np.inf))
    hi = np.where(hit, (-b + root) / safe, np.where(~moving & inside, 1.0, -np.inf))
    return lo, hi


def embedded_lengths(
    roots: np.ndarray, tips: np.ndarray, radius: float, half_thickness: float
) -> np.ndarray:
    """Length of each tine segment inside a cylindrical slab, in the slab's own frame.

    The slab is ``x^2 + y^2 <= radius^2, |z| <= half_thickness`` (origin at the slice
    centre, z along its axis).

    Args:
        roots, tips: (n, 3) segment ends (tine roots and tips) in the slab frame [m].
        radius, half_thickness: slab size [m].

    Returns:
        (n,) lengths inside [m].
    """
    roots, tips = np.atleast_2d(roots), np.atleast_2d(tips)
    d = tips - roots
    z_lo, z_hi = _linear_interval(roots[:, 2], d[:, 2], half_thickness)
    r_lo, r_hi = _disc_interval(roots[:, :2], d[:, :2], radius)
    lo = np.maximum.reduce([np.zeros(len(d)), z_lo, r_lo])
    hi = np.minimum.reduce([np.ones(len(d)), z_hi, r_hi])
    return np.clip(hi - lo, 0.0, None) * np.linalg.norm(d, axis=1)


def fit_rigid(rest: np.ndarray, now: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The rigid motion that best carries points at rest onto their current positions
    (least squares, Kabsch).

    Args:
        rest: (..., n, 3) rest positions [m].
        now: (..., n, 3) current positions [m].

    Returns:
        R (..., 3, 3) and t (..., 3) with ``now ~ rest @ R.T + t``.
    """
    rest_mean, now_mean = rest.mean(axis=-2), now.mean(axis=-2)
    H = np.swapaxes(rest - rest_mean[..., None, :], -1, -2) @ (now - now_mean[..., None, :])
    U, _, Vt = np.linalg.svd(H)
    V, Ut = np.swapaxes(Vt, -1, -2), np.swapaxes(U, -1, -2)
    flip = np.sign(np.linalg.det(V @ Ut))
    D = np.broadcast_to(np.eye(3), H.shape).copy()
    D[..., 2, 2] = np.where(flip == 0, 1.0, flip)
    R = V @ D @ Ut
    return R, now_mean - np.einsum("...ij,...j->...i", R, rest_mean)


class RigidFit:
    """``fit_rigid`` of one fixed rest shape (n, 3), with its centred rest taken once: the
    same arithmetic, a third less time a call."""

    def __init__(self, rest: np.ndarray) -> None:
        self._rest_mean = rest.mean(axis=0)
        self._rest_centred_t = (rest - self._rest_mean).T

    def __call__(self, now: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        now_mean = now.mean(axis=0)
        U, _, Vt = np.linalg.svd(self._rest_centred_t @ (now - now_mean))
        V, Ut = Vt.T, U.T
        flip = np.sign(np.linalg.det(V @ Ut))
        D = np.eye(3)
        D[2, 2] = 1.0 if flip == 0 else flip
        R = V @ D @ Ut
        return R, now_mean - np.einsum("ij,j->i", R, self._rest_mean)


def segment_box_intervals(
    roots: np.ndarray, tips: np.ndarray, centres: np.ndarray, R: np.ndarray, half: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Parameter interval of each segment inside an oriented box (slab method).

    Args:
        roots, tips: (n, 3) segment ends [m] (parameter 0 at the root, 1 at the tip).
        centres: (n, 3) box centres [m]; R: (n, 3, 3) box axes (columns).
        half: (3,) half extents along the box axes [m].

    Returns:
        lo, hi: (n,) parameters; the segment is inside where lo < s < hi (empty: lo >= hi).
    """
    start = np.einsum("nij,ni->nj", R, roots - centres)
    d = np.einsum("nij,ni->nj", R, tips - roots)
    a, b = _linear_interval(start, d, np.asarray(half, float))  # the three axes at once
    return np.maximum(a.max(axis=1), 0.0), np.minimum(b.min(axis=1), 1.0)


def union_length(lo: np.ndarray, hi: np.ndarray) -> float:
    """Total length of the union of parameter intervals (lo[i], hi[i]); empty ones skipped."""
    keep = hi > lo
    total, end = 0.0, -np.inf
    for a, b in sorted(zip(lo[keep], hi[keep], strict=True)):
        if b > end:
            total += b - max(a, end)
            end = b
    return total
