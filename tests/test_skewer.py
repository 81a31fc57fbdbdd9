"""The skewer (physics model 5) on the fork rig: channels only where a tine was driven along
itself into the flesh, links that follow the laws, forces that balance."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest
from dm_control import mjcf

from rotclone_sim.constants import MESH_DIR, TINE_RADIUS
from rotclone_sim.errors import SceneError
from rotclone_sim.models import fork, tomato
from rotclone_sim.models.fork import build_fork_mjcf
from rotclone_sim.physics import skewer
from rotclone_sim.physics.rig import RigRun
from rotclone_sim.physics.tissue import STANDARD_GRAVITY, friction_per_length

FIRM, RIPE = tomato.get_preset("firm"), tomato.get_preset("ripe")


class RecordingSkewer(skewer.Skewer):
    """The skewer, recording after every step how close each link came to its caps, the
    balance of its forces, and the stiffness on the nodes; the last instance is
    ``RecordingSkewer.last``."""

    last: RecordingSkewer | None = None

    def __init__(self, model, data, preset, link_stiffness=None, stiffness_step=None):
        super().__init__(model, data, preset, link_stiffness, stiffness_step)
        RecordingSkewer.last = self
        self.worst_along = self.worst_across = self.worst_imbalance = 0.0
        self.worst_stiffness = 0.0
        self.recaptured_cut = self.grew_after_cut = False

    def _step(self, *args):
        step = super()._step(*args)
        self._bounds = step.lo, step.hi  # the bounds each step's springs had
        self._kept = ~(step.torn | step.slipped)
        return step

    def step_update(self, model, data):
        events = super().step_update(model, data)
        if len(self.force):
            tip, R = self.tip_frame(data)
            along = self.force @ R[:, 2]
            across = np.linalg.norm(self.force - along[:, None] * R[:, 2], axis=1)
            # the law: spring and its share of the damping together within the grip (the
            # links the laws met this step; those grown after them carry no force yet)
            if hasattr(self, "_bounds"):
                lo, hi = (b[self._kept] for b in self._bounds)
                grip, damping = (hi - lo) / 2, -(hi + lo) / 2
                n = len(grip)
                want = (self.grip_per_length * self.length)[:n]
                np.testing.assert_allclose(grip, want, rtol=1e-12)
                assert np.all(self.force[n:] == 0.0)
                ratio = np.abs(along[:n] + damping) / grip
                self.worst_along = max(self.worst_along, float(ratio.max(initial=0.0)))
            self.worst_across = max(
                self.worst_across, float(np.max(across / (self.cut_per_length * self.length)))
            )
            fork = model.body("fork/fork").id
            imbalance = self.node_force.sum(axis=0) + data.xfrc_applied[fork, :3]
            self.worst_imbalance = max(self.worst_imbalance, float(np.abs(imbalance).max()))
            load = np.zeros(len(self._stable))
            np.add.at(load, self._idx, self._w * self._k[:, None])
            self.worst_stiffness = max(self.worst_stiffness, float((load / self._stable).max()))
        return events

    def _extend(self, i, *args):
        before = len(self.tine)
        added = super()._extend(i, *args)
        if added and self._cut[i].size:  # no new channel point in flesh this tine cut
            rest = self.material.rest_point(self.u[before:])
            cut = self.material.rest_point(self._cut[i])
            gap = np.linalg.norm(rest[:, None] - cut[None], axis=2).min()
            self.recaptured_cut |= bool(gap <= TINE_RADIUS)
            self.grew_after_cut = True
        return added


def test_add_skewer_names_the_missing_fork():
    with pytest.raises(SceneError, match="fork"):
        fork.add_skewer(mjcf.RootElement())


def test_skewer_needs_the_fork_and_a_trilinear_slice():
    root = mjcf.RootElement()
    root.option.set_attributes(**tomato.PHYSICS_OPTIONS)
    tomato.add_slice(root, (0, 0, 0.02), FIRM)
    model = mujoco.MjModel.from_xml_string(root.to_xml_string())
    with pytest.raises(SceneError, match="fork"):
        skewer.Skewer(model, mujoco.MjData(model), FIRM)
    root.worldbody.attach(build_fork_mjcf(str(MESH_DIR)))
    fork.add_skewer(root)
    model = mujoco.MjModel.from_xml_string(root.to_xml_string(), root.get_assets())
    tine = model.geom("fork/tine_0").id
    assert model.geom_contype[tine] == fork.TINE_CONTYPE  # the slice passes through


def test_a_reused_model_starts_without_the_last_runs_damping():
    """The skewer owns the slice nodes' dof damping: a model left damped by a run (reused,
    as bench_physics does) is undamped again when the next run's skewer starts."""
    root = mjcf.RootElement()
    root.option.set_attributes(**tomato.PHYSICS_OPTIONS)
    tomato.add_slice(root, (0, 0, 0.02), FIRM)
    root.worldbody.attach(build_fork_mjcf(str(MESH_DIR)))
    fork.add_skewer(root)
    model = mujoco.MjModel.from_xml_string(root.to_xml_string(), root.get_assets())
    model.dof_damping[:] = 5.0
    sk = skewer.Skewer(model, mujoco.MjData(model), FIRM)
    assert np.all(model.dof_damping[sk.damping.dofs] == 0.0)


