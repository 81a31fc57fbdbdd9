"""The static model's predictions beside the fork rig's measurements
(``rotclone predictions``).

Series, each on the fork rig (``physics.rig``) with the shipped takes:

- **depth**: the tilt take and the vertical take, both presets, pierced 0.25-7.5 mm deep
  (``DEPTHS_MM``): the shallowest depth that holds against ``d_tilt`` and ``d_vert``. The
  vertical series pierces the slice's centre (``VERTICAL_OFFSET``), so that its weight
  hangs along the tines as the law has it; the shipped vertical take, 20 mm off the centre,
  releases at 5.5 mm (tests/test_skewer.py);
- **load**: the tilt take at the demo depth with the slice's mass raised, while it hangs
  at the end of the peel, to 0.5 and 2 times the predicted ``m*``;
- **other constants**: the same depth series around the thresholds with the toughness
  doubled, the mass 1.5 times, and a 12 mm slice (``VARIANTS``), so no depth is fitted;
- **convergence**: the depth series around the thresholds at half the step and on a flex
  with twice the cells across the slice.

A resumable study (``runfolder.run_jobs``): ``rows.jsonl`` (a line per run), ``manifest.json``,
then ``predictions.json`` (the thresholds, predicted and measured), ``predictions.md`` and
``study.json`` (``rotclone predictions --config DIR/study.json`` resumes it).
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from rotclone_sim.models.tomato import SLICE_CELLS, TomatoPreset, get_preset
from rotclone_sim.motion.takes import PEEL_S, START_X
from rotclone_sim.physics.pickup import PHYSICS_MODEL_VERSION
from rotclone_sim.physics.rig import (
    RigRun,
    run_rig,
    take_lift_acceleration,
    take_time,
    with_mass,
)
from rotclone_sim.physics.statics import predict
from rotclone_sim.runfolder import row_from_json, run_jobs

DEPTHS_MM: tuple[float, ...] = (0.1, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 2.25, 2.5, 3.0)
DEPTHS_MM += (4.0, 5.5, 6.0, 6.5, 7.0, 7.5, 8.5, 9.0, 9.5, 10.0, 10.5, 11.0)
"""Pierce depths of the depth series into the resting flesh [mm] (the load series' is 5.5),
those that leave the tips at least 0.5 mm above the flesh's bottom: 0.25 mm apart up to
2.5 mm, so that a tilt threshold up to 1 mm past every predicted range (at most 1.45 mm)
is resolved."""
DEMO_DEPTH_MM = 5.5
"""The load series' pierce depth [mm]: the shipped take's depth below the slice's nominal top
(in the arm's scene, which keeps the planner's slice frame, 5.95 mm into the resting flesh)."""
LOADS = (0.5, 2.0)
"""The load series: the slice's mass over the predicted m*."""
VARIANTS = ("nominal", "toughness x2", "mass x1.5", "slice 12 mm", "step / 2", "cells x2")
"""``step / 2`` halves the physics step (the links as at 2 ms); ``cells x2`` doubles the
flex's cells across the slice and halves the step with them (its nodes are 3.4x lighter:
the links' stability limit m / h^2 stays where it was)."""
"""The slices and numerics of the series (``variant_run``)."""
CONVERGENCE_DEPTHS = {
    "tilt": (0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0),
    "vertical": (5.5, 6.5, 7.0, 7.5),
}
"""Depths of the convergence variants [mm]: both sides of the nominal series' thresholds."""
VERTICAL_OFFSET = (0.020, 0.0)
"""The vertical series' path moved onto the slice's centre [m] (the takes pierce 20 mm off
it, at ``START_X``)."""
THICK_SLICE = (0.012, 0.033)
"""The 12 mm slice: thickness [m] and mass [kg] (facts.md: 27-35 g at 12 mm)."""


@dataclass(frozen=True)
class Case:
    """One run of the study (a job)."""

    variant: str
    preset: str
    take: str
    depth_mm: float
    load: float = 1.0


@dataclass(frozen=True)
class Row:
    """One finished run (a line of ``rows.jsonl``)."""

    variant: str
    preset: str
    take: str
    depth_mm: float
    load: float
    outcome: str
    carried: float
    channel_mm: float
    channel_at_lift_mm: float | None
    net_ratio: float
    contact_down_n: float
    penetration_mm: float
    tears: int
    slips: int
    wall_s: float

    @property
    def case(self) -> Case:
        return Case(self.variant, self.preset, self.take, self.depth_mm, self.load)


def variant_preset(variant: str, preset: TomatoPreset) -> TomatoPreset:
    """The slice of a variant: the preset, or with doubled toughness, 1.5 times the mass,
    or 12 mm thick (and its mass, ``THICK_SLICE``)."""
    if variant == "toughness x2":
        return dataclasses.replace(preset, toughness=2 * preset.toughness)
    if variant == "mass x1.5":
        return with_mass(preset, 1.5 * preset.mass)
    if variant == "slice 12 mm":
        return dataclasses.replace(preset, thickness=THICK_SLICE[0], mass=THICK_SLICE[1])
    return preset


def variant_run(case: Case) -> RigRun:
    """The rig run of a case (the load test stops the take at the end of the peel, the slice
    hanging off the board, raises the mass, then lifts)."""
    preset = variant_preset(case.variant, get_preset(case.preset))
    refined = case.variant == "cells x2"
    timestep = 0.001 if case.variant in ("step / 2", "cells x2") else 0.002
    cells = (2 * SLICE_CELLS[0], 2 * SLICE_CELLS[1], 1) if refined else SLICE_CELLS
    factor, load_at = 1.0, None
    if case.load != 1.0:  # to case.load times m*, at the end of the peel
        factor = case.load * failing_mass(case.preset) / preset.mass
        load_at = take_time("tilt", "tilt") + PEEL_S
    return RigRun(
        preset,
        case.take,
        case.depth_mm / 1e3,
        timestep,
        cells,
        factor,
        load_at,
        stiffness_step=timestep if refined else 0.002,
        offset_m=VERTICAL_OFFSET if case.take == "vertical" else (0.0, 0.0),
    )


def predictions(variant: str, preset: str, take: str):
    """The static model's ``Predictions`` for a series (its slice, the take's lift and
    where it pierces)."""
    slice_ = variant_preset(variant, get_preset(preset))
    return predict(slice_, take_lift_acceleration(take), START_X)


def predicted(variant: str, preset: str, take: str) -> tuple[float, float]:
    """The predicted threshold of a series [mm]: d_tilt's range (``d_hang``, the larger of
    ``d_hang`` and ``d_flap``) or d_vert (twice)."""
    p = predictions(variant, preset, take)
    low, high = p.d_tilt_range_m if take == "tilt" else (p.d_vert_m, p.d_vert_m)
    return 1e3 * low, 1e3 * high


def failing_mass(preset: str) -> float:
    """m* of a preset at the demo depth [kg]."""
    return predictions("nominal", preset, "tilt").failing_mass(DEMO_DEPTH_MM / 1e3)


def cases(quick: bool = False) -> list[Case]:
    """Every run: the depth series (nominal), the load series, each other slice's runs at
    the depths either side of its predicted threshold and one past it, and the convergence
    variants at ``CONVERGENCE_DEPTHS``."""
    out = []
    for preset in ("firm", "ripe"):
        for take in ("tilt", "vertical"):
            depths: Sequence[float] = (
                _inside("nominal", preset) if not quick else (0.25, 1.0, 5.5, 7.0)
            )
            out += [Case("nominal", preset, take, d) for d in depths]
        out += [Case("nominal", preset, "tilt", DEMO_DEPTH_MM, load) for load in LOADS]
        for variant in VARIANTS[1:] if not quick else ():
            for take in ("tilt", "vertical"):
                depths = (
                    CONVERGENCE_DEPTHS[take]
                    if variant in ("step / 2", "cells x2")
                    else (_around(variant, preset, take))
                )
                out += [Case(variant, preset, take, d) for d in depths]
    return out


def _inside(variant: str, preset: str) -> list[float]:
    """The series depths inside a variant's slice, tips at least 0.5 mm above its bottom."""
    thickness = 1e3 * variant_preset(variant, get_preset(preset)).thickness
    return [x for x in DEPTHS_MM if x <= thickness - 0.5]


def _around(variant: str, preset: str, take: str) -> tuple[float, ...]:
    """Series depths of a variant: the deepest below its predicted range, those in it and up
    to 1.5 mm past it, and the first 2 mm or more past it (only depths inside the slice)."""
    low, high = predicted(variant, preset, take)
    inside = _inside(variant, preset)
    below = [x for x in inside if x < low][-1:]
    near = [x for x in inside if low <= x <= high + 1.5]
    far = [x for x in inside if x >= high + 2.0][:1]
    return tuple(below + near + far)


def run_case(case: Case) -> Row:
    """Run one case on the rig."""
    r = run_rig(variant_run(case))
    return Row(
        variant=case.variant,
        preset=case.preset,
        take=case.take,
        depth_mm=case.depth_mm,
        load=case.load,
        outcome=r.outcome,
        carried=r.carried_fraction,
        channel_mm=1e3 * r.max_embedded_m / 4,
        channel_at_lift_mm=None if r.embedded_at_lift_m is None else 1e3 * r.embedded_at_lift_m / 4,
        net_ratio=r.balance.net_ratio,
        contact_down_n=r.balance.contact_down_n,
        penetration_mm=1e3 * r.fork_penetration_m,
        tears=r.tears,
        slips=r.slips,
        wall_s=r.wall_s,
    )


def thresholds(rows: list[Row]) -> list[dict]:
    """Per variant, preset and take: the predicted threshold and the measured one (the
    shallowest depth held, the deepest not held, whether every deeper run held)."""
    out = []
    series = sorted({(r.variant, r.preset, r.take) for r in rows if r.load == 1.0})
    for variant, preset, take in series:
        runs = sorted(
            (
                r
                for r in rows
                if (r.variant, r.preset, r.take) == (variant, preset, take) and r.load == 1.0
            ),
            key=lambda r: r.depth_mm,
        )
        held = [r for r in runs if r.outcome == "held"]
        first = held[0].depth_mm if held else None
        below = [r for r in runs if r.outcome != "held" and (first is None or r.depth_mm < first)]
        not_held = [r.depth_mm for r in below]
        out.append(
            {
                "variant": variant,
                "preset": preset,
                "take": take,
                "predicted_mm": predicted(variant, preset, take),
                "within": within(
                    held[0].depth_mm if held else None, predicted(variant, preset, take)
                ),
                "shallowest_held_mm": first,
                "deepest_not_held_mm": not_held[-1] if not_held else None,
                "channel_held_mm": held[0].channel_mm if held else None,
                "channel_not_held_mm": below[-1].channel_mm if below else None,
                "monotone": first is not None
                and all(r.outcome == "held" for r in runs if r.depth_mm >= first),
                "runs": {str(r.depth_mm): r.outcome for r in runs},
            }
        )
    return out


STUDY = "predictions"


@dataclass(frozen=True)
class PredictionsConfig:
    """Which runs."""

    quick: bool = False
    """the nominal depth and load series only, at four depths (about 20 runs)"""

    def identity(self) -> dict:
        """What a folder's rows belong to (``runfolder.run_jobs``): the cases and the
        physics model (rows of another model are not resumed)."""
        return {
            "kind": STUDY,
            "cases": [dataclasses.asdict(c) for c in cases(self.quick)],
            "physics_model_version": PHYSICS_MODEL_VERSION,
        }


@dataclass(frozen=True)
class PredictionsResult:
    """The rows, the thresholds predicted and measured, the text and the files written."""

    out_dir: Path
    rows: list[Row]
    doc: dict
    text: str
    written: tuple[Path, ...]


def run_predictions(
    config: PredictionsConfig, out_dir: Path, workers: int = 2, progress: bool = True
) -> PredictionsResult:
    """Run (or resume) the study into ``out_dir``; write ``predictions.json`` and
    ``predictions.md``. Ctrl-C raises ``StudyInterrupted`` once the finished runs and
    ``study.json`` are stored."""
    from rotclone_sim.studies.outputs import write_text
    from rotclone_sim.studies.record import recorded

    out_dir = Path(out_dir)
    with recorded(STUDY, out_dir, config) as record:
        run = run_jobs(
            out_dir,
            config.identity(),
            cases(config.quick),
            run_case,
            lambda doc: row_from_json(Row, doc),
            lambda row: row.case,
            workers=workers,
            progress=STUDY if progress else None,
            describe=lambda r: (
                f"{r.variant} {r.preset} {r.take} {r.depth_mm} mm x{r.load}: {r.outcome}"
            ),
        )
        doc = {
            "thresholds": thresholds(run.rows),
            "failing_mass_kg": {p: failing_mass(p) for p in ("firm", "ripe")},
            "loads": [dataclasses.asdict(r) for r in run.rows if r.load != 1.0],
            "held_balance": _balance(run.rows),
        }
        text = markdown(doc)
        written = [
            write_text(out_dir / "predictions.json", json.dumps(doc, indent=1) + "\n"),
            write_text(out_dir / "predictions.md", text),
            record,
        ]
    return PredictionsResult(out_dir, run.rows, doc, text, tuple(written))


def within(held_mm: float | None, predicted_mm: tuple[float, float]) -> bool | None:
    """Whether the shallowest held depth lies within 1 mm of the predicted range (None:
    nothing held)."""
    if held_mm is None:
        return None
    return predicted_mm[0] - 1.0 <= held_mm <= predicted_mm[1] + 1.0


def _balance(rows: list[Row]) -> dict:
    """The worst force balance and penetration over the held runs."""
    held = [r for r in rows if r.outcome == "held"]
    return {
        "held_runs": len(held),
        "worst_net_ratio_error": max((abs(r.net_ratio - 1.0) for r in held), default=None),
        "worst_contact_down_n": max((r.contact_down_n for r in held), default=None),
        "deepest_penetration_mm": max((r.penetration_mm for r in rows), default=None),
    }


def _mm(x: float | None) -> str:
    return "-" if x is None else f"{x:.2f}"


def markdown(doc: dict) -> str:
    """The study's tables as Markdown."""
    lines = [
        "| series | preset | take | predicted [mm] | shallowest held [mm] (channel) "
        "| deepest not held [mm] (channel) | within 1 mm | runs |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for t in doc["thresholds"]:
        low, high = t["predicted_mm"]
        span = f"{low:.2f}" if high == low else f"{low:.2f}-{high:.2f}"
        verdict = {None: "-", True: "yes", False: "no"}[t["within"]]
        runs = ", ".join(f"{d}: {o}" for d, o in t["runs"].items())
        lines.append(
            f"| {t['variant']} | {t['preset']} | {t['take']} | {span} | "
            f"{t['shallowest_held_mm']} ({_mm(t['channel_held_mm'])}) | "
            f"{t['deepest_not_held_mm']} ({_mm(t['channel_not_held_mm'])}) | {verdict} | {runs} |"
        )
    lines += [
        "",
        "| preset | m* [g] | load | mass [g] | outcome | carried |",
        "|---|---|---|---|---|---|",
    ]
    for r in doc["loads"]:
        m = doc["failing_mass_kg"][r["preset"]]
        mass = 1e3 * r["load"] * m
        lines.append(
            f"| {r['preset']} | {1e3 * m:.0f} | {r['load']} m* | {mass:.0f} | {r['outcome']} "
            f"| {r['carried']:.2f} |"
        )
    b = doc["held_balance"]
    lines += [
        "",
        f"Held runs: {b['held_runs']}; worst |net / m(g + a_z) - 1|: {b['worst_net_ratio_error']}; "
        f"worst downward push of the fork body: {b['worst_contact_down_n']} N; deepest fork body "
        f"penetration over all runs: {b['deepest_penetration_mm']} mm.",
    ]
    return "\n".join(lines) + "\n"
