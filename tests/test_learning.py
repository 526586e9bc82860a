"""Learning within a fixed budget: HiTS with the original settings on Drawbridge.

Untrained deterministic HiTS hierarchies never reach the Drawbridge goal (0/8 seeds, 3 episodes
each): the top level's timed subgoals exhaust its budget of 5 long before the bridge opens. So
reaching the goal in evaluation is evidence of learning, and the test fails when learning is
broken (e.g. a zero learning rate, wrong targets or wrong HER labels).
"""

from __future__ import annotations

import numpy as np
import pytest

from asrd.config import resolve
from asrd.trainer import Trainer

BUDGET = 30_000  # env steps per member; about a minute on one core


@pytest.mark.slow
def test_hits_learns_drawbridge_within_budget() -> None:
    cfg = resolve("drawbridge", "hits", {"steps": BUDGET, "n_test_episodes": 2}, [{"seed": 1}, {"seed": 2}])
    untrained = Trainer(cfg)
    before = untrained.evaluate(untrained.members, 2)
    assert not any(r.success for rs in before.values() for r in rs)
    trainer = Trainer(cfg)
    trainer.run()
    best = [max(r["eval_success"] for r in trainer.metrics if r["member"] == i) for i in range(2)]
    last = [[r["eval_success"] for r in trainer.metrics if r["member"] == i][-3:] for i in range(2)]
    assert max(best) == 1.0, f"no member ever reached the goal in evaluation: {best}"
    assert np.mean([np.mean(x) for x in last]) >= 0.5, f"success over the last three evaluations: {last}"
