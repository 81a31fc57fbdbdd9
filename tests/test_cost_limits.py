"""Cost maps read: robust colour limits, and one scale for Fig. 3 and Fig. 4."""

from __future__ import annotations

import numpy as np

from rotclone_sim.show import plots
from rotclone_sim.sweep.records import Cell


def _cells(costs) -> list[Cell]:
    return [
        Cell(float(i), 0.0, int(c is not None), c, 0.0 if c else None, 0, 0, "ok")
        for i, c in enumerate(costs)
    ]


def test_limits_are_percentiles_of_the_union_of_finite_costs():
    rotated = _cells([*np.linspace(2.0, 3.0, 99), 50.0, None])
    unrotated = _cells([*np.linspace(2.5, 3.5, 99), float("inf")])
    low, high = plots.robust_limits(rotated, unrotated)
    finite = np.r_[np.linspace(2.0, 3.0, 99), 50.0, np.linspace(2.5, 3.5, 99)]
    assert (low, high) == tuple(np.percentile(finite, plots.COST_PERCENTILES))
    assert high < 4.0  # the outlier does not stretch the scale
    assert plots.robust_limits(_cells([None])) == (None, None)


def test_cost_map_uses_robust_limits_unless_given():
    cells = _cells([*np.linspace(2.0, 3.0, 50), 40.0])
    fig = plots.plot_cost_map(cells, "t")
    assert fig.axes[0].images[0].get_clim() == plots.robust_limits(cells)
    fig = plots.plot_cost_map(cells, "t", vmin=1.0, vmax=5.0)
    assert fig.axes[0].images[0].get_clim() == (1.0, 5.0)
