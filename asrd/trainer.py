"""The round loop: train K members in lockstep, each on the original schedule.

A round is one training episode of every member that still has budget and is not held (below):
1. **Collect** one episode per member in lockstep (``asrd.rollout``). Members that finish early
   wait; waiting costs no env steps and changes nothing in their own timeline.
2. **Learn**: the end-of-episode burst of each member (``asrd.learner``), batched and masked.
3. **Evaluate** a member after every ``test_frequency``-th of its own training episodes:
   ``n_test_episodes`` deterministic episodes on its own evaluation env, with no storage and no
   ASRD samples. A member is also evaluated once when its budget runs out, so the final-success
   window is never empty.
4. **Checkpoint** every ``checkpoint_every`` rounds, after the first round that ends
   ``checkpoint_minutes`` of wall time after the last checkpoint (so a killed piece of a long run
   loses at most that much), and at the end; always between rounds, so a resumed run continues
   from a round boundary and ends bit-identical to an uninterrupted one.

Where it computes is the start's ``asrd.device.Runtime``: the torch device of both levels'
networks, whether the replays keep a copy there, how the policies act, and how many worker
processes step the envs (``asrd.env_workers``). None of it is part of the configuration; each start
records its runtime in ``starts.jsonl`` (``asrd.provenance``), and a resumed run keeps its recorded
device unless the start names one. On the default runtime (``cpu``, all on the host, no env workers)
a run is the one it was before runtimes existed, bit for bit; env workers and a device copy of the
replay never change a result. Writing and reading the checkpoint files, and their layouts, are
``asrd.checkpoints``.

Per member, the timeline is exactly the original's: an episode, then its learning burst, then,
every ``test_frequency`` episodes, an evaluation. A driver may *hold* the members at an env-step
count (``hold_at``, successive halving's rungs): a member that has reached it sits out the rounds,
taking no env steps, gradient steps or evaluations, until the hold moves. It counts only its own
episodes, so a held member's timeline is the one it would have had without the hold.
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Any, Callable

import numpy as np
import torch

import envs
from asrd import checkpoints
from asrd import device as devices
from asrd import runs
from asrd.checkpoints import CheckpointError
from asrd.checkpoints import check_finished_under  # in __all__: older callers import it from here
from asrd.config import RunConfig, from_dict
from asrd.device import Runtime
from asrd.env_workers import EnvPool
from asrd.episodes import EpisodeResult
from asrd.levels import TwoLevels, two_levels
from asrd.learner import learn
from asrd.member import Member, member_threshold
from asrd.provenance import peak_rss_mb, start_record, versions
from asrd.replay import LowLevelReplay, ReplayBuffer, transition_fields
from asrd.rollout import Collector
from asrd.sac import BatchedSAC
from asrd.srd import Criterion, make_criterion

ProgressHook = Callable[[dict[str, Any]], None]


def learner_row(member: int, env_steps: int, level: str, stats: dict[str, float]) -> dict[str, Any]:
    """A ``learner.csv`` row from ``BatchedSAC.take_stats``: the mean squared TD error as its root."""
    return {"member": member, "env_steps": env_steps, "level": level, "grad_steps": stats["grad_steps"],
            "alpha": stats["alpha"], "q": stats["q"], "target": stats["target"],
            "td_rms": math.nan if math.isnan(stats["td_sq"]) else math.sqrt(stats["td_sq"]),
            "log_prob": stats["log_prob"]}


def _seed_streams(seed: int) -> tuple[np.random.Generator, torch.Generator]:
    """A member's numpy stream (env seeds, exploration, replay sampling, noise) and its torch init generator."""
    agent_seq, torch_seq = np.random.SeedSequence(seed).spawn(2)
    gen = torch.Generator().manual_seed(int(torch_seq.generate_state(1, np.uint64)[0] % (2**63)))
    return np.random.default_rng(agent_seq), gen


