"""Phase-by-phase statistics of a member on a hand-built run folder, checked by hand."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from asrd import runs
from asrd.experiments.results import diagnose
from asrd.experiments.results.aggregate import MemberRef

# member 0: (env_steps, eval_success, train_success, n_subgoals); member 1 evaluates at 0.5 once
ROWS = {0: [(250, 1.0, 0.5, 2.0), (500, 0.0, 0.25, 4.0), (750, 1.0, 1.0, 3.0), (1000, 1.0, 0.75, 5.0)],
        1: [(250, 0.5, 0.0, 1.0), (500, 0.0, 0.0, 1.0), (750, 0.0, 0.0, 1.0), (1000, 0.0, 0.0, 1.0)]}
# ended high-level actions of member 0: env step, reached, achieved - subgoal, epsilon
SUBGOALS = [(100, True, (3, 4, 0), (0.1, 0.2, 0.3)), (200, False, (0, 0, 0), (0.1, 0.2, 0.3)),
            (300, False, (1, 0, 0), (0.1, 0.2, 0.3)), (600, True, (0, 6, 8), (0.3, 0.2, 0.1)),
            (900, True, (0, 0, -2), (0.3, 0.2, 0.1))]


@pytest.fixture()
def run_dir(tmp_path: Path) -> Path:
    rows = [{"member": m, "round": i + 1, "env_steps": s, "train_episodes": i + 1, "eval_success": ev,
             "train_success": tr, "eval_return": -float(s), "n_subgoals": ns, "mean_subgoal_distance": 0.0,
             "steps_per_s": 1.0, "wall_time_s": 1.0, "eps_0": 0.1, "eps_1": 0.2, "eps_2": 0.3}
            for m, member_rows in ROWS.items() for i, (s, ev, tr, ns) in enumerate(member_rows)]
    runs.write_metrics(tmp_path, rows, 3)
    runs.write_subgoal_part(tmp_path, 1, {
        "member": np.zeros(len(SUBGOALS), np.int16),
        "env_step": np.array([s[0] for s in SUBGOALS], np.int64),
        "achieved": np.array([s[1] for s in SUBGOALS], bool),
        "delta": np.array([s[2] for s in SUBGOALS], np.float32),
        "epsilon": np.array([s[3] for s in SUBGOALS], np.float32)})
    return tmp_path


def ref(run_dir: Path, index: int) -> MemberRef:
    return MemberRef(run_dir, index, "drawbridge", "hac", 1000, {"seed": index})


def test_two_phases_by_hand(run_dir: Path) -> None:
    first, second = diagnose.member_phases(ref(run_dir, 0), phases=2)
    assert (first.lo, first.hi, second.lo, second.hi) == (0, 500, 500, 1000)
    # the evaluation at step 500 opens the second phase; the one at the last step closes it
    assert first.evaluations == 1 and second.evaluations == 3
    assert first.eval_success == pytest.approx(100.0) and second.eval_success == pytest.approx(200 / 3)
    assert first.train_success == pytest.approx(50.0) and second.train_success == pytest.approx(200 / 3)
    assert first.subgoals_per_eval_episode == pytest.approx(2.0) and second.subgoals_per_eval_episode == pytest.approx(4.0)
    assert first.subgoals_reached == pytest.approx(100 / 3) and second.subgoals_reached == pytest.approx(100.0)
    assert first.steps_per_subgoal == pytest.approx(500 / 3) and second.steps_per_subgoal == pytest.approx(250.0)
    assert first.epsilon == pytest.approx((0.1, 0.2, 0.3)) and second.epsilon == pytest.approx((0.3, 0.2, 0.1))
    # |delta| < ε per dimension: (3, 4, 0), (0, 0, 0), (1, 0, 0) against (0.1, 0.2, 0.3); then
    # (0, 6, 8), (0, 0, 2) against (0.3, 0.2, 0.1)
    assert first.within_epsilon == pytest.approx((100 / 3, 200 / 3, 100.0))
    assert second.within_epsilon == pytest.approx((100.0, 50.0, 0.0))
    assert first.distance == pytest.approx((5 + 0 + 1) / 3) and second.distance == pytest.approx((10 + 2) / 2)
    # only evaluations that failed in every episode: none in the first phase, the one at step 500 in the second
    assert math.isnan(first.failed_eval_return) and second.failed_eval_return == pytest.approx(-500.0)


def test_a_member_without_subgoal_records_has_no_subgoal_statistics(run_dir: Path) -> None:
    first, _ = diagnose.member_phases(ref(run_dir, 1), phases=2)
    assert first.eval_success == pytest.approx(50.0)
    assert math.isnan(first.subgoals_reached) and math.isnan(first.distance) and first.epsilon == ()


def test_cell_phases_average_the_members(run_dir: Path) -> None:
    both = diagnose.cell_phases([ref(run_dir, 0), ref(run_dir, 1)], phases=2)
    assert both[0].eval_success == pytest.approx((100 + 50) / 2)
    assert both[1].eval_success == pytest.approx((200 / 3 + 0) / 2)
    assert both[0].evaluations == 2 and both[1].evaluations == 6
    # subgoal statistics: only member 0 has records, and the mean skips the member without
    assert both[0].subgoals_reached == pytest.approx(100 / 3)
    assert both[0].epsilon == pytest.approx((0.1, 0.2, 0.3))
    assert both[1].within_epsilon == pytest.approx((100.0, 50.0, 0.0))
    assert both[1].failed_eval_return == pytest.approx((-500 + (-500 - 750 - 1000) / 3) / 2)


def test_final_success_over_moving_windows_and_all_or_nothing(run_dir: Path) -> None:
    m0 = ref(run_dir, 0)
    assert diagnose.final_success_over(m0, 0.3) == pytest.approx(100.0)  # steps 750 and 1000
    assert diagnose.final_success_over(m0, 0.6) == pytest.approx(200 / 3)  # 500, 750 and 1000
    assert diagnose.all_or_nothing([m0])
    assert not diagnose.all_or_nothing([m0, ref(run_dir, 1)])  # member 1 once succeeded in half its episodes


def test_the_phase_table_has_one_row_per_phase_and_the_header_s_columns(run_dir: Path) -> None:
    lines = diagnose.phase_table(diagnose.member_phases(ref(run_dir, 0), phases=2))
    n_columns = diagnose.PHASE_TABLE_HEADER[0].count("|")
    assert len(lines) == 2 and all(line.count("|") == n_columns for line in lines)
    assert lines[0] == "| 0–500 | 100.0 (1) | 50.0 | 33.3 | 33.3, 66.7, 100.0 | 166.7 | 2.00 | — | 0.100, 0.200, 0.300 | 2.000 |"


def test_within_epsilon_is_left_out_where_an_epsilon_group_spans_dimensions(tmp_path: Path) -> None:
    runs.write_metrics(tmp_path, [{"member": 0, "round": 1, "env_steps": 1000, "train_episodes": 1, "eval_success": 1.0,
                                   "train_success": 1.0, "eval_return": -1.0, "n_subgoals": 1.0,
                                   "mean_subgoal_distance": 0.0, "steps_per_s": 1.0, "wall_time_s": 1.0}], 0)
    runs.write_subgoal_part(tmp_path, 1, {  # a 3-dim subgoal, ε for the groups (0, 1) and (2,)
        "member": np.zeros(2, np.int16), "env_step": np.array([100, 900], np.int64), "achieved": np.array([True, False]),
        "delta": np.array([(0.1, 0.1, 0.0), (1.0, 0.0, 0.0)], np.float32), "epsilon": np.full((2, 2), 0.5, np.float32)})
    [phase] = diagnose.member_phases(ref(tmp_path, 0), phases=1)
    assert phase.within_epsilon == () and phase.subgoals_reached == pytest.approx(50.0)
    assert diagnose.within_text(phase) == "—"


# learner.csv of member 0: (env_steps, level, grad_steps, alpha, q, target, td_rms, log_prob)
LEARNER = [(250, "top", 0, math.nan, math.nan, math.nan, math.nan, math.nan), (250, "low", 10, 0.5, -2.0, -2.5, 1.0, 3.0),
           (500, "top", 30, 0.2, -8.0, -9.0, 2.0, 1.0), (500, "low", 30, 0.5, -6.0, -6.5, 3.0, 5.0),
           (750, "top", 10, 0.6, -4.0, -5.0, 4.0, 2.0), (1000, "low", 20, 0.4, -1.0, -1.0, 0.0, -1.0)]


def test_learner_phases_weight_each_row_by_its_gradient_steps(run_dir: Path) -> None:
    columns = runs.LEARNER_COLUMNS[1:]
    runs.write_learner(run_dir, [{"member": 0, **dict(zip(columns, row))} for row in LEARNER]
                       + [{"member": 1, **dict(zip(columns, (250, "low", 99, 9.0, 9.0, 9.0, 9.0, 9.0)))}])
    top0, low0, top1, low1 = diagnose.learner_phases(ref(run_dir, 0), phases=2)
    assert [(p.level, p.lo, p.grad_steps) for p in (top0, low0, top1, low1)] == [
        ("top", 0, 0), ("low", 0, 10), ("top", 500, 40), ("low", 500, 50)]
    assert math.isnan(top0.q) and math.isnan(top0.td_rms)  # a level without gradient steps in the phase
    assert (low0.alpha, low0.q, low0.target, low0.td_rms, low0.log_prob) == pytest.approx((0.5, -2.0, -2.5, 1.0, 3.0))
    # rows at steps 500 and 750: weights 30 and 10
    assert top1.q == pytest.approx((30 * -8.0 + 10 * -4.0) / 40) and top1.alpha == pytest.approx((30 * 0.2 + 10 * 0.6) / 40)
    assert top1.td_rms == pytest.approx(math.sqrt((30 * 4.0 + 10 * 16.0) / 40))
    assert low1.log_prob == pytest.approx((30 * 5.0 + 20 * -1.0) / 50) and low1.target == pytest.approx((30 * -6.5 + 20 * -1.0) / 50)
    table = diagnose.learner_table([top0, top1])
    assert table[0].startswith("| 0–500 | top | 0 | — | — |") and "| -7.00 |" in table[1]


def test_a_run_without_learner_records_has_no_learner_phases(run_dir: Path) -> None:
    assert diagnose.learner_phases(ref(run_dir, 0)) == []


def test_cell_learner_phases_average_the_members_that_have_records(run_dir: Path, tmp_path_factory: pytest.TempPathFactory) -> None:
    columns = runs.LEARNER_COLUMNS[1:]
    runs.write_learner(run_dir, [{"member": m, **dict(zip(columns, (500, "top", n, 0.1, q, q, td, 1.0)))}
                                 for m, n, q, td in ((0, 10, -2.0, 3.0), (1, 30, -4.0, 1.0))])
    old = tmp_path_factory.mktemp("old")  # a member of a run without learner.csv is left out
    top, _ = diagnose.cell_learner_phases([ref(run_dir, 0), ref(run_dir, 1), ref(old, 0)], phases=1)
    assert top.grad_steps == 40 and top.q == pytest.approx(-3.0) and top.td_rms == pytest.approx(2.0)
    assert diagnose.cell_learner_phases([ref(old, 0)]) == []
