"""The pieces of the report page (``show.report``), which trusts nothing in the folder:
``Folder`` reads only regular files in it (never through a symbolic link, never a FIFO or
device, each at most ``MAX_FILE_BYTES``) and notes what it left unread and why; ``esc`` is
the one way a value enters the page; ``Record`` reads a JSON record field by field, a
malformed one being one ``ConfigError`` naming the file and the field.
"""

from __future__ import annotations

import base64
import html
import json
import math
import os
import stat
from pathlib import Path
from typing import Any

from rotclone_sim.errors import ConfigError

MAX_FILE_BYTES = 64 << 20
"""The largest file the page reads [bytes]."""
ANONYMOUS = ("host", "cpu", "cpu_count", "git_sha")
"""Environment fields an anonymous page leaves out."""
PNG = b"\x89PNG\r\n\x1a\n"
_MISSING = object()
FIX = "regenerate the folder with its rotclone command"


def esc(value: Any) -> str:
    """The one way a value enters the page: finite floats to 4 significant digits, None
    as '–', everything as HTML-escaped text (quotes too)."""
    if isinstance(value, float) and math.isfinite(value):
        return html.escape(f"{value:.4g}")
    if value is None:
        return "–"
    return html.escape(str(value), quote=True)


class Folder:
    """A results folder as the page reads it: only regular files directly in it or in a
    real subfolder (``part``), opened without following links; ``skipped`` records each
    entry left unread and why."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        self.skipped: dict[str, str] = {}

    def _kind(self, name: str) -> str:
        """'file', 'missing' or why ``name`` is not read ('a symbolic link', ...)."""
        if "/" in name and not self.is_part(name.rsplit("/", 1)[0]):
            return "inside a link, not a folder" if self._exists(name) else "missing"
        try:
            mode = os.lstat(self.path / name).st_mode
        except FileNotFoundError:
            return "missing"
        except OSError as exc:
            return f"unreadable ({exc.strerror})"
        if stat.S_ISREG(mode):
            return "file"
        return {
            stat.S_IFLNK: "a symbolic link",
            stat.S_IFDIR: "a folder",
            stat.S_IFIFO: "a FIFO",
            stat.S_IFSOCK: "a socket",
        }.get(stat.S_IFMT(mode), "a device")

    def _exists(self, name: str) -> bool:
        return os.path.lexists(self.path / name)

    def is_part(self, name: str) -> bool:
        """Whether ``name`` is a real subfolder (not a link)."""
        try:
            return stat.S_ISDIR(os.lstat(self.path / name).st_mode)
        except OSError:
            return False

    def has(self, name: str) -> bool:
        """Whether ``name`` is a regular file the page may read (a link, FIFO, socket or
        device there is noted in ``skipped``)."""
        kind = self._kind(name)
        if kind not in ("file", "missing", "a folder"):
            self.skipped[name] = kind
        return kind == "file"

    def read_bytes(self, name: str) -> bytes:
        """The bytes of the regular file ``name``; ConfigError naming it otherwise."""
        kind = self._kind(name)
        if kind != "file":
            raise ConfigError(f"{self.path / name}: {kind}; the report reads only regular files")
        fd = os.open(self.path / name, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC)
        with os.fdopen(fd, "rb") as f:
            if not stat.S_ISREG(os.fstat(f.fileno()).st_mode):  # swapped since the check
                raise ConfigError(f"{self.path / name}: not a regular file; not read")
            data = f.read(MAX_FILE_BYTES + 1)
        if len(data) > MAX_FILE_BYTES:
            raise ConfigError(
                f"{self.path / name}: more than {MAX_FILE_BYTES} bytes; the report reads no "
                "larger file"
            )
        return data

    def text(self, name: str) -> str:
        """The UTF-8 text of ``name``; ConfigError naming the file and the offset."""
        data = self.read_bytes(name)
        try:
            return data.decode()
        except UnicodeDecodeError as exc:
            raise ConfigError(
                f"{self.path / name}: not UTF-8 text (byte {data[exc.start]:#04x} at offset "
                f"{exc.start}); {FIX}"
            ) from None

    def record(self, name: str) -> Record:
        """The JSON object of ``name`` (``jsonio.parse_json``: capped depth and numbers)."""
        from rotclone_sim.jsonio import parse_json

        label = str(self.path / name)
        doc = parse_json(self.text(name), label, FIX)
        return Record(label, doc, "").check(dict, "an object")

    def listing(self) -> list[str]:
        """The names of the folder's entries, sorted (each checked by ``has`` when read)."""
        return sorted(os.listdir(self.path))


