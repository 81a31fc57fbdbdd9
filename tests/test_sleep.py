"""The settled slice sleeps until the fork touches it (physics model 9,
``physics.pickup.sleep_after``), and sleeping changes nothing a pickup reads."""

from __future__ import annotations

import importlib

import mujoco
import pytest

from rotclone_sim.physics.pickup import SLEEP_TOLERANCE, build_pickup_model, pickup, sleep_after

PICKUP_MODULE = importlib.import_module("rotclone_sim.physics.pickup")
"""The pickup module itself (``rotclone_sim.physics`` exports its function ``pickup`` under
the module's name)."""

SLEEP = int(mujoco.mjtEnableBit.mjENBL_SLEEP)


def test_sleeping_is_on_only_after_the_settle():
    model = mujoco.MjModel.from_xml_string("<mujoco/>")
    data = mujoco.MjData(model)
    for time, on in ((0.0, False), (0.299, False), (0.3, True), (5.0, True), (0.0, False)):
        data.time = time
        sleep_after(model, data, 0.3)
        assert bool(model.opt.enableflags & SLEEP) == on  # a reused model starts awake again


def test_the_pickup_model_sleeps_below_the_tolerance():
    model = build_pickup_model("ur5", (0.45, 0.10), "firm")
    assert model.opt.sleep_tolerance == SLEEP_TOLERANCE
    assert not model.opt.enableflags & SLEEP  # awake until sleep_after turns it on


def _filmed(plan, monkeypatch=None):
    """The firm pickup (0.2 s hold) and (time [s], slice asleep) every 10 ms; sleeping
    switched off where ``monkeypatch`` is given (the negative control)."""
    if monkeypatch is not None:
        monkeypatch.setattr(PICKUP_MODULE, "sleep_after", lambda model, data, settle_s: None)
    frames: list[tuple[float, bool]] = []

    def film(model, data):
        frames.append((float(data.time), bool(data.ntree_awake < model.ntree)))

    return pickup(plan, tomato="firm", hold_s=0.2, on_frame=film, frame_dt=0.01), frames


@pytest.mark.physics
def test_the_slice_sleeps_while_the_arm_approaches_and_sleeping_moves_nothing(
    planner16, monkeypatch
):
    """Asleep only after the settle, awake from the step after the fork's first capture
    (whose force wakes it) to the end; the same run kept awake (negative control: it never
    sleeps) gives the same outcome, carried fraction and channels: within 1e-6 and 1e-6 m,
    below what another CPU moves them (5.4e-6 and 1.46e-4 m measured,
    ``tests/test_pickup_reference.py``)."""
    plan = planner16.plan((0.45, 0.10))
    slept, frames = _filmed(plan)
    asleep = [t for t, a in frames if a]
    assert asleep and min(asleep) >= 0.3
    first_capture = min(e.time for e in slept.events if e.kind == "capture")
    assert max(asleep) <= first_capture
    assert not any(a for t, a in frames if t > first_capture)
    awake, control = _filmed(plan, monkeypatch)
    assert not any(a for _, a in control)
    assert slept.outcome == awake.outcome == "held"
    assert slept.carried_fraction == pytest.approx(awake.carried_fraction, abs=1e-6)
    assert slept.embedded_at_end_m == pytest.approx(awake.embedded_at_end_m, abs=1e-6)
    assert slept.captures == awake.captures and slept.tears == awake.tears
