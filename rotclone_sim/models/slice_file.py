"""Slice files: a tomato slice (``TomatoPreset``) as JSON, read and checked against the
ranges the flex model is stable in.

A slice file is one JSON object whose keys are ``TomatoPreset``'s fields (units in its
docstring: SI, e.g. ``mass`` [kg], ``young`` [Pa]); a field with a default in the dataclass
may be left out, ``name`` defaults to the file's stem. The shipped presets are such files
(``assets/slices/firm.json``, ``ripe.json``, written from ``tomato.PRESETS`` by ``make
assets``; ``--tomato firm`` is ``--slice assets/slices/firm.json``).

Checks (``RANGES``; a value outside one raises a ConfigError naming the file, the field
and the range): the flex's numerical ``young`` at most 1e5 Pa and ``young x damping`` at
most 240 Pa s (above them MuJoCo's discrete flex reports an ill-conditioned model at the
2 ms step, ``tomato.PHYSICS_OPTIONS``: the figures of ``TomatoPreset``'s docstring), a
Poisson's ratio of at most 0.4, and physical ranges for the rest. A slice lighter than
``LIGHT_SLICE_KG`` is accepted with a ``SliceWarning``.
"""

from __future__ import annotations

import dataclasses
import json
import math
import warnings
from pathlib import Path

from rotclone_sim.errors import ConfigError
from rotclone_sim.jsonio import read_json
from rotclone_sim.models.tomato import PRESETS, TomatoPreset
from rotclone_sim.writer import write_text

RANGES: dict[str, tuple[float, float, str]] = {
    "young": (1.0, 1e5, "above 1e5 Pa the discrete flex is ill-conditioned at the 2 ms step"),
    "poisson": (0.0, 0.4, "0.45 made a captured flex ill-conditioned"),
    "damping": (0.0, 0.05, "Rayleigh damping [s]"),
    "mass": (0.001, 0.2, "[kg]"),
    "diameter": (0.02, 0.18, "[m]; the slice lies on the 20 cm board"),
    "thickness": (0.003, 0.03, "[m]; the demo's tips end 2.5 mm above the board"),
    "friction": (0.0, 2.0, "on the board and the fork body"),
    "tissue_modulus": (1e3, 1e8, "[Pa], the flesh's published figure"),
    "toughness": (1.0, 1e4, "[N/m]"),
    "steel_friction": (0.0, 1.0, "flesh on steel"),
}
"""(low, high, why) of each checked field, both ends included; a field of ``TomatoPreset``
without an entry is taken as any finite number."""
MAX_YOUNG_DAMPING = 240.0
"""Largest young x damping [Pa s]: 400 warned in a skewer run, 500 on the board (measured)."""
LIGHT_SLICE_KG = 0.016
"""Below this mass [kg] a slice is accepted with a warning: the population's lightest is
16.1 g, and the 12.5 g firm slice of the robustness sweep made the flex warn."""


class SliceWarning(UserWarning):
    """A slice the model accepts but may not run cleanly (e.g. a light one)."""


def slice_from_json(
    doc: object, source: str, name: str, cls: type[TomatoPreset] = TomatoPreset
) -> TomatoPreset:
    """A slice from a decoded JSON object, checked (module docstring).

    Args:
        doc: the decoded JSON.
        source: what to name in messages (the file).
        name: the name when ``doc`` has none.
        cls: the slice class whose fields are the keys (``TomatoPreset``).
    """
    if not isinstance(doc, dict):
        raise ConfigError(f"{source}: a JSON {type(doc).__name__}; give an object of slice fields")
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(doc) - set(fields))
    if unknown:
        raise ConfigError(
            f"{source}: unknown field {unknown[0]!r}; the fields are {sorted(fields)}"
        )
    values = {"name": name, **doc}
    for key, f in fields.items():
        optional = (
            f.default is not dataclasses.MISSING or f.default_factory is not dataclasses.MISSING
        )
        if key not in values and not optional:
            raise ConfigError(f"{source}: missing field {key!r}; add it (units: TomatoPreset)")
    for key, value in values.items():
        _check_field(source, key, value)
    preset = cls(**values)
    if preset.young * preset.damping > MAX_YOUNG_DAMPING:
        raise ConfigError(
            f"{source}: fields young x damping: {preset.young * preset.damping:g} Pa s is above "
            f"{MAX_YOUNG_DAMPING:g} Pa s (the flex warns); lower damping or young"
        )
    if preset.mass < LIGHT_SLICE_KG:
        warnings.warn(
            f"{source}: field mass: {preset.mass:g} kg is below {LIGHT_SLICE_KG:g} kg; a light "
            "slice may make MuJoCo's flex warn (its run is then 'unstable')",
            SliceWarning,
            stacklevel=2,
        )
    return preset


def _check_field(source: str, key: str, value: object) -> None:
    if key == "name":
        if not (isinstance(value, str) and value.strip()):
            raise ConfigError(f"{source}: field name: {value!r}; give a non-empty string")
        return
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ConfigError(f"{source}: field {key}: {value!r}; give a finite number")
    if key in RANGES:
        low, high, why = RANGES[key]
        if not low <= value <= high:
            raise ConfigError(
                f"{source}: field {key}: {value!r} is outside [{low:g}, {high:g}] ({why}); "
                "give a value inside"
            )


def load_slice(path: str | Path) -> TomatoPreset:
    """The slice of a slice file (module docstring); ConfigError naming the file, the field
    and the fix for a bad one."""
    path = Path(path)
    doc = read_json(path, str(path), "give a .json slice file: an object of slice fields")
    return slice_from_json(doc, str(path), path.stem)


def resolve_slice(tomato: str | TomatoPreset) -> TomatoPreset:
    """A slice given as itself, as a preset name (``PRESETS``) or as a slice file's path
    (ending in .json)."""
    if isinstance(tomato, TomatoPreset):
        return tomato
    if tomato in PRESETS:
        return PRESETS[tomato]
    if str(tomato).endswith(".json"):
        return load_slice(tomato)
    raise ConfigError(
        f"tomato: {tomato!r} is neither a preset ({', '.join(sorted(PRESETS))}) nor a .json "
        "slice file; give one"
    )


def slice_json(preset: TomatoPreset) -> str:
    """The slice file text of ``preset`` (its fields in order, one a line)."""
    return json.dumps(dataclasses.asdict(preset), indent=1) + "\n"


def write_preset_files(out_dir: Path) -> list[Path]:
    """Write ``<name>.json`` of every preset of ``PRESETS`` into ``out_dir``."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, preset in PRESETS.items():
        path = out_dir / f"{name}.json"
        paths.append(write_text(path, slice_json(preset)))
    return paths
