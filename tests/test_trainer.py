"""The round loop: member independence, bit-exact resume, corrupt checkpoints, the run folder."""

from __future__ import annotations


import re
from pathlib import Path

import numpy as np
import pytest
import torch

from asrd import runs
from asrd.config import resolve
from asrd.provenance import versions
from asrd.trainer import Trainer, open_run, train

# Small batches so both levels learn within a few episodes; both algorithms are exercised.
# Batch sizes are multiples of 32 floats, as in every preset (see asrd.sac.FlatParams on alignment).
SMALL = {"steps": 3000, "test_frequency": 2, "n_test_episodes": 1, "checkpoint_every": 2,
         "low.batch_size": 64, "top.batch_size": 32, "low.grad_steps_per_env_step": 0.05,
         "top.grad_steps_per_env_step": 0.05}


def member_view(trainer: Trainer, i: int) -> dict[str, np.ndarray]:
    """Everything member i owns, as arrays: network rows, replay contents, ASRD state, metrics."""
    out = {
        "top_actor": trainer.top.actor.flat[i].detach().numpy(),
        "top_critic": trainer.top.critic.flat[2 * i: 2 * i + 2].detach().numpy(),
        "low_actor": trainer.low.actor.flat[i].detach().numpy(),
        "low_critic": trainer.low.critic.flat[2 * i: 2 * i + 2].detach().numpy(),
        "low_target": trainer.low.critic_target[2 * i: 2 * i + 2].numpy(),
        "low_adam_v": trainer.low.critic_opt.v[2 * i: 2 * i + 2].numpy(),
        "srd": trainer.members[i].srd.window_contents(),
    }
    m = trainer.members[i]
    for name, replay in (("low", m.replay_low), ("top", m.replay_top)):
        for field, arr in replay.data.items():
            out[f"replay_{name}_{field}"] = arr[: len(replay)]
    rows = [r for r in trainer.metrics if r["member"] == i]
    keys = ["env_steps", "eval_success", "train_success", "eval_return", "n_subgoals", "mean_subgoal_distance"]
    out["metrics"] = np.array([[r[k] for k in keys] for r in rows])
    return out


def assert_same(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> None:
    assert a.keys() == b.keys()
    for key in a:
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)


@pytest.mark.parametrize("algo", ["hac", "hits"])
def test_changing_member_1_leaves_member_0_bit_identical(algo: str) -> None:
    base = resolve("drawbridge", algo, SMALL, [{"seed": 3}, {"seed": 4}])
    other = resolve("drawbridge", algo, SMALL, [{"seed": 3}, {"seed": 99, "quantile": 0.3, "window": 5,
                                                              "srd_multiplier": 2.0}])
    t1, t2 = Trainer(base), Trainer(other)
    t1.run()
    t2.run()
    assert t1.members[0].total_step == base.steps
    assert len(t1.members[0].replay_top) > 32, "the top level must have learned in this test"
    assert_same(member_view(t1, 0), member_view(t2, 0))
    # and the change did reach member 1
    assert not np.array_equal(member_view(t1, 1)["low_actor"], member_view(t2, 1)["low_actor"])


def test_single_member_run_equals_member_0_of_a_batched_run() -> None:
    one = Trainer(resolve("drawbridge", "hac", SMALL, [{"seed": 5}]))
    two = Trainer(resolve("drawbridge", "hac", SMALL, [{"seed": 5}, {"seed": 6}]))
    one.run()
    two.run()
    assert_same(member_view(one, 0), member_view(two, 0))


def _final_state(run_dir: Path) -> dict[str, np.ndarray]:
    state = torch.load(runs.list_checkpoints(run_dir)[0].path, weights_only=False)
    subgoals = runs.read_subgoals(run_dir)
    metrics = [{k: v for k, v in r.items() if k not in ("steps_per_s", "wall_time_s")} for r in runs.read_metrics(run_dir)]
    return {
        "low_actor": state["low"]["actor"].numpy(), "top_critic": state["top"]["critic"].numpy(),
        "low_adam_m": state["low"]["critic_opt"]["m"].numpy(),
        "replay": state["members"][0]["replay_low"]["transitions"]["data"]["goal"],
        "table": state["members"][0]["replay_low"]["table"]["data"]["obs"],
        "subgoal_delta": subgoals["delta"], "subgoal_step": subgoals["env_step"],
        "metrics": np.array([list(r.values()) for r in metrics]),
        "learner": np.array([[v for k, v in r.items() if k != "level"] for r in runs.read_learner(run_dir)]),
        "learner_levels": np.array([r["level"] for r in runs.read_learner(run_dir)]),
    }


