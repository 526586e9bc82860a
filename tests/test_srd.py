"""Value tests of asrd.srd against the ASRD paper (§4, Algorithm 1, Eq. 2).

Every expected value is derived by hand in the test (numpy's default 'linear' quantile of the
data 1..N at order q is 1 + (N − 1)·q), not by re-running the implementation's formula.
"""

from __future__ import annotations

import numpy as np
import pytest

from asrd.srd import Criterion, SubgoalThreshold, make_criterion
from envs.hierarchy import HierarchyView


def _platforms_like_view() -> HierarchyView:
    """A Platforms-like view: 4-D subgoal, L2 groups position (0, 1) and velocity (2, 3)."""
    return HierarchyView(
        name="platforms_like", episode_length=500, low_obs_indices=(0, 1, 2, 3),
        subgoal_low=-np.ones(4), subgoal_high=np.ones(4), achieved_subgoal=lambda o: o[..., :4],
        norm_groups=((0, 1), (2, 3)), epsilon0=np.array([0.05, 0.2]),
        top_budget={"hac": 10, "hits": 10}, group_names=("position", "velocity"),
    )


# ----- fixed ε0 × multiplier until the window is full -----

def test_fixed_epsilon_times_multiplier_until_window_full() -> None:
    """ε = ε0·multiplier for the first N−1 samples; the N-th sample switches to the quantile."""
    thr = SubgoalThreshold(np.array([0.1, 0.25]), multiplier=2.0, quantile=0.5, window=5)
    np.testing.assert_allclose(thr.epsilon(), [0.2, 0.5], rtol=0, atol=1e-15)
    for x in [1.0, 2.0, 3.0, 4.0]:
        thr.record(np.array([x, 10 * x]))
        np.testing.assert_allclose(thr.epsilon(), [0.2, 0.5], rtol=0, atol=1e-15)
    thr.record(np.array([5.0, 50.0]))
    # median of 1..5 is 3, of 10..50 is 30; the multiplier is no longer applied
    np.testing.assert_allclose(thr.epsilon(), [3.0, 30.0], rtol=0, atol=1e-12)


def test_multiplier_does_not_scale_the_adaptive_epsilon() -> None:
    """Once full, ε is the plain quantile, whatever the multiplier."""
    for mult in (0.25, 1.0, 4.0):
        thr = SubgoalThreshold(np.array([0.3]), multiplier=mult, quantile=0.25, window=11)
        for x in range(1, 12):
            thr.record(np.array([float(x)]))
        # 1 + (11 − 1)·0.25 = 3.5
        np.testing.assert_allclose(thr.epsilon(), [3.5], rtol=0, atol=1e-12)


def test_fixed_threshold_ignores_samples() -> None:
    """quantile=None is the fixed baseline: ε stays ε0·multiplier forever."""
    thr = SubgoalThreshold(np.array([0.05, 0.2]), multiplier=3.0, quantile=None, window=2)
    for _ in range(10):
        thr.record(np.array([9.0, 9.0]))
    np.testing.assert_allclose(thr.epsilon(), [0.15, 0.6], rtol=0, atol=1e-12)
    assert not thr.adaptive


# ----- the per-dimension quantile -----

@pytest.mark.parametrize("q", [0.1, 0.25, 0.5, 0.9])
def test_quantile_of_known_data_linear_interpolation(q: float) -> None:
    """Data 1..N recorded in shuffled order: ε = 1 + (N − 1)·q (numpy's default 'linear')."""
    n = 21
    data = np.arange(1, n + 1, dtype=np.float64)
    rng = np.random.default_rng(0)
    order = rng.permutation(n)
    thr = SubgoalThreshold(np.array([0.5, 0.5]), quantile=q, window=n)
    for idx in order:
        thr.record(np.array([data[idx], 2.0 * data[idx]]))
    expected = 1.0 + (n - 1) * q
    np.testing.assert_allclose(thr.epsilon(), [expected, 2.0 * expected], rtol=1e-12)


def test_quantile_interpolates_between_samples() -> None:
    """N = 4 samples {1, 2, 3, 4}, q = 0.1: position 0.3 between 1 and 2 gives 1.3."""
    thr = SubgoalThreshold(np.array([1.0]), quantile=0.1, window=4)
    for x in (4.0, 1.0, 3.0, 2.0):
        thr.record(np.array([x]))
    np.testing.assert_allclose(thr.epsilon(), [1.3], rtol=1e-12)


