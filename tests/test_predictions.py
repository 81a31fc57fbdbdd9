"""The static model's predictions against the fork rig (docs/physics.md, "Predictions"):
each computed before the runs, each with a negative control that a wrong model fails.

1. tilt needs depth: the shallowest tilt that holds lies within 1 mm of the predicted range
   (``d_hang`` to ``d_flap``), no run shallower than ``d_hang`` holds, every run 1 mm past
   the range does;
2. the vertical take follows its law: a run holds exactly when its channels' grip
   ``f_l sum(L)`` at the lift beats ``m (g + a_z)``; the shipped vertical take releases;
   hung on the vertical tines, a slice holds 0.95 of its engaged channels' grip and not
   1.05 (the law's static case);
3. mass: 0.5 m* holds, 2 m* does not;
4. balance: every held run carries ``m (g + a_z)`` within 5 %, nothing pushes it down.

The fast tier runs the firm slice; the other slice, the other constants and the
convergence check are in the slow tier.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from rotclone_sim.models import tomato
from rotclone_sim.physics import skewer
from rotclone_sim.physics.rig import SETTLE_S, RigRun, take_lift_acceleration, take_time
from rotclone_sim.physics.statics import predict
from rotclone_sim.physics.tissue import STANDARD_GRAVITY
from rotclone_sim.studies.predictions import (
    CONVERGENCE_DEPTHS,
    DEPTHS_MM,
    Case,
    failing_mass,
    predicted,
    variant_run,
)

pytestmark = pytest.mark.physics


class AnyDepthSkewer(skewer.Skewer):
    """Negative control: tines that reach through the whole slice wherever the real tips
    are (virtual tips ``REACH`` past them), so any pierce engages the full column below it,
    as model 2's node boxes did: flesh the tines never went through holds them."""

    REACH = 0.0075  # [m] the 8 mm slice less 0.5 mm: a 0.25 mm prick reaches inside it

    def tip_frame(self, data):  # what the outcome reads
        tip, R_tip = super().tip_frame(data)
        return tip + self.REACH * R_tip[:, 2], R_tip

    def _read(self, data):  # what each step reads
        tip, R_tip, nodes = super()._read(data)
        return tip + self.REACH * R_tip[:, 2], R_tip, nodes