@pytest.mark.parametrize("algo", ["hac", "hits"])
def test_resumed_run_equals_uninterrupted_run(tmp_path: Path, algo: str) -> None:
    cfg = resolve("drawbridge", algo, SMALL, [{"seed": 1, "quantile": 0.5, "window": 4}, {"seed": 2}])
    train(cfg, tmp_path / "straight")
    interrupted = Trainer(cfg, tmp_path / "resumed")
    runs.write_config(tmp_path / "resumed", cfg.to_dict())
    interrupted.run(stop_after_rounds=3)  # checkpoint at round 2; round 3 is lost as if killed
    assert runs.list_checkpoints(tmp_path / "resumed")[0].round_index == 2
    assert not runs.is_done(tmp_path / "resumed")
    train(cfg, tmp_path / "resumed")
    assert runs.is_done(tmp_path / "resumed")
    # the resume is recorded with the round it continued from and what it trained with
    [start] = runs.read_starts(tmp_path / "resumed")
    assert start["round"] == 2 and start["versions"] == versions()
    assert [s["round"] for s in runs.read_starts(tmp_path / "straight")] == [0]
    assert_same(_final_state(tmp_path / "straight"), _final_state(tmp_path / "resumed"))
    assert runs.read_summary(tmp_path / "straight")["final_success"] == runs.read_summary(tmp_path / "resumed")["final_success"]


def test_wall_clock_checkpoints_come_between_the_rounds_and_resume_bit_identical(tmp_path: Path) -> None:
    """``checkpoint_minutes`` checkpoints after the first round that ends that long after the last one;
    0 leaves only the round schedule. A tiny interval stands in for minutes: every round is past it."""
    by_rounds = {**SMALL, "checkpoint_every": 1000}
    members = [{"seed": 1, "quantile": 0.5, "window": 4}, {"seed": 2}]
    rounds_only = Trainer(resolve("drawbridge", "hac", {**by_rounds, "checkpoint_minutes": 0}, members), tmp_path / "off")
    rounds_only.run(stop_after_rounds=3)
    assert runs.list_checkpoints(tmp_path / "off") == []
    cfg = resolve("drawbridge", "hac", {**by_rounds, "checkpoint_minutes": 1e-9}, members)
    runs.write_config(tmp_path / "timed", cfg.to_dict())
    Trainer(cfg, tmp_path / "timed").run(stop_after_rounds=3)
    assert [c.round_index for c in runs.list_checkpoints(tmp_path / "timed")] == [3, 2]  # the two newest are kept
    train(cfg, tmp_path / "timed")
    train(cfg, tmp_path / "straight")
    assert_same(_final_state(tmp_path / "straight"), _final_state(tmp_path / "timed"))


def test_a_run_resumed_by_other_code_names_both_commits(tmp_path: Path) -> None:
    cfg = resolve("drawbridge", "hac", SMALL, [{"seed": 1}])
    open_run(cfg, tmp_path).run(stop_after_rounds=3)
    config = runs.read_config(tmp_path)
    config["versions"]["asrd_commit"] = "0" * 40  # as if the first session ran other code
    runs.write_config(tmp_path, config)
    newest = max(c.round_index for c in runs.list_checkpoints(tmp_path))
    train(cfg, tmp_path)
    assert newest > 0 and [s["round"] for s in runs.read_starts(tmp_path)] == [0, newest]
    assert runs.trained_with(tmp_path) == ["0" * 40, versions()["asrd_commit"]]


FIRST_LAYOUT_LISTS = ("window_train", "finished_eval", "last_eval_wall", "last_eval_steps")


def first_layout(state: dict) -> dict:
    """A checkpoint as the first layout wrote it: four per-member lists beside ``members``, no ``layout``."""
    members = [{k: v for k, v in ms.items() if k not in FIRST_LAYOUT_LISTS} for ms in state["members"]]
    lists = {key: [ms[key] for ms in state["members"]] for key in FIRST_LAYOUT_LISTS}
    return {**{k: v for k, v in state.items() if k != "layout"}, "members": members, **lists}


def test_checkpoint_of_the_first_layout_resumes_bit_identical(tmp_path: Path) -> None:
    """Runs of a campaign checkpointed by the first layout resume to the same end as an uninterrupted run."""
    cfg = resolve("drawbridge", "hac", {**SMALL, "steps": 5000, "checkpoint_every": 3},
                  [{"seed": 1, "quantile": 0.5, "window": 4}, {"seed": 2}])
    train(cfg, tmp_path / "straight")
    interrupted = Trainer(cfg, tmp_path / "resumed")
    runs.write_config(tmp_path / "resumed", cfg.to_dict())
    interrupted.run(stop_after_rounds=4)  # checkpoint at round 3, one training episode after an evaluation
    ref = runs.list_checkpoints(tmp_path / "resumed")[0]
    old = first_layout(torch.load(ref.path, weights_only=False))
    assert "layout" not in old and all(len(w) == 1 for w in old["window_train"])
    torch.save(old, ref.path)
    train(cfg, tmp_path / "resumed")
    assert_same(_final_state(tmp_path / "straight"), _final_state(tmp_path / "resumed"))


