"""The robustness sweep: levels, resuming a partial run, the rates."""

from __future__ import annotations

import json

import pytest

from rotclone_sim.errors import ConfigError
from rotclone_sim.physics import robustness as rb

TINY = rb.RobustnessConfig(
    factors=("toughness",), presets=("firm",), per_level=1, quick=True, hold_s=0.5
)


def test_the_nominal_run_is_shared_by_every_factor():
    config = rb.RobustnessConfig(per_level=2, presets=("firm",))
    levels = sum(len(f.levels) for f in rb.FACTORS.values())
    # every factor's nominal level is the same run
    assert len(config.runs()) == 2 * (levels - len(rb.FACTORS) + 1)


def test_lift_scaling_keeps_the_approach_and_speeds_the_lift():
    t = [0.0, 1.0, 2.0, 3.0]
    assert list(rb.scale_lift(t, 1.0, 4.0)) == [0.0, 1.0, 1.5, 2.0]


def test_tiny_sweep_resumes_without_losing_or_repeating_rows(tmp_path):
    out = tmp_path / "rb"
    first = rb.run_robustness(TINY, out, workers=1, progress=False)
    assert first.computed == 2 and [r.n for r in first.rates] == [1, 1]
    lines = (out / "rows.jsonl").read_text().splitlines()
    assert len(lines) == 2
    # a kill during the second run: its line is torn
    (out / "rows.jsonl").write_text(lines[0] + "\n" + lines[1][:40])
    again = rb.run_robustness(TINY, out, workers=1, progress=False)
    assert again.computed == 1
    resumed = (out / "rows.jsonl").read_text().splitlines()
    assert len(resumed) == 2 and resumed[0] == lines[0]
    assert {json.loads(x)["spec"]["toughness"] for x in resumed} == {130, 400}
    assert [r.successes for r in again.rates] == [r.successes for r in first.rates]
    manifest = json.loads((out / "manifest.json").read_text())
    assert len(manifest["sessions"]) == 2 and manifest["sessions"][1]["computed"] == 1
    assert (out / "rates.csv").is_file()
    from rotclone_sim.show.plots import plot_robustness  # the CLI draws the figures

    assert plot_robustness(out, TINY, again.rates) == [out / "toughness.png"]
    assert (out / "toughness.png").stat().st_size > 1000
    # nothing left to run
    assert rb.run_robustness(TINY, out, workers=1, progress=False).computed == 0


def test_a_folder_of_another_config_is_refused(tmp_path):
    out = tmp_path / "rb"
    out.mkdir()
    other = rb.RobustnessConfig(factors=("mass_factor",), per_level=1, quick=True)
    (out / "manifest.json").write_text(json.dumps({"config": other.identity(), "sessions": []}))
    (out / "rows.jsonl").write_text('{"config": "x"}\n')
    with pytest.raises(ConfigError, match="another robustness config"):
        rb.run_robustness(TINY, out, workers=1, progress=False)
