"""What the top level's critic makes of each kind of transition in its replay buffer.

A two-level HAC or HiTS top level stores three kinds of transitions (spec §2.2, §3.7):

- **penalty**: a failed subgoal test, with the original subgoal as action and the reward
  ``child_failure_penalty`` alone (no −1, no auxiliary term). The original code bootstraps it:
  done is the top level's own goal achievement. With ``bootstrap_testing_transitions: false``
  (the HAC paper's γ = 0) done is true, so its target is the penalty itself;
- **goal**: any other transition with done = true: the env goal, or a hindsight goal, reached;
- **step**: the rest, a reached (hindsight) subgoal that did not end the episode.

For each member and kind this gives the kind's share of the buffer, the share with done = true,
the critics' mean min(Q1, Q2) and the mean TD target y the learner regresses them on
(``BatchedSAC.td_target``, a′ drawn with a seeded generator). The difference between the step and
penalty targets is what a failed test costs against a reached subgoal: where it is small, the
top level learns little from its tests about which subgoals are reachable.

A row counts as a penalty when its reward equals the penalty exactly. HAC's other rewards are −1
and 0; a HiTS reward with its auxiliary term is continuous and equals the penalty with
probability zero.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import torch

if TYPE_CHECKING:
    from asrd.trainer import Trainer

KINDS = ("penalty", "step", "goal")
CHUNK_ROWS = 65536  # rows per member and forward pass: bounds the memory of a 20-million-row buffer


@dataclass(frozen=True)
class KindValues:
    """One kind of transition in one member's top-level buffer."""

    rows: int
    share: float        # of the member's stored rows
    done_share: float   # of this kind's rows
    q: float            # mean min(Q1, Q2)(s, a); nan when there are no rows
    target: float       # mean TD target y; nan when there are no rows


@dataclass(frozen=True)
class MemberValues:
    """A member's top-level buffer by kind, at the checkpoint's env steps."""

    member: int
    seed: int
    env_steps: int
    kinds: dict[str, KindValues]

    @property
    def target_gap(self) -> float:
        """Mean step target minus mean penalty target: what a failed test costs against a reached subgoal."""
        return self.kinds["step"].target - self.kinds["penalty"].target


def _mean(total: float, rows: float) -> float:
    return float(total / rows) if rows else float("nan")


def _kind_of(rew: np.ndarray, done: np.ndarray, penalty: np.float32) -> np.ndarray:
    """0 (penalty), 1 (step) or 2 (goal) per row, in the order of ``KINDS``."""
    is_penalty = rew == penalty
    return np.where(is_penalty, 0, np.where(done > 0.5, 2, 1))


def top_values(trainer: "Trainer", seed: int = 0) -> list[MemberValues]:
    """Per member with a non-empty top-level buffer, its rows by kind (see the module docstring)."""
    sac = trainer.top
    penalty = np.float32(trainer.cfg.child_failure_penalty)
    members = trainer.members
    sizes = [m.replay_top.size for m in members]
    sums = np.zeros((len(members), len(KINDS), 4))  # rows, done rows, sum Q, sum y
    gen = torch.Generator().manual_seed(seed)
    for start in range(0, max(sizes, default=0), CHUNK_ROWS):
        n = min(CHUNK_ROWS, max(sizes) - start)
        fields = members[0].replay_top.fields
        batch = {k: np.zeros((len(members), n, *shape), dtype) for k, (shape, dtype) in fields.items()}
        valid = np.zeros((len(members), n), bool)
        for i, m in enumerate(members):
            take = max(0, min(n, sizes[i] - start))
            for k in batch:
                batch[k][i, :take] = m.replay_top.data[k][start:start + take]
            valid[i, :take] = True
        tensors = {k: torch.from_numpy(v).to(sac.device) for k, v in batch.items()}
        noise = torch.randn(len(members), n, sac.act_dim, generator=gen).to(sac.device)
        with torch.no_grad():
            q = sac.q_min(tensors["obs"], tensors["act"]).double().cpu().numpy()
            y = sac.td_target(tensors, noise).double().cpu().numpy()
        kind = _kind_of(batch["rew"], batch["done"], penalty)
        for i in range(len(members)):
            for j in range(len(KINDS)):
                rows = valid[i] & (kind[i] == j)
                sums[i, j] += (rows.sum(), (batch["done"][i][rows] > 0.5).sum(), q[i][rows].sum(), y[i][rows].sum())
    out = []
    for i, m in enumerate(members):
        if sizes[i] == 0:
            continue
        kinds = {}
        for j, name in enumerate(KINDS):
            rows, done, sum_q, sum_y = sums[i, j]
            kinds[name] = KindValues(int(rows), float(rows / sizes[i]), _mean(done, rows), _mean(sum_q, rows),
                                     _mean(sum_y, rows))
        out.append(MemberValues(i, m.cfg.seed, m.total_step, kinds))
    return out


CSV_COLUMNS = ("member", "seed", "env_steps", "kind", "rows", "share", "done_share", "q", "target")


def csv_text(values: list[MemberValues]) -> str:
    """One row per member and kind, in ``CSV_COLUMNS`` (floats at full precision)."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    for mv in values:
        for kind, v in mv.kinds.items():
            writer.writerow([mv.member, mv.seed, mv.env_steps, kind, v.rows, v.share, v.done_share, v.q, v.target])
    return buf.getvalue()
