"""Plating (``rotclone plate``): the row of targets, its checks, and (slow) the runs: a
slice placed on the platter, and a second one aimed onto the first, which lands on it and
not on the platter (``off_plate``)."""

from __future__ import annotations

import numpy as np
import pytest

from rotclone_sim.errors import ConfigError
from rotclone_sim.studies import FilmConfig, PlatingConfig, run_plating
from rotclone_sim.studies.plating import PLATTER_RADIUS


def test_the_row_is_centred_on_the_platter_and_spaced():
    config = PlatingConfig(place="0.45,-0.22", slices=3, spacing_m=0.07, row_deg=90.0)
    targets = np.array(config.targets())
    np.testing.assert_allclose(targets.mean(axis=0), [0.45, -0.22], atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(np.diff(targets, axis=0), axis=1), 0.07)
    np.testing.assert_allclose(targets[:, 0], 0.45, atol=1e-12)  # along y at 90 deg


@pytest.mark.parametrize(
    "kwargs", [{"slices": 0}, {"spacing_m": 0.0}, {"slices": 6, "spacing_m": 0.07}]
)
def test_bad_rows_are_refused(kwargs):
    with pytest.raises(ConfigError):
        PlatingConfig(**kwargs)
    assert 2 * 0.07 / 2 + 0.033 < PLATTER_RADIUS  # the default row of three fits


@pytest.mark.slow
def test_a_slice_aimed_onto_the_one_before_is_not_placed(tmp_path):
    config = PlatingConfig(slices=2, spacing_m=0.01, film=FilmConfig(64, 48))
    result = run_plating(config, tmp_path)
    first, second = result.results
    assert first.outcome == "placed" and first.landing_error_m < 0.01
    assert second.pickup.outcome == "held" and second.release_s is not None
    assert second.outcome == "off_plate" and second.plate_support < 0.9
    assert (tmp_path / "plate.mp4").stat().st_size > 1000
    assert "1/2 slices placed" in result.text
