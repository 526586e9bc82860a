"""Value tests of asrd.srd against the ASRD paper (§4, Algorithm 1, Eq. 2).

Every expected value is derived by hand in the test (numpy's default 'linear' quantile of the
data 1..N at order q is 1 + (N − 1)·q), not by re-running the implementation's formula.
"""

from __future__ import annotations

import numpy as np
import pytest

from asrd.member import member_threshold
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


# ----- srd_rule joint: one factor over the per-group thresholds, a fraction q reached jointly -----

def _window_a() -> np.ndarray:
    """20 two-group samples; each column is a permutation of 1..20 (per-group 0.25-quantile 5.75).

    Block A (x, x + 5), x = 1..5: max 6..10   (the only samples small in both groups)
    Block B (x, x − 10), x = 11..15: max 11..15
    Block C (x, x + 10), x = 6..10: max 16..20
    Block D (x, x − 5), x = 16..20: max 16..20
    """
    a = [(x, x + 5) for x in range(1, 6)]
    b = [(x, x - 10) for x in range(11, 16)]
    c = [(x, x + 10) for x in range(6, 11)]
    d = [(x, x - 5) for x in range(16, 21)]
    return np.array(a + b + c + d, np.float64)


def _filled(window: np.ndarray, rule: str, q: float | list[float] = 0.25, **kw) -> SubgoalThreshold:
    thr = SubgoalThreshold(np.ones(window.shape[1]), quantile=q, window=len(window), rule=rule, **kw)
    for sample in window:
        thr.record(sample)
    return thr


def _n_reached(window: np.ndarray, eps: np.ndarray) -> int:
    """How many window samples the strict subgoal test accepts under ε (all groups at once)."""
    crit = Criterion(tuple((j,) for j in range(window.shape[1])), np.ones(window.shape[1]),
                     tuple(f"g{j}" for j in range(window.shape[1])))
    return int(np.sum(crit.reached(window, np.zeros_like(window), eps)))


def test_joint_reaches_a_known_fraction_where_per_group_reaches_none() -> None:
    """Window A, q = 0.25. Per group: ε = (5.75, 5.75) (1 + 19·0.25), and no sample has both
    components below 5.75: 0 of 20 reached jointly. Joint: e = (5.75, 5.75), r_i = max_i/5.75; the
    sorted maxima are 6, 7, 8, 9, 10, 11, …, so Q_0.25 = 10 + 0.75·(11 − 10) = 10.75 and
    ε = (10.75, 10.75): exactly block A, 5 of 20 = 0.25, is reached."""
    window = _window_a()
    np.testing.assert_array_equal(np.sort(window, axis=0), np.tile(np.arange(1.0, 21.0)[:, None], (1, 2)))
    per_group = _filled(window, "per_group")
    np.testing.assert_allclose(per_group.epsilon(), [5.75, 5.75], rtol=1e-12)
    assert _n_reached(window, per_group.epsilon()) == 0
    joint = _filled(window, "joint")
    np.testing.assert_allclose(joint.epsilon(), [10.75, 10.75], rtol=1e-12)
    assert _n_reached(window, joint.epsilon()) == 5
    reached = Criterion(((0,), (1,)), np.ones(2), ("x", "y")).reached(window, np.zeros_like(window), joint.epsilon())
    assert reached.tolist() == [True] * 5 + [False] * 15  # block A, nothing else


def test_joint_keeps_the_shape_of_the_per_group_thresholds_over_several_groups() -> None:
    """Three groups at scales 1, 2 and 4 (window A's x, 2·y, 4·x): e = (5.75, 11.5, 23); dividing by
    powers of two is exact, so the ratios are those of window A, s = 10.75/5.75, and
    ε = (10.75, 21.5, 43): block A again, 5 of 20."""
    a = _window_a()
    window = np.stack([a[:, 0], 2.0 * a[:, 1], 4.0 * a[:, 0]], axis=1)
    np.testing.assert_allclose(_filled(window, "per_group").epsilon(), [5.75, 11.5, 23.0], rtol=1e-12)
    joint = _filled(window, "joint")
    np.testing.assert_allclose(joint.epsilon(), [10.75, 21.5, 43.0], rtol=1e-12)
    assert _n_reached(window, joint.epsilon()) == 5


