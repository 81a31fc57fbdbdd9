"""Skewering strategies of the fork-skewering study behind SPANet, simulated on the slice.

Feng et al. 2019 ("Robot-Assisted Feeding: Generalizing Skewering Strategies across Food
Items on a Plate") compare three approach strategies of a fork, 30 trials per food item,
counting a trial a success when the food is still on the fork 5 s after lift-off. Our
reading of each, scripted as fork-tip motions in the slice frame (the tip frame: z along
the tines toward the tips, y the face normal; the tip ends 2.5 mm above the board and
``START_X`` = 20 mm off the slice centre, as in the shipped takes):

- ``VS`` vertical skewer: tines vertical, down along themselves into the slice, lift.
- ``TV`` tilted-vertical: tines pitched ``TILT_DEG`` from vertical about the tip's x axis
  (across the tines; the same sense as the seed paper's tilt, the face turning up), but the
  fork moves straight down into the slice, then lifts.
- ``TA`` tilted-angled: tilted the same, moving along its own tines into the slice, then
  lifts. TV and TA end in the same pose; only the entry differs.
- ``PTL`` the seed paper's pierce-tilt-lift: the shipped demonstration itself
  (``DEFAULT_DEMO``), vertical pierce, tilt flat about the tips, lift.

Every strategy lifts straight up by ``LIFT_HEIGHT`` (the takes: ``strategy_takes``). The
population is a seeded slice position error (``trial_slice_error``), not the population
model of ``rotclone_sim.physics.population``.

The folder (``rotclone strategies``, ``runfolder.run_jobs``): ``trials.jsonl`` (a line per
finished trial, tagged with its config's hash; a rerun skips them), ``manifest.json``,
``lock``, ``comparison.md`` (the table) and ``study.json`` (``rotclone strategies
--config DIR/study.json`` resumes it).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotclone_sim.errors import ConfigError
from rotclone_sim.models.slice_file import resolve_slice
from rotclone_sim.models.tomato import TomatoPreset
from rotclone_sim.rowfile import RunFormat
from rotclone_sim.runfolder import run_jobs
from rotclone_sim.studies.rates import wilson_interval
from rotclone_sim.studies.record import recorded
from rotclone_sim.studies.strategy_takes import STRATEGIES, get_strategy
from rotclone_sim.writer import write_text

STRATEGY_XY = (0.45, 0.10)
"""Where the strategies are planned on the UR5 table [m]."""
POSITION_SIGMA_M = 0.003
"""Slice position error of the population: isotropic Gaussian, this sigma per axis [m]."""
HOLD_S = 5.0
"""Hold after the motion [s]: the study's 5 s on the fork after lift-off (the hold starts
0.5 s after the lift ends, so the slice has been up at least 5 s when it is judged)."""
ON_FORK = ("held",)
"""Outcomes that count as on the fork under the study's rule (carried >= 90 % of the
weight, wherever the slice hangs on the tines)."""
PRESETS = ("firm", "ripe")

PUBLISHED: dict[str, dict[str, tuple[int, int]]] = {
    "banana slice": {"VS": (6, 30), "TV": (3, 30), "TA": (17, 30)},
    "kiwi slice": {"VS": (15, 30), "TV": (17, 30), "TA": (12, 30)},
}
"""Feng et al. 2019, successes / trials of the foods closest to a tomato slice."""


@functools.cache
def strategy_plan(name: str, xy: tuple[float, float] = STRATEGY_XY):
    """The UR5 plan of a strategy at ``xy`` (the grid's default rotations), built once per
    process."""
    from rotclone_sim.motion.trajectory import TaskTrajectory
    from rotclone_sim.planning import Planner, PlannerConfig

    t, T = get_strategy(name).trajectory()
    plan = Planner(TaskTrajectory(t, T), PlannerConfig()).plan(xy)
    if plan.best is None:
        raise ConfigError(f"strategy {name}: no feasible rotation at {xy}; move STRATEGY_XY")
    return plan


def trial_slice_error(trial: int, sigma_m: float = POSITION_SIGMA_M) -> float:
    """Distance [m] of the slice from the target in trial ``trial``: Rayleigh(sigma), so
    that with ``pickup``'s uniform direction (seed ``trial``) the error is an isotropic
    Gaussian of ``sigma_m`` per axis. The same trial, the same slice, for every strategy."""
    return float(np.random.default_rng([trial, 1]).rayleigh(sigma_m))


def run_trial(args: tuple[str, TomatoPreset, int, float]) -> dict:
    """One trial (a worker task): ``(strategy, slice, trial, hold_s)`` -> a JSON row."""
    from rotclone_sim.physics.pickup import pickup

    name, tomato, trial, hold_s = args
    plan = strategy_plan(name)
    error = trial_slice_error(trial)
    r = pickup(plan, tomato=tomato, seed=trial, slice_error_m=error, hold_s=hold_s)
    return {
        "strategy": name,
        "tomato": tomato.name,
        "trial": trial,
        "hold_s": hold_s,
        "slice_error_m": error,
        "slice_xy": list(r.slice_xy),
        "rotation_rad": plan.best.rotation_rad,
        "outcome": r.outcome,
        "on_fork": r.outcome in ON_FORK,
        "carried_fraction": r.carried_fraction,
        "max_embedded_m": r.max_embedded_m,
        "tears": r.tears,
        "slips": r.slips,
        "wall_s": r.wall_s,
    }


def _key(row: dict) -> tuple[str, str, int]:
    return (row["strategy"], row["tomato"], int(row["trial"]))


TRIAL_FIELDS = ("strategy", "tomato", "trial", "hold_s", "outcome", "on_fork")
"""The fields of a stored trial that the study reads."""


def _trial_row(doc: dict) -> dict:
    """A stored trial; ValueError names a missing field."""
    missing = [k for k in TRIAL_FIELDS if k not in doc]
    if missing:
        raise ValueError(f"field {missing[0]} missing")
    return doc


def _stored(row: dict) -> dict:
    return row


TRIALS_FORMAT = RunFormat("strategies", _trial_row, _key, to_json=_stored, file="trials.jsonl")
"""The study's rows (``runfolder.run_jobs``): a trial a line in ``trials.jsonl``."""


def _run_job(slices: dict[str, TomatoPreset], hold_s: float, job: tuple[str, str, int]) -> dict:
    """The trial of job (strategy, slice name, trial) (a worker task)."""
    name, tomato, trial = job
    return run_trial((name, slices[tomato], trial, hold_s))


def trials_identity(hold_s: float) -> dict:
    """What a folder's trials belong to: the hold and the physics model (``run_jobs``)."""
    from rotclone_sim.physics.pickup import PHYSICS_MODEL_VERSION

    return {"kind": STUDY, "hold_s": hold_s, "physics_model_version": PHYSICS_MODEL_VERSION}


def run_population(
    out: Path,
    trials: int,
    hold_s: float = HOLD_S,
    strategies: tuple[str, ...] = tuple(STRATEGIES),
    presets: tuple[str, ...] = PRESETS,
    workers: int = 1,
    progress: bool = True,
) -> list[dict]:
    """Run (or resume) every (strategy, slice, trial) into the run folder ``out``
    (``runfolder.run_jobs``: a line per finished trial in ``trials.jsonl``, a kill loses
    none); returns every row of the set, in task order (trial by trial, each over the
    strategies and slices: ``presets``, names or slice files)."""
    if isinstance(trials, bool) or not isinstance(trials, int) or trials < 1:
        raise ConfigError(f"trials: {trials!r}; give an integer >= 1")
    slices = {p.name: p for p in (resolve_slice(p) for p in presets)}
    # trial-major: an interrupted set has about as many trials of every strategy
    jobs = [(s, p, i) for i in range(trials) for s in strategies for p in slices]

    def describe(row: dict) -> str:
        return f"{row['strategy']} {row['tomato']} trial {row['trial']}: {row['outcome']}"

    return run_jobs(
        out,
        trials_identity(hold_s),
        jobs,
        functools.partial(_run_job, slices, hold_s),
        fmt=TRIALS_FORMAT,
        workers=workers,
        progress=STUDY if progress else None,
        describe=describe,
        unit="trial",
    ).rows


@dataclass(frozen=True)
class RateCell:
    """Successes over trials with the 95 % Wilson interval."""

    successes: int
    n: int

    @property
    def interval(self) -> tuple[float, float]:
        return wilson_interval(self.successes, self.n)

    @property
    def rate(self) -> float:
        return self.successes / self.n if self.n else float("nan")

    def text(self) -> str:
        lo, hi = self.interval
        return f"{self.successes}/{self.n} = {self.rate:.2f} [{lo:.2f}, {hi:.2f}]"


def rate_table(rows: list[dict]) -> dict[str, dict[str, RateCell]]:
    """Column (``<preset> on fork``: the study's rule, ``<preset> held``) -> strategy ->
    rate, over ``rows``."""
    names = [s for s in STRATEGIES if any(r["strategy"] == s for r in rows)]
    presets = [p for p in PRESETS if any(r["tomato"] == p for r in rows)]
    table: dict[str, dict[str, RateCell]] = {}
    for preset in presets:
        for column, ok in ((f"{preset} on fork", lambda r: r["on_fork"]), (f"{preset} held", None)):
            table[column] = {}
            for name in names:
                group = [r for r in rows if r["strategy"] == name and r["tomato"] == preset]
                k = sum(bool(ok(r)) if ok else r["outcome"] == "held" for r in group)
                table[column][name] = RateCell(k, len(group))
    return table


def ranking(rates: dict[str, float]) -> str:
    """``'TA > VS > TV'``: highest rate first, ``=`` for ties; ``'-'`` when no strategy
    is ranked (a run of PTL alone)."""
    if not rates:
        return "-"
    order = sorted(rates, key=lambda s: -rates[s])
    text = order[0]
    for a, b in zip(order, order[1:], strict=False):
        text += (" = " if math.isclose(rates[a], rates[b]) else " > ") + b
    return text


def comparison_markdown(rows: list[dict]) -> str:
    """The table: simulated rates (on the fork; held) beside the published ones of the
    closest foods, and each column's ranking of VS, TV, TA."""
    table = rate_table(rows)
    columns = list(table)
    published = {
        food: {s: RateCell(*counts[s]) for s in ("VS", "TV", "TA")}
        for food, counts in PUBLISHED.items()
    }
    head = ["strategy", *[f"sim {c}" for c in columns], *[f"published {f}" for f in published]]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for name in STRATEGIES:
        if not any(name in table[c] for c in columns):
            continue
        cells = [table[c][name].text() if name in table[c] else "-" for c in columns]
        cells += [published[f][name].text() if name in published[f] else "-" for f in published]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    ranks = [
        ranking({s: table[c][s].rate for s in ("VS", "TV", "TA") if s in table[c]}) for c in columns
    ]
    ranks += [ranking({s: v.rate for s, v in published[f].items()}) for f in published]
    lines.append("| ranking (VS, TV, TA) | " + " | ".join(ranks) + " |")
    return "\n".join(lines) + "\n"


STUDY = "strategies"


@dataclass(frozen=True)
class StrategiesConfig:
    """The trials of the strategies comparison."""

    trials: int = 30
    """trials per strategy and slice"""
    hold_s: float = HOLD_S
    """hold after the motion [s] (the study: 5 s on the fork after lift-off)"""
    strategies: tuple[str, ...] = tuple(STRATEGIES)
    """the strategies (VS, TV, TA, PTL)"""
    presets: tuple[str, ...] = PRESETS
    """the slices: presets (firm, ripe) or .json slice files"""

    def __post_init__(self) -> None:
        t = self.trials
        if isinstance(t, bool) or not isinstance(t, int) or t < 1:
            raise ConfigError(f"trials: {t!r}; give an integer >= 1")
        if not (math.isfinite(self.hold_s) and self.hold_s >= 0):
            raise ConfigError(f"hold_s: {self.hold_s!r}; give a duration >= 0 [s]")
        for name in self.strategies:
            get_strategy(name)
        for p in self.presets:
            resolve_slice(p)


@dataclass(frozen=True)
class StrategiesResult:
    """Every trial's row, the comparison table (Markdown, also the text) and the files."""

    rows: list[dict]
    text: str
    written: tuple[Path, ...]


def run_strategies(
    config: StrategiesConfig, out: Path, workers: int = 1, progress: bool = True
) -> StrategiesResult:
    """Run (or resume) the trials into ``out`` and write the comparison (module
    docstring). Ctrl-C or SIGTERM raises ``StudyInterrupted`` (``record.recorded``) with
    every finished trial kept."""
    out = Path(out)
    with recorded(STUDY, out, config) as record:
        rows = run_population(
            out, config.trials, config.hold_s, config.strategies, config.presets, workers,
            progress,
        )  # fmt: skip
        table = comparison_markdown(rows)
        written = (out / TRIALS_FORMAT.file, write_text(out / "comparison.md", table), record)
    return StrategiesResult(rows, table, written)
