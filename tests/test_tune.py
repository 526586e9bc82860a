"""asrd tune-q: successive halving over quantile orders, stopping members, one-line errors."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from asrd.config import resolve
from asrd.experiments.results import aggregate
from asrd.experiments.sweeps import cost, grid
from asrd.experiments.report import build as report
from asrd.experiments.studies import tune
from asrd.experiments.sweeps.spec import load_spec
from asrd.trainer import Trainer, load_trainer, read_run_config
from asrd_cli.main import app
from test_trainer import assert_same, member_view

TINY = {"steps": 3000, "test_frequency": 1, "n_test_episodes": 1, "checkpoint_every": 4,
        "low.batch_size": 64, "top.batch_size": 32, "low.grad_steps_per_env_step": 0.05,
        "top.grad_steps_per_env_step": 0.05, "low.learning_starts": 0, "top.learning_starts": 0}


def test_survivors_keep_the_better_half_then_the_best_with_ties_broken_by_distance() -> None:
    rung0 = {0: (0.2, 1.0), 1: (0.5, 2.0), 2: (0.5, 1.0), 3: (0.1, 0.1), 4: (float("nan"), 0.0)}
    after0 = tune.survivors(range(5), rung0, last_rung=False)
    assert after0 == [0, 1, 2]  # 2 beats 1 on distance; 3 and 4 (no evaluation yet) stop
    rung1 = {0: (0.9, 5.0), 1: (0.9, 4.0), 2: (0.3, 0.0)}
    assert tune.survivors(after0, rung1, last_rung=True) == [1]


def _rows(member: int, steps: list[int], success: float, distance: float) -> list[dict[str, float]]:
    return [{"member": member, "env_steps": s, "eval_success": success, "mean_subgoal_distance": distance}
            for s in steps]


def test_the_tuner_stops_the_members_of_the_rejected_candidates_at_each_rung() -> None:
    plan = tune.TunePlan("drawbridge", "hac", quantiles=(0.1, 0.25, 0.5), seeds=(0, 1), rungs=(0.5, 0.75),
                         steps=1000, overrides=TINY)
    trainer = Trainer(plan.config())
    tuner = tune.Tuner(plan, trainer)
    assert tuner.rung_steps == [500, 750]
    # hand-built evaluations: candidate 2 (members 4, 5) is best at rung 0.5, candidate 0 (members 0, 1) worst;
    # at rung 0.75 candidate 1 beats candidate 2; rows past a rung's window do not count for it
    succ = {0: [(0.0, 0.0), (0.0, 0.0)], 1: [(0.5, 0.4), (0.9, 0.9)], 2: [(0.6, 0.3), (0.6, 0.3)]}
    for c, per_seed in succ.items():
        for j, (at_500, at_750) in enumerate(per_seed):
            m = 2 * c + j
            trainer.metrics += _rows(m, [440, 460, 500], at_500, 1.0) + _rows(m, [700, 750], at_750, 1.0)
            trainer.metrics += _rows(m, [760], 1.0, 0.0)
    for m in trainer.members:
        m.total_step = 499
    tuner.apply_rungs()
    assert tuner.rungs == [] and len(trainer.active_members()) == 6  # rung not reached by every member
    assert trainer.hold_at == 500  # the members that get there first wait for the others
    for m in trainer.members:
        m.total_step = 510
    tuner.apply_rungs()
    assert tuner.rungs[0].kept == [1, 2]
    assert tuner.rungs[0].scores[0] == (0.0, 1.0)
    assert [m.index for m in trainer.active_members()] == [2, 3, 4, 5]
    trainer.members[2].total_step = 760
    tuner.apply_rungs()
    assert len(tuner.rungs) == 1  # members 3, 4, 5 have not reached 750 yet
    assert trainer.hold_at == 750 and [m.index for m in trainer.training_members()] == [3, 4, 5]
    trainer.members[3].stop_reason = "member 3 (seed 1): non-finite loss"  # a failed member holds up no rung
    for m in trainer.members[4:]:
        m.total_step = 751
    tuner.apply_rungs()
    assert tuner.rungs[1].kept == [1]
    assert tuner.rungs[1].scores[1] == pytest.approx((0.65, 1.0))
    assert [m.index for m in trainer.active_members()] == [2]
    assert [m.step_budget for m in trainer.members] == [510, 510] + [trainer.cfg.steps] * 2 + [751, 751]
    assert trainer.hold_at is None  # the chosen candidate runs to the end


def _opt_steps(trainer: Trainer, i: int) -> list[np.ndarray]:
    return [sac_opt.step_count[rows].clone().numpy() for sac in (trainer.low, trainer.top)
            for sac_opt, rows in ((sac.actor_opt, slice(i, i + 1)), (sac.critic_opt, slice(2 * i, 2 * i + 2)))]


def test_a_stopped_member_takes_no_more_steps_and_the_others_are_unchanged_by_it() -> None:
    both = Trainer(resolve("drawbridge", "hac", TINY, [{"seed": 3, "quantile": 0.3, "window": 5}, {"seed": 4}]))
    both.run(stop_after_rounds=3)
    both.end_budget(1)
    steps, grads = both.members[1].total_step, _opt_steps(both, 1)
    rows = len([r for r in both.metrics if r["member"] == 1])
    assert grads[0].max() > 0, "member 1 must have learned before it stopped"
    both.run()
    assert both.members[1].total_step == steps
    for before, after in zip(grads, _opt_steps(both, 1)):
        np.testing.assert_array_equal(before, after)
    assert len([r for r in both.metrics if r["member"] == 1]) == rows  # and no more evaluations
    alone = Trainer(resolve("drawbridge", "hac", TINY, [{"seed": 3, "quantile": 0.3, "window": 5}]))
    alone.run()
    assert both.members[0].total_step == TINY["steps"]
    assert_same(member_view(alone, 0), member_view(both, 0))


TIMING = ("steps_per_s", "wall_time_s")


def _own_rows(rows: list[dict], member: int) -> list[dict]:
    return [{k: v for k, v in r.items() if k not in TIMING} for r in rows if r["member"] == member]


def test_a_held_member_sits_out_rounds_and_ends_as_if_it_had_never_been_held() -> None:
    from asrd import runs

    members = [{"seed": 3, "quantile": 0.3, "window": 5}, {"seed": 4}]
    held = Trainer(resolve("drawbridge", "hac", TINY, members))
    held.hold_at = 1600  # seed 4 gets there one episode before seed 3 does
    while held.training_members():
        held.run(stop_after_rounds=1)
    episode = held.levels.top_budget * held.levels.low_budget  # the longest episode, in env steps
    assert all(1600 <= m.total_step < 1600 + episode for m in held.members)  # at most one episode past it
    episodes = sorted(m.train_episodes for m in held.members)
    assert episodes[0] < episodes[1] == held.round, "one member must have sat out rounds"
    first = min(held.members, key=lambda m: m.train_episodes)
    before = (first.total_step, _opt_steps(held, first.index), len(_own_rows(held.metrics, first.index)))
    assert first.train_episodes % TINY["test_frequency"] == 0  # so an evaluation would fall due every round
    held.run(stop_after_rounds=3)  # every member held: no round runs
    after = (first.total_step, _opt_steps(held, first.index), len(_own_rows(held.metrics, first.index)))
    assert held.round == episodes[1] and before[0] == after[0] and before[2] == after[2]
    for b, a in zip(before[1], after[1]):
        np.testing.assert_array_equal(b, a)
    held.hold_at = None
    held.run()
    free = Trainer(resolve("drawbridge", "hac", TINY, members))
    free.run()
    for i in range(2):
        assert_same(member_view(free, i), member_view(held, i))
        assert runs.same_rows(_own_rows(held.metrics, i), _own_rows(free.metrics, i))  # rounds included
        assert runs.same_rows([r for r in held.learner_rows if r["member"] == i],
                              [r for r in free.learner_rows if r["member"] == i])


def test_tune_q_chooses_one_order_and_its_members_equal_a_run_without_the_others(tmp_path: Path) -> None:
    out = tmp_path / "tune"
    result = CliRunner().invoke(app, ["tune-q", "--env", "drawbridge", "--algo", "hac", "--quantiles", "0.1,0.5",
                                      "--seeds", "0", "--rungs", "0.5", "--out", str(out)]
                                + [f"--set={k}={v}" for k, v in TINY.items()])
    assert result.exit_code == 0, result.output
    info = json.loads((out / "tune.json").read_text())
    assert info["chosen_quantile"] in (0.1, 0.5)
    assert info["agent_env_steps"] < info["full_grid_agent_env_steps"] == 2 * TINY["steps"]
    assert set(info["rung_scores"][0]["scores"]) == {"0.1", "0.5"}
    assert "chosen q" in (out / "tune.md").read_text()
    chosen = [0.1, 0.5].index(info["chosen_quantile"])
    resumed = tune.tune(tune.TunePlan("drawbridge", "hac", (0.1, 0.5), (0,), (0.5,), None, TINY), out)
    assert resumed.chosen == chosen  # a finished tuning reads back the same decisions
    tuned = load_trainer(out / "run")
    alone = Trainer(resolve("drawbridge", "hac", TINY, [{"seed": 0, "quantile": info["chosen_quantile"]}]))
    alone.run()
    # a trainer loaded from a checkpoint holds its replay in buffers of another allocated size: compare
    # the networks, optimiser moments, ASRD window and metrics
    def learned(view: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        return {k: v for k, v in view.items() if not k.startswith("replay_")}

    assert_same(learned(member_view(alone, 0)), learned(member_view(tuned, chosen)))


def test_a_finished_tuning_rebuilds_its_tables_from_the_run_folder_without_checkpoints(tmp_path: Path) -> None:
    out = tmp_path / "tune"
    args = ["tune-q", "--env", "drawbridge", "--algo", "hac", "--quantiles", "0.1,0.5,0.75", "--seeds", "0",
            "--rungs", "0.4,0.7", "--out", str(out)] + [f"--set={k}={v}" for k, v in TINY.items()]
    assert CliRunner().invoke(app, args).exit_code == 0
    tables = {name: (out / name).read_text() for name in tune.FILES}
    metrics = (out / "run" / "metrics.csv").read_text()
    info = json.loads(tables["tune.json"])
    assert [len(r["kept"]) for r in info["rung_scores"]] == [2, 1]  # the better half of three, then the best
    shutil.rmtree(out / "run" / "checkpoints")
    for name in tune.FILES:
        (out / name).unlink()
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    assert {name: (out / name).read_text() for name in tune.FILES} == tables
    assert (out / "run" / "metrics.csv").read_text() == metrics  # nothing trained
    # a folder trained before members were held at the rungs reads back too: there a rejected candidate's
    # member may have run to the end while it waited for the slowest one to reach the rung
    summary = json.loads((out / "run" / "summary.json").read_text())
    recorded = json.loads(json.dumps(summary))
    # each rejected candidate's member (seed 0: member c is candidate c) stopped at its rung, held there
    levels = Trainer(read_run_config(out / "run")).levels
    episode = levels.top_budget * levels.low_budget
    at_rung = list(summary["env_steps"])
    for rung in info["rung_scores"]:
        for q in set(map(float, rung["scores"])) - set(rung["kept"]):
            assert rung["step"] <= summary["env_steps"][info["quantiles"].index(q)] < rung["step"] + episode
            at_rung[info["quantiles"].index(q)] = rung["step"]
    assert info["held_agent_env_steps"] is None and "held at their rungs" not in tables["tune.md"]
    rejected = next(i for i, q in enumerate(info["quantiles"]) if q not in info["rung_scores"][0]["kept"])
    summary["env_steps"][rejected] = TINY["steps"]
    (out / "run" / "summary.json").write_text(json.dumps(summary))
    for name in tune.FILES:
        (out / name).unlink()
    assert CliRunner().invoke(app, args).exit_code == 0
    unheld = json.loads((out / "tune.json").read_text())
    assert unheld["chosen_quantile"] == info["chosen_quantile"]
    # its tables bound what holding would have cost: at least each stopped member at its rung, at most at its
    # first evaluation past it, which (an evaluation after every episode here) is where it was held
    assert unheld["held_agent_env_steps"] == [sum(at_rung), info["agent_env_steps"]]
    assert "held at their rungs" in (out / "tune.md").read_text()
    # a folder whose steps disagree with its evaluations: the chosen q's member short of the end
    chosen = info["quantiles"].index(info["chosen_quantile"])
    summary = json.loads(json.dumps(recorded))
    summary["env_steps"][chosen] = TINY["steps"] - 1
    (out / "run" / "summary.json").write_text(json.dumps(summary))
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 2
    errors = [line for line in result.output.splitlines() if line.startswith("error: ")]
    assert len(errors) == 1 and "Traceback" not in result.output
    assert errors[0] == (f"error: {out / 'run' / 'summary.json'}: env_steps: member {chosen} took "
                         f"{TINY['steps'] - 1:,}, but the evaluations in metrics.csv keep its q "
                         f"{info['chosen_quantile']:g} at the rung at {info['rung_scores'][1]['step']:,} steps, "
                         f"so it should have taken at least {TINY['steps']:,}")
    # a member stopped by a failure is not held to the steps of its candidate
    summary["member_status"][chosen] = {"status": "stopped", "message": "member 0 (seed 0): non-finite loss"}
    (out / "run" / "summary.json").write_text(json.dumps(summary))
    assert CliRunner().invoke(app, args).exit_code == 0


def test_the_confirmation_trains_the_chosen_q_on_its_seeds_and_is_read_back(tmp_path: Path) -> None:
    from asrd import runs

    out = tmp_path / "tune"
    args = ["tune-q", "--env", "drawbridge", "--algo", "hac", "--quantiles", "0.1,0.5", "--seeds", "0",
            "--rungs", "0.5", "--out", str(out)] + [f"--set={k}={v}" for k, v in TINY.items()]
    assert CliRunner().invoke(app, args).exit_code == 0
    assert "confirmation" not in (out / "tune.md").read_text() and not (out / tune.CONFIRM).exists()
    tuned = json.loads((out / "tune.json").read_text())
    assert tuned["confirmation"] is None
    result = CliRunner().invoke(app, args + ["--confirm-seeds", "0,2"])  # the tuning is done: only the confirmation trains
    assert result.exit_code == 0, result.output
    info = json.loads((out / "tune.json").read_text())
    q = info["chosen_quantile"]
    conf = info["confirmation"]
    assert conf["quantile"] == q and conf["seeds"] == [0, 2] and conf["agent_env_steps"] == 2 * TINY["steps"]
    cfg = tune.read_run_config(out / tune.CONFIRM)
    assert [(m.seed, m.quantile) for m in cfg.members] == [(0, q), (2, q)] and cfg.steps == TINY["steps"]
    # seed 0 is the tuning's own chosen member trained again: member independence makes it the same run
    chosen = info["quantiles"].index(q)
    assert _learned_rows_of(out / "run", chosen) == _learned_rows_of(out / tune.CONFIRM, 0)
    assert conf["final_success"][0] == info["final_success"][0]
    assert f"confirmation (`confirm/`): q = {q:g} trained to the end on seeds 0, 2" in (out / "tune.md").read_text()
    # read back without the option, and from tune.json's folder alone, with the confirmation
    metrics = (out / tune.CONFIRM / "metrics.csv").read_text()
    assert CliRunner().invoke(app, args).exit_code == 0
    assert json.loads((out / "tune.json").read_text()) == info
    assert tune.load_result(out).confirmation == tune.read_confirmation(out / tune.CONFIRM, q)
    assert (out / tune.CONFIRM / "metrics.csv").read_text() == metrics  # nothing trained again
    # other seeds than the finished confirmation's: one line naming the option and the folder
    again = CliRunner().invoke(app, args + ["--confirm-seeds", "0-3"])
    errors = [line for line in again.output.splitlines() if line.startswith("error: ")]
    assert again.exit_code == 2 and len(errors) == 1 and "Traceback" not in again.output
    assert errors[0].startswith(f"error: --confirm-seeds: {out / tune.CONFIRM} holds a confirmation of another q")
    bad = CliRunner().invoke(app, args + ["--confirm-seeds", "x"])
    assert bad.exit_code == 2 and bad.output.strip() == "error: --confirm-seeds: expected a range like 0-4 or a list like 0,3,7, got 'x'"
    assert runs.is_done(out / tune.CONFIRM)


def _learned_rows_of(run_dir: Path, member: int) -> list[dict[str, float]]:
    return [{k: v for k, v in r.items() if k != "member"} for r in _learned_rows(run_dir) if r["member"] == member]


@pytest.mark.parametrize("option,value,message", [
    ("--quantiles", "0,0.5", "--quantiles: expected a quantile order strictly between 0 and 1"),
    ("--quantiles", "0.5,1.5", "--quantiles: expected a quantile order strictly between 0 and 1"),
    ("--quantiles", "0.5", "--quantiles: expected at least two distinct quantile orders"),
    ("--rungs", "0.7,0.4", "--rungs: expected fractions strictly increasing inside (0, 1)"),
    ("--rungs", "0.5,1", "--rungs: expected fractions strictly increasing inside (0, 1)"),
    ("--rungs", "a", "--rungs: expected a comma list of numbers"),
])
def test_bad_tune_options_get_one_line(tmp_path: Path, option: str, value: str, message: str) -> None:
    result = CliRunner().invoke(app, ["tune-q", "--env", "drawbridge", "--algo", "hac", option, value,
                                      "--out", str(tmp_path / "t")])
    assert result.exit_code == 2
    assert result.output.strip().startswith("error: " + message)
    assert len(result.output.strip().splitlines()) == 1
    assert not (tmp_path / "t").exists()


def _cell(q: float, values: list[float], planned_seeds: int | None = None) -> "aggregate.CellResult":
    cell = {"env": "drawbridge", "algo": "hac", "quantile": q, "srd_multiplier": 1.0, "window": 1000}
    planned = len(values) if planned_seeds is None else planned_seeds
    return aggregate.CellResult(key=(q,), cell=cell, stats=aggregate.summarise(values, list(range(len(values)))),
                                expected_seeds=tuple(range(planned)), reported=None)


def test_the_report_sets_each_tuning_beside_the_campaigns_best_q(tmp_path: Path) -> None:
    out = tmp_path / "results" / "tune" / "drawbridge-hac"
    args = ["tune-q", "--env", "drawbridge", "--algo", "hac", "--quantiles", "0.1,0.5", "--seeds", "0",
            "--rungs", "0.5", "--out", str(out)] + [f"--set={k}={v}" for k, v in TINY.items()]
    assert CliRunner().invoke(app, args).exit_code == 0
    chosen = json.loads((out / "tune.json").read_text())["chosen_quantile"]
    other = 0.5 if chosen == 0.1 else 0.1
    spec = load_spec(Path(__file__).resolve().parents[1] / "paper" / "table1.yaml")
    plan = grid.expand(spec, spec.budget("smoke"))

    def row(cells: list[aggregate.CellResult]) -> list[str]:
        lines = report.tune_section([report.TableBlock("table1", "smoke", plan, cells)], tmp_path / "results")
        found = [ln for ln in lines if ln.startswith("| `")]
        assert len(found) == 1, lines
        return [c.strip() for c in found[0].strip("|").split("|")]

    agrees = row([_cell(chosen, [80.0, 90.0, 100.0]), _cell(other, [85.0, 95.0, 100.0])])
    assert agrees[2] == f"{chosen:g}" and agrees[5].startswith(f"q = {other:g}: 93.3") and agrees[8] == "**agrees**"
    assert agrees[6] == "85.0 ± 0.0 (seeds 0)"  # the tuning's seeds are 0
    assert agrees[4] == f"{100 * json.loads((out / 'tune.json').read_text())['agent_env_steps'] / (2 * TINY['steps']):.0f} % of 6,000"
    worse = row([_cell(chosen, [0.0, 10.0, 0.0]), _cell(other, [85.0, 95.0, 100.0])])
    assert worse[7] == "3.3 ± 4.7 (3 seeds)" and worse[8] == "**worse**"
    assert row([_cell(other, [85.0, 95.0])])[7:] == ["not run", "**not in the grid**"]
    # no verdict on a grid the campaign has not finished: planned cells without seeds, or with some missing
    assert row([_cell(chosen, [], 5), _cell(other, [], 5)])[5:] == [
        "— (no campaign cell of this setting yet)", "—", "—", "**grid not run**"]
    partial = row([_cell(chosen, [80.0, 90.0, 100.0, 90.0, 95.0]), _cell(other, [85.0, 95.0], 5)])
    assert partial[5:] == [f"— (seeds run: {', '.join(f'q = {q:g}: {n}/5' for q, n in sorted([(chosen, 5), (other, 2)]))})",
                           "—", "—", "**grid not complete**"]
    # the chosen q outside the campaign's grid: its confirmation run stands in for the campaign's cell
    assert CliRunner().invoke(app, args + ["--confirm-seeds", "0,1"]).exit_code == 0
    finals = json.loads((out / "tune.json").read_text())["confirmation"]["final_success"]
    confirmed = aggregate.summarise([100 * v for v in finals], [0, 1])
    outside = row([_cell(other, [85.0, 95.0])])
    assert outside[7].startswith(f"{confirmed.text()} (2 seeds, confirmation `{(out / 'confirm').as_posix()}`")
    assert outside[8] == ("**agrees**" if confirmed.mean >= aggregate.summarise([85.0, 95.0], [0, 1]).ci_low
                          else "**worse**")
    assert row([_cell(chosen, [0.0, 10.0, 0.0]), _cell(other, [85.0, 95.0, 100.0])])[7] == "3.3 ± 4.7 (3 seeds)"
    # the compute section charges the tuning what its process cost
    proc, steps = cost.process_cost(out / "run")
    summary = json.loads((out / "run" / "summary.json").read_text())
    assert steps == TINY["steps"] and proc.members == 2 and proc.cpu_seconds == summary["cpu_time_s"] > 0
    [compute] = report.beyond_compute(tmp_path / "results")  # the tuning and its confirmation
    info = json.loads((out / "tune.json").read_text())
    assert compute.startswith(f"| beyond the paper: `{out.as_posix()}` | 4 members in 2 processes | "
                              f"{info['agent_env_steps'] + info['confirmation']['agent_env_steps']:,} | ")
    elsewhere = _cell(chosen, [80.0])
    elsewhere.cell["srd_multiplier"] = 2.0  # another setting is not compared
    assert row([elsewhere])[5:] == ["— (no campaign cell of this setting yet)", "—", "—", "**grid not run**"]


def _learned_rows(run_dir: Path) -> list[dict[str, float]]:
    from asrd import runs

    return [{k: v for k, v in r.items() if k not in ("steps_per_s", "wall_time_s")} for r in runs.read_metrics(run_dir)]


def test_a_tuning_killed_after_a_rung_resumes_to_the_same_result(tmp_path: Path) -> None:
    from asrd.trainer import open_run

    longer = {**TINY, "steps": 12000, "checkpoint_every": 2}  # rounds of up to 1000 steps: rungs 3 k steps apart
    plan = tune.TunePlan("drawbridge", "hac", (0.1, 0.5, 0.75), (0,), (0.4, 0.7), None, longer)
    straight = tune.tune(plan, tmp_path / "straight")
    # the same tuning, killed at the first checkpoint after its first rung (nothing after it is kept)
    trainer = open_run(plan.config(), tmp_path / "killed" / tune.RUN)
    tuner = tune.Tuner(plan, trainer)
    while True:
        tuner.apply_rungs()
        if tuner.rungs and trainer.round % longer["checkpoint_every"] == 0:
            break
        trainer.run(stop_after_rounds=1)
    assert len(tuner.rungs) == 1 and trainer.active_members(), "must stop between the two rungs"
    del tuner, trainer
    resumed = tune.tune(plan, tmp_path / "killed")
    from asrd import runs

    assert [start["round"] > 0 for start in runs.read_starts(tmp_path / "killed" / tune.RUN)] == [False, True]
    assert resumed.chosen == straight.chosen and resumed.rungs == straight.rungs
    assert resumed.agent_env_steps == straight.agent_env_steps
    assert (tmp_path / "killed" / "tune.json").read_text() == (tmp_path / "straight" / "tune.json").read_text()
    assert _learned_rows(tmp_path / "killed" / tune.RUN) == _learned_rows(tmp_path / "straight" / tune.RUN)
