"""Optional TensorBoard logging of the evaluation metrics, one event folder per member.

Tags follow CleanRL's layout: ``charts/…`` for episode statistics and ``asrd/…`` for the SRD.
Needs the ``tensorboard`` package (``pip install 'asrd[tensorboard]'``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from asrd.config import ConfigError

CHART_TAGS = {"eval_success": "charts/eval_success_rate", "train_success": "charts/train_success_rate",
              "eval_return": "charts/eval_episodic_return", "n_subgoals": "charts/eval_subgoals_per_episode",
              "mean_subgoal_distance": "charts/mean_subgoal_distance", "steps_per_s": "charts/SPS"}


class TensorBoardLogger:
    """A progress hook that writes every new metric row as scalars at the member's env step."""

    def __init__(self, log_dir: Path, n_members: int) -> None:
        try:
            from torch.utils.tensorboard import SummaryWriter
        except ImportError as exc:  # tensorboard is an optional extra
            raise ConfigError("--tensorboard: the tensorboard package is not installed "
                              "(pip install 'asrd[tensorboard]')") from exc
        self.writers = [SummaryWriter(str(Path(log_dir) / f"member_{i}")) for i in range(n_members)]

    def __call__(self, info: dict[str, Any]) -> None:
        for row in info["new_rows"]:
            writer = self.writers[row["member"]]
            step = int(row["env_steps"])
            for key, tag in CHART_TAGS.items():
                writer.add_scalar(tag, row[key], step)
            j = 0
            while f"eps_{j}" in row:
                writer.add_scalar(f"asrd/epsilon_{j}", row[f"eps_{j}"], step)
                j += 1
        for writer in self.writers:
            writer.flush()
