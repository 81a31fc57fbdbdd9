"""The robustness sweep: levels, resuming a partial run, the rates."""

from __future__ import annotations

import json

import pytest

from rotclone_sim.errors import ConfigError
from rotclone_sim.studies import robustness as rb
from rotclone_sim.studies import robustness_runs as runs

TINY = rb.RobustnessConfig(
    factors=("toughness",), presets=("firm",), per_level=1, quick=True, hold_s=0.5
)


def test_the_nominal_run_is_shared_by_every_factor():
    config = rb.RobustnessConfig(per_level=2, presets=("firm",))
    levels = sum(len(f.levels) for f in runs.FACTORS.values())
    # every factor's nominal level is the same run
    assert len(config.runs()) == 2 * (levels - len(runs.FACTORS) + 1)


def test_lift_scaling_keeps_the_approach_and_speeds_the_lift():
    t = [0.0, 1.0, 2.0, 3.0]
    assert list(runs.scale_lift(t, 1.0, 4.0)) == [0.0, 1.0, 1.5, 2.0]


@pytest.mark.study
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
    assert (out / "rates.csv").is_file() and (out / "toughness.png").stat().st_size > 1000
    assert out / "toughness.png" in again.written and out / "study.json" in again.written
    # nothing left to run
    assert rb.run_robustness(TINY, out, workers=1, progress=False).computed == 0


def test_a_folder_of_another_config_is_refused(tmp_path):
    out = tmp_path / "rb"
    out.mkdir()
    other = rb.RobustnessConfig(factors=("mass_factor",), per_level=1, quick=True)
    (out / "manifest.json").write_text(json.dumps({"config": other.identity(), "sessions": []}))
    (out / "rows.jsonl").write_text('{"config": "x"}\n')
    with pytest.raises(ConfigError, match=r"rows.jsonl:1: field config: a row of another config"):
        rb.run_robustness(TINY, out, workers=1, progress=False)


def _row(spec: runs.RunSpec, outcome: str) -> runs.RobustRow:
    return runs.RobustRow(spec.__dict__, 0, outcome, 0.0, {}, 0.0, 2.0, 0.0, 0, 0.0)


def test_unplanned_runs_are_counted_apart_not_as_failures():
    """A level whose runs were never planned has no rate (n = 0, drawn as no point), and
    an unplanned run of a mixed level counts in its outcomes, not in n."""
    config = rb.RobustnessConfig(factors=("depth_mm",), presets=("firm",), per_level=2, quick=True)
    (_, _, _, shallow), (_, _, _, deep) = config.cells()
    rows = [_row(shallow[0], "held"), _row(shallow[1], "unplanned")]
    rows += [_row(s, "unplanned") for s in deep]
    one, seven = rb.rates(config, rows)
    assert (one.successes, one.n, one.outcomes) == (1, 1, {"held": 1, "unplanned": 1})
    assert one.tip_peak_accel_mps2 == 2.0  # the planned run's only
    assert (seven.n, seven.outcomes["unplanned"]) == (0, 2) and seven.rate != seven.rate
    assert (seven.low, seven.high) == (0.0, 1.0)
