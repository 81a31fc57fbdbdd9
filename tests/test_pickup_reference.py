"""The shipped demo's pickup at (0.45, 0.10) against the figures stored for this physics
model (``tests/data/pickup_reference.json``, written by ``python -m
tests.test_pickup_reference`` when the model changes on purpose).

Only figures that hold across CPUs are compared: the outcome and the tear count exactly, the
carried fraction and the channel length to the tolerances below, each set from the spread
measured across solver noise and across machines (issue 18):

- the same code on two CPUs (physics model 2): carried fractions 0.99995 and 0.9999985;
- model 3, an AMD EPYC against model 3's copy of this file (written on another machine):
  carried fraction 5.4e-6 (firm) and 2.1e-7 (ripe) apart, channel length 1.46e-4 m and
  4.2e-7 m apart (models 4 and 5 wrote their copies on that EPYC: the same figures to 1e-12);
- model 3 on that EPYC, the path moved by Gaussian noise of 1e-12 / 1e-9 / 1e-6 rad
  (4 / 2 / 2 runs a preset): carried fraction within 3e-12 / 2.3e-10 / 4.2e-6, channel
  length within 2e-12 / 9e-10 / 1.3e-4 m of the unmoved run; outcomes and tears the same.

So another machine moves these figures as much as a 1e-6 rad change of the path does, far
more than rounding-sized noise: noise alone would not have set these tolerances.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from rotclone_sim.physics.pickup import PHYSICS_MODEL_VERSION, pickup

pytestmark = pytest.mark.physics

PATH = Path(__file__).parent / "data" / "pickup_reference.json"
XY = (0.45, 0.10)
CARRIED_TOL = 1e-3
"""Carried fraction across CPUs [-]: 20x the largest spread measured (4.85e-5, model 2's
two CPUs), 185x model 3's (5.4e-6)."""
CHANNEL_TOL = 5e-4
"""Total channel length across CPUs [m]: two channel points, 3.4x the largest spread
measured (1.46e-4 m between two machines; one point, 2.5e-4, left only 1.7x)."""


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
