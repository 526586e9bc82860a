"""Evaluating a trained run: deterministic episodes at every level, optionally recorded as a GIF."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image

from asrd.her import convert_time
from asrd.runs import atomic_write
from asrd.trainer import Trainer


@dataclass(frozen=True)
class MemberEvaluation:
    member: int
    success_rate: float
    mean_return: float
    mean_length: float
    mean_subgoals: float


def evaluate_run(trainer: Trainer, episodes: int) -> list[MemberEvaluation]:
    """``episodes`` deterministic episodes per member on the members' evaluation envs."""
    results = trainer.evaluate(trainer.members, episodes)
    return [
        MemberEvaluation(
            member=i, success_rate=float(np.mean([r.success for r in rs])),
            mean_return=float(np.mean([r.env_return for r in rs])), mean_length=float(np.mean([r.length for r in rs])),
            mean_subgoals=float(np.mean([r.n_subgoals for r in rs])),
        )
        for i, rs in results.items()
    ]


def record_gif(trainer: Trainer, path: Path, member: int = 0, every: int = 2, fps: int = 25) -> int:
    """Render one deterministic episode of ``member`` with its current subgoal drawn; returns the frame count.

    The envs are rendered on a fresh copy built with ``render_mode='rgb_array'``, so the member's
    own evaluation env keeps its state. The GIF is written atomically (``asrd.runs.atomic_write``): a
    write that fails (disk full, no permission) leaves an earlier file at ``path`` as it was and
    raises ``RunFolderError`` naming it.
    """
    env_cls = type(trainer.members[member].eval_env)
    target = trainer.members[member]
    original_env = target.eval_env
    target.eval_env = env_cls(render_mode="rgb_array", goal_tolerance_scale=target.cfg.goal_tolerance_scale)
    target.eval_env.set_state(original_env.get_state())
    frames: list[np.ndarray] = []
    steps = [0]

    def observe(state) -> None:
        steps[0] += 1
        if steps[0] % every == 0:
            subgoal_time = (float(convert_time(state.time_left, trainer.levels.delta_t_max))
                            if trainer.levels.timed else None)
            state.env.set_render_subgoal(state.subgoal, subgoal_time)
            frames.append(state.env.render())

    try:
        trainer.collector.run([target], training=False, observer=observe)
    finally:
        target.eval_env.close()
        target.eval_env = original_env
    images = [Image.fromarray(f) for f in frames]
    atomic_write(path, lambda f: images[0].save(f, format="GIF", save_all=True, append_images=images[1:],
                                                duration=int(1000 / fps), loop=0))
    return len(images)
