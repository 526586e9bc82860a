"""Value tests of asrd.her and asrd.levels: every transition kind the original writes, by value.

Episodes are hand-built with values that are exact in binary (multiples of 1/8), so the expected
"reached" table is written out by hand. Each output row is decoded back to its source index i
(from the partial observation, which is 10·t at time t) and its goal index j (from the relabeled
goal), and checked against the j range and the hand-derived reward for (i, j).
"""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

import envs
from asrd import her, levels
from asrd.config import resolve
from asrd.levels import TwoLevels
from asrd.srd import Criterion
from envs.hierarchy import HierarchyView

# ----- a hand-built low-level episode (n = 4 steps) -----
# subgoal g = (1, 1), ε = (0.25, 0.25), per-dimension criterion, strict '<'.
GOAL = np.array([1.0, 1.0])
EPS = np.array([0.25, 0.25])
ACHIEVED = np.array([
    [0.0, 0.0],
    [0.125, 0.125],   # within ε of a0
    [1.0, 0.75],      # |Δ| to g = (0, 0.25) = ε: NOT reached (strict)
    [1.0, 0.875],     # |Δ| to g = (0, 0.125): reached; within ε of a2
])
N = 4
OBS = np.array([[10.0 * t] for t in range(N + 1)])           # partial obs identifies the step
ACTIONS = np.array([[0.1 * i + 0.05] for i in range(N)])
# Hand-derived: original reached vs g, and pairwise reached achieved[i] vs achieved[j].
ORIG_REACHED = [False, False, False, True]
PAIR_REACHED = {frozenset({0, 1}), frozenset({2, 3})}


def pair_reached(i: int, j: int) -> bool:
    return i == j or frozenset({i, j}) in PAIR_REACHED


CRIT = Criterion(((0,), (1,)), np.array([0.25, 0.25]), ("a", "b"))


def low_episode(time_left: np.ndarray | None = None) -> her.LowEpisode:
    return her.LowEpisode(OBS.copy(), ACTIONS.copy(), ACHIEVED.copy(), GOAL.copy(), time_left)


def goal_index(goal: np.ndarray) -> int | None:
    """The j with achieved[j] == goal, or None if the goal is the original subgoal."""
    if np.array_equal(goal, GOAL.astype(np.float32)):
        return None
    hits = [j for j in range(N) if np.array_equal(goal, ACHIEVED[j].astype(np.float32))]
    assert len(hits) == 1, f"goal {goal} is neither the subgoal nor one achieved goal"
    return hits[0]


def rows(out: dict[str, np.ndarray]) -> list[dict[str, np.ndarray]]:
    n = len(out["rew"])
    assert all(len(v) == n for v in out.values())
    return [{k: v[r] for k, v in out.items()} for r in range(n)]


# =====================================================================================
# HAC low level
# =====================================================================================

def decode_hac(row: dict[str, np.ndarray]) -> tuple[int, int | None]:
    """(i, j) of a HAC low row with obs = [goal(2), partial(1)]."""
    i = int(round(row["obs"][2] / 10.0))
    assert row["obs_next"][2] == pytest.approx(10.0 * (i + 1))
    np.testing.assert_array_equal(row["obs"][:2], row["obs_next"][:2])  # same goal in obs and obs_next
    np.testing.assert_allclose(row["act"], ACTIONS[i].astype(np.float32))
    return i, goal_index(row["obs"][:2])


@pytest.mark.parametrize("strategy,k", [("future", 2), ("future", 5), ("episode", 2), ("episode", 6)])
def test_hac_low_transitions_by_value(strategy: str, k: int) -> None:
    """Originals: reward 0/−1, done = reached (strict). HER copies: counts, j range, recomputed reward."""
    out = her.hac_low_transitions(low_episode(), CRIT, EPS, strategy, k, np.random.default_rng(3))
    originals: dict[int, dict] = {}
    copies: Counter = Counter()
    for row in rows(out):
        i, j = decode_hac(row)
        if j is None:
            assert i not in originals
            originals[i] = row
            expected = ORIG_REACHED[i]
        else:
            if strategy == "future":
                assert i + 1 <= j <= N - 1, (i, j)
            else:
                assert 0 <= j <= N - 1
            copies[i] += 1
            expected = pair_reached(i, j)
        assert row["rew"] == (0.0 if expected else -1.0), (i, j)
        assert row["done"] == (1.0 if expected else 0.0), (i, j)
    assert sorted(originals) == [0, 1, 2, 3]
    if strategy == "future":
        expected_counts = {i: min(k, N - 1 - i) for i in range(N)}
    else:
        expected_counts = {i: min(k, N) for i in range(N)}
    assert {i: copies[i] for i in range(N)} == expected_counts
    assert len(out["rew"]) == N + sum(expected_counts.values())