def test_checkpoint_from_before_learner_records_resumes_bit_identical(tmp_path: Path) -> None:
    """A checkpoint written before asrd kept learner statistics resumes to the same training results;
    learner.csv then holds the evaluations after the resume, and from the second of them per member
    and level (the first also counts gradient steps taken before the checkpoint) the same rows as an
    uninterrupted run."""
    cfg = resolve("drawbridge", "hac", {**SMALL, "steps": 5000, "checkpoint_every": 3}, [{"seed": 1}, {"seed": 2}])
    train(cfg, tmp_path / "straight")
    interrupted = Trainer(cfg, tmp_path / "resumed")
    runs.write_config(tmp_path / "resumed", cfg.to_dict())
    interrupted.run(stop_after_rounds=4)
    ref = runs.list_checkpoints(tmp_path / "resumed")[0]
    state = torch.load(ref.path, weights_only=False)
    resumed_at = {m: row["env_steps"] for row in state["metrics"] for m in [row["member"]]}
    del state["learner_rows"]
    for level in ("top", "low"):
        del state[level]["stat_sums"], state[level]["stat_steps"]
    torch.save(state, ref.path)
    train(cfg, tmp_path / "resumed")
    straight, resumed = _final_state(tmp_path / "straight"), _final_state(tmp_path / "resumed")
    assert_same({k: v for k, v in straight.items() if not k.startswith("learner")},
                {k: v for k, v in resumed.items() if not k.startswith("learner")})
    rows = runs.read_learner(tmp_path / "resumed")
    assert rows and all(r["env_steps"] > resumed_at[r["member"]] for r in rows)
    later = {(r["member"], r["level"], r["env_steps"]): r for r in runs.read_learner(tmp_path / "straight")}
    for member in (0, 1):
        for level in ("top", "low"):
            mine = [r for r in rows if r["member"] == member and r["level"] == level][1:]
            assert mine and runs.same_rows([later[(member, level, r["env_steps"])] for r in mine], mine)


def test_a_resume_may_checkpoint_at_another_cadence_and_ends_bit_identical(tmp_path: Path) -> None:
    """How often a run checkpoints is each start's to choose (``with_checkpoints``): a run stopped at
    its round-3 checkpoint and resumed checkpointing every 2 rounds and by rounds only ends as the
    uninterrupted run, subgoal records included; each start records its cadence, and config.yaml
    keeps the one the run was created with."""
    from asrd.config import with_checkpoints

    cfg = resolve("drawbridge", "hac", {**SMALL, "steps": 5000, "checkpoint_every": 3}, [{"seed": 1}, {"seed": 2}])
    train(cfg, tmp_path / "straight")
    first = open_run(cfg, tmp_path / "resumed")
    first.run(stop_after_rounds=4)
    assert [c.round_index for c in runs.list_checkpoints(tmp_path / "resumed")] == [3]
    resumed = train(with_checkpoints(cfg, every=2, minutes=0), tmp_path / "resumed")
    assert resumed is not None and resumed.cfg.checkpoint_every == 2

    def by_member(run_dir: Path) -> dict[str, np.ndarray]:
        """The final state, its subgoal records member by member: a checkpoint writes the records since
        the last one member by member, so the files' row order follows where the checkpoints fell."""
        state = _final_state(run_dir)
        order = np.argsort(runs.read_subgoals(run_dir)["member"], kind="stable")
        return {**state, "subgoal_delta": state["subgoal_delta"][order], "subgoal_step": state["subgoal_step"][order]}

    assert_same(by_member(tmp_path / "straight"), by_member(tmp_path / "resumed"))
    final, previous = runs.list_checkpoints(tmp_path / "resumed")[:2]
    assert previous.round_index % 2 == 0 and previous.round_index % 3 != 0 and final.round_index > previous.round_index
    assert [s["checkpoints"] for s in runs.read_starts(tmp_path / "resumed")] == [
        {"every_rounds": 3, "minutes": 10.0}, {"every_rounds": 2, "minutes": 0.0}]
    assert runs.read_config(tmp_path / "resumed")["checkpoint_every"] == 3


def test_corrupt_latest_checkpoint_falls_back_to_previous(tmp_path: Path) -> None:
    cfg = resolve("drawbridge", "hac", {**SMALL, "steps": 4000}, [{"seed": 1}])
    trainer = Trainer(cfg, tmp_path)
    runs.write_config(tmp_path, cfg.to_dict())
    trainer.run(stop_after_rounds=4)
    latest, previous = runs.list_checkpoints(tmp_path)[:2]
    latest.path.write_bytes(latest.path.read_bytes()[:1000])  # truncated as by a crash mid-copy
    warnings: list[str] = []
    fresh = Trainer(cfg, tmp_path)
    assert fresh.load_latest_checkpoint(warnings.append)
    assert fresh.round == previous.round_index
    assert len(warnings) == 1 and latest.path.name in warnings[0] and "corrupt" in warnings[0]