class UncutSkewer(skewer.Skewer):
    """Negative control: the flesh never cuts (no toughness limit across the tines)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.cut_per_length *= 1e6


class MassStiffenedSkewer(skewer.Skewer):
    """Negative control: model 3's links, whose stability limit grows with the node mass
    whatever the slice weighs (no ``FLESH_DENSITY`` bound): a heavier slice gets stiffer
    links."""

    def __init__(self, model, data, preset, *args, **kwargs):
        super().__init__(model, data, preset, *args, **kwargs)
        self._stable /= min(1.0, skewer.FLESH_DENSITY / preset.density)


def _series(rig, variant, preset, take, depths, cls=skewer.Skewer):
    """Outcomes {depth [mm]: result} of a series on the rig."""
    out = {}
    for d in depths:
        run = dataclasses.replace(variant_run(Case(variant, preset, take, d)), skewer=cls)
        out[d] = rig(run)
    return out


def tilt_criterion(results: dict, predicted_mm: tuple[float, float]) -> bool:
    """Prediction 1 met: the shallowest held depth is within 1 mm of the predicted range
    (low, high), no run shallower than its low end holds, every run 1 mm or more past its
    high end holds."""
    low, high = predicted_mm
    held = sorted(d for d, r in results.items() if r.outcome == "held")
    if not held or not low - 1.0 <= held[0] <= high + 1.0:
        return False
    below_ok = all(r.outcome != "held" for d, r in results.items() if d < low)
    above_ok = all(r.outcome == "held" for d, r in results.items() if d >= high + 1.0)
    return below_ok and above_ok


TILT_DEPTHS = (0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5)


def test_tilt_needs_depth_firm(rig):
    d = predicted("nominal", "firm", "tilt")
    assert tilt_criterion(_series(rig, "nominal", "firm", "tilt", TILT_DEPTHS), d)


def test_a_model_that_captures_at_any_depth_fails_the_tilt_test(rig):
    d = predicted("nominal", "firm", "tilt")
    control = _series(rig, "nominal", "firm", "tilt", (0.25,), AnyDepthSkewer)
    assert control[0.25].outcome == "held"  # a 0.25 mm prick holds: the criterion rejects it
    assert not tilt_criterion(
        {**_series(rig, "nominal", "firm", "tilt", TILT_DEPTHS), **control}, d
    )


def grip_over_load(preset, length: float, lift_accel: float) -> float:
    """The law's grip of channels ``length`` [m] long in all over the load it lifts,
    ``f_l sum(L) / (m (g + a_z))``."""
    grip = predict(preset, lift_accel, 0.0).grip_n_per_m  # where it pierces is moot
    return grip * length / (preset.mass * (STANDARD_GRAVITY + lift_accel))


def vertical_law(result, preset, lift_accel) -> bool | None:
    """Prediction 2 for one run: held exactly when the grip of the channels that lift the
    slice beats its weight and inertia (None: within 10 % of the threshold, undecided)."""
    length = (
        result.embedded_at_lift_m
        if result.embedded_at_lift_m is not None
        else (result.embedded_at_end_m)
    )
    ratio = grip_over_load(preset, length, lift_accel)
    if abs(ratio - 1.0) < 0.1:
        return None
    return (result.outcome == "held") == (ratio > 1.0)


def test_the_vertical_take_follows_its_law_firm(rig):
    preset = tomato.get_preset("firm")
    a = take_lift_acceleration("vertical")
    runs = _series(rig, "nominal", "firm", "vertical", (3.0, 5.5, 7.5))
    assert runs[5.5].outcome != "held"  # the shipped vertical take releases (the paper)
    verdicts = [vertical_law(r, preset, a) for r in runs.values()]
    assert all(v in (True, None) for v in verdicts) and any(v for v in verdicts)


def test_a_model_that_captures_at_any_depth_breaks_the_vertical_law(rig):
    """With full-thickness channels a 3 mm pierce holds on the vertical tines, which its
    own grip could not do."""
    preset = tomato.get_preset("firm")
    r = _series(rig, "nominal", "firm", "vertical", (3.0,), AnyDepthSkewer)[3.0]
    a = take_lift_acceleration("vertical")
    real_length = 4 * 0.003  # the control's reported channels are longer than the pierce
    assert r.outcome == "held" and grip_over_load(preset, real_length, a) < 1.0


def _load_run(rig, preset, load, cls=skewer.Skewer):
    run = variant_run(Case("nominal", preset, "tilt", 5.5, load))
    return rig(dataclasses.replace(run, skewer=cls))


def _half_holds_twice_does_not(rig, preset):
    """Prediction 3: the load is raised while the fork stands still at the peel's end, the
    slice hanging clear of the board (a static load), then the lift adds its acceleration."""
    half, twice = _load_run(rig, preset, 0.5), _load_run(rig, preset, 2.0)
    load_at = variant_run(Case("nominal", preset, "tilt", 5.5, 0.5)).load_at_s
    assert half.left_board_s is not None and half.left_board_s - SETTLE_S < load_at
    assert half.outcome == "held" and twice.outcome != "held"


def test_half_the_failing_mass_holds_twice_does_not_firm(rig):
    _half_holds_twice_does_not(rig, "firm")


def _heavier(rig, preset, factor, cls=skewer.Skewer):
    """The tilt at the demo depth on a slice ``factor`` times as heavy from the start."""
    p = tomato.get_preset(preset)
    p = dataclasses.replace(p, mass=factor * p.mass)
    return rig(RigRun(p, "tilt", 0.0055, skewer=cls))


@pytest.mark.parametrize("preset", ["firm", "ripe"])
def test_a_heavier_slice_below_the_failing_mass_holds(rig, preset):
    """Mass x2 and x4 (50 and 100 g) are below half of m* (285 g): held, as the statics
    say, whatever the links' numerical limit would allow a heavier node."""
    nominal = tomato.get_preset(preset).mass
    for factor in (2.0, 4.0):
        assert factor * nominal < 0.5 * failing_mass(preset)
        assert _heavier(rig, preset, factor).outcome == "held"