@pytest.fixture(scope="module")
def nominal(rig):
    """The shipped tilt take on the firm slice, recorded."""
    result = rig(RigRun(FIRM, "tilt", 0.0055, skewer=RecordingSkewer))
    return result, RecordingSkewer.last


@pytest.mark.physics
def test_the_shipped_take_picks_up_the_slice_on_its_channels(nominal):
    r, _ = nominal
    assert r.outcome == "held" and r.warnings == {}
    # each tine's channel is the 5.5 mm it was driven into (0.25 mm spacing, the flesh
    # compressed a little under the pierce)
    assert r.max_embedded_m / 4 == pytest.approx(0.0055, abs=0.0006)
    assert r.slice_height_m > 0.05 and r.stayed_captured


@pytest.mark.physics
def test_links_never_pass_their_laws(nominal):
    """Every link's force stays within the grip along (its spring and its share of its
    nodes' damping together) and the cut law across (to rounding), the whole run."""
    _, sk = nominal
    assert sk.worst_along <= 1 + 1e-9 and sk.worst_across <= 1 + 1e-9
    assert sk.worst_along > 0.5  # the pierce and the lift load them: the caps are reached


@pytest.mark.physics
def test_forces_on_fork_and_slice_are_equal_and_opposite(nominal):
    _, sk = nominal
    assert sk.worst_imbalance < 1e-12


@pytest.mark.physics
def test_links_on_a_node_stay_under_the_stability_bound(nominal):
    _, sk = nominal
    assert sk.worst_stiffness <= skewer.STABLE_STIFFNESS * (1 + 1e-9)


@pytest.mark.physics
def test_the_hold_balances_and_nothing_fights(nominal):
    """In the hold the links carry m (g + a_z) within 5 % and no contact pushes down."""
    b = nominal[0].balance
    assert b.net_ratio == pytest.approx(1.0, abs=0.05)
    assert b.contact_down_n <= 0.2 * FIRM.weight
    assert nominal[0].fork_penetration_m <= 0.001


@pytest.mark.physics
def test_depth_is_resolved_below_a_cell(rig):
    """Two pierces half a millimetre apart in one 8 mm cell give channels half a millimetre
    apart (a node's box would give the same)."""
    a = rig(RigRun(FIRM, "vertical", 0.0020)).max_embedded_m / 4
    b = rig(RigRun(FIRM, "vertical", 0.0025)).max_embedded_m / 4
    assert b - a == pytest.approx(0.0005, abs=0.0002)


@pytest.mark.physics
def test_the_vertical_lift_slides_the_slice_off_at_the_grip(rig):
    """The shipped vertical take (5.5 mm): the flesh slides off the tines; its hold f_l L
    on four channels is below the weight (the calibration point, not a prediction)."""
    r = rig(RigRun(FIRM, "vertical", 0.0055))
    f_l = friction_per_length(FIRM.tissue_modulus, FIRM.steel_friction)
    assert f_l * r.max_embedded_m < FIRM.weight
    # slips > 0 is the claim here (the flesh slid off the tips, not cut), not a detail: 74
    # slips and no tear (model 3), the same with the path moved by 1e-9 or 1e-6 m (issue
    # 18's failing slip count was the UR5 pickup's, tests/test_pickup.py, physics model 2).
    assert r.outcome == "missed" and r.slips > 0 and r.slice_height_m < 0.01