def test_a_checkpoint_that_is_not_a_state_is_skipped_and_a_bug_in_loading_is_not(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    cfg = resolve("drawbridge", "hac", {**SMALL, "steps": 4000}, [{"seed": 1}])
    trainer = Trainer(cfg, tmp_path)
    runs.write_config(tmp_path, cfg.to_dict())
    trainer.run(stop_after_rounds=4)
    latest, previous = runs.list_checkpoints(tmp_path)[:2]
    torch.save([1, 2, 3], latest.path)  # a readable file that holds no trainer state
    warnings: list[str] = []
    fresh = Trainer(cfg, tmp_path)
    assert fresh.load_latest_checkpoint(warnings.append) and fresh.round == previous.round_index
    assert warnings == [f"checkpoint {latest.path.name} is corrupt (not a trainer state); trying the previous one"]

    def broken(self: Trainer, state: dict) -> None:
        raise AttributeError("a bug in loading")

    monkeypatch.setattr(Trainer, "load_state_dict", broken)
    with pytest.raises(AttributeError, match="a bug in loading"):
        Trainer(cfg, tmp_path).load_latest_checkpoint(warnings.append)


def test_run_folder_is_self_describing(tmp_path: Path) -> None:
    cfg = resolve("drawbridge", "hac", SMALL, [{"seed": 1, "quantile": 0.1, "window": 3}])
    train(cfg, tmp_path)
    config = runs.read_config(tmp_path)
    assert config["members"][0]["quantile"] == 0.1 and "torch" in config["versions"]
    assert config["versions"]["torch_cpu_capability"] == torch.backends.cpu.get_cpu_capability()
    assert config["versions"]["cpu"] not in ("", "unknown")
    commit = config["versions"]["asrd_commit"]
    assert commit == "unknown" or re.fullmatch(r"[0-9a-f]{40}(\+dirty)?", commit), commit
    [start] = runs.read_starts(tmp_path)
    assert start["round"] == 0 and start["versions"]["asrd_commit"] == commit
    assert runs.trained_with(tmp_path) == [commit]
    rows = runs.read_metrics(tmp_path)
    assert rows and rows[-1]["env_steps"] == cfg.steps
    assert {"eps_0", "eps_1", "eps_2", "eval_success", "train_success", "n_subgoals"} <= rows[0].keys()
    subgoals = runs.read_subgoals(tmp_path)
    assert subgoals["delta"].shape[1] == 3 and subgoals["epsilon"].shape[1] == 3
    assert np.all(np.diff(subgoals["env_step"]) >= 0)
    # once three samples exist the logged ε is no longer the fixed ε0 (adaptive SRD acted)
    assert not np.allclose(subgoals["epsilon"][-1], [0.1, 0.05, 0.2])
    summary = runs.read_summary(tmp_path)
    assert summary["final_success"][0] == pytest.approx(runs.final_success(rows, 0, cfg.steps))
    assert 0 < summary["cpu_time_s"] <= summary["wall_time_s"] * 1.5 and summary["peak_rss_mb"] > 50
    assert runs.is_done(tmp_path)
    assert train(cfg, tmp_path) is None  # DONE: nothing to do


def test_eval_first_evaluates_the_untrained_members_and_progress_reports_each_member() -> None:
    cfg = resolve("drawbridge", "hac", {**SMALL, "eval_first": True, "steps": 1500}, [{"seed": 1}, {"seed": 2}])
    trainer = Trainer(cfg)
    seen: list[dict] = []
    trainer.run(progress=seen.append)
    first = [r for r in trainer.metrics if r["env_steps"] == 0]
    assert sorted(r["member"] for r in first) == [0, 1]
    latest = seen[-1]["eval_success"]
    for i in range(2):
        assert latest[i] == [r for r in trainer.metrics if r["member"] == i][-1]["eval_success"]


def test_same_rows_takes_nan_as_equal_to_nan_and_nothing_else() -> None:
    nan = float("nan")
    row = {"member": 0, "q": nan, "td": 1.5}
    assert runs.same_rows([row], [dict(row)])
    assert not runs.same_rows([row], [{**row, "td": 1.25}])
    assert not runs.same_rows([row], [{**row, "q": 0.0}]) and not runs.same_rows([{**row, "q": 0.0}], [row])
    assert not runs.same_rows([row], [row, row]) and not runs.same_rows([row], [{"member": 0, "q": nan}])
