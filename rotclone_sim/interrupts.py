"""Ctrl-C and SIGTERM as one way of stopping, held off inside critical sections; imports
nothing of the package's subpackages.

``Interrupts`` (the CLI holds it around every command) turns SIGINT and SIGTERM into a
``KeyboardInterrupt`` where the program is, so a long run stops its workers and keeps its
rows the same way for both; a second signal while it stops is ignored. Inside a
``critical()`` block (a batch of rows being written and counted) the signal waits for the
block's end, so what is on disk and what the run reports never differ.
"""

from __future__ import annotations

import signal
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

_state = {"depth": 0, "pending": False}
"""How deep in ``critical`` blocks the program is, and whether a signal waits."""


@contextmanager
def critical() -> Iterator[None]:
    """A block that a signal under ``Interrupts`` does not cut: the KeyboardInterrupt is
    raised when the outermost block ends."""
    _state["depth"] += 1
    try:
        yield
    finally:
        _state["depth"] -= 1
    if _state["depth"] == 0 and _state["pending"]:
        _state["pending"] = False
        raise KeyboardInterrupt


class Interrupts:
    """While the block runs, SIGINT and SIGTERM raise one KeyboardInterrupt (held off
    inside ``critical``); ``received`` is the first signal's number, ``exit_code``
    128 plus it (130 for Ctrl-C, 143 for SIGTERM)."""

    def __init__(self) -> None:
        self.received: int | None = None
        self._previous: dict[int, Any] = {}

    def _handle(self, signum: int, frame: object) -> None:
        if self.received is not None:
            return  # already stopping
        self.received = signum
        if _state["depth"]:
            _state["pending"] = True
        else:
            raise KeyboardInterrupt

    @property
    def exit_code(self) -> int:
        return 128 + (self.received or signal.SIGINT)

    def __enter__(self) -> Interrupts:
        for signum in (signal.SIGINT, signal.SIGTERM):
            self._previous[signum] = signal.signal(signum, self._handle)
        return self

    def __exit__(self, *exc: object) -> None:
        for signum, handler in self._previous.items():
            signal.signal(signum, handler)
        _state["pending"] = False