@pytest.mark.physics
def test_hovering_above_makes_no_channel(rig):
    """Negative control: the tilt take with the tips 2 cm above the slice."""
    r = rig(RigRun(FIRM, "tilt", -0.020))
    assert r.max_embedded_m == 0.0 and not r.events and r.outcome == "missed"


@pytest.mark.physics
def test_a_pierce_beside_the_slice_makes_no_channel(rig):
    r = rig(RigRun(FIRM, "tilt", 0.0055, offset_m=(0.0, 0.05)))
    assert r.max_embedded_m == 0.0 and r.outcome == "missed"


@pytest.mark.physics
def test_cut_flesh_is_never_engaged_again(rig):
    """The ripe slice pricked 1.5 mm (channels of 1.3 mm, below its tilt threshold): the
    tilt cuts the channels (shallower pricks slide off the tips: 0.5 and 1 mm, measured);
    no channel point added after a cut lies within a tine's radius of flesh that tine cut."""
    r = rig(RigRun(RIPE, "tilt", 0.0015, skewer=RecordingSkewer))
    assert r.tears > 0 and not RecordingSkewer.last.recaptured_cut


@pytest.mark.physics
def test_turning_the_slice_grid_leaves_the_outcome(rig, nominal):
    """The channels live in the slice's material: a node grid turned under the same take
    gives the same outcome and channel."""
    turned = rig(RigRun(FIRM, "tilt", 0.0055, slice_yaw=np.radians(30.0)))
    assert turned.outcome == nominal[0].outcome
    assert turned.max_embedded_m == pytest.approx(nominal[0].max_embedded_m, abs=0.001)


class StretchReleaseSkewer(skewer.Skewer):
    """Negative control: model 4's slip rule, a link released as soon as its flesh point
    lies past the tip, though its place on the tine has not slid there (the link's
    compliance alone stretched the flesh past the tip)."""

    def _step(self, data, tip, R_tip, nodes, dt):
        step = super()._step(data, tip, R_tip, nodes, dt)
        flesh = np.einsum("nk,nkj->nj", self._w, nodes[self._idx])
        past = np.einsum("nj,j->n", flesh - step.tips[self.tine], R_tip[:, 2]) > 0.0
        slipped = step.slipped | past
        return step._replace(slipped=slipped, dropped=int((slipped | step.torn).sum()))


@pytest.mark.physics
def test_the_channel_survives_the_links_turn_to_the_lift(rig):
    """After the vertical pierce (at the slice centre, 7.5 mm) the links drag the flesh down
    at their grip; the lift turns them up, which stretches them by twice their grip over
    their (stability-limited) stiffness. That stretch alone must not release flesh: the
    slice leaves the board on channels whose grip beats its weight and the lift's inertia,
    and is held. The negative control (model 4's rule) releases the flesh the turn stretches
    past the tips: it leaves the board on shorter channels (measured: 0.51 against 0.25 mm
    lost a tine; the test asks for more than one link spacing in all)."""
    from rotclone_sim.physics.rig import take_lift_acceleration
    from rotclone_sim.studies.predictions import Case, variant_run

    run = variant_run(Case("nominal", "firm", "vertical", 7.5))
    r = rig(run)
    assert r.outcome == "held" and r.embedded_at_lift_m is not None
    f_l = friction_per_length(FIRM.tissue_modulus, FIRM.steel_friction)
    load = FIRM.mass * (STANDARD_GRAVITY + take_lift_acceleration("vertical"))
    assert f_l * r.embedded_at_lift_m > load
    control = rig(dataclasses.replace(run, skewer=StretchReleaseSkewer))
    assert control.embedded_at_lift_m is not None
    lost = r.max_embedded_m - r.embedded_at_lift_m
    lost_control = control.max_embedded_m - control.embedded_at_lift_m
    assert lost_control > lost + skewer.LINK_SPACING
