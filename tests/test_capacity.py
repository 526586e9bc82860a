"""Replay capacities: a run shorter than the original is the start of the original run."""

from __future__ import annotations

import pytest

from asrd import config as asrd_config
from asrd.experiments.sweeps import grid
from asrd.experiments.reproduce import spec_path
from asrd.experiments.sweeps.spec import load_spec
from asrd.trainer import Trainer
from test_trainer import assert_same, member_view

PAIRS = [(env, algo) for env in ("drawbridge", "platforms", "pendulum", "ur5reacher") for algo in ("hac", "hits")]


def short_budget_config(env: str, algo: str) -> asrd_config.RunConfig:
    """The resolved config of one Table-1 run at the ``short`` budget, as the sweep builds it."""
    spec = load_spec(spec_path("table1"))
    plan = grid.expand(spec, spec.budget("short"))
    process = next(p for p in plan.processes if p.env == env and p.algo == algo)
    return process.resolve()


@pytest.mark.parametrize("env,algo", PAIRS)
def test_short_budget_keeps_the_original_capacities(env: str, algo: str) -> None:
    short = short_budget_config(env, algo)
    paper = asrd_config.resolve(env, algo)
    assert short.steps < paper.steps
    low, top = short.derived.buffer_sizes
    assert (low, top) == paper.derived.buffer_sizes
    assert low >= short.low.batch_size and top >= short.top.batch_size


def test_a_run_longer_than_the_preset_derives_capacities_from_its_own_steps() -> None:
    paper = asrd_config.resolve("drawbridge", "hac")
    longer = asrd_config.resolve("drawbridge", "hac", {"steps": 2 * paper.steps})
    assert longer.derived.buffer_sizes[1] == 2 * paper.derived.buffer_sizes[1]
    pinned = asrd_config.resolve("drawbridge", "hac", {"steps": 1000, "capacity_steps": 1000})
    assert pinned.derived.buffer_sizes[1] < pinned.top.batch_size


@pytest.mark.parametrize("algo", ["hac", "hits"])
def test_a_short_run_is_the_start_of_the_original_run(algo: str) -> None:
    """The first rounds of a 4000-step run equal those of the preset-length run, bit for bit.

    Pinning the capacities to 2000 steps (what the old rule, capacities from the run's own steps,
    gives a 2000-step run) makes the top buffer (40 rows) wrap within these rounds, and the runs
    part: the test tells the two rules apart.
    """
    small = {"low.batch_size": 64, "top.batch_size": 32, "top.grad_steps_per_env_step": 0.05,
             "low.grad_steps_per_env_step": 0.05, "test_frequency": 1000}
    members = [{"seed": 2, "quantile": 0.25, "window": 5}]
    original = Trainer(asrd_config.resolve("drawbridge", algo, small, members))
    short = Trainer(asrd_config.resolve("drawbridge", algo, {**small, "steps": 4000}, members))
    pinned = Trainer(asrd_config.resolve("drawbridge", algo, {**small, "steps": 4000, "capacity_steps": 2000}, members))
    for trainer in (original, short, pinned):
        while trainer.members[0].total_step < 3000:
            trainer.train_round()
    assert len(original.members[0].replay_top) > 40, "the top buffer must outgrow the pinned capacity"
    assert original.round == short.round == pinned.round
    assert_same(member_view(original, 0), member_view(short, 0))
    with pytest.raises(AssertionError):
        assert_same(member_view(original, 0), member_view(pinned, 0))
