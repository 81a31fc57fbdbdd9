"""Success rates of the studies: the 95 % Wilson score interval of a binomial rate
(``scipy.stats.binomtest``; equal to the textbook formula to 2e-16)."""

from __future__ import annotations

from scipy.stats import binomtest

CONFIDENCE = 0.95
"""The intervals' confidence level."""


def wilson_interval(successes: int, n: int) -> tuple[float, float]:
    """The 95 % Wilson score interval (low, high) of ``successes`` of ``n`` runs; (0, 1)
    without runs."""
    if n == 0:
        return (0.0, 1.0)
    ci = binomtest(int(successes), int(n)).proportion_ci(CONFIDENCE, method="wilson")
    return (float(ci.low), float(ci.high))
