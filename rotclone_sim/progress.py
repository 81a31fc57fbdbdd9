"""Progress of the long commands on stderr: a tqdm bar on a terminal, lines elsewhere.

On a terminal the bar redraws in place; in a log (CI, a pipe, a file) a redrawn bar is
noise, so each finished item prints one line instead, e.g. ``[3/16] rotation 45.0 deg:
success``.
"""

from __future__ import annotations

import sys
from typing import TextIO


class Progress:
    """Counts finished items of a job and reports each one.

    Args:
        desc: the job's name (the bar's label).
        total: the number of items; None when not known yet (``advance`` can set it).
        unit: what an item is, for the bar ('run', 'cell').
        initial: items already done (a resumed job).
        stream: where to report (default: stderr); a bar only when it is a terminal.
        enabled: report at all (False: count silently).
    """

    def __init__(
        self,
        desc: str,
        total: int | None = None,
        unit: str = "item",
        initial: int = 0,
        stream: TextIO | None = None,
        enabled: bool = True,
    ) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.total = total
        self.count = initial
        self.enabled = enabled
        self._bar = None
        if enabled and self.stream.isatty():
            from tqdm import tqdm

            self._bar = tqdm(total=total, initial=initial, unit=unit, desc=desc, file=self.stream)

    def advance(self, label: str, n: int = 1, total: int | None = None) -> None:
        """Record ``n`` more finished items, described by ``label``; ``total`` updates the
        item count when it became known."""
        if total is not None and total != self.total:
            self.total = total
            if self._bar is not None:
                self._bar.total = total
        self.count += n
        if self._bar is not None:
            self._bar.set_postfix_str(label, refresh=False)
            self._bar.update(n)
        elif self.enabled:
            of = "?" if self.total is None else self.total
            print(f"[{self.count}/{of}] {label}", file=self.stream, flush=True)

    def close(self) -> None:
        """End the bar (nothing to do for lines)."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
