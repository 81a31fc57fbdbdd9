"""One self-contained HTML page of a results folder (``rotclone report``): a sweep,
regression, compare, demo or planners folder (``show.report``)."""

from __future__ import annotations

from pathlib import Path

from rotclone_sim.errors import ConfigError
from rotclone_sim.studies.outputs import write_text


def write_report(folder: Path, out: Path | None = None) -> Path:
    """Write the page of ``folder`` to ``out`` (default ``folder/report.html``)."""
    from rotclone_sim.show.report import build_report

    folder = Path(folder)
    if not folder.is_dir():
        raise ConfigError(f"{folder}: not a folder; give a results folder")
    return write_text(Path(out) if out else folder / "report.html", build_report(folder))
