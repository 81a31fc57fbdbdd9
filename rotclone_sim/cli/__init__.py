"""The ``rotclone`` command line: flags from the studies' configs, one call per command."""

from __future__ import annotations

from rotclone_sim.cli.main import build_parser, main

__all__ = ["build_parser", "main"]
