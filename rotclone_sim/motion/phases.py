"""Phases of a demonstration: named spans of its time axis, each optionally narrowing the tube.

A demo file's sidecar may hold the optional field ``phases``, a list of objects in time
order::

    "phases": [
      {"name": "approach", "until_s": 1.7},
      {"name": "pierce", "until_s": 2.7, "max_eps_m": 0.002, "max_delta_deg": 0.0},
      {"name": "tilt", "until_s": 4.7, "max_eps_m": 0.002, "max_delta_deg": 0.0},
      {"name": "lift", "until_s": 6.7, "max_delta_deg": 0.0}
    ]

Keys of a phase: ``name`` (a non-empty label), ``until_s`` (when the phase ends [s], on
the clock of the CSV's ``t``) and, optionally, ``max_eps_m`` (cap of the tube's position
radius in this phase [m]) and ``max_delta_deg`` (cap of its fork-axis tilt [deg]), each a
number >= 0; a cap left out leaves the planner's radius as it is. Phase k spans
(until_s[k-1], until_s[k]], the first one from the first sample. The phases cover the
recording, each a part of it: t[0] < until_s[0] < ... < until_s[-2] < t[-1] <= until_s[-1].

Resampling to planning waypoints (``Phases.caps_at``): the offsets of the tube planner are
interpolated linearly in time between waypoints, so a waypoint takes the tightest caps of
every phase that the path between it and its neighbours passes through; the interpolated
offsets then stay inside each phase's caps on the whole executed path.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotclone_sim.errors import DemoError

PHASES_KEY = "phases"
"""The optional sidecar key holding the phases (``Phases.from_json``)."""
PHASE_KEYS = ("name", "until_s", "max_eps_m", "max_delta_deg")
"""Keys a phase object may hold (``name`` and ``until_s`` required)."""
_EXAMPLE = (
    '[{"name": "approach", "until_s": 1.7}, {"name": "pierce", "until_s": 2.7, "max_eps_m": 0.002}]'
)


@dataclass(frozen=True, eq=False)
class Phases:
    """Named, consecutive spans of a recording's time axis with optional tube caps.

    Attributes:
        names: (P,) phase labels.
        until_s: (P,) strictly increasing end times [s]; phase k spans
            (until_s[k-1], until_s[k]], the first from the first sample.
        max_eps_m: (P,) cap of the tube's position radius [m], inf where uncapped.
        max_delta_deg: (P,) cap of the tube's fork-axis tilt [deg], inf where uncapped.
    """

    names: tuple[str, ...]
    until_s: np.ndarray
    max_eps_m: np.ndarray
    max_delta_deg: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "names", tuple(self.names))
        for name in ("until_s", "max_eps_m", "max_delta_deg"):
            value = np.array(getattr(self, name), dtype=float)
            value.flags.writeable = False
            object.__setattr__(self, name, value)
        P = len(self.names)
        if P == 0 or any(
            getattr(self, n).shape != (P,) for n in ("until_s", "max_eps_m", "max_delta_deg")
        ):
            raise DemoError(
                f"Phases: names ({P}), until_s {self.until_s.shape}, max_eps_m "
                f"{self.max_eps_m.shape} and max_delta_deg {self.max_delta_deg.shape} must "
                "all be (P,) with P >= 1"
            )
        _validate(self.names, self.until_s, self.max_eps_m, self.max_delta_deg, "Phases")

    def __len__(self) -> int:
        return len(self.names)

    @classmethod
    def from_json(cls, value, file: Path | str) -> Phases:
        """The sidecar field ``phases`` of ``file``, validated (module docstring).

        Raises:
            DemoError: one per problem, naming the file, the field ('phases[k].key') and
                the fix.
        """
        if not isinstance(value, list) or not value:
            raise DemoError(
                f"{file}: field 'phases': got {value!r}; give a non-empty list of phase "
                f"objects in time order, e.g. {_EXAMPLE}"
            )
        names, until, eps, delta = [], [], [], []
        for k, item in enumerate(value):
            where = f"{file}: field 'phases[{k}]'"
            if not isinstance(item, dict):
                raise DemoError(
                    f"{where}: got {item!r}; give an object with the keys 'name' and "
                    "'until_s' (optional: 'max_eps_m', 'max_delta_deg')"
                )
            unknown = [key for key in item if key not in PHASE_KEYS]
            if unknown:
                raise DemoError(
                    f"{where}: unknown key {unknown[0]!r}; use only {', '.join(PHASE_KEYS)}"
                )
            for key in ("name", "until_s"):
                if key not in item:
                    raise DemoError(f"{where}: key '{key}' missing; add it")
            names.append(item["name"])
            until.append(_number(file, k, "until_s", item["until_s"], "a time [s]"))
            caps = [
                _number(file, k, key, item[key], "a number >= 0 (leave the key out for no cap)")
                if key in item
                else math.inf
                for key in ("max_eps_m", "max_delta_deg")
            ]
            eps.append(caps[0])
            delta.append(caps[1])
        _validate(names, np.array(until), np.array(eps), np.array(delta), file)
        return cls(tuple(names), np.array(until), np.array(eps), np.array(delta))

    def to_json(self) -> list[dict]:
        """The sidecar field ``phases`` (caps left out where uncapped)."""
        out = []
        for k, name in enumerate(self.names):
            item: dict = {"name": name, "until_s": float(self.until_s[k])}
            if math.isfinite(self.max_eps_m[k]):
                item["max_eps_m"] = float(self.max_eps_m[k])
            if math.isfinite(self.max_delta_deg[k]):
                item["max_delta_deg"] = float(self.max_delta_deg[k])
            out.append(item)
        return out

    def sidecar_entry(self) -> str:
        """The sidecar's ``"phases": [...]`` entry, one phase a line, indented 2 spaces."""
        rows = ",\n".join(f"    {json.dumps(item)}" for item in self.to_json())
        return f"  {json.dumps(PHASES_KEY)}: [\n{rows}\n  ]"

    def check_covers(self, t: np.ndarray, file: Path | str) -> None:
        """DemoError naming ``file`` unless the phases cover the recording times ``t`` (T,)
        [s], each a part of it: t[0] < until_s[0] < ... < until_s[-2] < t[-1] <= until_s[-1].
        """
        t0, t1 = float(t[0]), float(t[-1])
        u = self.until_s.tolist()
        if u[0] <= t0:
            raise DemoError(
                f"{file}: field 'phases[0].until_s': {u[0]!r} s is not after the recording's "
                f"first sample at {t0!r} s; give end times on the clock of the CSV's 't'"
            )
        if u[-1] < t1:
            raise DemoError(
                f"{file}: field 'phases[{len(u) - 1}].until_s': the phases end at {u[-1]!r} s, "
                f"before the recording's last sample at {t1!r} s; extend the last phase to "
                f"at least {t1!r} s"
            )
        if len(u) > 1 and u[-2] >= t1:
            k = next(i for i, end in enumerate(u) if end >= t1) + 1
            raise DemoError(
                f"{file}: field 'phases[{k}]': it starts at {u[k - 1]!r} s, at or after the "
                f"recording's last sample at {t1!r} s; drop it or end an earlier phase sooner"
            )

    def index(self, t: np.ndarray) -> np.ndarray:
        """(T,) the phase of each time of ``t`` (T,) [s] (times past the last phase: the last)."""
        k = np.searchsorted(self.until_s, np.asarray(t, dtype=float), side="left")
        return np.minimum(k, len(self) - 1)

    def caps_at(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Caps at waypoint times ``t`` (W,) [s], strictly increasing: per waypoint the
        tightest caps of every phase that the path between it and its neighbours passes
        through (module docstring); position [m] and tilt [deg], each (W,), inf uncapped."""
        t = np.asarray(t, dtype=float)
        if len(t) < 2:
            k = self.index(t)
            return self.max_eps_m[k].copy(), self.max_delta_deg[k].copy()
        # segment [t_j, t_j+1] meets phase k iff until_s[k-1] < t_j+1 and until_s[k] > t_j
        first = np.minimum(np.searchsorted(self.until_s, t[:-1], side="right"), len(self) - 1)
        last = np.minimum(np.searchsorted(self.until_s, t[1:], side="left"), len(self) - 1)
        seg = np.array(
            [
                (self.max_eps_m[a : b + 1].min(), self.max_delta_deg[a : b + 1].min())
                for a, b in zip(first, last, strict=True)
            ]
        )  # (W - 1, 2)
        caps = np.minimum(np.vstack([seg[:1], seg]), np.vstack([seg, seg[-1:]]))
        return caps[:, 0], caps[:, 1]


def _validate(
    names, until_s: np.ndarray, max_eps_m: np.ndarray, max_delta_deg: np.ndarray, file
) -> None:
    """DemoError naming ``file`` unless the names are non-empty strings, the end times
    finite and strictly increasing and the caps >= 0 (NaN refused)."""
    until_s = np.asarray(until_s, dtype=float).tolist()
    caps = {"max_eps_m": max_eps_m, "max_delta_deg": max_delta_deg}
    for k, name in enumerate(names):
        if not isinstance(name, str) or not name.strip():
            raise DemoError(
                f"{file}: field 'phases[{k}].name': got {name!r}; give a non-empty string"
            )
        if not math.isfinite(until_s[k]):
            raise DemoError(
                f"{file}: field 'phases[{k}].until_s': got {until_s[k]!r}; give a finite time [s]"
            )
        for key, values in caps.items():
            cap = float(values[k])
            if not cap >= 0:  # NaN too
                raise DemoError(
                    f"{file}: field 'phases[{k}].{key}': got {cap!r}; give a number >= 0 "
                    "(leave the key out for no cap)"
                )
        if k and until_s[k] <= until_s[k - 1]:
            raise DemoError(
                f"{file}: field 'phases[{k}].until_s': {until_s[k]!r} s is not after "
                f"phases[{k - 1}]'s {until_s[k - 1]!r} s; list the phases in time order with "
                "strictly increasing end times"
            )


def _number(file: Path | str, k: int, key: str, value, what: str) -> float:
    """``value`` as a finite float, or a DemoError naming 'phases[k].key'."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise DemoError(f"{file}: field 'phases[{k}].{key}': got {value!r}; give {what}")
    return float(value)