def test_hac_future_last_transition_gets_no_copy() -> None:
    """future, k = 3, n = 4: min(k, n − 1 − i) = 3, 2, 1, 0 copies of i = 0..3, each with j > i;
    so 6 copies, none of the last transition, beside the 4 originals."""
    for seed in range(20):
        out = her.hac_low_transitions(low_episode(), CRIT, EPS, "future", 3, np.random.default_rng(seed))
        decoded = [decode_hac(row) for row in rows(out)]
        copies = [(i, j) for i, j in decoded if j is not None]
        assert sorted(i for i, j in decoded if j is None) == [0, 1, 2, 3]
        assert Counter(i for i, _ in copies) == Counter({0: 3, 1: 2, 2: 1})  # i = N − 1 = 3: none
        assert all(j > i for i, j in copies), copies  # the current transition is excluded


def test_hac_index_draws_cover_range_with_replacement() -> None:
    """future: j ∈ {i+1..n−1} all appear, j = i never; draws are with replacement (duplicates occur)."""
    seen: dict[int, set] = {i: set() for i in range(N)}
    duplicates = 0
    for seed in range(200):
        src, dst = her.hac_goal_indices(N, "future", 3, np.random.default_rng(seed))
        for i in range(N):
            js = dst[src == i].tolist()
            seen[i].update(js)
            duplicates += len(js) != len(set(js))
    assert seen == {0: {1, 2, 3}, 1: {2, 3}, 2: {3}, 3: set()}
    assert duplicates > 0
    seen_ep: set = set()
    for seed in range(50):
        src, dst = her.hac_goal_indices(N, "episode", 3, np.random.default_rng(seed))
        seen_ep.update(dst[src == 0].tolist())
    assert seen_ep == {0, 1, 2, 3}  # episode includes j = i and earlier steps


def test_hac_single_step_episode() -> None:
    """n = 1: future gives no copies; episode gives one copy with j = 0 (reward 0, done)."""
    ep = her.LowEpisode(OBS[:2].copy(), ACTIONS[:1].copy(), ACHIEVED[:1].copy(), GOAL.copy())
    out = her.hac_low_transitions(ep, CRIT, EPS, "future", 3, np.random.default_rng(0))
    assert len(out["rew"]) == 1 and out["rew"][0] == -1.0 and out["done"][0] == 0.0
    out = her.hac_low_transitions(ep, CRIT, EPS, "episode", 3, np.random.default_rng(0))
    assert len(out["rew"]) == 2
    her_rows = [r for r in rows(out) if goal_index(r["obs"][:2]) == 0]
    assert len(her_rows) == 1 and her_rows[0]["rew"] == 0.0 and her_rows[0]["done"] == 1.0


def test_hac_low_uses_given_epsilon() -> None:
    """With ε = (0.5, 0.5) the original at step 2 (|Δ| = (0, 0.25)) is reached."""
    out = her.hac_low_transitions(low_episode(), CRIT, np.array([0.5, 0.5]), "future", 0, np.random.default_rng(0))
    assert out["rew"].tolist() == [-1.0, -1.0, 0.0, 0.0]
    assert out["done"].tolist() == [0.0, 0.0, 1.0, 1.0]


# =====================================================================================
# HiTS low level
# =====================================================================================

DT_MAX = 10.0
TAU_STEPS = 3.5                                       # max(1, ceil(3.5)) = 4 = N steps
TIME_LEFT = TAU_STEPS - np.arange(N + 1, dtype=np.float64)   # 3.5, 2.5, 1.5, 0.5, −0.5


