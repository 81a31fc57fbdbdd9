"""A study's record: ``study.json`` in its folder (the study's name and the config it ran
with), read back into the config to rerun it (``rotclone STUDY --config DIR/study.json``),
and the interruption a study reports.

Configs are frozen dataclasses (fields: numbers, strings, None, booleans, tuples, nested
configs); ``config_to_json`` and ``config_from_json`` convert them from and to JSON by the
fields' types, so a record holds nothing but the config.
"""

from __future__ import annotations

import dataclasses
import types
import typing
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, TypeVar

from rotclone_sim.constants import VERSION
from rotclone_sim.errors import ConfigError
from rotclone_sim.jsonio import read_json
from rotclone_sim.runfolder import JobsInterrupted
from rotclone_sim.runlock import folder_lock
from rotclone_sim.writer import check_output_folder, remove_stale_temps, write_json

STUDY_FILE = "study.json"
"""The record's file name in a study's folder."""

C = TypeVar("C")


class StudyInterrupted(Exception):
    """Ctrl-C stopped a study; what it finished is stored and a rerun resumes it.

    Attributes:
        study: the study's name (its ``rotclone`` command).
        out_dir: its folder (holding ``study.json``).
        detail: what was kept, e.g. 'interrupted: 40 of 81 cells stored in DIR'.
    """

    def __init__(self, study: str, out_dir: Path, detail: str) -> None:
        super().__init__(detail)
        self.study, self.out_dir, self.detail = study, Path(out_dir), detail

    @property
    def resume(self) -> str:
        """The command that resumes it."""
        return f"rotclone {self.study} --config {self.out_dir / STUDY_FILE}"


@contextmanager
def recorded(study: str, out: Path, config: Any) -> Iterator[Path]:
    """A long study's work in its folder ``out``: created (a folder holding a link refused),
    locked, ``study.json`` written first, so that an interruption anywhere (Ctrl-C or
    SIGTERM, in the jobs or while the figures draw) leaves a folder the printed command
    resumes: it raises ``StudyInterrupted``. Yields the path of ``study.json``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    check_output_folder(out)
    with folder_lock(out):
        remove_stale_temps(out)
        record = write_study(out, study, config)
        try:
            yield record
        except KeyboardInterrupt as exc:
            jobs = isinstance(exc, JobsInterrupted)
            detail = str(exc) if jobs else f"interrupted: finished work is kept in {out}"
            raise StudyInterrupted(study, out, detail) from None


def config_to_json(config: Any) -> Any:
    """A config as JSON values (tuples as lists, nested configs as objects)."""
    if dataclasses.is_dataclass(config) and not isinstance(config, type):
        return {f.name: config_to_json(getattr(config, f.name)) for f in dataclasses.fields(config)}
    if isinstance(config, tuple | list):
        return [config_to_json(v) for v in config]
    return config


def config_from_json(cls: type[C], doc: object, source: str) -> C:
    """The config ``cls`` of JSON values (``config_to_json``'s); a field left out takes its
    default, an unknown field or a value of the wrong kind raises ConfigError naming
    ``source`` and the field."""
    return _value(cls, doc, source, cls.__name__)


def _value(kind: Any, doc: object, source: str, where: str) -> Any:
    """``doc`` as a value of type ``kind`` (a dataclass, tuple[X, ...], X | None, or a
    number, string or boolean)."""
    origin, args = typing.get_origin(kind), typing.get_args(kind)
    if isinstance(kind, type) and dataclasses.is_dataclass(kind):
        if not isinstance(doc, dict):
            raise ConfigError(f"{source}: {where}: {doc!r}; give an object of its fields")
        hints = typing.get_type_hints(kind)
        names = {f.name for f in dataclasses.fields(kind) if f.init}
        unknown = sorted(set(doc) - names)
        if unknown:
            raise ConfigError(
                f"{source}: {where}.{unknown[0]}: unknown field; the fields are {sorted(names)}"
            )
        values = {k: _value(hints[k], v, source, f"{where}.{k}") for k, v in doc.items()}
        return kind(**values)
    if origin in (types.UnionType, typing.Union):
        if doc is None and type(None) in args:
            return None
        (inner,) = [a for a in args if a is not type(None)]
        return _value(inner, doc, source, where)
    if origin is tuple:
        if not isinstance(doc, list):
            raise ConfigError(f"{source}: {where}: {doc!r}; give a list")
        return tuple(_value(args[0], v, source, f"{where}[{i}]") for i, v in enumerate(doc))
    if kind is float and isinstance(doc, int) and not isinstance(doc, bool):
        return float(doc)
    if not isinstance(doc, kind) or (kind is int and isinstance(doc, bool)):
        raise ConfigError(f"{source}: {where}: {doc!r}; give a {kind.__name__}")
    return doc


def write_study(out_dir: Path, study: str, config: Any) -> Path:
    """Write ``out_dir/study.json``: the study's name, the package version and its config."""
    doc = {"study": study, "rotclone_sim": VERSION, "config": config_to_json(config)}
    return write_json(Path(out_dir) / STUDY_FILE, doc)


def read_study(path: str | Path, study: str, cls: type[C]) -> C:
    """The config of a study record (``write_study``) of study ``study``."""
    path = Path(path)
    doc = read_json(path, f"--config {path}", "give a study's study.json")
    if not isinstance(doc, dict) or not isinstance(doc.get("config"), dict):
        raise ConfigError(f"--config {path}: no 'config' object; give a study's study.json")
    if doc.get("study") != study:
        raise ConfigError(
            f"--config {path}: field study: {doc.get('study')!r}, not {study!r}; rerun it "
            f"with rotclone {doc.get('study')}"
        )
    return config_from_json(cls, doc["config"], str(path))
