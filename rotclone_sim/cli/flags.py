"""A study's config as command-line flags: one flag per field (nested configs flattened),
its default the field's, its help the field's docstring, its type from the annotation.

``add_config_flags`` adds them; ``config_from_args`` builds the config back, starting from a
base config (the class's defaults, or a recorded ``study.json``) so that fields without a
flag (tuples of configs, e.g. the planners benchmark's planner lists) keep the base's value.
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import functools
import inspect
import math
import textwrap
import types
import typing
from collections.abc import Iterator, Mapping
from typing import Any

FLAG_NAMES: dict[str, tuple[str, ...]] = {
    "eps_m": ("--eps",),
    "delta_deg": ("--delta",),
    "slice_error_m": ("--slice-error",),
    "hold_s": ("--hold",),
    "tomato": ("--tomato", "--slice"),
    "presets": ("--presets", "--slice"),
}
"""Fields whose flags are not ``--<field-name>`` (the CLI's names since before configs)."""


class OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line, ``rotclone CMD: error: ...``, exit 2."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())}\n")


def _number(cast: type):
    """An argparse type: ``cast`` of the text, finite."""
    kind = "an integer" if cast is int else "a number"

    def parse(text: str):
        try:
            value = cast(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not {kind}; give {kind}") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{text!r} is not finite; give {kind}")
        return value

    parse.__name__ = cast.__name__  # argparse names the type in its messages
    return parse


FLOAT = _number(float)
INT = _number(int)


def positive_int(text: str) -> int:
    """An argparse type: an integer >= 1."""
    value = INT(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is below 1; give an integer >= 1")
    return value


def path_text(text: str) -> str:
    """An argparse type for a path: any non-empty text."""
    if not text.strip():
        raise argparse.ArgumentTypeError("empty path; give a file or folder name")
    return text


@functools.cache
def field_docs(cls: type) -> dict[str, str]:
    """The docstring of every field of a dataclass and its bases (the string literal after
    the field in the class body), one line each; read once per class."""
    docs: dict[str, str] = {}
    for klass in reversed(cls.__mro__):
        if not dataclasses.is_dataclass(klass):
            continue
        body = ast.parse(textwrap.dedent(inspect.getsource(klass))).body[0]
        assert isinstance(body, ast.ClassDef)
        for node, after in zip(body.body, body.body[1:], strict=False):
            if (
                isinstance(node, ast.AnnAssign)
                and isinstance(node.target, ast.Name)
                and isinstance(after, ast.Expr)
                and isinstance(after.value, ast.Constant)
                and isinstance(after.value.value, str)
            ):
                docs[node.target.id] = " ".join(after.value.value.split())
    return docs


@dataclasses.dataclass(frozen=True)
class Flag:
    """One field's flag: its path in the (nested) config and its type."""

    path: tuple[str, ...]
    kind: Any
    default: Any
    doc: str

    @property
    def dest(self) -> str:
        return self.path[-1]


def config_flags(cls: type, base: Any = None) -> Iterator[Flag]:
    """The flags of a config class, nested configs flattened, with the defaults of
    ``base`` (an instance; default: the class's own defaults where it has them)."""
    hints, docs = typing.get_type_hints(cls), field_docs(cls)
    for f in dataclasses.fields(cls):
        kind = hints[f.name]
        value = _default(f) if base is None else getattr(base, f.name)
        if isinstance(kind, type) and dataclasses.is_dataclass(kind):
            for inner in config_flags(kind, None if value is dataclasses.MISSING else value):
                yield dataclasses.replace(inner, path=(f.name, *inner.path))
        elif _flag_type(kind) is not None:
            yield Flag((f.name,), kind, value, docs.get(f.name, f.name))


def _default(f: dataclasses.Field) -> Any:
    if f.default is not dataclasses.MISSING:
        return f.default
    if f.default_factory is not dataclasses.MISSING:
        return f.default_factory()
    return dataclasses.MISSING


def _flag_type(kind: Any) -> Any:
    """The element type of a flag's values (None: the field takes no flag)."""
    origin, args = typing.get_origin(kind), typing.get_args(kind)
    if origin in (types.UnionType, typing.Union):
        (inner,) = [a for a in args if a is not type(None)]
        return _flag_type(inner)
    if origin is tuple:
        return _flag_type(args[0]) if args[0] in (str, int, float) else None
    return kind if kind in (str, int, float, bool) else None


def add_config_flags(
    parser: argparse.ArgumentParser,
    cls: type,
    choices: Mapping[str, Any],
    base: Any = None,
) -> None:
    """Add a flag per field of ``cls`` (``config_flags``); ``choices``: field name -> the
    registry its values come from."""
    dests = [flag.dest for flag in config_flags(cls, base)]
    if len(set(dests)) != len(dests):
        raise ValueError(f"{cls.__name__}: flattened fields repeat a name: {dests}")
    for flag in config_flags(cls, base):
        names = FLAG_NAMES.get(flag.dest, ("--" + flag.dest.replace("_", "-"),))
        kwargs: dict[str, Any] = {"dest": flag.dest, "help": flag.doc}
        element = _flag_type(flag.kind)
        if element is bool:
            if flag.default is True:
                names = ("--no-" + flag.dest.replace("_", "-"),)
                kwargs.update(action="store_false", help=f"{flag.doc} (on unless this flag)")
            else:
                kwargs.update(action="store_true")
            kwargs["default"] = bool(flag.default)
        else:
            kwargs["type"] = {float: FLOAT, int: INT, str: path_text}[element]
            if typing.get_origin(flag.kind) is tuple:
                kwargs["nargs"] = "+"
            if flag.dest in choices:
                kwargs["choices"] = sorted(choices[flag.dest])
            if flag.default is dataclasses.MISSING:
                kwargs["required"] = True
            else:
                kwargs["default"] = flag.default
                kwargs["help"] += f" (default: {_shown(flag.default)})"
        parser.add_argument(*names, **kwargs)


def _shown(value: Any) -> str:
    if isinstance(value, tuple):
        return " ".join(map(str, value))
    return "none" if value is None else str(value)


def config_from_args(cls: type, args: argparse.Namespace, base: Any = None) -> Any:
    """The config of ``cls`` from parsed flags; fields without a flag from ``base``
    (default: the class's defaults). Its own checks run (ConfigError for a bad value)."""
    values: dict[str, Any] = {}
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):
        kind = hints[f.name]
        inner_base = None if base is None else getattr(base, f.name)
        if isinstance(kind, type) and dataclasses.is_dataclass(kind):
            values[f.name] = config_from_args(kind, args, inner_base)
        elif _flag_type(kind) is not None:
            value = getattr(args, f.name)
            values[f.name] = tuple(value) if isinstance(value, list) else value
        elif base is not None:
            values[f.name] = inner_base
    return cls(**values)