@pytest.mark.parametrize(("n_groups", "n", "q", "expected"), [(6, 1000, 0.1, 100), (4, 21, 0.25, 5), (2, 41, 0.5, 20)])
def test_joint_reaches_ceil_of_n_minus_1_times_q_on_continuous_samples(n_groups: int, n: int, q: float,
                                                                        expected: int) -> None:
    """Untied samples: exactly ⌈(N − 1)·q⌉ of the N are reached in every group at once
    (⌈999·0.1⌉ = 100, ⌈20·0.25⌉ = 5, ⌈40·0.5⌉ = 20); per group, independent columns reach far fewer."""
    rng = np.random.default_rng(n)
    window = rng.exponential(size=(n, n_groups)) * rng.uniform(0.1, 10.0, size=n_groups)
    assert _n_reached(window, _filled(window, "joint", q).epsilon()) == expected
    assert _n_reached(window, _filled(window, "per_group", q).epsilon()) < expected


def test_joint_with_one_group_is_the_per_group_rule_bit_for_bit() -> None:
    """One group: every ε after every sample equals the per-group one exactly (also at the floor)."""
    rng = np.random.default_rng(7)
    data = np.concatenate([rng.exponential(0.3, size=60), np.zeros(12), rng.uniform(0, 1e-7, size=12),
                           rng.exponential(2.0, size=40)])
    for q in (0.1, 0.37, 0.9):
        per_group = SubgoalThreshold(np.array([0.2]), 1.5, q, window=9, floor=1e-6)
        joint = SubgoalThreshold(np.array([0.2]), 1.5, q, window=9, floor=1e-6, rule="joint")
        for x in data:
            per_group.record(np.array([x]))
            joint.record(np.array([x]))
            np.testing.assert_array_equal(joint.epsilon(), per_group.epsilon())


def test_joint_ties_at_the_quantile_are_not_reached() -> None:
    """N = 5, q = 0.5 (h = 2): e = medians (2, 2); the ratios max(x/2, y/2) are 0.5, 1.5, 1.5, 2.5,
    2.5, so s = 1.5 and ε = (3, 3), all exact in binary. The strict test rejects both samples whose
    ratio ties at s ((3, 1) and (1, 3): 3 < 3 fails), so 1 of 5 is reached, not ⌈h⌉ = 2."""
    window = np.array([[1.0, 1.0], [3.0, 1.0], [1.0, 3.0], [2.0, 5.0], [5.0, 2.0]])
    joint = _filled(window, "joint", 0.5)
    np.testing.assert_array_equal(joint.epsilon(), [3.0, 3.0])
    assert _n_reached(window, joint.epsilon()) == 1
    # break one tie: (1, 3) -> (1, 2.5). The medians stay (2, 2), the ratios are 0.5, 1.5, 1.25, 2.5, 2.5,
    # s = 1.5 and ε = (3, 3) still, but now only (3, 1) ties at s: (1, 1) and (1, 2.5) are reached, ⌈h⌉ = 2
    untied = window.copy()
    untied[2] = [1.0, 2.5]
    eps = _filled(untied, "joint", 0.5).epsilon()
    np.testing.assert_array_equal(eps, [3.0, 3.0])
    assert _n_reached(untied, eps) == 2


def test_joint_uses_fixed_epsilon_times_multiplier_until_window_full() -> None:
    """ε0·multiplier = (0.2, 0.5) for the first N − 1 = 4 samples; the 5th switches to the joint rule:
    samples (1, 50), (2, 40), (3, 30), (4, 20), (5, 10), q = 0.5, e = (3, 30), ratios 5/3, 4/3, 1,
    4/3, 5/3, s = 4/3: ε = (4, 40), where the per-group rule gives (3, 30)."""
    samples = [np.array([float(x), 10.0 * (6 - x)]) for x in range(1, 6)]
    thr = SubgoalThreshold(np.array([0.1, 0.25]), multiplier=2.0, quantile=0.5, window=5, rule="joint")
    np.testing.assert_array_equal(thr.epsilon(), [0.2, 0.5])
    for sample in samples[:4]:
        thr.record(sample)
        np.testing.assert_array_equal(thr.epsilon(), [0.2, 0.5])
    thr.record(samples[4])
    np.testing.assert_allclose(thr.epsilon(), [4.0, 40.0], rtol=1e-12)


def test_joint_fixed_threshold_and_explicit_epsilon_ignore_the_rule() -> None:
    """quantile None: ε0·multiplier (or srd_epsilon) forever, under either rule."""
    from asrd.config import MemberConfig
    crit = Criterion(((0,), (1,)), np.array([0.05, 0.2]), ("a", "b"))
    fixed = member_threshold(crit, MemberConfig(seed=0, srd_multiplier=3.0, window=2), 1e-6, "joint")
    explicit = member_threshold(crit, MemberConfig(seed=0, srd_epsilon=(0.5, 0.7), window=2), 1e-6, "joint")
    for _ in range(5):
        fixed.record(np.array([9.0, 9.0]))
        explicit.record(np.array([9.0, 9.0]))
    np.testing.assert_allclose(fixed.epsilon(), [0.15, 0.6], rtol=1e-12)
    np.testing.assert_array_equal(explicit.epsilon(), [0.5, 0.7])


