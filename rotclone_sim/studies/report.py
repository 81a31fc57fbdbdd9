"""One self-contained HTML page of a results folder (``rotclone report``): a sweep,
regression, compare, demo, planners, robustness, strategies or predictions folder
(``show.report``)."""

from __future__ import annotations

from pathlib import Path

from rotclone_sim.errors import ConfigError
from rotclone_sim.studies.outputs import check_file, write_text


def write_report(folder: Path, out: Path | None = None, anonymous: bool = False) -> Path:
    """Write the page of ``folder`` to ``out`` (default ``folder/report.html``; checked
    before the page is built); ``anonymous`` leaves out host, CPU and git sha."""
    from rotclone_sim.show.report import build_report

    folder = Path(folder)
    if not folder.is_dir():
        raise ConfigError(f"{folder}: not a folder; give a results folder")
    target = check_file(Path(out) if out else folder / "report.html", "--out", (".html",))
    return write_text(target, build_report(folder, anonymous))
