"""The shipped demo's pickup at (0.45, 0.10) against the figures stored for this physics
model (``tests/data/pickup_reference.json``, written by ``python -m
tests.test_pickup_reference`` when the model changes on purpose).

Only figures that hold across CPUs are compared (the same code gave carried fractions
0.99995 and 0.9999985 on two CPUs): the outcome and the counts of channel events exactly,
the carried fraction and the channel length to the tolerances below, the first found
between two processors' solver rounding.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from rotclone_sim.physics.pickup import PHYSICS_MODEL_VERSION, pickup

PATH = Path(__file__).parent / "data" / "pickup_reference.json"
XY = (0.45, 0.10)
CARRIED_TOL = 1e-3
"""Carried fraction across CPUs [-] (50x the spread measured between two machines)."""
CHANNEL_TOL = 2.5e-4
"""Total channel length across CPUs [m]: one channel point."""


def _figures(result) -> dict:
    return {
        "outcome": result.outcome,
        "carried_fraction": result.carried_fraction,
        "embedded_at_end_m": result.embedded_at_end_m,
        "tears": result.tears,
    }


@pytest.fixture(scope="module")
def plan(planner16):
    return planner16.plan(XY)


@pytest.mark.parametrize("tomato", ["firm", "ripe"])
def test_pickup_matches_the_reference(plan, tomato):
    reference = json.loads(PATH.read_text())
    assert reference["physics_model_version"] == PHYSICS_MODEL_VERSION, (
        "the reference was made with another physics model; regenerate it"
    )
    want = reference["results"][tomato]
    got = _figures(pickup(plan, tomato=tomato))
    assert got["outcome"] == want["outcome"] and got["tears"] == want["tears"]
    assert got["carried_fraction"] == pytest.approx(want["carried_fraction"], abs=CARRIED_TOL)
    assert got["embedded_at_end_m"] == pytest.approx(want["embedded_at_end_m"], abs=CHANNEL_TOL)


if __name__ == "__main__":
    from rotclone_sim import PlannerConfig, build_planner
    from rotclone_sim.constants import DEFAULT_DEMO

    best = build_planner(DEFAULT_DEMO, PlannerConfig(rotations=16)).plan(XY)
    results = {t: _figures(pickup(best, tomato=t)) for t in ("firm", "ripe")}
    doc = {"physics_model_version": PHYSICS_MODEL_VERSION, "xy": XY, "results": results}
    PATH.write_text(json.dumps(doc, indent=1) + "\n")
    print(PATH, results)
