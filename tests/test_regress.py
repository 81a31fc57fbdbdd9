"""The success-rate regression set: Wilson intervals, the verdict rule, a CI subset."""

from __future__ import annotations

import json
import math

import pytest

from rotclone_sim.constants import SLICES_DIR
from rotclone_sim.errors import ConfigError
from rotclone_sim.models.slice_file import load_slice
from rotclone_sim.physics.population import draw
from rotclone_sim.studies import regress
from rotclone_sim.studies.rates import wilson_interval

Z_95 = 1.959963984540054
"""The 97.5 % quantile of the standard normal."""


@pytest.mark.parametrize(("k", "n"), [(8, 10), (0, 40), (40, 40), (1, 4), (19, 20)])
def test_wilson_interval_against_the_closed_form_by_hand(k, n):
    """scipy's interval against Wilson's (1927) formula, e.g. 8 of 10: centre
    (0.8 + 0.19208) / 1.38416, half 1.96 sqrt(0.016 + 0.009604) / 1.38416."""
    p = k / n
    centre = (p + Z_95**2 / (2 * n)) / (1 + Z_95**2 / n)
    half = Z_95 * math.sqrt(p * (1 - p) / n + Z_95**2 / (4 * n * n)) / (1 + Z_95**2 / n)
    low, high = wilson_interval(k, n)
    assert (low, high) == pytest.approx((max(0, centre - half), min(1, centre + half)), abs=1e-15)
    assert wilson_interval(8, 10) == pytest.approx((0.4902, 0.9433), abs=1e-4)
    assert wilson_interval(0, 0) == (0.0, 1.0)


def _row(index: int, tomato: str, success: bool) -> regress.RegressionRow:
    outcome = "held" if success else "dropped"
    return regress.RegressionRow(index, 0, 0, tomato, outcome, success, 0, 0, None, None, {})


def test_verdict_flags_a_real_drop_only():
    rows = [_row(i, "firm", i < 30) for i in range(40)] + [
        _row(i, "ripe", i < 38) for i in range(40)
    ]
    firm, ripe = regress.rates(rows, {"firm": 0.95, "ripe": 0.95})
    assert firm.regressed  # 30/40: upper bound 0.86 < 0.95
    assert not ripe.regressed  # 38/40: upper bound 0.99 >= 0.95


def test_the_set_is_fixed_and_spread():
    assert len(regress.LOCATIONS) == 40 and len(set(regress.LOCATIONS)) == 40
    radii = {round(math.hypot(x, y), 6) for x, y in regress.LOCATIONS}
    assert radii == set(regress.RADII)
    assert regress.subset_indices(3) == [0, 20, 39]
    with pytest.raises(ConfigError):
        regress.subset_indices(0)


def test_a_baseline_of_another_model_or_population_is_refused(tmp_path):
    from rotclone_sim.physics.pickup import PHYSICS_MODEL_VERSION

    rows = [_row(i, t, True) for i in range(2) for t in regress.PRESETS]
    path = regress.write_baseline(rows, tmp_path / "baseline.json")
    assert regress.load_baseline(path) == {"firm": 1.0, "ripe": 1.0}
    doc = json.loads(path.read_text())
    assert doc["physics_model_version"] == PHYSICS_MODEL_VERSION
    path.write_text(json.dumps(dict(doc, physics_model_version=PHYSICS_MODEL_VERSION - 1)))
    old = f"physics_model_version: {PHYSICS_MODEL_VERSION - 1}, but this is physics model "
    with pytest.raises(ConfigError, match=old + str(PHYSICS_MODEL_VERSION)):
        regress.load_baseline(path)
    doc["set"]["population"]["sigma_m"] = 0.01
    path.write_text(json.dumps(doc))
    with pytest.raises(ConfigError, match="set.population differs"):
        regress.load_baseline(path)


def test_ci_subset_holds_the_baseline():
    """A few locations of the set, both presets, against the committed baseline."""
    rows = regress.run_set(regress.subset_indices(2), workers=1)
    again = regress.run_case((rows[0].index, rows[0].tomato))
    assert again == rows[0]  # re-running gives the same numbers
    assert rows[0].draw == draw(rows[0].tomato, rows[0].index).to_json()
    for rate in regress.rates(rows, regress.load_baseline()):
        assert not rate.regressed, rate.line()


def test_a_slice_of_ones_own_runs_the_set_without_a_baseline(tmp_path):
    """A slice file of another name: its population draws keep its flesh modulus, its rate
    has no baseline, and the baseline cannot be updated from it."""
    doc = json.loads((SLICES_DIR / "ripe.json").read_text())
    path = tmp_path / "heirloom.json"
    path.write_text(json.dumps(dict(doc, name="heirloom", tissue_modulus=0.3e6)))
    sample = draw(load_slice(path), 5)
    assert sample.preset.tissue_modulus == 0.3e6 and sample.preset.name == "heirloom"
    (rate,) = regress.rates([_row(0, "heirloom", True)], regress.load_baseline())
    assert rate.baseline is None and not rate.regressed and "no baseline" in rate.line()
    with pytest.raises(ConfigError, match="--update-baseline"):
        regress.run_regress(
            regress.RegressConfig(subset=1, presets=(str(path),)), update_baseline=True
        )
