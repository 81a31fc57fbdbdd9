"""The tomato slice: presets, the flexcomp, and a slice settling on the board."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from dm_control import mjcf

from rotclone_sim.errors import ConfigError
from rotclone_sim.models import tomato
from tests.conftest import BOARD_TOP, board_and_slice_root

SETTLE_TIME = 2.0
WINDOW = 0.1


def board_and_slice(preset: tomato.TomatoPreset) -> mujoco.MjModel:
    """Cutting board (0.20 x 0.20 x 0.012 m) with the slice resting centred on it."""
    root = board_and_slice_root(preset)
    return mujoco.MjModel.from_xml_string(root.to_xml_string())


def test_get_preset_names_the_valid_ones():
    assert tomato.get_preset("ripe") is tomato.PRESETS["ripe"]
    with pytest.raises(ConfigError, match="firm"):
        tomato.get_preset("rotten")


@pytest.mark.parametrize("name", sorted(tomato.PRESETS))
def test_preset_figures(name):
    p = tomato.get_preset(name)
    assert 0.020 <= p.mass <= 0.035
    assert p.diameter == pytest.approx(0.066)
    assert p.thickness == pytest.approx(0.008)
    assert 0.3 <= p.poisson <= 0.45
    assert p.weight == pytest.approx(p.mass * 9.81)


def test_tissue_figures_are_the_published_ones():
    """facts.md: flesh modulus ripe 0.1-0.2 MPa, firm 0.4-0.6 MPa; toughness 130 N/m;
    steel-flesh (knife) friction 0.18."""
    firm, ripe = tomato.get_preset("firm"), tomato.get_preset("ripe")
    assert 0.4e6 <= firm.tissue_modulus <= 0.6e6 and 0.1e6 <= ripe.tissue_modulus <= 0.2e6
    for p in (firm, ripe):
        assert p.toughness == 130.0 and p.steel_friction == 0.18
    assert ripe.young < firm.young  # the flex's numerical stand-ins keep the order


def test_add_slice_rejects_a_bad_centre():
    root = mjcf.RootElement()
    with pytest.raises(ConfigError, match="center_xyz"):
        tomato.add_slice(root, (0.0, 0.0), tomato.get_preset("firm"))


@pytest.mark.parametrize("name", sorted(tomato.PRESETS))
def test_model_mass_size_and_nodes(name):
    p = tomato.get_preset(name)
    m = board_and_slice(p)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    nodes = m.flex_nodebodyid
    assert len(nodes) == np.prod(tomato.node_grid_shape())
    assert m.body_mass[nodes].sum() == pytest.approx(p.mass)
    v = d.flexvert_xpos
    center = v.mean(axis=0)
    assert 2 * np.hypot(*(v[:, :2] - center[:2]).T).max() == pytest.approx(p.diameter, rel=0.01)
    assert np.ptp(v[:, 2]) == pytest.approx(p.thickness, rel=0.01)
    assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "slice_0_0_0") >= 0


@pytest.mark.parametrize("name", sorted(tomato.PRESETS))
def test_slice_settles_on_the_board(name):
    """2 s on the board: still, above the board, no warning.

    Speeds are mean speeds over the last 0.1 s. The instantaneous speeds carry a few-micron
    numerical buzz of the contact (up to about 2 mm/s at vertices and 5 mm/s at the
    few-milligram corner nodes that lie outside the disc), which no displacement shows.
    """
    p = tomato.get_preset(name)
    m = board_and_slice(p)
    d = mujoco.MjData(m)
    nodes = m.flex_nodebodyid
    n_steps = int(round(SETTLE_TIME / m.opt.timestep))
    n_window = int(round(WINDOW / m.opt.timestep))
    for _ in range(n_steps - n_window):
        mujoco.mj_step(m, d)
    verts0, nodes0 = d.flexvert_xpos.copy(), d.xpos[nodes].copy()
    for _ in range(n_window):
        mujoco.mj_step(m, d)
    assert np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.qvel))
    assert [w.number for w in d.warning] == [0] * len(d.warning)
    assert np.linalg.norm(d.flexvert_xpos - verts0, axis=1).max() / WINDOW < 1e-3
    assert np.linalg.norm(d.xpos[nodes] - nodes0, axis=1).max() / WINDOW < 1e-3
    assert (d.flexvert_xpos[:, 2] - tomato.FLEX_RADIUS).min() > BOARD_TOP - 1e-3
    assert d.flexvert_xpos[:, 2].max() < BOARD_TOP + p.thickness + 1e-3