def conv(t: float) -> float:
    """convert(t) = 2t/Δt_max − 1, by hand."""
    return 2.0 * t / DT_MAX - 1.0


def unconv(x: float) -> float:
    return (x + 1.0) * DT_MAX / 2.0


def decode_hits(row: dict[str, np.ndarray]) -> tuple[int, int | None]:
    """(i, j) of a HiTS low row with obs = [time, goal(2), partial(1)]."""
    i = int(round(row["obs"][3] / 10.0))
    assert row["obs_next"][3] == pytest.approx(10.0 * (i + 1))
    np.testing.assert_array_equal(row["obs"][1:3], row["obs_next"][1:3])
    np.testing.assert_allclose(row["act"], ACTIONS[i].astype(np.float32))
    return i, goal_index(row["obs"][1:3])


def test_hits_low_originals_by_value() -> None:
    """Reward 1 only at time up AND reached; done = time up; time obs = convert(time left)."""
    out = her.hits_low_transitions(low_episode(TIME_LEFT.copy()), CRIT, EPS, "future", 0,
                                   np.random.default_rng(0), DT_MAX)
    assert len(out["rew"]) == N
    assert out["rew"].tolist() == [0.0, 0.0, 0.0, 1.0]
    assert out["done"].tolist() == [0.0, 0.0, 0.0, 1.0]
    # 3.5 -> −0.3, 2.5 -> −0.5, 1.5 -> −0.7, 0.5 -> −0.9, −0.5 -> −1.1 (not clipped)
    np.testing.assert_allclose(out["obs"][:, 0], [-0.3, -0.5, -0.7, -0.9], atol=1e-6)
    np.testing.assert_allclose(out["obs_next"][:, 0], [-0.5, -0.7, -0.9, -1.1], atol=1e-6)
    np.testing.assert_allclose(out["obs"][:, 1:3], np.tile(GOAL, (N, 1)))


def test_hits_low_reached_early_but_not_at_deadline_gets_no_reward() -> None:
    """Subgoal reached at step 0 and 1 (achieved = g) but not at the deadline: all rewards 0, done at time up."""
    achieved = np.array([[1.0, 1.0], [1.0, 1.0], [0.0, 0.0], [0.0, 0.0]])
    ep = her.LowEpisode(OBS.copy(), ACTIONS.copy(), achieved, GOAL.copy(), TIME_LEFT.copy())
    out = her.hits_low_transitions(ep, CRIT, EPS, "future", 0, np.random.default_rng(0), DT_MAX)
    assert out["rew"].tolist() == [0.0, 0.0, 0.0, 0.0]
    assert out["done"].tolist() == [0.0, 0.0, 0.0, 1.0]


def test_hits_low_cut_episode_is_not_done() -> None:
    """An episode cut before its deadline (env done): no time-up, so done 0 and reward 0 everywhere."""
    ep = her.LowEpisode(OBS[:3].copy(), ACTIONS[:2].copy(), np.array([[1.0, 1.0], [1.0, 1.0]]), GOAL.copy(),
                        TIME_LEFT[:3].copy())
    out = her.hits_low_transitions(ep, CRIT, EPS, "future", 0, np.random.default_rng(0), DT_MAX)
    assert out["done"].tolist() == [0.0, 0.0]
    assert out["rew"].tolist() == [0.0, 0.0]


