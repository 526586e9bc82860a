"""Learning within a fixed budget: HAC with the original hyperparameters on Drawbridge.

For the seeds below the untrained deterministic hierarchy never reaches the goal (the ship does
not wait for the bridge or stops short of the goal), so reaching it in evaluation is evidence of
learning. The same run with learning switched off (a learning rate of 1e-12) must stay at zero,
which shows the test fails when learning is broken. About half a minute on a free core.
"""

from __future__ import annotations

import numpy as np
import pytest

from asrd.config import resolve
from asrd.trainer import Trainer

SEEDS = [1, 2, 6, 7]
BUDGET = {"steps": 20_000, "n_test_episodes": 1, "test_frequency": 2}  # Drawbridge is deterministic


def eval_history(overrides: dict) -> list[list[float]]:
    cfg = resolve("drawbridge", "hac", {**BUDGET, **overrides}, [{"seed": s} for s in SEEDS])
    trainer = Trainer(cfg)
    trainer.run()
    return [[r["eval_success"] for r in trainer.metrics if r["member"] == i] for i in range(len(SEEDS))]


@pytest.mark.slow
def test_hac_learns_drawbridge_within_budget() -> None:
    cfg = resolve("drawbridge", "hac", BUDGET, [{"seed": s} for s in SEEDS])
    untrained = Trainer(cfg)
    assert not any(r.success for rs in untrained.evaluate(untrained.members, 1).values() for r in rs)
    learned = eval_history({})
    assert all(max(h) == 1.0 for h in learned), f"a member never reached the goal: {learned}"
    assert np.mean([v for h in learned for v in h]) >= 0.4, learned
    frozen = eval_history({"low.lr": 1e-12, "top.lr": 1e-12})
    assert max(v for h in frozen for v in h) == 0.0, f"success without learning: {frozen}"