def test_per_group_quantile_orders() -> None:
    """A list of orders gives each group its own quantile: data 1..11, q = (0.1, 0.75) -> (2, 8.5)."""
    thr = SubgoalThreshold(np.array([0.05, 0.2]), quantile=[0.1, 0.75], window=11)
    for x in range(11, 0, -1):
        thr.record(np.array([float(x), float(x)]))
    np.testing.assert_allclose(thr.epsilon(), [2.0, 8.5], rtol=1e-12)


# ----- FIFO eviction -----

def test_fifo_evicts_oldest_sample_first() -> None:
    """Window 3: after [100, 1, 2, 3] the 100 is gone; after 4 more the window is {2, 3, 4}."""
    thr = SubgoalThreshold(np.array([0.5]), quantile=0.5, window=3)
    for x in (100.0, 1.0, 2.0):
        thr.record(np.array([x]))
    np.testing.assert_allclose(thr.epsilon(), [2.0])          # median{100, 1, 2}
    thr.record(np.array([3.0]))
    np.testing.assert_allclose(thr.epsilon(), [2.0])          # median{1, 2, 3}
    np.testing.assert_allclose(np.sort(thr.window_contents()[:, 0]), [1.0, 2.0, 3.0])
    thr.record(np.array([4.0]))
    np.testing.assert_allclose(thr.epsilon(), [3.0])          # median{2, 3, 4}
    np.testing.assert_allclose(thr.window_contents()[:, 0], [2.0, 3.0, 4.0])  # oldest first


def test_fifo_max_quantile_forgets_large_old_sample() -> None:
    """A high order would stay near 100 if the oldest sample were not evicted."""
    thr = SubgoalThreshold(np.array([0.5]), quantile=0.99, window=4)
    for x in (100.0, 1.0, 2.0, 3.0, 4.0):
        thr.record(np.array([x]))
    # window {1, 2, 3, 4}: 1 + 3·0.99 = 3.97
    np.testing.assert_allclose(thr.epsilon(), [3.97], rtol=1e-12)


# ----- grouped L2 norms versus the box criterion -----

def test_grouped_criterion_uses_l2_per_group() -> None:
    """Platforms-like groups ((0, 1), (2, 3)): distances are the two group norms."""
    crit = make_criterion(_platforms_like_view(), "grouped")
    assert crit.groups == ((0, 1), (2, 3))
    np.testing.assert_allclose(crit.epsilon0, [0.05, 0.2])
    d = crit.distances(np.array([3.0, 4.0, 1.0, 0.0]), np.array([0.0, 0.0, 0.0, 0.0]))
    np.testing.assert_allclose(d, [5.0, 1.0])
    # batched
    d2 = crit.distances(np.zeros((2, 4)), np.array([[0.6, 0.8, 0.0, 0.0], [0.0, 0.0, 0.3, 0.4]]))
    np.testing.assert_allclose(d2, [[1.0, 0.0], [0.0, 0.5]])


def test_box_criterion_splits_groups_into_dimensions() -> None:
    """The box variant: one |Δ| test per dimension, each starting from its group's ε0."""
    crit = make_criterion(_platforms_like_view(), "box")
    assert crit.groups == ((0,), (1,), (2,), (3,))
    np.testing.assert_allclose(crit.epsilon0, [0.05, 0.05, 0.2, 0.2])
    np.testing.assert_allclose(crit.distances(np.array([3.0, -4.0, 1.0, 0.0]), np.zeros(4)), [3.0, 4.0, 1.0, 0.0])


def test_grouped_and_box_acceptance_regions_differ() -> None:
    """Δposition = (0.04, 0.04): L2 = 0.0566 ≥ 0.05 fails the disc but passes the box."""
    view = _platforms_like_view()
    grouped, box = make_criterion(view, "grouped"), make_criterion(view, "box")
    achieved = np.array([0.04, 0.04, 0.0, 0.0])
    subgoal = np.zeros(4)
    assert not bool(grouped.reached(achieved, subgoal, grouped.epsilon0))
    assert bool(box.reached(achieved, subgoal, box.epsilon0))


def test_unknown_criterion_rejected() -> None:
    with pytest.raises(ValueError):
        make_criterion(_platforms_like_view(), "sphere")