@pytest.mark.parametrize("seed", range(5))
def test_hits_timed_her_copies_by_value(seed: int) -> None:
    """k = 2, n = 4: m = 2(n−i)/n·k = 4, 3, 2, 1 exactly; j ∈ {i..n−1}; time relabeling; rewards."""
    out = her.hits_low_transitions(low_episode(TIME_LEFT.copy()), CRIT, EPS, "future", 2,
                                   np.random.default_rng(seed), DT_MAX)
    counts: Counter = Counter()
    n_orig = 0
    for row in rows(out):
        i, j = decode_hits(row)
        if j is None:
            n_orig += 1
            continue
        counts[i] += 1
        assert i <= j <= N - 1
        before, after = unconv(float(row["obs"][0])), unconv(float(row["obs_next"][0]))
        u = (j - i + 1) - before                       # time left before = j − i + 1 − u
        assert -1e-5 <= u < 1.0 + 1e-5
        assert after == pytest.approx(j - i - u, abs=1e-5)  # the same u in obs and obs_next
        if j == i:
            assert -1.0 - 1e-5 < after <= 1e-5        # time up: new time left in (−1, 0]
            assert row["rew"] == 1.0 and row["done"] == 1.0
        else:
            assert after > 0
            # even where achieved[i] is within ε of achieved[j] (pairs 0-1, 2-3): no reward before the deadline
            assert row["rew"] == 0.0 and row["done"] == 0.0
    assert n_orig == N
    assert {i: counts[i] for i in range(N)} == {0: 4, 1: 3, 2: 2, 3: 1}


def test_hits_timed_her_includes_current_transition() -> None:
    """Over many draws, j = i occurs for every i (unlike HAC future)."""
    seen_self = set()
    for seed in range(50):
        src, dst = her.hits_goal_indices(N, "future", 2, np.random.default_rng(seed))
        seen_self.update(int(i) for i, j in zip(src, dst) if i == j)
    assert seen_self == {0, 1, 2, 3}


def test_hits_timed_her_stochastic_rounding_expected_count() -> None:
    """k = 3, n = 4: m = 6, 4.5, 3, 1.5. Integer m exact; others ⌊m⌋ or ⌈m⌉ with mean m."""
    rng = np.random.default_rng(123)
    draws = {i: [] for i in range(N)}
    for _ in range(4000):
        src, _ = her.hits_goal_indices(N, "future", 3, rng)
        for i in range(N):
            draws[i].append(int(np.sum(src == i)))
    assert set(draws[0]) == {6}
    assert set(draws[2]) == {3}
    assert set(draws[1]) == {4, 5}
    assert set(draws[3]) == {1, 2}
    assert np.mean(draws[1]) == pytest.approx(4.5, abs=0.05)
    assert np.mean(draws[3]) == pytest.approx(1.5, abs=0.05)


def test_hits_only_j_equal_i_copies_are_time_up() -> None:
    """Across many episodes, every rewarded or done copy has j = i, and every j = i copy is rewarded."""
    for seed in range(30):
        out = her.hits_low_transitions(low_episode(TIME_LEFT.copy()), CRIT, EPS, "future", 3,
                                       np.random.default_rng(seed), DT_MAX)
        for row in rows(out):
            i, j = decode_hits(row)
            if j is None:
                continue
            assert (row["done"] == 1.0) == (i == j)
            assert (row["rew"] == 1.0) == (i == j)


def test_convert_time() -> None:
    np.testing.assert_allclose(her.convert_time(np.array([0.0, 5.0, 10.0, -0.5]), 10.0), [-1.0, 0.0, 1.0, -1.1])


# =====================================================================================
# TwoLevels helpers (hindsight action, subgoal mapping, low-level step end)
# =====================================================================================

def two_levels(timed: bool, low_budget: int = 3) -> TwoLevels:
    view = HierarchyView(
        name="toy", episode_length=100, low_obs_indices=(0, 2),
        subgoal_low=np.array([-2.0, -4.0]), subgoal_high=np.array([2.0, 4.0]),
        achieved_subgoal=lambda o: o[..., :2], norm_groups=((0,), (1,)), epsilon0=np.array([0.25, 0.25]),
        top_budget={"hac": 10, "hits": 10},
    )
    return TwoLevels(timed=timed, view=view, env_obs_dim=3, env_goal_dim=1, env_act_low=-np.ones(1),
                     env_act_high=np.ones(1), top_budget=10, low_budget=low_budget,
                     delta_t_max=DT_MAX if timed else 0.0, low_her_strategy="future", low_her_goals=3,
                     top_her_strategy="future", top_her_goals=3, child_failure_penalty=-10.0,
                     delta_t_aux_weight=0.0)


