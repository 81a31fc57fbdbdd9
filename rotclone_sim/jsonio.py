"""Reading a JSON input file (a slice file, a study record) with one-line errors that name
the file and the fix; imports nothing of the package's subpackages."""

from __future__ import annotations

import json
from pathlib import Path

from rotclone_sim.errors import ConfigError


def read_json(path: str | Path, label: str, fix: str) -> object:
    """The decoded JSON of ``path``; ConfigError '``label``: cannot read it (why); ``fix``'
    or '``label``: not JSON (why); ``fix``'."""
    try:
        return json.loads(Path(path).read_text())
    except OSError as exc:
        raise ConfigError(f"{label}: cannot read it ({exc.strerror}); {fix}") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{label}: not JSON ({exc}); {fix}") from None