def test_asrd_on_grouped_norms_takes_quantile_of_group_norms() -> None:
    """Samples are group norms: 3-4-5 triangles scaled by s give position norm 5s."""
    crit = make_criterion(_platforms_like_view(), "grouped")
    thr = SubgoalThreshold(crit.epsilon0, quantile=0.5, window=3)
    for s in (1.0, 2.0, 3.0):
        thr.record(crit.distances(np.array([3 * s, 4 * s, 0.0, s]), np.zeros(4)))
    np.testing.assert_allclose(thr.epsilon(), [10.0, 2.0], rtol=1e-12)


# ----- invalid quantile orders -----

@pytest.mark.parametrize("q", [0.0, 1.0, -0.1, 1.5])
def test_invalid_quantile_rejected(q: float) -> None:
    with pytest.raises(ValueError):
        SubgoalThreshold(np.array([0.1, 0.2]), quantile=q)


@pytest.mark.parametrize("q", [[0.5, 1.0], [0.0, 0.5], [-0.1, 0.2], [0.3, 1.5]])
def test_invalid_quantile_in_list_rejected(q: list[float]) -> None:
    with pytest.raises(ValueError):
        SubgoalThreshold(np.array([0.1, 0.2]), quantile=q)


def test_invalid_window_rejected() -> None:
    with pytest.raises(ValueError):
        SubgoalThreshold(np.array([0.1]), quantile=0.5, window=0)


# ----- the floor -----

def test_floor_keeps_adaptive_epsilon_positive() -> None:
    """All-zero distances give quantile 0; ε is lifted to the floor, and distance 0 then passes."""
    thr = SubgoalThreshold(np.array([0.1]), quantile=0.5, window=2, floor=1e-3)
    thr.record(np.array([0.0]))
    thr.record(np.array([0.0]))
    np.testing.assert_allclose(thr.epsilon(), [1e-3])
    crit = Criterion(((0,),), np.array([0.1]), ("x",))
    assert bool(crit.reached(np.array([0.5]), np.array([0.5]), thr.epsilon()))


def test_floor_applies_to_fixed_epsilon() -> None:
    thr = SubgoalThreshold(np.array([0.0, 0.2]), quantile=None, floor=1e-4)
    np.testing.assert_allclose(thr.epsilon(), [1e-4, 0.2])


def test_floor_does_not_raise_epsilon_above_floor() -> None:
    thr = SubgoalThreshold(np.array([0.1]), quantile=0.5, window=1, floor=1e-3)
    thr.record(np.array([0.02]))
    np.testing.assert_allclose(thr.epsilon(), [0.02])


# ----- the strict '<' test -----

def test_reached_is_strict_per_dimension() -> None:
    """Exactly-representable values: |Δ| = ε is NOT reached; below ε is."""
    crit = Criterion(((0,), (1,)), np.array([0.25, 0.5]), ("a", "b"))
    eps = np.array([0.25, 0.5])
    assert not bool(crit.reached(np.array([0.5, 0.0]), np.array([0.25, 0.0]), eps))   # 0.25 == ε
    assert not bool(crit.reached(np.array([0.0, 1.0]), np.array([0.0, 0.5]), eps))    # 0.5 == ε
    assert bool(crit.reached(np.array([0.5, 1.0]), np.array([0.375, 0.625]), eps))    # 0.125, 0.375
    # all factors must pass
    assert not bool(crit.reached(np.array([0.0, 0.0]), np.array([0.0, 0.75]), eps))


def test_reached_is_strict_for_grouped_l2() -> None:
    """‖(0.3, 0.4)‖ = 0.5 exactly equals ε = 0.5 -> not reached; ε slightly larger -> reached."""
    crit = Criterion(((0, 1),), np.array([0.5]), ("pos",))
    a, g = np.array([0.75, 1.0]), np.array([0.75 - 0.375, 1.0 - 0.5])  # Δ = (0.375, 0.5), norm 0.625
    assert not bool(crit.reached(a, g, np.array([0.625])))
    assert bool(crit.reached(a, g, np.array([0.625 + 1e-9])))


def test_reached_vectorised_over_batch() -> None:
    crit = Criterion(((0,),), np.array([0.25]), ("x",))
    out = crit.reached(np.array([[0.0], [0.25], [0.125]]), np.zeros((3, 1)), np.array([0.25]))
    assert out.tolist() == [True, False, True]
