"""Tests over seeds of one cell against another, as the paper's claims and the controls are tested.

- ``permutation_p``: the one-sided exact permutation test that one side's mean exceeds the other's
  (difference of means over every split of the pooled seeds; ``scipy.stats.permutation_test``,
  or a count of the splits where a side has one seed). With five seeds a side the smallest p is
  1/252.
- ``difference_ci``: the 95 % percentile-bootstrap CI of the difference of means, each side
  resampled on its own, with the fixed random state of ``aggregate``'s CIs.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from scipy import stats

from asrd.experiments.results.aggregate import BOOTSTRAP_SEED, CONFIDENCE, N_RESAMPLES


def permutation_p(larger: np.ndarray, smaller: np.ndarray) -> float:
    """One-sided p-value that mean(larger) > mean(smaller), exact over all splits of the seeds.

    scipy's test takes two or more seeds a side. With one seed on a side there are only as many splits
    as seeds in all, and ``_enumerated_p`` counts them, with scipy's tolerance for ties.
    """
    if len(larger) < 1 or len(smaller) < 1:
        return math.nan
    if np.ptp(np.concatenate([larger, smaller])) == 0:
        return 1.0
    if min(len(larger), len(smaller)) < 2:
        return _enumerated_p(np.asarray(larger, dtype=float), np.asarray(smaller, dtype=float))
    res = stats.permutation_test((larger, smaller), lambda x, y, axis: np.mean(x, axis=axis) - np.mean(y, axis=axis),
                                 permutation_type="independent", alternative="greater", n_resamples=np.inf,
                                 vectorized=True)
    return float(res.pvalue)


def _enumerated_p(larger: np.ndarray, smaller: np.ndarray) -> float:
    """Share of the splits of the pooled seeds whose mean difference is at least the observed one."""
    pooled = np.concatenate([larger, smaller])
    observed = larger.mean() - smaller.mean()
    tie = abs(np.finfo(float).eps * 100 * observed)
    splits = list(itertools.combinations(range(len(pooled)), len(larger)))
    at_least = 0
    for chosen in splits:
        mask = np.zeros(len(pooled), dtype=bool)
        mask[list(chosen)] = True
        at_least += pooled[mask].mean() - pooled[~mask].mean() >= observed - tie
    return at_least / len(splits)


def difference_ci(larger: np.ndarray, smaller: np.ndarray) -> tuple[float, float]:
    """95 % percentile-bootstrap CI of mean(larger) − mean(smaller), each side resampled on its own
    (10 000 resamples, fixed random state); NaN with fewer than two seeds on a side."""
    larger, smaller = np.asarray(larger, dtype=float), np.asarray(smaller, dtype=float)
    if min(len(larger), len(smaller)) < 2:
        return (math.nan, math.nan)
    diff = float(larger.mean() - smaller.mean())
    if np.ptp(larger) == 0 and np.ptp(smaller) == 0:
        return (diff, diff)
    res = stats.bootstrap((larger, smaller), lambda x, y, axis: np.mean(x, axis=axis) - np.mean(y, axis=axis),
                          confidence_level=CONFIDENCE, n_resamples=N_RESAMPLES, method="percentile",
                          random_state=np.random.default_rng(BOOTSTRAP_SEED), vectorized=True)
    return (float(res.confidence_interval.low), float(res.confidence_interval.high))
