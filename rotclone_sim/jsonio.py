"""Reading a JSON input file (a slice file, a study record, a demo's sidecar, a results
folder's records) with caps checked before the work and one-line errors that name the file,
the field and the fix; imports nothing of the package's subpackages.

Caps: ``MAX_JSON_BYTES`` of text (a caller may give its own), ``MAX_DEPTH`` levels of
nesting, numbers of at most ``MAX_NUMBER_CHARS`` characters (a double needs 24).
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from rotclone_sim.errors import ConfigError, RotcloneError

MAX_JSON_BYTES = 64 << 20
"""The largest JSON input read by default [bytes]."""
MAX_DEPTH = 64
"""The deepest nesting of lists and objects read."""
MAX_NUMBER_CHARS = 40
"""The longest number read [characters]."""
_STRING = re.compile(r'"(?:[^"\\]|\\.)*"', re.DOTALL)


class _TooLong(str):
    """A number too long to read: kept as its text until its field is named."""


def _number(cast: type):
    def parse(text: str):
        return _TooLong(text) if len(text) > MAX_NUMBER_CHARS else cast(text)

    return parse


def _depth(text: str) -> int:
    """The deepest nesting of ``[`` and ``{`` in JSON text (strings left out)."""
    import numpy as np

    data = np.frombuffer(_STRING.sub('""', text).encode(), np.uint8)
    step = np.isin(data, (ord("["), ord("{"))).astype(np.int64)
    step -= np.isin(data, (ord("]"), ord("}")))
    return int(np.cumsum(step).max()) if step.size else 0


def _too_long(doc: object, where: str = "") -> tuple[str, str] | None:
    """(field, text) of the first number of ``doc`` too long to read, or None."""
    if isinstance(doc, _TooLong):
        return where or "(top)", doc
    if isinstance(doc, dict):
        items = [(f"{where}.{k}" if where else str(k), v) for k, v in doc.items()]
    elif isinstance(doc, list):
        items = [(f"{where}[{i}]", v) for i, v in enumerate(doc)]
    else:
        return None
    for field, value in items:
        found = _too_long(value, field)
        if found:
            return found
    return None


def parse_json(
    text: str,
    label: str,
    fix: str,
    error: type[RotcloneError] = ConfigError,
    max_bytes: int = MAX_JSON_BYTES,
) -> object:
    """The decoded JSON ``text`` of ``label`` (a file), its caps checked first; ``error``
    '``label``: <what is wrong, naming the field>; ``fix``'."""
    size = len(text.encode())
    if size > max_bytes:
        raise error(f"{label}: {size} bytes, more than the {max_bytes} read; {fix}")
    depth = _depth(text)
    if depth > MAX_DEPTH:
        raise error(f"{label}: nested {depth} levels deep, more than {MAX_DEPTH}; {fix}")
    try:
        doc = json.loads(text, parse_int=_number(int), parse_float=_number(float))
    except json.JSONDecodeError as exc:
        where = f"line {exc.lineno}, column {exc.colno}: {exc.msg}"
        raise error(f"{label}: not JSON ({where}); {fix}") from None
    found = _too_long(doc)
    if found:
        field, number = found
        raise error(
            f"{label}: field {field}: a number of {len(number)} characters, more than "
            f"{MAX_NUMBER_CHARS}; {fix}"
        )
    return doc


def read_text(path: str | Path, label: str, fix: str, max_bytes: int = MAX_JSON_BYTES) -> str:
    """The UTF-8 text of ``path``, at most ``max_bytes`` long (checked before reading);
    ConfigError '``label``: cannot read it (why); ``fix``', '``label``: not UTF-8 text
    (where); ``fix``' or '``label``: N bytes, more than ...'."""
    try:
        size = Path(path).stat().st_size
        if size > max_bytes:
            raise ConfigError(f"{label}: {size} bytes, more than the {max_bytes} read; {fix}")
        data = Path(path).read_bytes()
    except OSError as exc:
        raise ConfigError(f"{label}: cannot read it ({exc.strerror}); {fix}") from None
    try:
        return data.decode()
    except UnicodeDecodeError as exc:
        raise ConfigError(
            f"{label}: not UTF-8 text (byte {data[exc.start]:#04x} at offset {exc.start}); {fix}"
        ) from None


def read_json(path: str | Path, label: str, fix: str) -> object:
    """The decoded JSON of ``path`` (``parse_json``); ConfigError '``label``: cannot read
    it (why); ``fix``', '``label``: not JSON (why); ``fix``' or a cap's."""
    return parse_json(read_text(path, label, fix), label, fix)
