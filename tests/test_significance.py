"""The tests over seeds (``asrd.experiments.results.significance``) against a count of every split."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from asrd.experiments.results.significance import permutation_p


def brute_force_p(larger: list[float], smaller: list[float]) -> float:
    """Share of all splits of the pooled values whose mean difference is at least the observed one."""
    pooled = larger + smaller
    observed = np.mean(larger) - np.mean(smaller)
    hits = total = 0
    for idx in itertools.combinations(range(len(pooled)), len(larger)):
        a = [pooled[i] for i in idx]
        b = [pooled[i] for i in range(len(pooled)) if i not in idx]
        hits += np.mean(a) - np.mean(b) >= observed - 1e-12
        total += 1
    return hits / total


def test_permutation_p_is_exact() -> None:
    assert permutation_p(np.array([3.0, 4, 5]), np.array([0.0, 1, 2])) == pytest.approx(1 / 20)
    x, y = [20.0, 50, 80], [0.0, 10, 20, 30, 100]
    assert permutation_p(np.array(x), np.array(y)) == pytest.approx(brute_force_p(x, y))
    assert permutation_p(np.array([5.0, 5]), np.array([5.0, 5])) == 1.0


@pytest.mark.parametrize("larger, smaller", [([40.0], [10.0, 20, 30]), ([10.0, 20, 30], [25.0]), ([1.0], [0.0]),
                                             ([0.0], [1.0]), ([2.0], [2.0, 2.0, 1.0])])
def test_permutation_p_with_one_seed_a_side_counts_every_split(larger: list[float], smaller: list[float]) -> None:
    # scipy's test needs two seeds a side; one seed (a flat agent's first run, a single control) still has a p
    assert permutation_p(np.array(larger), np.array(smaller)) == pytest.approx(brute_force_p(larger, smaller))
