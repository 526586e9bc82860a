"""Bad input, second round (issue 34), through the CLI: overrides that would pick another experiment,
values read loosely, keys given twice, resumes that would change a run, runs too big for the machine,
two trainers on one folder, duplicate seeds, the timing columns, envs that return non-finite values.

Each refusal is one line ``error: <field>: ...`` with exit code 2 and nothing written; the cases of
writes, plots and evaluation are in ``test_bad_input_outputs.py``.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from asrd import runs, yamlio
from asrd.config import ConfigError, resolve
from asrd.experiments.sweeps.spec import SpecError, load_spec
from asrd.rollout import nonfinite_part
from asrd.trainer import Trainer
from test_failures import SPEC, assert_one_line_error, cli, snapshot

POINT = "goal_envs:PointGoal-v0"  # 20-step episodes: a 600-step run has 30 rounds
TINY = ["--steps", 600, "--set", "test_frequency=1", "--set", "n_test_episodes=1", "--set", "checkpoint_every=2",
        "--quiet"]


@pytest.fixture(scope="module")
def finished_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("finished") / "run"
    result = cli("train", "--env-id", POINT, "--algo", "hac", "--quantile", 0.25, "--window", 3, *TINY, "--out", out)
    assert result.exit_code == 0, result.output
    return out


# ----------------------------------------------------------------------------- 1. overrides that choose the experiment

@pytest.mark.parametrize("setting,option", [("env=platforms", "--env"), ("algo=hac", "--algo"),
                                            ("members=[{seed: 3}]", "--seeds")])
def test_a_key_that_chooses_the_preset_or_the_members_is_refused_naming_the_option(
        tmp_path: Path, setting: str, option: str) -> None:
    key = setting.split("=")[0]
    result = cli("train", "--env", "drawbridge", "--algo", "hits", "--set", setting, *TINY, "--out", tmp_path / "r")
    assert_one_line_error(result, f"--set {key}", option)
    assert not (tmp_path / "r").exists()


# ----------------------------------------------------------------------------- 2. values read loosely

@pytest.mark.parametrize("setting,needles", [
    ("deterministic_subgoal_tests=flase", ("deterministic_subgoal_tests", "true or false", "'flase'")),
    ("eval_first=nope", ("eval_first", "true or false")),
    ("bootstrap_testing_transitions=0", ("bootstrap_testing_transitions", "true or false", "0")),
    ("low.force_negative=yes please", ("low.force_negative", "true or false")),
    ("seed=abc", ("seed:", "non-negative integer", "'abc'")),
    ("seed=1.7", ("seed:", "non-negative integer", "1.7")),
    ("low.hidden=[32,", ("--set low.hidden", "YAML value", "'[32,'")),
    ("low.hidden={a: 1, a: 2}", ("--set low.hidden", "duplicate key 'a'")),
])
def test_a_loose_value_is_refused_naming_its_key(tmp_path: Path, setting: str, needles: tuple[str, ...]) -> None:
    result = cli("train", "--env", "drawbridge", "--algo", "hac", "--set", setting, *TINY, "--out", tmp_path / "r")
    assert_one_line_error(result, *needles)
    assert not (tmp_path / "r").exists()


def test_the_checked_values_still_take_what_is_right() -> None:
    cfg = resolve("drawbridge", "hac", {"deterministic_subgoal_tests": True, "eval_first": False, "seed": 7,
                                        "bootstrap_testing_transitions": False})
    assert cfg.deterministic_subgoal_tests is True and cfg.eval_first is False and cfg.seed == 7
    assert cfg.bootstrap_testing_transitions is False


# ----------------------------------------------------------------------------- 3. keys given twice

def test_a_key_given_twice_in_a_spec_names_both_lines(tmp_path: Path) -> None:
    spec = tmp_path / "twice.yaml"
    spec.write_text(SPEC.replace("seeds: [0, 1]\n", "seeds: [0, 1, 2, 3]\nseeds: [0, 1]\n"))
    with pytest.raises(SpecError, match=r"duplicate key 'seeds' \(lines 4 and 5\)"):
        load_spec(spec)
    result = cli("sweep", spec, "--budget", "tiny", "--dry-run")
    assert_one_line_error(result, str(spec), "duplicate key 'seeds' (lines 4 and 5)")


def test_a_key_given_twice_in_a_run_folders_config_names_the_file(finished_run: Path, tmp_path: Path) -> None:
    run = tmp_path / "run"
    shutil.copytree(finished_run, run)
    text = (run / "config.yaml").read_text()
    (run / "config.yaml").write_text(text.replace("steps: 600\n", "steps: 600\nsteps: 300\n", 1))
    before = snapshot(run)
    assert_one_line_error(cli("summarize", run), "config.yaml", "duplicate key 'steps'")
    assert snapshot(run) == before


def test_the_loader_keeps_merge_keys_and_nested_mappings() -> None:
    assert yamlio.load("base: &b {x: 1}\nd:\n  <<: *b\n  y: 2\n") == {"base": {"x": 1}, "d": {"x": 1, "y": 2}}
    assert yamlio.load("a: {x: 1}\nb: {x: 2}\n") == {"a": {"x": 1}, "b": {"x": 2}}
    with pytest.raises(yaml.YAMLError, match="duplicate key 'x'"):
        yamlio.load("a:\n  x: 1\n  x: 2\n")


# ----------------------------------------------------------------------------- 4. resuming changes nothing silently

@pytest.mark.parametrize("extra,named", [(["--steps", 1200], "--steps"), (["--set", "low.lr=1e-3"], "--set"),
                                         (["--quantile", 0.75], "--quantile"), (["--seeds", "0-2"], "--seeds")])
def test_resume_with_options_that_change_the_run_is_refused(finished_run: Path, extra: list, named: str) -> None:
    before = snapshot(finished_run)
    assert_one_line_error(cli("train", "--resume", finished_run, *extra), "--resume", named)
    assert snapshot(finished_run) == before


def _interrupted(tmp_path: Path) -> Path:
    """A run folder with a checkpoint at round 2 that has not finished."""
    cfg = resolve(POINT, "hac", {"steps": 600, "test_frequency": 1, "n_test_episodes": 1, "checkpoint_every": 2},
                  [{"seed": 0, "quantile": 0.25, "window": 3}])
    run = tmp_path / "run"
    runs.write_config(run, cfg.to_dict())
    Trainer(cfg, run).run(stop_after_rounds=2)
    assert runs.list_checkpoints(run) and not runs.is_done(run)
    return run


@pytest.mark.parametrize("old,new,key", [("steps: 600", "steps: 1200", "steps: 600 -> 1200"),
                                         ("quantile: 0.25", "quantile: 0.75", "members[0].quantile: 0.25 -> 0.75")])
def test_a_config_edited_after_its_checkpoint_is_refused_naming_the_keys(tmp_path: Path, old: str, new: str,
                                                                          key: str) -> None:
    run = _interrupted(tmp_path)
    path = run / "config.yaml"
    path.write_text(path.read_text().replace(old, new, 1))
    before = snapshot(run)
    line = assert_one_line_error(cli("train", "--resume", run), str(path), "round_0000002.pt", key)
    assert line.count("->") == 1  # only the edited key
    assert snapshot(run) == before
    assert_one_line_error(cli("evaluate", run, "--episodes", 1), key)  # evaluation reads the same checkpoint


def test_a_finished_run_whose_config_was_edited_is_refused(finished_run: Path, tmp_path: Path) -> None:
    run = tmp_path / "run"
    shutil.copytree(finished_run, run)
    path = run / "config.yaml"
    path.write_text(path.read_text().replace("steps: 600", "steps: 12000", 1))
    assert_one_line_error(cli("train", "--resume", run), "summary.json", "steps: 600 -> 12000")


def test_a_resume_may_change_only_how_often_it_checkpoints(tmp_path: Path) -> None:
    """A config.yaml whose checkpoint cadence was edited resumes from its checkpoint (cadence is no part
    of what a run computes); the next checkpoints follow the new cadence."""
    run = _interrupted(tmp_path)
    path = run / "config.yaml"
    path.write_text(path.read_text().replace("checkpoint_every: 2", "checkpoint_every: 5", 1))
    result = cli("train", "--resume", run, "--quiet")
    assert result.exit_code == 0, result.output
    [start] = runs.read_starts(run)  # the resume (``_interrupted`` trains without recording a start)
    assert runs.is_done(run) and start["round"] == 2 and start["checkpoints"]["every_rounds"] == 5


@pytest.mark.parametrize("option,value,needle", [("--checkpoint-every", "0", "a positive number of rounds, got 0"),
                                                 ("--checkpoint-minutes", "-1", "a non-negative number of minutes"),
                                                 ("--checkpoint-minutes", "nan", "got nan")])
def test_a_bad_checkpoint_cadence_of_a_sweep_is_refused_before_anything_is_written(
        tmp_path: Path, option: str, value: str, needle: str) -> None:
    spec = tmp_path / "spec.yaml"
    spec.write_text(SPEC)
    result = cli("sweep", spec, "--budget", "tiny", option, value, "--out", tmp_path / "sweep")
    assert_one_line_error(result, option, needle)
    assert not (tmp_path / "sweep").exists()


def test_a_resume_as_configured_still_continues_the_run(tmp_path: Path) -> None:
    run = _interrupted(tmp_path)
    result = cli("train", "--resume", run, "--quiet")
    assert result.exit_code == 0, result.output
    assert runs.is_done(run)


# ----------------------------------------------------------------------------- 6. too big for the machine

@pytest.mark.parametrize("extra,needles", [(["--seeds", "0-99999"], ("100000 member(s)", "is available")),
                                           (["--quantile", 0.1, "--window", 10**12], ("ASRD windows", "is available"))])
def test_a_run_that_cannot_fit_in_memory_is_refused_before_anything_is_written(
        tmp_path: Path, extra: list, needles: tuple[str, ...]) -> None:
    result = cli("train", "--env", "drawbridge", "--algo", "hac", *extra, *TINY, "--out", tmp_path / "r")
    assert_one_line_error(result, "--seeds/--window/--steps", *needles)
    assert not (tmp_path / "r").exists()


# ----------------------------------------------------------------------------- 7. two trainers on one run folder

def test_a_second_trainer_on_a_run_folder_is_refused_while_the_first_holds_it(tmp_path: Path) -> None:
    run = tmp_path / "run"
    with runs.training_lock(run):  # as a trainer in another terminal holds it while it trains
        assert_one_line_error(cli("train", "--env-id", POINT, "--algo", "hac", *TINY, "--out", run),
                              str(run), "another trainer is training this run")
        assert [p.name for p in run.iterdir()] == [runs.RUN_LOCK]
    result = cli("train", "--env-id", POINT, "--algo", "hac", *TINY, "--out", run)  # the lock is free again
    assert result.exit_code == 0, result.output
    interrupted = _interrupted(tmp_path / "second")
    before = snapshot(interrupted)
    with runs.training_lock(interrupted):
        assert_one_line_error(cli("train", "--resume", interrupted), "another trainer is training this run")
    assert snapshot(interrupted) == before


# ----------------------------------------------------------------------------- 8. duplicate seeds, the timing columns

@pytest.mark.parametrize("seeds", ["0,0", "0-2,1"])
def test_a_seed_given_twice_is_refused(tmp_path: Path, seeds: str) -> None:
    result = cli("train", "--env", "drawbridge", "--algo", "hac", "--seeds", seeds, *TINY, "--out", tmp_path / "r")
    assert_one_line_error(result, "--seeds", "given twice")


def test_the_first_metric_rows_time_the_training_that_came_before_them(finished_run: Path) -> None:
    """A row's wall time includes the round that made it due, and its speed is the env steps since the
    previous row over the wall time since then (the first rows once read 0.0 s and 1e11 steps/s)."""
    first, second = runs.read_metrics(finished_run)[:2]
    assert first["wall_time_s"] > 0 and second["wall_time_s"] > first["wall_time_s"]
    assert first["steps_per_s"] == pytest.approx(first["env_steps"] / first["wall_time_s"], rel=1e-9)
    assert second["steps_per_s"] == pytest.approx(
        (second["env_steps"] - first["env_steps"]) / (second["wall_time_s"] - first["wall_time_s"]), rel=1e-9)
    assert first["steps_per_s"] < 1e7  # an env step here takes microseconds, not picoseconds


# ----------------------------------------------------------------------------- 9. non-finite env values

# an external env's levels observe concat(achieved_goal, observation): a NaN achieved goal shows there first
@pytest.mark.parametrize("part,named", [("observation", "observation"), ("achieved_goal", "observation"),
                                        ("desired_goal", "desired goal")])
def test_an_env_that_returns_non_finite_values_stops_its_member_naming_env_and_step(
        tmp_path: Path, part: str, named: str) -> None:
    run = tmp_path / "r"
    result = cli("train", "--env-id", "goal_envs:NonFiniteGoalEnv", "--algo", "hac",
                 "--set", "env_settings.episode_length=20", "--set", f"env_settings.kwargs={{nan_after: 150, part: {part}}}",
                 *TINY, "--out", run)
    assert result.exit_code == 2 and "Traceback" not in result.output
    line = result.output.strip().splitlines()[-1]  # after the run's own lines, as for a non-finite loss
    for needle in ("error: member 0 (seed 0)", "goal_envs:NonFiniteGoalEnv", f"non-finite {named}", "env step",
                   "summary.json"):
        assert needle in line, (needle, line)
    summary = runs.read_summary(run)
    assert summary["member_status"][0]["status"] == "stopped" and summary["final_success"] == [None]
    assert summary["env_steps"][0] < 600  # it stopped there instead of training on to 100 % success
    rows = runs.read_metrics(run)
    assert all(math.isfinite(r["eval_return"]) for r in rows)


# ----------------------------------------------------------------------------- 10. did you mean

@pytest.mark.parametrize("args,needles", [
    (["--algo", "hitz"], ("algo:", "did you mean 'hits'?")),
    (["--set", "low.lrr=1e-3"], ("low.lrr", "did you mean 'low.lr'?")),
    (["--set", "tset_frequency=3"], ("tset_frequency", "did you mean 'test_frequency'?")),
    (["--set", "top.batch_sise=64"], ("top.batch_sise", "did you mean 'top.batch_size'?")),
])
def test_a_mistyped_algorithm_or_key_gets_the_closest_one(tmp_path: Path, args: list, needles: tuple[str, ...]) -> None:
    result = cli("train", "--env", "drawbridge", *args, *TINY, "--out", tmp_path / "r")
    assert_one_line_error(result, *needles)


def test_an_unknown_key_far_from_every_known_one_gets_no_guess() -> None:
    with pytest.raises(ConfigError) as err:
        resolve("drawbridge", "hac", {"zzzzzz": 1})
    assert str(err.value) == "zzzzzz: unknown configuration key"


def test_the_finiteness_check_names_the_first_non_finite_part() -> None:
    finite = {"observation": np.zeros(3), "achieved_goal": np.zeros(2), "desired_goal": np.ones(2)}
    assert nonfinite_part(finite, -1.0) == ""
    assert nonfinite_part(finite, float("nan")) == "reward"
    assert nonfinite_part({**finite, "desired_goal": np.array([0.0, np.inf])}, -1.0) == "desired goal"
    assert nonfinite_part({**finite, "observation": np.array([np.nan, 0.0, 0.0])}, float("nan")) == "observation"


@pytest.mark.parametrize("criterion,orders,expected", [("box", "0.1,0.2", "4 quantile orders (one per dimension"),
                                                       ("grouped", "0.1,0.2,0.3", "2 quantile orders (one per norm group")])
def test_per_group_quantiles_are_counted_by_the_criterion(tmp_path: Path, criterion: str, orders: str,
                                                         expected: str) -> None:
    """Under ``srd_criterion: box`` Platforms has one ε per dimension (4), not per norm group (2)."""
    result = cli("train", "--env", "platforms", "--algo", "hits", "--set", f"srd_criterion={criterion}",
                 "--quantile", orders, *TINY, "--out", tmp_path / "r")
    assert_one_line_error(result, "members[0].quantile", expected)
    assert resolve("platforms", "hits", {"srd_criterion": "box"}, [{"seed": 0, "quantile": [0.1, 0.2, 0.3, 0.4]}])
