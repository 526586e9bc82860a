"""``asrd top-values``: the top level's buffer by kind, on hand-built rows and on real short runs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from asrd import top_values as tv
from asrd.config import resolve
from asrd.replay import ReplayBuffer
from asrd.trainer import Trainer, load_trainer, train
from asrd_cli.main import app

PENALTY = -5.0  # Drawbridge HAC's top budget is 5 (spec §6.1)


@pytest.fixture(scope="module")
def runs_by_bootstrap(tmp_path_factory: pytest.TempPathFactory) -> dict[bool, Path]:
    """Two short Drawbridge HAC runs, penalties bootstrapped (the original) and not (the HAC paper)."""
    out = {}
    for bootstrap in (True, False):
        cfg = resolve("drawbridge", "hac", {"steps": 1500, "bootstrap_testing_transitions": bootstrap},
                      [{"seed": 0}, {"seed": 1}])
        out[bootstrap] = tmp_path_factory.mktemp(f"bootstrap_{bootstrap}")
        train(cfg, out[bootstrap])
    return out


def _fill(buffer: ReplayBuffer, rew: list[float], done: list[float], rng: np.random.Generator) -> None:
    """Replace the buffer's rows with ``len(rew)`` rows of random states and actions."""
    n = len(rew)
    buffer.size = buffer.cursor = 0
    rows = {k: rng.uniform(-1, 1, (n, *shape)).astype(dtype) for k, (shape, dtype) in buffer.fields.items()}
    rows["rew"], rows["done"] = np.asarray(rew, np.float32), np.asarray(done, np.float32)
    buffer.add(rows)


def _hand_built(run: Path) -> Trainer:
    """The run's trainer with hand-built top-level rows: member 0 has 10, member 1 has 7."""
    trainer = load_trainer(run)
    rng = np.random.default_rng(3)
    _fill(trainer.members[0].replay_top, [PENALTY] * 5 + [-1.0] * 4 + [0.0], [1, 1, 0, 0, 0, 0, 0, 0, 0, 1], rng)
    _fill(trainer.members[1].replay_top, [PENALTY] * 2 + [-1.0] * 2 + [0.0] * 3, [1, 1, 0, 0, 1, 1, 1], rng)
    return trainer


def test_kinds_shares_and_exact_targets_on_hand_built_rows(runs_by_bootstrap: dict[bool, Path]) -> None:
    m0, m1 = tv.top_values(_hand_built(runs_by_bootstrap[True]))
    assert {k: (v.rows, v.done_share) for k, v in m0.kinds.items()} == {
        "penalty": (5, 0.4), "step": (4, 0.0), "goal": (1, 1.0)}
    assert [m0.kinds[k].share for k in tv.KINDS] == [0.5, 0.4, 0.1]
    assert {k: v.rows for k, v in m1.kinds.items()} == {"penalty": 2, "step": 2, "goal": 3}
    assert m0.env_steps == m1.env_steps == 1500 and (m0.seed, m1.seed) == (0, 1)
    # done rows are not bootstrapped: their target is their reward, exactly
    assert m1.kinds["penalty"].target == PENALTY and m0.kinds["goal"].target == m1.kinds["goal"].target == 0.0
    # a bootstrapped row's target is its reward plus γ times the soft value of the next state
    assert m0.kinds["step"].target != -1.0 and np.isfinite(m0.kinds["step"].target)
    assert m0.target_gap == m0.kinds["step"].target - m0.kinds["penalty"].target


def test_rows_in_several_chunks_give_the_same_q(runs_by_bootstrap: dict[bool, Path],
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    trainer = _hand_built(runs_by_bootstrap[True])
    whole = tv.top_values(trainer)
    monkeypatch.setattr(tv, "CHUNK_ROWS", 3)  # member 1's 7 rows end inside the third chunk: padded rows
    chunked = tv.top_values(trainer)
    for a, b in zip(whole, chunked):
        for k in tv.KINDS:
            assert (a.kinds[k].rows, a.kinds[k].done_share) == (b.kinds[k].rows, b.kinds[k].done_share)
            assert a.kinds[k].q == pytest.approx(b.kinds[k].q, rel=1e-6)  # float32 matmuls of other batch sizes
            if a.kinds[k].done_share == 1.0:
                assert a.kinds[k].target == b.kinds[k].target


def test_an_empty_member_is_left_out(runs_by_bootstrap: dict[bool, Path]) -> None:
    trainer = _hand_built(runs_by_bootstrap[True])
    trainer.members[0].replay_top.size = 0
    assert [mv.member for mv in tv.top_values(trainer)] == [1]


def test_terminal_penalties_target_the_penalty_alone(runs_by_bootstrap: dict[bool, Path]) -> None:
    for bootstrap, run in runs_by_bootstrap.items():
        for mv in tv.top_values(load_trainer(run)):
            pen = mv.kinds["penalty"]
            assert pen.rows >= 1, "these short runs fail at least one subgoal test per member"
            if bootstrap:  # the original: done is the top level's own success, rare this early
                assert pen.done_share < 1.0 and pen.target != PENALTY
            else:  # the HAC paper's γ = 0
                assert pen.done_share == 1.0 and pen.target == PENALTY


def test_cli_prints_the_table_and_writes_the_csv(runs_by_bootstrap: dict[bool, Path], tmp_path: Path) -> None:
    out = tmp_path / "values.csv"
    result = CliRunner().invoke(app, ["top-values", str(runs_by_bootstrap[False]), "--csv", str(out)],
                                env={"COLUMNS": "160"})
    assert result.exit_code == 0, result.output
    assert "penalty -5" in result.output and "1,500" in result.output
    lines = out.read_text().splitlines()
    assert lines[0] == "member,seed,env_steps,kind,rows,share,done_share,q,target"
    assert [line.split(",")[3] for line in lines[1:]] == list(tv.KINDS) * 2
    penalty_rows = [line.split(",") for line in lines[1:] if line.split(",")[3] == "penalty"]
    assert all(float(r[6]) == 1.0 and float(r[8]) == PENALTY for r in penalty_rows)


def test_cli_names_the_bad_run_folder(tmp_path: Path) -> None:
    result = CliRunner().invoke(app, ["top-values", str(tmp_path / "nowhere")])
    assert result.exit_code != 0
    assert result.output.strip().splitlines() == [f"error: run_dir: {tmp_path / 'nowhere'} is not a run folder (no config.yaml)"]