def test_hindsight_action_hits_time_and_goal() -> None:
    """τ = convert(e − u) = 2(4 − u)/10 − 1 with u the member stream's next U[0, 1) draw; goal
    normalised by the box (±2, ±4)."""
    lv = two_levels(timed=True)
    u = np.random.default_rng(3).random()
    out = lv.hindsight_action(np.array([1.0, -2.0]), 4, np.random.default_rng(3))
    np.testing.assert_allclose(out, [2 * (4 - u) / DT_MAX - 1, 0.5, -0.5])


def test_hindsight_action_clipped_to_unit_box() -> None:
    """An achieved goal outside the box, e − u > Δt_max and e − u < 0 are clipped to [−1, 1]."""
    lv = two_levels(timed=True)
    rng = np.random.default_rng(0)
    np.testing.assert_allclose(lv.hindsight_action(np.array([3.0, -8.0]), 12, rng), [1.0, 1.0, -1.0])
    np.testing.assert_allclose(lv.hindsight_action(np.array([0.0, 0.0]), 0, rng), [-1.0, 0.0, 0.0])


def test_hindsight_action_hac_has_no_time_and_draws_nothing() -> None:
    lv = two_levels(timed=False)
    rng = np.random.default_rng(0)
    before = rng.bit_generator.state
    np.testing.assert_allclose(lv.hindsight_action(np.array([1.0, 6.0]), 4, rng), [0.5, 1.0])
    assert rng.bit_generator.state == before


def test_subgoal_from_action() -> None:
    """HiTS action [τ, g]: flattened with delta_t_ach first; τ_steps = (τ+1)/2·Δt_max."""
    goal, tau_steps = two_levels(timed=True).subgoal_from_action(np.array([0.0, 0.5, -0.5]))
    np.testing.assert_allclose(goal, [1.0, -2.0])
    assert tau_steps == pytest.approx(5.0)
    goal, tau_steps = two_levels(timed=False).subgoal_from_action(np.array([-1.0, 1.0]))
    np.testing.assert_allclose(goal, [-2.0, 4.0])
    assert tau_steps == 0.0


def test_low_observation_time_left() -> None:
    lv = two_levels(timed=True)
    obs = lv.low_observation(np.array([0.5, 0.25]), np.array([7.0, 8.0, 9.0]), 2.5)
    np.testing.assert_allclose(obs, [-0.5, 0.5, 0.25, 7.0, 9.0])
    obs = two_levels(timed=False).low_observation(np.array([0.5, 0.25]), np.array([7.0, 8.0, 9.0]), 2.5)
    np.testing.assert_allclose(obs, [0.5, 0.25, 7.0, 9.0])


def test_subgoal_time_runs_down_only_in_hits_and_the_top_level_ends_at_its_budget() -> None:
    assert two_levels(timed=True).time_left_after_step(2.5) == 1.5
    assert two_levels(timed=False).time_left_after_step(0.0) == 0.0
    lv = two_levels(timed=False)  # top budget 10
    assert not lv.top_ended(9, False) and lv.top_ended(10, False) and lv.top_ended(1, True)


def test_low_step_end_hits() -> None:
    """HiTS: reaching early neither achieves nor ends; time up ends, achieved only if reached then."""
    lv = two_levels(timed=True)
    assert lv.low_step_end(True, 1, 0.5, False) == (False, False)
    assert lv.low_step_end(True, 2, 0.0, False) == (True, True)
    assert lv.low_step_end(False, 2, -0.5, False) == (False, True)
    assert lv.low_step_end(True, 1, 1.5, True) == (False, True)   # cut by env done before deadline


def test_low_step_end_hac() -> None:
    """HAC: reached ends at once; the budget test is n ≥ budget; env done ends."""
    lv = two_levels(timed=False, low_budget=3)
    assert lv.low_step_end(True, 1, 0.0, False) == (True, True)
    assert lv.low_step_end(False, 2, 0.0, False) == (False, False)
    assert lv.low_step_end(False, 3, 0.0, False) == (False, True)
    assert lv.low_step_end(False, 1, 0.0, True) == (False, True)


# =====================================================================================
# Top level
# =====================================================================================

