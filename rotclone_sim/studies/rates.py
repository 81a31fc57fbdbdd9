"""Success rates of the studies: the 95 % Wilson score interval of a binomial rate
(``scipy.stats.binomtest``; equal to the textbook formula to 2e-16), and the tally of a
group of pickups' outcomes."""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

CONFIDENCE = 0.95
"""The intervals' confidence level."""


def wilson_interval(successes: int, n: int) -> tuple[float, float]:
    """The 95 % Wilson score interval (low, high) of ``successes`` of ``n`` runs; (0, 1)
    without runs."""
    if n == 0:
        return (0.0, 1.0)
    from scipy.stats import binomtest  # here: a sweep never loads it

    ci = binomtest(int(successes), int(n)).proportion_ci(CONFIDENCE, method="wilson")
    return (float(ci.low), float(ci.high))


@dataclass(frozen=True)
class HeldTally:
    """The outcomes of a group of pickups: ``successes`` (held) of the ``n`` planned runs
    with their Wilson interval, and every outcome by name ('unplanned' included: a run
    without a plan says nothing of the grip, so it is not in ``n``)."""

    successes: int
    n: int
    low: float
    high: float
    outcomes: dict[str, int]


def held_tally(outcomes: Sequence[str]) -> HeldTally:
    """The tally of a group's outcomes (``outcome.OUTCOMES`` or 'unplanned')."""
    planned = [o for o in outcomes if o != "unplanned"]
    k = sum(o == "held" for o in planned)
    low, high = wilson_interval(k, len(planned))
    return HeldTally(k, len(planned), low, high, dict(Counter(outcomes)))
