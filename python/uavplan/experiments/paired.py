"""Paired statistics of a comparison on the same cases: the per-case differences, their effect
with a 95% interval, and a paired test (scipy.stats, imported when first needed).

A comparison of method A with method B on a metric pairs A's and B's values case by case (the
same map, scenario and seed) and reads the differences ``A - B``:

- the **effect** is the estimate the interval belongs to, in the metric's unit (and, from the
  per-case relative changes, in %): the Hodges–Lehmann shift (the median of the Walsh averages
  ``(d_i + d_j) / 2``, i <= j) with the Wilcoxon test, the median of the differences with the
  sign test. Each lies inside its own interval; the plain median is kept beside it;
- the **test** is the Wilcoxon signed-rank test (:func:`scipy.stats.wilcoxon`), or the sign test
  (:func:`scipy.stats.binomtest` on the untied cases) when more than half the cases are ties;
- the **interval** is the one that test inverts, so that it excludes 0 exactly when the test
  rejects at 5%: for Wilcoxon the Hodges–Lehmann interval (order statistics of the Walsh
  averages at the exact signed-rank quantiles), for the sign test the distribution-free interval
  of the median (order statistics of the differences at the binomial quantiles). Below 6 cases
  no 95% interval exists (the most extreme outcome has probability 2/2^n > 5%) and the interval
  is unbounded.

Differences within 1e-9 of the larger value are ties (the same path summed in another order).
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

__all__ = ["Paired", "paired"]

# Relative size below which a difference is a tie.
_TIE = 1e-9
# Below this many cases the exact signed-rank distribution is computed, above it the normal one.
_EXACT_UP_TO = 60


@dataclass(frozen=True)
class Paired:
    """The paired statistics of one comparison (:func:`paired`).

    Attributes
    ----------
    n : int
        Cases with both values finite.
    lower, higher, ties : int
        Cases where A is lower, higher, equal.
    effect : float
        The estimate of the shift A - B that :attr:`ci` is the interval of: the Hodges–Lehmann
        shift with the Wilcoxon test, the median with the sign test.
    median : float
        The median of the differences A - B.
    ci : tuple of float
        The 95% interval of :attr:`effect` (see the module); (-inf, inf) below 6 cases.
    p_value : float
        Two-sided, of :attr:`test`; 1 when every case is a tie, NaN without cases.
    test : {"wilcoxon", "sign", "none"}
        "none" without cases.

    Examples
    --------
    >>> from uavplan.experiments.paired import paired
    >>> s = paired([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0], [2.0, 3.5, 3.5, 6.0, 6.0, 8.0, 9.5])
    >>> s.n, s.lower, s.effect, s.median, s.test
    (7, 7, -1.5, -1.5, 'wilcoxon')
    """

    n: int
    lower: int
    higher: int
    ties: int
    effect: float
    median: float
    ci: tuple[float, float]
    p_value: float
    test: Literal["wilcoxon", "sign", "none"]


def paired(a: Sequence[float], b: Sequence[float], *, confidence: float = 0.95) -> Paired:
    """The paired statistics of ``a - b`` over the cases where both are finite.

    Parameters
    ----------
    a, b : sequence of float
        One value per case, in the same order.
    confidence : float, default 0.95
        Of the interval, in (0, 1).

    Returns
    -------
    Paired
        The statistics.

    Raises
    ------
    ValueError
        If ``a`` and ``b`` differ in length or are not 1D, or ``confidence`` is outside (0, 1).

    Examples
    --------
    >>> from uavplan.experiments.paired import paired
    >>> s = paired([10.0, 11.0, 9.0, 12.0, 10.5, 9.5, 11.5, 10.2], [12.0, 12.5, 11.0, 13.0, 13.5, 10.0, 14.0, 12.0])
    >>> round(s.effect, 6), round(s.median, 6), s.ci, round(s.p_value, 4)
    (-1.775, -1.9, (-2.5, -1.0), 0.0078)
    """
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if x.ndim != 1 or x.shape != y.shape:
        raise ValueError(f"a, b: expected two 1D sequences of the same length, got shapes {x.shape} and {y.shape}")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence: expected a number in (0, 1), got {confidence!r}")
    keep = np.isfinite(x) & np.isfinite(y)
    x, y = x[keep], y[keep]
    d = x - y
    d[np.abs(d) <= _TIE * np.maximum(np.abs(x), np.abs(y))] = 0.0
    n = int(d.size)
    lower, higher = int(np.sum(d < 0)), int(np.sum(d > 0))
    ties = n - lower - higher
    if n == 0:
        return Paired(0, 0, 0, 0, math.nan, math.nan, (math.nan, math.nan), math.nan, "none")
    alpha = 1.0 - confidence
    median = float(np.median(d))
    if 2 * ties > n:
        interval = _sign_interval(d, alpha)
        return Paired(n, lower, higher, ties, median, median, interval, _sign_p(lower, higher), "sign")
    walsh = _walsh_averages(d)
    interval = _order_interval(walsh, _signed_rank_cdf(n), alpha)
    return Paired(n, lower, higher, ties, float(np.median(walsh)), median, interval, _wilcoxon_p(d), "wilcoxon")


def _sign_p(lower: int, higher: int) -> float:
    if lower + higher == 0:
        return 1.0
    from scipy.stats import binomtest

    return float(binomtest(lower, lower + higher, 0.5).pvalue)


def _wilcoxon_p(d: np.ndarray) -> float:
    if not np.any(d):
        return 1.0
    from scipy.stats import wilcoxon

    return float(wilcoxon(d).pvalue)


def _sign_interval(d: np.ndarray, alpha: float) -> tuple[float, float]:
    """Order statistics of ``d`` at the binomial(n, 1/2) quantiles: the interval of the median."""
    from scipy.stats import binom

    n = d.size
    cdf = binom.cdf(np.arange(n + 1), n, 0.5)
    return _order_interval(np.sort(d), cdf, alpha)


def _walsh_averages(d: np.ndarray) -> np.ndarray:
    """The Walsh averages (d_i + d_j) / 2, i <= j, sorted: their median is the Hodges–Lehmann
    shift and their order statistics at the signed-rank quantiles its interval."""
    i, j = np.triu_indices(d.size)
    return np.sort((d[i] + d[j]) / 2.0)


def _order_interval(values: np.ndarray, cdf: np.ndarray, alpha: float) -> tuple[float, float]:
    """[values[c], values[M - 1 - c]] (sorted, 0-based) for the largest c with P(T <= c) <=
    alpha / 2, T the statistic counting the values above the true location (M = len(values)):
    the shifts the two-sided test at level alpha accepts."""
    below = np.nonzero(cdf <= alpha / 2.0)[0]
    if below.size == 0:
        return (-math.inf, math.inf)
    c = int(below[-1])
    return (float(values[c]), float(values[values.size - 1 - c]))


def _signed_rank_cdf(n: int) -> np.ndarray:
    """P(T+ <= t), t = 0 .. n(n+1)/2, of the signed-rank statistic of n untied cases: exact up to
    60 cases (the subset sums of 1..n), the normal approximation with continuity correction above."""
    total = n * (n + 1) // 2
    if n > _EXACT_UP_TO:
        from scipy.stats import norm

        mean, sd = total / 2.0, math.sqrt(n * (n + 1) * (2 * n + 1) / 24.0)
        return norm.cdf((np.arange(total + 1) + 0.5 - mean) / sd)
    p = np.zeros(total + 1)
    p[0] = 1.0
    for k in range(1, n + 1):
        p[k:] = 0.5 * (p[k:] + p[: total + 1 - k])
        p[:k] *= 0.5
    return np.cumsum(p)
