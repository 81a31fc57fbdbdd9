"""The skewering strategies of Feng et al. 2019: trajectories, the resumable CLI run and its
table (a tiny run: one trial per strategy and preset, a short hold)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from rotclone_sim.cli.main import main
from rotclone_sim.errors import ConfigError
from rotclone_sim.models.slice_file import resolve_slice
from rotclone_sim.motion.takes import PIERCE_HEIGHT, START_X
from rotclone_sim.studies import strategies as st
from rotclone_sim.studies import strategy_takes as takes


@pytest.mark.parametrize("name", ["VS", "TV", "TA"])
def test_scripted_strategies_end_on_the_pierce_point_at_their_tilt(name):
    t, T = takes.get_strategy(name).trajectory()
    assert np.allclose(np.diff(t), 1 / 50)
    pierced = np.argmin(T[:, 2, 3])
    assert np.allclose(T[pierced, :3, 3], [START_X, 0.0, PIERCE_HEIGHT], atol=1e-9)
    tines = T[:, :3, 2]  # tip z: along the tines, toward the tips
    tilt = np.degrees(np.arccos(-tines[:, 2]))
    assert np.allclose(tilt, 0.0 if name == "VS" else takes.TILT_DEG, atol=1e-6)
    # the pierce stroke: straight down (VS, TV) or along the tines (TA)
    stroke = T[pierced, :3, 3] - T[pierced - 25, :3, 3]
    direction = stroke / np.linalg.norm(stroke)
    want = tines[pierced] if name in ("VS", "TA") else np.array([0.0, 0.0, -1.0])
    assert np.allclose(direction, want, atol=1e-6)
    assert math.isclose(T[-1, 2, 3] - PIERCE_HEIGHT, 0.15)  # lift


def test_population_errors_are_seeded_and_shared():
    errors = [st.trial_slice_error(i) for i in range(200)]
    assert errors == [st.trial_slice_error(i) for i in range(200)]
    # Rayleigh(sigma): mean sigma sqrt(pi / 2)
    assert abs(np.mean(errors) / (st.POSITION_SIGMA_M * math.sqrt(math.pi / 2)) - 1) < 0.1
    with pytest.raises(ConfigError):
        takes.get_strategy("XX")


def test_a_table_of_pierce_tilt_lift_alone_ranks_nothing_of_its_own():
    rows = [
        {"strategy": "PTL", "tomato": p, "on_fork": held, "outcome": "held" if held else "missed"}
        for p in st.PRESETS
        for held in (True, True, False)
    ]
    table = st.comparison_markdown(rows).splitlines()
    assert len(table) == 2 + 1 + 1 and "2/3" in table[2]
    ranks = [c.strip() for c in table[-1].strip("|").split("|")][1:]
    assert ranks[: 2 * len(st.PRESETS)] == ["-"] * (2 * len(st.PRESETS))
    assert "TA > VS > TV" in ranks  # the published columns keep their ranking


@pytest.mark.study
def test_tiny_strategy_run_table_resume_and_determinism(tmp_path, capsys):
    out = tmp_path / "strategies"
    args = ["strategies", "--out", str(out), "--trials", "1", "--hold", "0.2"]
    assert main(args) == 0
    err = capsys.readouterr().err
    assert "[8/8]" in err
    rows = [json.loads(line) for line in (out / "trials.jsonl").read_text().splitlines()]
    assert len(rows) == 8 and {(r["strategy"], r["tomato"]) for r in rows} == {
        (s, p) for s in takes.STRATEGIES for p in st.PRESETS
    }
    table = (out / "comparison.md").read_text().splitlines()
    # header, rule, one row per strategy, the ranking row
    assert len(table) == 2 + len(takes.STRATEGIES) + 1
    assert table[0].count("|") == 1 + 1 + 2 * len(st.PRESETS) + len(st.PUBLISHED)
    assert all(line.count("|") == table[0].count("|") for line in table)
    assert "6/30" in table[2] and "TA > VS > TV" in table[-1]  # published banana
    # a restart runs nothing and gives the same table
    assert main(args) == 0
    assert capsys.readouterr().err == ""
    assert (out / "comparison.md").read_text().splitlines() == table
    # the same trial again: the same result
    again = st.run_trial((rows[0]["strategy"], resolve_slice(rows[0]["tomato"]), 0, 0.2))
    for key in ("outcome", "carried_fraction", "slice_xy", "max_embedded_m"):
        assert again[key] == rows[0][key]