DESIRED = np.array([1.0])
ENV_ACHIEVED = np.array([[0.0], [0.05], [0.95]])     # success only after subgoal 2 (|Δ| = 0.05 ≤ 0.1)
TOP_OBS = np.array([[1.0, 100.0 + t] for t in range(4)])   # [desired_goal, observation]
PENALTY = -10.0
W = 2.0


def env_goal_reached(achieved: np.ndarray, desired: np.ndarray) -> np.ndarray:
    """The env-goal test (≤, as env.compute_reward == 0)."""
    return np.all(np.abs(np.asarray(achieved) - np.asarray(desired)) <= 0.1, axis=-1)


# Hand-derived env-goal table: success[i] and reached(env_achieved[i], env_achieved[j]).
SUCCESS = [False, False, True]
TOP_PAIR = {frozenset({0, 1})}


def top_pair_reached(i: int, j: int) -> bool:
    return i == j or frozenset({i, j}) in TOP_PAIR


def top_episode(timed: bool, test_flags: list[bool]) -> her.TopEpisode:
    if timed:
        actions = np.array([[0.0, 0.1, 0.2], [0.5, 0.3, 0.4], [-0.5, 0.5, 0.6]])
        hindsight = np.array([[-0.2, -0.1, -0.2], [0.3, -0.3, -0.4], [-0.9, -0.5, -0.6]])
    else:
        actions = np.array([[0.1, 0.2], [0.3, 0.4], [0.5, 0.6]])
        hindsight = np.array([[-0.1, -0.2], [-0.3, -0.4], [-0.5, -0.6]])
    return her.TopEpisode(TOP_OBS.copy(), actions, hindsight, np.array([True, False, False]),
                          np.array(test_flags), ENV_ACHIEVED.copy(), DESIRED.copy())


def classify_top(out: dict[str, np.ndarray]) -> tuple[list, list, list]:
    """Split rows into testing (reward = penalty), hindsight-action (desired goal kept) and HER rows."""
    testing, hind, copies = [], [], []
    for row in rows(out):
        i = int(round(row["obs"][1] - 100.0))
        assert row["obs_next"][1] == pytest.approx(100.0 + i + 1)
        np.testing.assert_array_equal(row["obs"][:1], row["obs_next"][:1])
        if row["rew"] == PENALTY:
            testing.append((i, row))
        elif row["obs"][0] == np.float32(DESIRED[0]):
            hind.append((i, row))
        else:
            js = [j for j in range(3) if row["obs"][0] == np.float32(ENV_ACHIEVED[j, 0])]
            assert len(js) == 1
            copies.append((i, js[0], row))
    return testing, hind, copies


@pytest.mark.parametrize("timed", [False, True])
def test_top_testing_transitions(timed: bool) -> None:
    """Only test-flagged AND child-failed subgoals: reward = penalty exactly, original action, done = success."""
    ep = top_episode(timed, [True, True, False])    # 0: flagged but achieved; 2: failed but not flagged
    out = her.top_transitions(ep, env_goal_reached, "future", 3, np.random.default_rng(0), PENALTY, W, timed=timed)
    testing, _, _ = classify_top(out)
    assert [i for i, _ in testing] == [1]
    i, row = testing[0]
    assert row["rew"] == PENALTY           # no −1, no Δt term
    np.testing.assert_allclose(row["act"], ep.actions[1].astype(np.float32))
    assert row["done"] == 0.0
    np.testing.assert_array_equal(row["obs"], TOP_OBS[1].astype(np.float32))


@pytest.mark.parametrize("timed", [False, True])
def test_top_testing_transition_done_when_env_goal_reached(timed: bool) -> None:
    """A flagged subgoal whose child 'failed' while the env goal was reached gets done = True."""
    ep = top_episode(timed, [True, True, True])
    out = her.top_transitions(ep, env_goal_reached, "future", 0, np.random.default_rng(0), PENALTY, W, timed=timed)
    testing, _, _ = classify_top(out)
    assert sorted(i for i, _ in testing) == [1, 2]
    done = {i: row["done"] for i, row in testing}
    assert done == {1: 0.0, 2: 1.0}
    assert all(row["rew"] == PENALTY for _, row in testing)


