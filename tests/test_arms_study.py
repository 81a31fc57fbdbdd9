"""``rotclone arms``: each arm's Figure 3 and 4 sweeps and the table, against the sweeps'
own cells; a rerun resumes with nothing computed; a bad arm is refused in one line."""

from __future__ import annotations

import csv

import pytest

from rotclone_sim.errors import ConfigError
from rotclone_sim.studies.arms import COLUMNS, ArmsConfig, run_arms
from rotclone_sim.sweep.store import read_cells_csv

pytestmark = pytest.mark.study

CONFIG = ArmsConfig(arms=("ur5", "ur3"), closed_form_step=0.25, rotations=2)
"""Two closed-form arms, 81 cells each, 2 rotations: seconds."""


@pytest.fixture(scope="module")
def arms(tmp_path_factory):
    out = tmp_path_factory.mktemp("arms")
    return out, run_arms(CONFIG, out, workers=1, progress=False, backend="inline")


def test_the_table_counts_the_sweeps_cells(arms):
    out, result = arms
    rows = list(csv.DictReader((out / "table.csv").open()))
    assert [r["arm"] for r in rows] == list(CONFIG.arms) and list(rows[0]) == list(COLUMNS)
    for row in rows:
        flat = {(c.x, c.y): c for c in read_cells_csv(out / row["arm"] / "fig3" / "cells.csv")}
        turned = {(c.x, c.y): c for c in read_cells_csv(out / row["arm"] / "fig4" / "cells.csv")}
        assert int(row["cells"]) == len(turned) == 81
        step2 = CONFIG.closed_form_step**2
        assert float(row["area_unrotated_m2"]) == pytest.approx(
            sum(c.feasible for c in flat.values()) * step2
        )
        assert float(row["area_rotated_m2"]) == pytest.approx(
            sum(c.feasible for c in turned.values()) * step2
        )
        gained = sum(turned[k].feasible and not flat[k].feasible for k in flat)
        assert int(row["cells_gained"]) == gained
        both = [k for k in flat if flat[k].feasible and turned[k].feasible]
        assert both, row["arm"]  # each arm reaches some cells of this grid
        saved = sum(flat[k].best_cost - turned[k].best_cost for k in both) / len(both)
        assert float(row["mean_cost_saved_rad"]) == pytest.approx(saved, abs=1e-9)
        assert saved >= 0.0  # the best of 2 rotations includes the unrotated one
        assert float(row["s_per_cell"]) > 0.0
    assert (out / "arms.md").read_text().count("| ur") == 2
    assert out / "maps.png" in result.written and "](maps.png)" in (out / "arms.md").read_text()


def test_the_maps_figure_has_a_row_an_arm():
    """``plot_arm_maps``: two maps a row, each row's maps on one colour scale."""
    import matplotlib.pyplot as plt

    from rotclone_sim.show.plots import plot_arm_maps
    from tests.test_summary import _cell as cell

    flat = [cell(0.0, 0.0, 1.0), cell(0.1, 0.0, None)]
    turned = [cell(0.0, 0.0, 0.5), cell(0.1, 0.0, 2.0)]
    fig = plot_arm_maps([("a", flat, turned), ("b", turned, turned)])
    images = [ax.images[0] for ax in fig.axes if ax.images]
    assert len(images) == 4
    assert images[0].get_clim() == images[1].get_clim()
    plt.close(fig)


def test_a_rerun_resumes_every_sweep(arms):
    out, _ = arms
    before = (out / "table.csv").read_text()
    again = run_arms(CONFIG, out, workers=1, progress=False, backend="inline")
    assert (out / "table.csv").read_text() == before
    assert [r.cells for r in again.rows] == [81, 81]


def test_an_unknown_arm_is_refused():
    with pytest.raises(ConfigError, match="arms: \\['ur7'\\]; give distinct names"):
        ArmsConfig(arms=("ur7",))
