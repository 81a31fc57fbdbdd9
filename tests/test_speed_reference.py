"""The sped-up skewer and pickup loop reproduce the results saved before the speed-up.

``tests/data/pickup_reference.json`` was computed by the code before the change (the
shipped demo planned at (0.45, 0.10), both presets); every outcome, carried fraction and
event must come out the same, numbers to 1e-9.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from rotclone_sim.physics.pickup import pickup

REFERENCE = json.loads((Path(__file__).parent / "data" / "pickup_reference.json").read_text())
TOL = 1e-9


@pytest.fixture(scope="module")
def plan(planner16):
    return planner16.plan(tuple(REFERENCE["xy"]))


def _close(a, b) -> bool:
    if isinstance(a, float) or isinstance(b, float):
        return a is not None and b is not None and abs(a - b) <= TOL
    if isinstance(a, list):
        return len(a) == len(b) and all(_close(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_close(a[k], b[k]) for k in a)
    return a == b


@pytest.mark.parametrize("tomato", ["firm", "ripe"])
def test_pickup_matches_reference_before_speedup(plan, tomato):
    ref = REFERENCE["results"][tomato]
    doc = pickup(plan, tomato=tomato, hold_s=REFERENCE["hold_s"]).to_json()
    assert doc["outcome"] == ref["outcome"]
    assert abs(doc["carried_fraction"] - ref["carried_fraction"]) <= TOL
    differ = [k for k in ref if not _close(doc[k], ref[k])]
    assert not differ, {k: (doc[k], ref[k]) for k in differ if k != "events"}