class Record:
    """A JSON value of one file and where it sits (``label``: the file, ``where``: the
    field's path), read field by field: a field of the wrong kind is one ConfigError
    naming the file and the field."""

    def __init__(self, label: str, value: Any, where: str) -> None:
        self.label, self.value, self.where = label, value, where

    def check(self, kind: type | tuple[type, ...], name: str) -> Record:
        """This record, when its value is of ``kind`` (a bool is never a number)."""
        value = self.value
        number = kind in ((int, float), int)
        if not isinstance(value, kind) or (number and isinstance(value, bool)):
            field = f"field {self.where}" if self.where else "the file"
            found = json.dumps(value)[:60] if _jsonable(value) else type(value).__name__
            raise ConfigError(f"{self.label}: {field}: {found} is not {name}; {FIX}")
        return self

    def field(self, key: str | int, default: Any = _MISSING) -> Record:
        """The record of field ``key`` (a name, or an index of a list)."""
        where = (
            f"{self.where}[{key}]"
            if isinstance(key, int)
            else (f"{self.where}.{key}" if self.where else key)
        )
        container = self.value
        present = (
            key in container
            if isinstance(container, dict)
            else isinstance(container, list) and isinstance(key, int) and 0 <= key < len(container)
        )
        if not present:
            if default is _MISSING:
                raise ConfigError(f"{self.label}: field {where}: missing; {FIX}")
            return Record(self.label, default, where)
        return Record(self.label, container[key], where)

    def get(self, key: str | int, kind: Any = None, default: Any = _MISSING) -> Any:
        """The value of field ``key``: of ``kind`` ('number', 'int', 'str', 'bool',
        'list', 'object'; None: any), or ``default`` (unchecked) when absent."""
        inner = self.field(key, default)
        if kind is None or (inner.value is default and default is not _MISSING):
            return inner.value
        if kind == "number" and inner.value is None:
            return None
        return inner.check(*KINDS[kind]).value

    def items(self, key: str) -> list[Record]:
        """The records of field ``key``, a list (empty when absent)."""
        inner = self.field(key, []).check(list, "a list")
        return [inner.field(i) for i in range(len(inner.value))]

    def obj(self, key: str) -> Record:
        """The record of field ``key``, an object (empty when absent)."""
        return self.field(key, {}).check(dict, "an object")


KINDS: dict[str, tuple[Any, str]] = {
    "number": ((int, float), "a number"),
    "int": (int, "an integer"),
    "str": (str, "a string"),
    "bool": (bool, "true or false"),
    "list": (list, "a list"),
    "object": (dict, "an object"),
}


def _jsonable(value: Any) -> bool:
    try:
        json.dumps(value)
    except (TypeError, ValueError):
        return False
    return True


def section(heading: str, body: str) -> str:
    """A section of the page: ``body`` is HTML built from ``esc``-ed values."""
    return f"<section><h2>{esc(heading)}</h2>{body}</section>"


def table(header: list[Any], rows: list[list[Any]]) -> str:
    """A table: every cell ``esc``-ed, numbers right-aligned."""
    head = "".join(f"<th>{esc(h)}</th>" for h in header)

    def cell(v: Any) -> str:
        number = isinstance(v, int | float) and not isinstance(v, bool)
        return f"<td class='num'>{esc(v)}</td>" if number else f"<td>{esc(v)}</td>"

    body = "".join("<tr>" + "".join(cell(v) for v in row) + "</tr>" for row in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


def key_values(doc: dict) -> str:
    """A two-column table of an object's fields."""
    return table(["key", "value"], [[k, v] for k, v in doc.items()])


def preformatted(text: str) -> str:
    return f"<pre>{esc(text)}</pre>"


def figures(folder: Folder) -> str:
    """Every regular ``*.png`` of the folder that is a PNG, inlined."""
    out = []
    for name in folder.listing():
        if not name.lower().endswith(".png") or not folder.has(name):
            continue
        data = folder.read_bytes(name)
        if not data.startswith(PNG):
            folder.skipped[name] = "not a PNG"
            continue
        src = "data:image/png;base64," + base64.b64encode(data).decode("ascii")
        out.append(
            f"<figure><img src='{src}' alt='{esc(name)}'><figcaption>{esc(name)}"
            "</figcaption></figure>"
        )
    body = f"<div class='figures'>{''.join(out)}</div>" if out else "<p>none</p>"
    return section("Figures", body)