def test_joint_needs_one_quantile_order() -> None:
    with pytest.raises(ValueError, match="one order"):
        SubgoalThreshold(np.array([0.1, 0.2]), quantile=[0.1, 0.2], rule="joint")
    with pytest.raises(ValueError, match="srd_rule"):
        SubgoalThreshold(np.array([0.1, 0.2]), quantile=0.1, rule="both")
    window = _window_a()
    np.testing.assert_array_equal(_filled(window, "joint", [0.25, 0.25]).epsilon(), _filled(window, "joint").epsilon())


# ----- srd_rule through the run configuration and training -----

def test_srd_rule_config_validation() -> None:
    from asrd.config import ConfigError, from_dict, resolve
    assert resolve("drawbridge", "hac").srd_rule == "per_group"
    with pytest.raises(ConfigError, match=r"^srd_rule: expected one of \('per_group', 'joint'\), got 'both'$"):
        resolve("drawbridge", "hac", {"srd_rule": "both"})
    with pytest.raises(ConfigError, match=r"^members\[1\]\.quantile: .*srd_rule joint"):
        resolve("drawbridge", "hac", {"srd_rule": "joint"}, [{"seed": 0, "quantile": 0.1},
                                                             {"seed": 1, "quantile": [0.1, 0.2, 0.1]}])
    cfg = resolve("drawbridge", "hac", {"srd_rule": "joint"}, [{"seed": 0, "quantile": [0.1, 0.1, 0.1]}])
    assert cfg.srd_rule == "joint"
    # per-group orders stay fine under the default; a config.yaml without the key loads equal
    default = resolve("drawbridge", "hac", None, [{"seed": 0, "quantile": [0.1, 0.2, 0.1]}])
    old = default.to_dict()
    del old["srd_rule"]
    assert from_dict(old) == default
    assert from_dict(cfg.to_dict()) == cfg


@pytest.mark.parametrize("criterion", ["grouped", "box"])
def test_joint_rule_in_training_records_the_joint_epsilon(criterion: str) -> None:
    """UR5Reacher HAC, q = 0.1, window 30, a few thousand env steps with tiny batches: every ε in
    force once the window is full (recorded with each ended subgoal and in the metrics' eps_j)
    accepts exactly ⌈29·0.1⌉ = 3 of the window's 30 samples in all six dimensions at once and is
    proportional to the per-dimension 0.1-quantiles. (Per group, this run reaches 0 of 30.)"""
    from asrd.config import resolve
    from asrd.trainer import Trainer
    tiny = {"steps": 1500, "test_frequency": 1, "n_test_episodes": 1, "low.batch_size": 64, "top.batch_size": 32,
            "low.grad_steps_per_env_step": 0.05, "top.grad_steps_per_env_step": 0.05,
            "srd_rule": "joint", "srd_criterion": criterion}
    n = 30
    trainer = Trainer(resolve("ur5reacher", "hac", tiny, [{"seed": 0, "quantile": 0.1, "window": n}]))
    trainer.run()
    log = trainer.members[0].subgoal_log
    assert len(log) > n + 10, "the window must fill and then move"
    steps = np.array([rec[0] for rec in log])
    delta = np.array([rec[1] for rec in log])  # |Δ| per dimension: UR5's groups (and boxes) are 1-D
    eps = np.array([rec[3] for rec in log])
    np.testing.assert_array_equal(eps[:n], np.tile([0.174532925] * 3 + [2.0] * 3, (n, 1)))
    for k in range(n, len(log)):
        window = delta[k - n: k]
        assert _n_reached(window, eps[k]) == 3, k
        ratio = eps[k] / np.quantile(window, 0.1, axis=0)
        np.testing.assert_allclose(ratio, ratio[0], rtol=1e-9)
        assert ratio[0] > 1.0  # scaled up from the per-group thresholds
    rows = [r for r in trainer.metrics if np.sum(steps <= r["env_steps"]) >= n]
    assert rows, "an evaluation after the window filled"
    for row in rows:
        window = delta[steps <= row["env_steps"]][-n:]
        assert _n_reached(window, np.array([row[f"eps_{j}"] for j in range(6)])) == 3
