"""Slice files: the shipped presets are such files, every bad field is one line naming the
file, the field and the range, and new preset fields with defaults are taken in stride."""

from __future__ import annotations

import dataclasses
import json
import warnings

import pytest

from rotclone_sim.constants import SLICES_DIR
from rotclone_sim.errors import ConfigError
from rotclone_sim.models.slice_file import (
    MAX_YOUNG_DAMPING,
    RANGES,
    SliceWarning,
    load_slice,
    resolve_slice,
    slice_from_json,
    slice_json,
)
from rotclone_sim.models.tomato import PHYSICS_OPTIONS, PRESETS, TomatoPreset


def test_shipped_slice_files_are_the_presets():
    """``assets/slices/<name>.json`` is what ``make assets`` writes from ``PRESETS`` now."""
    assert sorted(p.stem for p in SLICES_DIR.glob("*.json")) == sorted(PRESETS)
    for name, preset in PRESETS.items():
        path = SLICES_DIR / f"{name}.json"
        assert path.read_text() == slice_json(preset)
        assert load_slice(path) == preset == resolve_slice(name) == resolve_slice(str(path))


def test_ranges_name_fields_of_the_preset_and_hold_the_presets():
    fields = {f.name for f in dataclasses.fields(TomatoPreset)}
    assert set(RANGES) <= fields
    for preset in PRESETS.values():
        for name, (low, high, _) in RANGES.items():
            assert low <= getattr(preset, name) <= high, (preset.name, name)
        assert preset.young * preset.damping <= MAX_YOUNG_DAMPING


def test_the_stability_bounds_are_those_measured_at_2_ms():
    """The young and young x damping bounds were measured at the 2 ms step: a change of the
    step must come with new bounds."""
    assert PHYSICS_OPTIONS["timestep"] == 0.002
    assert RANGES["young"][1] == 1e5 and MAX_YOUNG_DAMPING == 240.0


def _firm(**changes) -> dict:
    doc = dataclasses.asdict(PRESETS["firm"])
    doc.update(changes)
    return {k: v for k, v in doc.items() if v is not None}


@pytest.mark.parametrize(
    ("doc", "needles"),
    [
        (_firm(young=2e5), ["field young", "200000.0", "[1, 100000]", "2 ms"]),
        (_firm(damping=0.004), ["young x damping", "320 Pa s", "240"]),
        (_firm(poisson=0.45), ["field poisson", "0.45"]),
        (_firm(thickness=-0.008), ["field thickness", "-0.008"]),
        (_firm(mass="heavy"), ["field mass", "'heavy'", "finite number"]),
        (_firm(mass=float("nan")), ["field mass", "finite number"]),
        (_firm(mass=True), ["field mass", "finite number"]),
        (_firm(name=""), ["field name", "non-empty"]),
        (_firm(wetness=0.5), ["unknown field 'wetness'", "young"]),
        (_firm(toughness=None), ["missing field 'toughness'"]),
        ([1, 2], ["a JSON list", "object"]),
    ],
)
def test_bad_slice_is_one_line_naming_file_and_field(tmp_path, doc, needles):
    path = tmp_path / "mine.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(ConfigError) as info:
        load_slice(path)
    message = str(info.value)
    assert message.startswith(str(path)) and len(message.splitlines()) == 1
    for needle in needles:
        assert needle in message, (needle, message)


def test_not_json_and_missing_file(tmp_path):
    path = tmp_path / "cut.json"
    path.write_text('{"young": 8e4,')
    with pytest.raises(ConfigError, match="cut.json: not JSON"):
        load_slice(path)
    with pytest.raises(ConfigError, match="none.json: cannot read it"):
        load_slice(tmp_path / "none.json")
    with pytest.raises(ConfigError, match="neither a preset"):
        resolve_slice("crisp")


def test_a_slice_file_of_its_own_takes_its_name_and_figures(tmp_path):
    path = tmp_path / "heirloom.json"
    doc = _firm(diameter=0.08, thickness=0.01, mass=0.04)
    del doc["name"]
    path.write_text(json.dumps(doc))
    mine = load_slice(path)
    assert mine.name == "heirloom" and (mine.diameter, mine.thickness, mine.mass) == (
        0.08,
        0.01,
        0.04,
    )


def test_a_light_slice_is_accepted_with_a_warning(tmp_path):
    path = tmp_path / "light.json"
    path.write_text(json.dumps(_firm(mass=0.0125)))
    with pytest.warns(SliceWarning, match="field mass: 0.0125 kg"):
        assert load_slice(path).mass == 0.0125
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        load_slice(SLICES_DIR / "firm.json")  # the presets do not warn


def test_a_field_the_preset_gains_with_a_default_may_be_left_out():
    """The keys are the dataclass's fields: a new field with a default is optional, and
    accepted when given (no range: any finite number)."""

    @dataclasses.dataclass(frozen=True)
    class Future(TomatoPreset):
        wetness: float = 0.5

    doc = _firm()
    assert slice_from_json(doc, "f.json", "f", Future).wetness == 0.5
    assert slice_from_json({**doc, "wetness": 0.7}, "f.json", "f", Future).wetness == 0.7
    with pytest.raises(ConfigError, match="field wetness"):
        slice_from_json({**doc, "wetness": "wet"}, "f.json", "f", Future)
