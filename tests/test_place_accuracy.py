"""The placement-accuracy study (``rotclone place-accuracy``): its summary, its line for the
draws the take cannot release, its one-line error for a plate out of reach, one real run."""

from __future__ import annotations

import json

import pytest

from rotclone_sim.cli.main import main
from rotclone_sim.errors import ConfigError
from rotclone_sim.studies.place_accuracy import (
    PlaceAccuracyConfig,
    Row,
    markdown,
    run_place_accuracy,
    summary,
)


def _row(seed: int, outcome: str, error: float, static: float = 60.0) -> Row:
    return Row(
        preset="firm",
        seed=seed,
        pickup="held",
        outcome=outcome,
        landing_error_m=error,
        landing_offset_m=[error, 0.0],
        tilt_deg=0.0,
        face_down=False,
        folded=False,
        release_s=None if outcome == "kept" else 1.7,
        release_turn_deg=None if outcome == "kept" else 60.0,
        static_release_deg=static,
        channel_m=0.0055,
        draw={},
    )


def test_summary_counts_the_placed_runs_only():
    rows = [_row(0, "placed", 0.001), _row(1, "placed", 0.003), _row(2, "kept", 0.05, 90.0)]
    s = summary(rows)["firm"]
    assert s["placed"] == 2 and s["outcomes"] == {"placed": 2, "kept": 1}
    assert s["error_mean_m"] == pytest.approx(0.002)
    assert s["error_std_m"] == pytest.approx(0.0014142, rel=1e-4)
    assert s["error_worst_m"] == pytest.approx(0.003)
    assert s["cannot_release"] == [2] and s["cannot_release_outcomes"] == {"kept": 1}
    text = markdown(summary(rows), PlaceAccuracyConfig(runs=3))
    assert "cannot release draws [2]" in text and "| firm | 2/3 |" in text


def test_bad_configs_are_refused():
    for kwargs in ({"runs": 0}, {"presets": ("mushy",)}, {"place": ""}, {"place": "1"}):
        with pytest.raises(ConfigError):
            PlaceAccuracyConfig(**kwargs)


def test_a_plate_out_of_reach_is_one_line(tmp_path, capsys):
    argv = ["place-accuracy", "--place", "0.45,-1.0", "--runs", "1", "--rotations", "4"]
    assert main([*argv, "--out", str(tmp_path / "far")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no rotation of the pick-and-place take" in err[0]


@pytest.mark.physics
def test_one_run_per_preset_places_the_nominal_slice(tmp_path):
    config = PlaceAccuracyConfig(runs=1, presets=("ripe",), population=False)
    result = run_place_accuracy(config, tmp_path, workers=1, progress=False)
    (row,) = result.rows
    assert row.outcome == "placed" and row.landing_error_m < 0.01
    doc = json.loads((tmp_path / "place_accuracy.json").read_text())
    assert doc["summary"]["ripe"]["placed"] == 1
    assert (tmp_path / "study.json").is_file() and (tmp_path / "place_accuracy.md").is_file()