class Trainer:
    """All state of one run: members, both levels' batched SAC, metrics and the run folder.

    ``runtime`` says where it computes (``asrd.device``; default: the CPU, all on the host, no env
    workers); settings it leaves unset take their defaults. With env workers, ``close`` ends them.
    The process-wide settings (one torch thread, the heap) are the entry point's to set
    (``asrd.process.configure_training_process``).
    """

    def __init__(self, cfg: RunConfig, run_dir: Path | None = None, warn: Callable[[str], None] = print,
                 runtime: Runtime | None = None) -> None:
        self.cfg = cfg
        self.run_dir = None if run_dir is None else Path(run_dir)
        self.warn = warn  # tells the user of a member that stopped
        self.runtime = devices.for_start(runtime, None)
        device = self.runtime.torch_device()
        self.env_pool = EnvPool(self.runtime.env_workers, cfg.env, cfg.env_settings) if self.runtime.env_workers else None
        self.view = envs.hierarchy_view(cfg.env, cfg.env_settings)
        self.criterion: Criterion = make_criterion(self.view, cfg.srd_criterion)
        env_cls = envs.env_class(cfg.env, cfg.env_settings)
        gens = []
        self.members: list[Member] = []
        cap_low, cap_top = cfg.derived.buffer_sizes
        probe = env_cls()
        self.levels: TwoLevels = two_levels(cfg, self.view, probe)
        probe.close()
        lv = self.levels
        for i, mc in enumerate(cfg.members):
            rng, gen = _seed_streams(mc.seed)
            gens.append(gen)
            self.members.append(Member(
                index=i, cfg=mc, rng=rng,
                env=self._make_env(env_cls, i, mc.goal_tolerance_scale),
                eval_env=self._make_env(env_cls, i, mc.goal_tolerance_scale),
                srd=member_threshold(self.criterion, mc, cfg.srd_floor, cfg.srd_rule),
                replay_low=LowLevelReplay(cap_low, len(self.view.low_obs_indices), lv.subgoal_dim, lv.low_act_dim,
                                          lv.delta_t_max if lv.timed else None),
                replay_top=ReplayBuffer(cap_top, transition_fields(lv.top_obs_dim, lv.top_act_dim)),
                step_budget=cfg.steps,
            ))
        if self.runtime.replay == "device":
            for m in self.members:
                m.replay_low.keep_on(device)
                m.replay_top.keep_on(device)
        k = cfg.n_members
        acting = self.runtime.acting or devices.DEFAULT.acting
        self.top = BatchedSAC(k, lv.top_obs_dim, lv.top_act_dim, cfg.top, gens, device, acting)
        self.low = BatchedSAC(k, lv.low_obs_dim, lv.low_act_dim, cfg.low, gens, device, acting)
        self.collector = Collector(cfg, lv, self.criterion, self.top, self.low, self.env_pool)
        self.round = 0
        self.metrics: list[dict[str, Any]] = []
        self.learner_rows: list[dict[str, Any]] = []  # learner.csv: one row per metric row and level
        self.wall_time = 0.0
        self.cpu_time = 0.0  # CPU seconds of this run's processes, summed over resumes
        self.peak_rss_mb = 0.0  # the largest peak RSS of any of them
        self.last_checkpoint: int | None = None  # round of the newest checkpoint written or loaded
        self.hold_at: int | None = None  # members with this many env steps sit out rounds (a driver's pause)
        self._reported_rows = 0
        self._latest_row: dict[int, dict[str, Any]] = {}

    def _make_env(self, env_cls: type, member: int, goal_tolerance_scale: float) -> Any:
        """A member's env: in this process, or in env worker ``member`` mod the worker count."""
        if self.env_pool is None:
            return env_cls(goal_tolerance_scale=goal_tolerance_scale)
        return self.env_pool.make(member, goal_tolerance_scale=goal_tolerance_scale)

    def close(self) -> None:
        """End the env workers, if any (the trainer can no longer step its envs)."""
        if self.env_pool is not None:
            self.env_pool.close()

    # ----- the loop -----

    def active_members(self) -> list[Member]:
        return [m for m in self.members if m.total_step < m.step_budget and not m.stop_reason]

    def training_members(self) -> list[Member]:
        """The active members that play the next round: those not held at ``hold_at`` env steps."""
        return [m for m in self.active_members() if self.hold_at is None or m.total_step < self.hold_at]

    def end_budget(self, index: int) -> None:
        """End a member's training between rounds at the env steps it has taken: it takes no more env
        steps, gradient steps or evaluations, and keeps its whole state (successive halving's stop)."""
        member = self.members[index]
        member.step_budget = min(member.step_budget, member.total_step)
        member.finished_eval = True

    def train_round(self) -> list[EpisodeResult]:
        """Collect one episode per member still training (not held), then learn."""
        active = self.training_members()
        results = self.collector.run(active, training=True)
        trained = [False] * len(self.members)
        for r in results:
            member = self.members[r.member]
            if r.nonfinite:
                self.stop_failed(member, r.nonfinite)
                continue
            member.train_episodes += 1
            member.window_train.append(r)
            trained[r.member] = not r.budget_exhausted
        for member, level in learn(self.members, trained, self.top, self.low, self.cfg.top, self.cfg.low):
            self.stop_failed(member, f"non-finite {level}-level loss or parameters at env step {member.total_step}")
        self.round += 1
        return results

    def stop_failed(self, member: Member, reason: str) -> None:
        """Stop one member for good; the others go on. Its network rows are cleared, so no
        checkpoint holds its non-finite values, and its last good checkpoint is kept."""
        member.stop_reason = f"member {member.index} (seed {member.cfg.seed}): {reason}"
        member.last_good_checkpoint = self.last_checkpoint
        for sac in (self.top, self.low):
            sac.clear_members(np.array([member.index]))
        kept = ("no checkpoint was written before" if self.run_dir is None or self.last_checkpoint is None
                else f"its last good checkpoint is {runs.checkpoint_path(self.run_dir, self.last_checkpoint)}")
        self.warn(f"{member.stop_reason}; it stopped ({kept}), the other members go on")

    def evaluate(self, members: list[Member], episodes: int | None = None) -> dict[int, list[EpisodeResult]]:
        """Deterministic episodes of the given members; nothing is stored or learned."""
        out: dict[int, list[EpisodeResult]] = {m.index: [] for m in members}
        for _ in range(episodes or self.cfg.n_test_episodes):
            for r in self.collector.run([m for m in members if not m.stop_reason], training=False):
                if r.nonfinite:
                    self.stop_failed(self.members[r.member], r.nonfinite)
                    del out[r.member]
                else:
                    out[r.member].append(r)
        return out

    def _metric_rows(self, evals: dict[int, list[EpisodeResult]]) -> list[dict[str, Any]]:
        rows = []
        for idx, results in evals.items():
            m = self.members[idx]
            train = m.window_train
            dists = [d for r in train for d in r.subgoal_distances]
            elapsed = max(self.wall_time - m.last_eval_wall, 1e-9)
            row = {
                "member": idx, "round": m.train_episodes, "env_steps": m.total_step, "train_episodes": m.train_episodes,
                "eval_success": float(np.mean([r.success for r in results])),
                "train_success": float(np.mean([r.success for r in train])) if train else float("nan"),
                "eval_return": float(np.mean([r.env_return for r in results])),
                "n_subgoals": float(np.mean([r.n_subgoals for r in results])),
                "mean_subgoal_distance": float(np.mean(dists)) if dists else float("nan"),
                "steps_per_s": (m.total_step - m.last_eval_steps) / elapsed,
                "wall_time_s": self.wall_time,
            }
            for j, eps in enumerate(m.srd.epsilon()):
                row[f"eps_{j}"] = float(eps)
            rows.append(row)
            for level, sac in (("top", self.top), ("low", self.low)):
                (stats,) = sac.take_stats([idx])
                self.learner_rows.append(learner_row(idx, m.total_step, level, stats))
            m.window_train = []
            m.last_eval_wall = self.wall_time
            m.last_eval_steps = m.total_step
        return rows

    def run(self, progress: ProgressHook | None = None, stop_after_rounds: int | None = None) -> None:
        """Train until every member used its budget or is held (or ``stop_after_rounds`` rounds ran in
        this call). The run folder is finished once no member has budget left."""
        rounds_here = 0
        last_save = time.perf_counter()
        if self.cfg.eval_first and self.round == 0 and not self.metrics:
            self.metrics += self._metric_rows(self.evaluate(self.members))
        while self.training_members():
            start, cpu_start = time.perf_counter(), time.process_time()
            played = {r.member for r in self.train_round()}
            # the round's training counts in the rows of the evaluations it makes due; their own time in the next
            self.wall_time += time.perf_counter() - start
            self.cpu_time += time.process_time() - cpu_start
            start, cpu_start = time.perf_counter(), time.process_time()
            due = [m for m in self.members if m.index in played and not m.finished_eval and not m.stop_reason and
                   (m.total_step >= m.step_budget or m.train_episodes % self.cfg.test_frequency == 0)]
            if due:
                self.metrics += self._metric_rows(self.evaluate(due))
                for m in due:
                    if m.total_step >= m.step_budget:
                        m.finished_eval = True
            self.wall_time += time.perf_counter() - start
            self.cpu_time += time.process_time() - cpu_start
            self.peak_rss_mb = max(self.peak_rss_mb, peak_rss_mb())
            rounds_here += 1
            if progress is not None:
                progress(self.progress_info())
            if self.run_dir is not None and (self.round % self.cfg.checkpoint_every == 0 or not self.active_members()
                                             or self._checkpoint_due(last_save)):
                self.save_checkpoint()
                last_save = time.perf_counter()
            if stop_after_rounds is not None and rounds_here >= stop_after_rounds:
                return
        if self.run_dir is not None and not self.active_members():
            self.finish()

    def _checkpoint_due(self, last_save: float) -> bool:
        """Whether ``checkpoint_minutes`` of wall time have passed since the last checkpoint."""
        minutes = self.cfg.checkpoint_minutes
        return minutes > 0 and time.perf_counter() - last_save >= 60.0 * minutes

    def progress_info(self) -> dict[str, Any]:
        """Counters for progress displays; ``new_rows`` are the metric rows added since the last call."""
        new_rows = self.metrics[self._reported_rows:]
        self._reported_rows = len(self.metrics)
        for row in new_rows:
            self._latest_row[row["member"]] = row
        steps = [m.total_step for m in self.members]
        last = self._latest_row
        return {
            "round": self.round, "env_steps": steps, "total_steps": self.cfg.steps, "wall_time": self.wall_time,
            "eval_success": [last.get(i, {}).get("eval_success", float("nan")) for i in range(len(self.members))],
            "train_success": [last.get(i, {}).get("train_success", float("nan")) for i in range(len(self.members))],
            "epsilon": [m.srd.epsilon().tolist() for m in self.members],
            "new_rows": new_rows,
        }

    # ----- the run folder -----

    def summary(self) -> dict[str, Any]:
        return {
            "env": self.cfg.env, "algo": self.cfg.algo, "steps": self.cfg.steps,
            "final_success": [runs.final_success(self.metrics, m.index, self.cfg.steps) for m in self.members],
            "members": [dict(vars(m.cfg)) for m in self.members],
            "env_steps": [m.total_step for m in self.members],
            "member_status": [self._status(m) for m in self.members],
            "wall_time_s": self.wall_time,
            "cpu_time_s": self.cpu_time,
            "peak_rss_mb": self.peak_rss_mb,
            "metric": "mean eval success over evaluations in the last 10% of training steps",
            "config": self.cfg.to_dict(),  # what the run was trained under (check_finished_under)
        }

    def _status(self, member: Member) -> dict[str, Any]:
        if not member.stop_reason:
            if member.total_step < member.step_budget:
                return {"status": "training"}
            ended = {} if member.step_budget == self.cfg.steps else {"ended_early_at": member.step_budget}
            return {"status": "finished", **ended}
        last = member.last_good_checkpoint
        return {"status": "stopped", "message": member.stop_reason,
                "last_good_checkpoint": None if last is None else runs.checkpoint_path(Path(), last).as_posix()}

    def finish(self) -> None:
        assert self.run_dir is not None
        runs.write_summary(self.run_dir, _json_safe(self.summary()))
        runs.mark_done(self.run_dir)

    def _flush_subgoals(self) -> None:
        assert self.run_dir is not None
        member, step, delta, achieved, eps = [], [], [], [], []
        for m in self.members:
            for (env_step, d, ach, e) in m.subgoal_log:
                member.append(m.index)
                step.append(env_step)
                delta.append(d)
                achieved.append(ach)
                eps.append(e)
            m.subgoal_log = []
        if member:
            runs.write_subgoal_part(self.run_dir, self.round, {
                "member": np.asarray(member, np.int16), "env_step": np.asarray(step, np.int64),
                "delta": np.asarray(delta, np.float32), "achieved": np.asarray(achieved, bool),
                "epsilon": np.asarray(eps, np.float32)})

    def state_dict(self) -> dict[str, Any]:
        return {
            "layout": checkpoints.CHECKPOINT_LAYOUT,
            "config": self.cfg.to_dict(),  # what it was trained under (see load_latest_checkpoint)
            "round": self.round, "wall_time": self.wall_time, "metrics": self.metrics,
            "learner_rows": self.learner_rows,
            "cpu_time": self.cpu_time, "peak_rss_mb": self.peak_rss_mb,
            "top": self.top.state_dict(), "low": self.low.state_dict(),
            "members": [m.state_dict() for m in self.members],
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        state = checkpoints.upgraded_checkpoint(state)
        self.round, self.wall_time, self.metrics = state["round"], state["wall_time"], state["metrics"]
        self.cpu_time, self.peak_rss_mb = state.get("cpu_time", 0.0), state.get("peak_rss_mb", 0.0)
        self.learner_rows = state.get("learner_rows", [])  # none in a checkpoint written before learner.csv
        self.top.load_state_dict(state["top"])
        self.low.load_state_dict(state["low"])
        for m, ms in zip(self.members, state["members"]):
            m.load_state_dict(ms)

    def save_checkpoint(self) -> None:
        """Write subgoal records, metrics and the full state; keep the two newest checkpoints and
        the last good one of each stopped member."""
        assert self.run_dir is not None
        self._flush_subgoals()
        runs.write_metrics(self.run_dir, self.metrics, self.criterion.n_groups)
        runs.write_learner(self.run_dir, self.learner_rows)
        checkpoints.write_checkpoint(runs.checkpoint_path(self.run_dir, self.round), self.state_dict())
        self.last_checkpoint = self.round
        runs.prune_checkpoints(self.run_dir, also_keep=[m.last_good_checkpoint for m in self.members
                                                        if m.stop_reason and m.last_good_checkpoint is not None])

    def load_latest_checkpoint(self, warn: Callable[[str], None] = print) -> bool:
        """Resume from the newest readable checkpoint; a corrupt one is reported and skipped. A checkpoint
        trained under another configuration than this trainer's (``config.yaml`` edited after it was
        written) is a ``ConfigError`` naming the keys that differ: resuming it would train a run that is
        half one configuration and half another. Checkpoints written before they recorded their
        configuration are trusted."""
        assert self.run_dir is not None
        found = checkpoints.newest_readable(self.run_dir, warn)
        if found is None:
            return False
        ref, state = found
        checkpoints.check_trained_under(state, self.cfg, self.run_dir / "config.yaml", ref.path)
        self.load_state_dict(state)
        runs.drop_subgoal_parts_after(self.run_dir, self.round)
        self.last_checkpoint = ref.round_index
        return True


def _json_safe(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


def open_run(cfg: RunConfig, run_dir: Path, warn: Callable[[str], None] = print,
             runtime: Runtime | None = None) -> Trainer:
    """The trainer of ``run_dir`` for ``cfg``, at its newest checkpoint if it has one.

    A new folder gets ``config.yaml``; an existing one must hold the same configuration, but for how
    often it checkpoints: ``cfg``'s cadence is this start's (``asrd.config.with_checkpoints``). Every
    start, the first and each resume, is recorded in ``starts.jsonl`` with the round it starts
    from, the versions (commit, CPU, kernels, libraries) it trains with and its runtime (device,
    the device's name, replay and acting placement, env workers), since a resumed run may be
    continued by other code, on another host or on another device than the one ``config.yaml``
    names. The settings ``runtime`` leaves unset are those the run's last start recorded
    (``asrd.device.for_start``): a resumed run keeps its device. A device this machine lacks is a
    ``DeviceError`` before anything is written.
    """
    run_dir = Path(run_dir)
    runtime = devices.for_start(runtime, devices.recorded_runtime(runs.read_starts(run_dir)))
    runs.make_folder(run_dir)
    trained_with = versions()
    if (run_dir / "config.yaml").exists():
        runs.check_same_config(run_dir, cfg)
    else:
        runs.write_config(run_dir, {**cfg.to_dict(), "versions": trained_with})
    trainer = Trainer(cfg, run_dir, warn, runtime)
    try:
        trainer.load_latest_checkpoint(warn)
        runs.record_start(run_dir, start_record(trainer.round, trained_with, trainer.runtime,
                                                (cfg.checkpoint_every, cfg.checkpoint_minutes)))
    except BaseException:
        trainer.close()
        raise
    return trainer


def train(cfg: RunConfig, run_dir: Path, progress: ProgressHook | None = None,
          warn: Callable[[str], None] = print, runtime: Runtime | None = None) -> Trainer | None:
    """Train all members of ``cfg`` into ``run_dir`` on ``runtime`` (see ``open_run``); resumes from its
    checkpoint, returns at once if DONE. The env workers, if any, end with the training."""
    if runs.is_done(run_dir):
        return None
    trainer = open_run(cfg, run_dir, warn, runtime)
    try:
        trainer.run(progress)
    finally:
        trainer.close()
    return trainer


def read_run_config(run_dir: Path) -> RunConfig:
    """The validated ``RunConfig`` stored in a run folder (its ``versions`` record is ignored)."""
    return from_dict(runs.read_config(run_dir))


def load_trainer(run_dir: Path) -> Trainer:
    """The trainer of a run folder at its latest checkpoint (for evaluation)."""
    run_dir = Path(run_dir)
    trainer = Trainer(read_run_config(run_dir), run_dir)
    if not trainer.load_latest_checkpoint():
        raise CheckpointError(f"checkpoints: {run_dir} has no checkpoint yet")
    return trainer


# what other modules import from here; CheckpointError and check_finished_under live in asrd.checkpoints,
# versions in asrd.provenance (tests/test_fingerprint.py imports it from here)
__all__ = ["CheckpointError", "ProgressHook", "Trainer", "check_finished_under", "learner_row", "load_trainer",
           "open_run", "read_run_config", "train", "versions"]
