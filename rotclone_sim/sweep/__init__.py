"""Sweeps of the planner over grids of slice locations: config, backends, store, run,
summary."""

from __future__ import annotations

from rotclone_sim.sweep.backends import BACKENDS, sweep_planner
from rotclone_sim.sweep.config import SweepConfig
from rotclone_sim.sweep.records import Cell, SweepRow
from rotclone_sim.sweep.run import SweepResult, run_sweep
from rotclone_sim.sweep.store import cell_table, load_rows, read_cells_csv, write_cells_csv
from rotclone_sim.sweep.summary import SweepSummary, SymmetryRing, summarize, symmetry_rings

__all__ = [
    "SweepConfig",
    "Cell",
    "SweepRow",
    "BACKENDS",
    "sweep_planner",
    "cell_table",
    "load_rows",
    "read_cells_csv",
    "write_cells_csv",
    "SweepResult",
    "run_sweep",
    "SweepSummary",
    "SymmetryRing",
    "summarize",
    "symmetry_rings",
]
