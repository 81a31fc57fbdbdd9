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
from tests.conftest import HANG_S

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


@pytest.mark.physics
@pytest.mark.study
def test_ci_subset_holds_the_baseline(tmp_path):
    """A few locations of the set, both presets, against the committed baseline."""
    slices = tuple(regress.resolve_slice(p) for p in regress.PRESETS)
    rows = regress.run_set(tmp_path, regress.subset_indices(2), slices, workers=1, progress=False)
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


REGRESS_ARGV = ["regress", "--subset", "3", "--workers", "1", "--no-progress"]  # 6 runs


@pytest.fixture
def fake_physics(monkeypatch):
    """The set's runs without physics (a row a job, the same every time), counted; a
    baseline of this model; ``stop_at`` makes the n-th run press Ctrl-C."""
    calls: list[tuple[int, str]] = []
    stop_at: list[int] = []

    def run_case(args):
        index, preset = args
        calls.append((index, preset.name))
        if len(calls) in stop_at:
            raise KeyboardInterrupt
        return _row(index, preset.name, index % 3 != 0)

    monkeypatch.setattr(regress, "run_case", run_case)
    monkeypatch.setattr(regress, "load_baseline", lambda: {"firm": 0.5, "ripe": 0.5})
    return calls, stop_at


def test_regress_resumes_after_ctrl_c_byte_equal(tmp_path, fake_physics, capsys):
    from rotclone_sim.cli.main import main

    calls, stop_at = fake_physics
    assert main([*REGRESS_ARGV, "--out", str(tmp_path / "clean")]) == 0
    reference = (tmp_path / "clean" / "regress.json").read_bytes()
    calls.clear()
    out = tmp_path / "stopped"
    stop_at.append(4)  # Ctrl-C in the 4th run: three are finished
    assert main([*REGRESS_ARGV, "--out", str(out)]) == 130
    err = capsys.readouterr().err
    assert err == (
        f"interrupted: 3 of 6 runs stored in {out}; resume with: rotclone regress --config "
        f"{out / 'study.json'}\n"
    )
    stored = (out / "rows.jsonl").read_bytes()
    assert len(stored.splitlines()) == 3 and not (out / "regress.json").exists()
    calls.clear()
    resume = ["regress", "--config", str(out / "study.json"), "--workers", "1"]
    assert main([*resume, "--no-progress"]) == 0
    assert len(calls) == 3  # only the runs not stored
    assert (out / "rows.jsonl").read_bytes().startswith(stored)
    assert (out / "regress.json").read_bytes() == reference


def test_update_baseline_is_atomic(tmp_path, monkeypatch):
    from rotclone_sim import writer

    path = tmp_path / "regress_baseline.json"
    path.write_text("old")

    def killed(point, where):
        if point == "write.synced":
            raise KeyboardInterrupt  # stopped between writing and replacing

    monkeypatch.setattr(writer, "on_checkpoint", killed)
    with pytest.raises(KeyboardInterrupt):
        regress.write_baseline([_row(0, "firm", True), _row(0, "ripe", True)], path)
    assert path.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == [path.name]
    monkeypatch.setattr(writer, "on_checkpoint", None)
    regress.write_baseline([_row(0, "firm", True), _row(0, "ripe", True)], path)
    assert json.loads(path.read_text())["rates"] == {"firm": 1.0, "ripe": 1.0}


KILLED_REGRESS = """
import os, sys
from rotclone_sim import writer
from rotclone_sim.studies import regress
def run_case(args):
    index, preset = args
    outcome = "held" if index % 3 else "dropped"
    return regress.RegressionRow(index, 0, 0, preset.name, outcome, index % 3 != 0, 0, 0,
                                 None, None, {})
regress.run_case = run_case
regress.load_baseline = lambda: {"firm": 0.5, "ripe": 0.5}
seen = []
def kill(point, path):
    if point == "append.synced" and path.name == "rows.jsonl":
        seen.append(point)
        if len(seen) == int(sys.argv[1]):
            os._exit(9)
writer.on_checkpoint = kill
from rotclone_sim.cli.main import main
sys.exit(main(sys.argv[2:]))
"""


@pytest.mark.study
def test_a_killed_regress_keeps_its_finished_runs(tmp_path):
    import os
    import subprocess
    import sys
    from pathlib import Path

    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[1])}

    def regress_cli(out, kill_at: int) -> int:
        cmd = [sys.executable, "-c", KILLED_REGRESS, str(kill_at), *REGRESS_ARGV, "--out", out]
        return subprocess.run(cmd, env=env, capture_output=True, timeout=HANG_S).returncode

    assert regress_cli(str(tmp_path / "clean"), 0) == 0
    out = tmp_path / "killed"
    assert regress_cli(str(out), 4) == 9  # killed once the 4th run was stored
    stored = (out / "rows.jsonl").read_bytes()
    assert len(stored.splitlines()) == 4
    assert regress_cli(str(out), 0) == 0
    assert (out / "rows.jsonl").read_bytes().startswith(stored)
    assert len((out / "rows.jsonl").read_bytes().splitlines()) == 6  # two more computed
    assert (out / "regress.json").read_bytes() == (tmp_path / "clean" / "regress.json").read_bytes()