def test_links_that_stiffen_with_the_mass_tear_a_heavier_slice(rig):
    """Negative control of the test above: with model 3's mass-scaled link limit the firm
    slice of twice the mass tears out in the tilt (measured: 78 cuts from 4.07 s)."""
    assert _heavier(rig, "firm", 2.0, MassStiffenedSkewer).outcome != "held"


def test_a_model_without_the_cut_law_holds_twice_the_failing_mass(rig):
    """Negative control: with no toughness limit the channels carry 2 m*: the test above
    would fail it."""
    assert _load_run(rig, "firm", 2.0, UncutSkewer).outcome == "held"


class GripTwiceSkewer(skewer.Skewer):
    """Negative control: flesh that grips a tine twice as hard as its law says."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.grip_per_length *= 2.0


def _hung_then_loaded(rig, depth_mm, load, cls=skewer.Skewer):
    """The firm slice pierced at its centre on the vertical take to the end of its lift (it
    hangs on the tines), then its mass raised ``load`` times with the fork standing still."""
    run = variant_run(Case("nominal", "firm", "vertical", depth_mm))
    lifted = take_time("vertical", "lift")
    return rig(dataclasses.replace(run, load=load, load_at_s=lifted, skewer=cls))


def _grip_capacity(rig, cls=skewer.Skewer) -> float:
    """The law's load factor of the firm slice hung at 7.5 mm: ``f_l L / (m g)`` for the
    channel ``L`` its tines still engage once it hangs (the run at its own mass; flesh that
    slid off the tips in the lift is not counted)."""
    engaged = _hung_then_loaded(rig, 7.5, 1.0, cls).embedded_at_end_m
    return grip_over_load(tomato.get_preset("firm"), engaged, 0.0)  # standing still


def test_hung_on_vertical_tines_the_slice_holds_what_its_grip_law_carries_firm(rig):
    """Prediction 2's static case, the lift's dynamics left out: hung at 7.5 mm, the slice
    holds 0.95 of the load the grip of its engaged channels carries and not 1.05 (the
    balance criterion's 5 %). Measured: 28.5 mm of channel at the lift, 26.4 mm still
    engaged once it hangs (7 % slid off the tips in the board-to-hang transfer)."""
    capacity = _grip_capacity(rig)
    assert _hung_then_loaded(rig, 7.5, 0.95 * capacity).outcome == "held"
    assert _hung_then_loaded(rig, 7.5, 1.05 * capacity).outcome != "held"


def test_flesh_that_grips_twice_the_law_holds_past_it(rig):
    """Negative control of the test above: with twice the grip the slice holds 1.05 of the
    law's load, which the test rejects."""
    capacity = _grip_capacity(rig, GripTwiceSkewer)  # the law's factor, its grip not doubled
    assert _hung_then_loaded(rig, 7.5, 1.05 * capacity, GripTwiceSkewer).outcome == "held"


def test_held_runs_balance(rig):
    """Prediction 4 over the fast tier's held runs: net force within 5 % of m (g + a_z),
    the fork body's contacts push down at most 0.2 W, the fork body stays out."""
    runs = list(_series(rig, "nominal", "firm", "tilt", TILT_DEPTHS).values())
    runs.append(_load_run(rig, "firm", 0.5))
    held = [r for r in runs if r.outcome == "held"]
    assert len(held) >= 4
    for r in held:
        assert r.balance.net_ratio == pytest.approx(1.0, abs=0.05)
        assert r.balance.contact_down_n <= 0.2 * r.balance.expected_n
        assert r.fork_penetration_m <= 0.001


def test_the_old_take_drives_the_palm_into_the_slice(rig):
    """Negative control of the balance test: model 2's take (the tilt without the rise)
    lays the palm into the slice and presses it down."""
    r = rig(RigRun(tomato.get_preset("firm"), "tilt", 0.0055, rise=False))
    assert r.fork_penetration_m > 0.001 or r.balance.contact_down_n > 0.2 * r.balance.expected_n


TILT_SERIES = [
    *[(variant, "firm") for variant in ("nominal", "toughness x2", "mass x1.5", "slice 12 mm")],
    *[(variant, "ripe") for variant in ("nominal", "toughness x2", "mass x1.5", "slice 12 mm")],
]


@pytest.mark.slow
@pytest.mark.parametrize("variant, preset", TILT_SERIES)
def test_tilt_needs_depth_with_other_constants(rig, variant, preset):
    depths = tuple(d for d in DEPTHS_MM if d <= 3.0)  # 0.25 mm apart to 2.5 mm
    d = predicted(variant, preset, "tilt")
    assert tilt_criterion(_series(rig, variant, preset, "tilt", depths), d)


@pytest.mark.slow
@pytest.mark.parametrize("variant", ["nominal", "toughness x2", "mass x1.5", "slice 12 mm"])
@pytest.mark.parametrize("preset", ["firm", "ripe"])
def test_vertical_law_with_other_constants(rig, variant, preset):
    p = tomato.get_preset(preset)
    from rotclone_sim.studies.predictions import variant_preset

    slice_ = variant_preset(variant, p)
    depths = (5.5, 7.5) if slice_.thickness < 0.01 else (7.5, 9.0, 11.0)
    runs = _series(rig, variant, preset, "vertical", depths)
    a = take_lift_acceleration("vertical")
    assert all(vertical_law(r, slice_, a) in (True, None) for r in runs.values())


@pytest.mark.slow
def test_half_the_failing_mass_holds_twice_does_not_ripe(rig):
    _half_holds_twice_does_not(rig, "ripe")


@pytest.mark.slow
@pytest.mark.parametrize(
    "variant, preset",
    [
        ("step / 2", "firm"),
        ("step / 2", "ripe"),
        ("cells x2", "firm"),
        ("cells x2", "ripe"),
    ],
)
def test_outcomes_converge(rig, variant, preset):
    """Half the step, and a flex with twice the cells: the same outcomes on both sides of
    each nominal threshold (the study's convergence depths), so the same thresholds."""
    for take in ("tilt", "vertical"):
        coarse = _series(rig, "nominal", preset, take, CONVERGENCE_DEPTHS[take])
        depths = _bracket(coarse)
        fine = _series(rig, variant, preset, take, depths)
        assert {d: fine[d].outcome == "held" for d in depths} == {
            d: coarse[d].outcome == "held" for d in depths
        }, take


@pytest.mark.slow
def test_a_board_that_drops_contacts_fails_the_convergence_check(rig):
    """Negative control: on one board box MuJoCo keeps 50 of the slice's contacts, so the
    refined flex, whose candidates are twice as many, sinks deeper and its channels come
    out shorter (model 5): its outcomes at the firm vertical threshold differ."""
    coarse = _series(rig, "nominal", "firm", "vertical", CONVERGENCE_DEPTHS["vertical"])
    depths = _bracket(coarse)
    capped = {}
    for d in depths:
        run = dataclasses.replace(
            variant_run(Case("cells x2", "firm", "vertical", d)), board_tiles=False
        )
        capped[d] = rig(run).outcome == "held"
    assert capped != {d: coarse[d].outcome == "held" for d in depths}


def _bracket(series: dict) -> tuple[float, ...]:
    """The depths either side of a series' threshold: its deepest run not held below the
    shallowest held, and that one (one depth where no run, or every run, holds)."""
    held = sorted(d for d, r in series.items() if r.outcome == "held")
    if not held:
        return (max(series),)
    below = [d for d in series if d < held[0]]
    return (max(below), held[0]) if below else (held[0],)


def test_failing_mass_is_the_hangs_capacity():
    """m* at the demo depth: four channels of 5.5 mm at the cut law against g + a_z."""
    a = take_lift_acceleration("tilt")
    assert failing_mass("firm") == pytest.approx(4 * 130.0 * 0.0055 / (STANDARD_GRAVITY + a))
    assert np.isclose(failing_mass("firm"), failing_mass("ripe"))  # toughness alike