@pytest.mark.parametrize("timed", [False, True])
def test_top_testing_transitions_without_bootstrap_end_their_target(timed: bool) -> None:
    """bootstrap_testing false (the HAC paper's γ = 0): every testing transition has done = True,
    whether the env goal was reached or not; every other transition is as with bootstrapping."""
    ep = top_episode(timed, [True, True, True])
    kept = her.top_transitions(ep, env_goal_reached, "future", 3, np.random.default_rng(0), PENALTY, W, timed=timed)
    ended = her.top_transitions(ep, env_goal_reached, "future", 3, np.random.default_rng(0), PENALTY, W, timed=timed,
                                bootstrap_testing=False)
    testing_kept, hind_kept, copies_kept = classify_top(kept)
    testing, hind, copies = classify_top(ended)
    assert {i: row["done"] for i, row in testing_kept} == {1: 0.0, 2: 1.0}
    assert {i: row["done"] for i, row in testing} == {1: 1.0, 2: 1.0}
    for (i, a), (j, b) in zip(testing_kept, testing):
        assert i == j and all(np.array_equal(a[k], b[k]) for k in a if k != "done")
    for x, y in ((hind_kept, hind), (copies_kept, copies)):
        assert len(x) == len(y) and all(np.array_equal(a[-1][k], b[-1][k]) for a, b in zip(x, y) for k in a[-1])


def test_the_config_option_reaches_the_top_levels_transitions() -> None:
    """``bootstrap_testing_transitions: false`` in a run's configuration ends its testing transitions."""
    for flag, done in ((True, 0.0), (False, 1.0)):
        cfg = resolve("drawbridge", "hac", {"bootstrap_testing_transitions": flag})
        env = envs.make(cfg.env)
        hier = levels.two_levels(cfg, envs.hierarchy_view(cfg.env), env)
        assert hier.bootstrap_testing_transitions is flag
        out = hier.top_transitions(top_episode(False, [True, True, False]), env_goal_reached, np.random.default_rng(0))
        penalised = out["rew"] == np.float32(cfg.child_failure_penalty)
        assert cfg.child_failure_penalty < -1 and penalised.sum() == 1  # subgoal 1: flagged, not achieved
        assert out["done"][penalised].tolist() == [done]


def test_top_hindsight_action_transitions_hac() -> None:
    """Original action if the child achieved, else its achieved goal; reward 0/−1 from the env goal."""
    ep = top_episode(False, [False, False, False])
    out = her.top_transitions(ep, env_goal_reached, "future", 0, np.random.default_rng(0), PENALTY, 0.0, timed=False)
    testing, hind, copies = classify_top(out)
    assert testing == [] and copies == []
    assert [i for i, _ in hind] == [0, 1, 2]
    expected_act = [ep.actions[0], ep.hindsight_actions[1], ep.hindsight_actions[2]]
    for (i, row), act in zip(hind, expected_act):
        np.testing.assert_allclose(row["act"], act.astype(np.float32))
        assert row["rew"] == (0.0 if SUCCESS[i] else -1.0)
        assert row["done"] == (1.0 if SUCCESS[i] else 0.0)


def test_top_hindsight_action_reward_not_recomputed_hits() -> None:
    """HiTS: the hindsight-action row keeps −w(τ_orig+1)/2 although the stored τ is the hindsight one."""
    ep = top_episode(True, [False, False, False])
    out = her.top_transitions(ep, env_goal_reached, "future", 0, np.random.default_rng(0), PENALTY, W, timed=True)
    _, hind, _ = classify_top(out)
    got = {i: (row["rew"], row["act"]) for i, row in hind}
    # i=0: achieved, τ=0 -> −1 − 2·0.5 = −2
    # i=1: failed, stored τ = 0.3 but reward from τ = 0.5 -> −1 − 2·0.75 = −2.5 (not −2.3)
    # i=2: failed, env goal reached, reward from τ = −0.5 -> 0 − 2·0.25 = −0.5 (not −0.1)
    assert got[0][0] == pytest.approx(-2.0)
    assert got[1][0] == pytest.approx(-2.5)
    assert got[2][0] == pytest.approx(-0.5)
    np.testing.assert_allclose(got[1][1], [0.3, -0.3, -0.4], atol=1e-7)
    np.testing.assert_allclose(got[2][1], [-0.9, -0.5, -0.6], atol=1e-7)


