"""A seeded population of tomato slices: each draw is a slice (a ``TomatoPreset`` variant) and
where it really lies relative to the planned target.

Ranges (reference/facts.md; docs/physics.md tabulates them with their sources):

- thickness uniform in 6-12 mm (the facts' slice figures are at 6.4 and 12 mm);
- diameter uniform in 60-75 mm (medium tomatoes; facts.md: about 66 mm);
- mass: the facts give 20-25 g at 6.4 mm and 27-35 g at 12 mm for a medium (66 mm) tomato;
  the band is interpolated linearly in thickness (22.0-27.9 g at 8 mm, around the nominal
  25 g), a uniform draw inside it, times the face area relative to 66 mm (mass grows with
  the area of the slice): 16.1-45.2 g over the whole population;
- flesh modulus (``tissue_modulus``) uniform in the preset's published range
  (``MODULUS_RANGES``: firm 0.4-0.6 MPa, ripe 0.1-0.2 MPa); a slice of another name (a slice
  file of one's own) keeps its own figure;
- fracture toughness uniform in 130-400 N/m (Mu, Xue & Jia 2019's two figures);
- steel friction stays 0.18 (one published figure; the robustness sweep varies it);
- position error: an isotropic Gaussian offset of the slice centre, ``sigma_m`` per axis
  (default 3 mm).

The same seed gives the same draws; a firm and a ripe draw of one seed share their geometry,
toughness and position error, and their moduli sit at the same place in their ranges (the
two presets are compared on paired slices).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from rotclone_sim.errors import ConfigError
from rotclone_sim.models.tomato import TomatoPreset, resolve_preset

MODULUS_RANGES: dict[str, tuple[float, float]] = {
    "firm": (0.4e6, 0.6e6),
    "ripe": (0.1e6, 0.2e6),
}
"""Published flesh modulus range of each preset [Pa] (facts.md, after J. Hort. Sci. 39:284)."""
MASS_BAND_ANCHORS = ((0.0064, 0.020, 0.025), (0.012, 0.027, 0.035))
"""(thickness [m], lightest [kg], heaviest [kg]) of a 66 mm slice (facts.md)."""
REFERENCE_DIAMETER = 0.066
"""Diameter the mass band refers to [m] (facts.md: a medium tomato about 66 mm)."""


@dataclass(frozen=True)
class PopulationConfig:
    """Ranges of the population (uniform draws between the two figures).

    Attributes:
        thickness_m: slice thickness [m].
        diameter_m: slice diameter [m].
        toughness_n_per_m: fracture toughness of the flesh [N/m].
        sigma_m: standard deviation of the slice position error per axis [m].
    """

    thickness_m: tuple[float, float] = (0.006, 0.012)
    diameter_m: tuple[float, float] = (0.060, 0.075)
    toughness_n_per_m: tuple[float, float] = (130.0, 400.0)
    sigma_m: float = 0.003

    def __post_init__(self) -> None:
        for name in ("thickness_m", "diameter_m", "toughness_n_per_m"):
            low, high = getattr(self, name)
            if not (np.isfinite([low, high]).all() and 0 < low <= high):
                raise ConfigError(f"population {name}: {(low, high)!r}; give 0 < low <= high")
        if not (np.isfinite(self.sigma_m) and self.sigma_m >= 0):
            raise ConfigError(f"population sigma_m: {self.sigma_m!r}; give a distance >= 0 [m]")

    def identity(self) -> dict:
        """The settings as JSON (stored in baselines and robustness manifests), with the
        fixed figures they depend on."""
        return {
            **{k: list(v) if isinstance(v, tuple) else v for k, v in vars(self).items()},
            "modulus_ranges_pa": {k: list(v) for k, v in MODULUS_RANGES.items()},
            "mass_band_anchors": [list(a) for a in MASS_BAND_ANCHORS],
            "reference_diameter_m": REFERENCE_DIAMETER,
        }


POPULATION = PopulationConfig()
"""The benchmark's population."""


@dataclass(frozen=True)
class SliceDraw:
    """One slice of the population.

    Attributes:
        preset: the slice (its preset with the drawn figures).
        offset_m: (dx, dy) of the slice centre from the planned target [m].
    """

    preset: TomatoPreset
    offset_m: tuple[float, float]

    def to_json(self) -> dict:
        p = self.preset
        return {
            "preset": p.name,
            "mass_kg": p.mass,
            "diameter_m": p.diameter,
            "thickness_m": p.thickness,
            "toughness_n_per_m": p.toughness,
            "tissue_modulus_pa": p.tissue_modulus,
            "steel_friction": p.steel_friction,
            "offset_m": list(self.offset_m),
        }


def mass_band(thickness_m: float) -> tuple[float, float]:
    """Lightest and heaviest mass [kg] of a 66 mm slice ``thickness_m`` [m] thick: the facts'
    bands interpolated (and extrapolated) linearly in thickness."""
    (t0, lo0, hi0), (t1, lo1, hi1) = MASS_BAND_ANCHORS
    w = (thickness_m - t0) / (t1 - t0)
    return (lo0 + w * (lo1 - lo0), hi0 + w * (hi1 - hi0))


def position_offset(seed: int, sigma_m: float) -> tuple[float, float]:
    """An isotropic Gaussian offset (dx, dy) [m] of standard deviation ``sigma_m`` per axis,
    from ``seed`` alone (the same seed, the same direction and size relative to sigma)."""
    dx, dy = _rng(seed, "position").standard_normal(2) * sigma_m
    return (float(dx), float(dy))


def draw(tomato: str | TomatoPreset, seed: int, config: PopulationConfig = POPULATION) -> SliceDraw:
    """Slice ``seed`` of the population of ``tomato`` (a preset or its name; its modulus range
    is ``MODULUS_RANGES[preset.name]``, a slice of another name keeps its own modulus)."""
    preset = resolve_preset(tomato)
    modulus = MODULUS_RANGES.get(preset.name, (preset.tissue_modulus, preset.tissue_modulus))
    u_thick, u_diam, u_mass, u_tough, u_mod = _rng(seed, "slice").uniform(size=5)
    thickness = _between(config.thickness_m, u_thick)
    diameter = _between(config.diameter_m, u_diam)
    mass = _between(mass_band(thickness), u_mass) * (diameter / REFERENCE_DIAMETER) ** 2
    slice_preset = dataclasses.replace(
        preset,
        mass=mass,
        diameter=diameter,
        thickness=thickness,
        toughness=_between(config.toughness_n_per_m, u_tough),
        tissue_modulus=_between(modulus, u_mod),
    )
    return SliceDraw(slice_preset, position_offset(seed, config.sigma_m))


def _between(bounds: tuple[float, float], u: float) -> float:
    return float(bounds[0] + u * (bounds[1] - bounds[0]))


_STREAMS = {"slice": 0, "position": 1}


def _rng(seed: int, stream: str) -> np.random.Generator:
    """The generator of one stream of draw ``seed`` (independent streams, so a sigma of 0
    leaves the slice draws unchanged)."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ConfigError(f"seed: {seed!r}; give an integer >= 0")
    return np.random.default_rng([int(seed), _STREAMS[stream]])
