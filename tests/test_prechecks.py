"""``prechecks.fit_joint_limits`` against a per-path loop written here: the 2 pi shift per
joint that keeps a path inside the limits, the smallest |q0| among those that fit."""

from __future__ import annotations

import itertools

import numpy as np

from rotclone_sim.models.robots import UR5
from rotclone_sim.planning.prechecks import fit_joint_limits


def _fit_one(path: np.ndarray, lower: np.ndarray, upper: np.ndarray):
    """One path (T, 6): the shifted path and whether every joint fits, by trying each k."""
    out, fits = path.copy(), True
    for j in range(6):
        options = [
            k
            for k in np.arange(-2, 3) * 2 * np.pi
            if path[:, j].min() + k >= lower[j] and path[:, j].max() + k <= upper[j]
        ]
        if options:
            out[:, j] = path[:, j] + min(options, key=lambda k: abs(path[0, j] + k))
        fits = fits and bool(options)
    return out, fits


def test_the_shift_is_the_loops_on_random_paths_with_nan_rows():
    rng = np.random.default_rng(3)
    q = np.cumsum(rng.normal(0, 0.3, (6, 8, 48, 6)), axis=-2) + rng.uniform(-9, 9, (6, 8, 1, 6))
    q[2, 5] = np.nan  # a path that was never tracked
    shifted, fits = fit_joint_limits(q, UR5.lower, UR5.upper)
    assert fits.any() and not fits.all()  # both outcomes met
    for n, b in itertools.product(range(6), range(8)):
        if np.isnan(q[n, b]).any():
            assert not fits[n, b]
            continue
        expected, expected_fits = _fit_one(q[n, b], UR5.lower, UR5.upper)
        assert fits[n, b] == expected_fits
        if expected_fits:
            np.testing.assert_array_equal(shifted[n, b], expected)