@pytest.mark.parametrize("timed", [False, True])
@pytest.mark.parametrize("seed", range(4))
def test_top_her_copies_by_value(timed: bool, seed: int) -> None:
    """HER copies: goal = env_achieved[j], j > i (future), count min(k, m−1−i), hindsight action,
    reward/done recomputed against the new goal, Δt penalty from the copy's (hindsight) τ."""
    ep = top_episode(timed, [True, True, False])
    out = her.top_transitions(ep, env_goal_reached, "future", 3, np.random.default_rng(seed), PENALTY, W, timed=timed)
    _, _, copies = classify_top(out)
    hind_act = [ep.actions[0], ep.hindsight_actions[1], ep.hindsight_actions[2]]
    counts: Counter = Counter()
    for i, j, row in copies:
        counts[i] += 1
        assert i < j <= 2
        np.testing.assert_allclose(row["act"], hind_act[i].astype(np.float32))
        reached = top_pair_reached(i, j)
        aux = -W * (hind_act[i][0] + 1.0) / 2.0 if timed else 0.0
        assert row["rew"] == pytest.approx((0.0 if reached else -1.0) + aux, abs=1e-6), (i, j)
        assert row["done"] == (1.0 if reached else 0.0)
        np.testing.assert_allclose(row["obs"][1:], TOP_OBS[i, 1:])
    assert {i: counts[i] for i in range(3)} == {0: 2, 1: 1, 2: 0}


def test_top_her_episode_strategy_counts() -> None:
    ep = top_episode(False, [False, False, False])
    out = her.top_transitions(ep, env_goal_reached, "episode", 5, np.random.default_rng(1), PENALTY, 0.0)
    _, hind, copies = classify_top(out)
    assert len(hind) == 3
    assert Counter(i for i, _, _ in copies) == Counter({0: 3, 1: 3, 2: 3})   # min(k, m) = 3
    for i, j, row in copies:
        assert row["rew"] == (0.0 if top_pair_reached(i, j) else -1.0)


def test_top_hac_no_time_penalty() -> None:
    """HAC top (timed=False) ignores the Δt weight: each reward is exactly 0/−1 from the env goal alone.

    By hand (the timed formula would subtract W·(a₀ + 1)/2 = a₀ + 1, between 0.5 and 1.5 for these actions):
    hindsight-action rows: SUCCESS = (F, F, T) -> −1, −1, 0;
    HER copies (future, k = 3, m = 3 -> 2 copies of i = 0, 1 of i = 1, j > i): (0, 1) -> 0 (|0 − 0.05| ≤ 0.1),
    (0, 2) -> −1 (|0 − 0.95|), (1, 2) -> −1 (|0.05 − 0.95|)."""
    ep = top_episode(False, [False, False, False])
    expected = {(0, 1): 0.0, (0, 2): -1.0, (1, 2): -1.0}
    seen: set = set()
    for seed in range(10):  # the draws of j differ by seed; together they cover every (i, j) pair
        out = her.top_transitions(ep, env_goal_reached, "future", 3, np.random.default_rng(seed), PENALTY, W,
                                  timed=False)
        testing, hind, copies = classify_top(out)
        assert testing == []   # nothing test-flagged
        assert [(i, row["rew"]) for i, row in hind] == [(0, -1.0), (1, -1.0), (2, 0.0)]
        assert sorted(i for i, _, _ in copies) == [0, 0, 1]
        for i, j, row in copies:
            assert row["rew"] == expected[(i, j)], (seed, i, j, row["rew"])
            assert row["done"] == (1.0 if expected[(i, j)] == 0.0 else 0.0), (seed, i, j)
            seen.add((i, j))
        # the weight changes nothing at all: the same rows as with W = 0
        plain = her.top_transitions(ep, env_goal_reached, "future", 3, np.random.default_rng(seed), PENALTY, 0.0,
                                    timed=False)
        assert out.keys() == plain.keys() and all(np.array_equal(out[key], plain[key]) for key in out)
    assert seen == set(expected)
