"""``--device``: cpu explicit is the default bit for bit, cuda is refused in one line where there is no
CUDA, auto resolves to what the machine has, a run folder records its device, and the device paths
of ``BatchedSAC`` and the replay compute what the default path computes."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch
from typer.testing import CliRunner

from asrd import device as devices
from asrd.checkpoints import read_checkpoint
from asrd.config import resolve
from asrd.device import DeviceError, Runtime
from asrd.replay import LowLevelReplay, ReplayBuffer, transition_fields
from asrd.sac import BatchedSAC
from asrd.trainer import Trainer
from asrd_cli.main import app
from test_fingerprint import MEMBERS, SCENARIOS, SMALL, host_key, load_record, sha256, state_blocks

NO_CUDA_LINE = "error: device: CUDA is not available on this machine (torch.cuda.is_available() is False)"
TINY = {"steps": 600, "test_frequency": 2, "n_test_episodes": 1, "checkpoint_every": 100,
        "low.batch_size": 32, "top.batch_size": 16, "low.learning_starts": 0, "top.learning_starts": 0,
        "low.grad_steps_per_env_step": 0.05, "top.grad_steps_per_env_step": 0.05}
no_cuda = pytest.mark.skipif(torch.cuda.is_available(), reason="this machine has CUDA")


def _train(out: Path, *extra: str) -> object:
    return CliRunner().invoke(app, ["train", "--env", "drawbridge", "--algo", "hac", "--quantile", "0.25",
                                    "--seeds", "3,5", "--quiet", "--out", str(out), *extra]
                              + [f"--set={k}={v}" for k, v in TINY.items()])


def _last_start(run_dir: Path) -> dict:
    return json.loads((run_dir / "starts.jsonl").read_text().splitlines()[-1])


def _checkpoint_tensors(run_dir: Path) -> dict[str, torch.Tensor]:
    path = sorted((run_dir / "checkpoints").glob("round_*.pt"))[-1]
    state = read_checkpoint(path)
    out = {}
    for level in ("top", "low"):
        for key, value in state[level].items():
            if isinstance(value, dict):
                out.update({f"{level}.{key}.{k}": v for k, v in value.items()})
            else:
                out[f"{level}.{key}"] = value
    return out


def test_device_cpu_given_trains_the_default_run_bit_for_bit(tmp_path: Path) -> None:
    default, given = tmp_path / "default", tmp_path / "cpu"
    for out, extra in ((default, ()), (given, ("--device", "cpu"))):
        result = _train(out, *extra)
        assert result.exit_code == 0, result.output
    a, b = _checkpoint_tensors(default), _checkpoint_tensors(given)
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)
    timing = ("steps_per_s", "wall_time_s")
    rows = [[{k: v for k, v in zip(lines[0].split(","), line.split(",")) if k not in timing}
             for line in lines[1:]] for lines in ((p / "metrics.csv").read_text().splitlines() for p in (default, given))]
    assert rows[0] == rows[1] and rows[0]
    assert (default / "learner.csv").read_text() == (given / "learner.csv").read_text()


def test_a_trainer_on_the_cpu_runtime_matches_the_recorded_fingerprint() -> None:
    name = "drawbridge-hac"
    exact = load_record()[name]["sha256"].get(host_key())
    if exact is None:
        pytest.skip(f"no exact fingerprint recorded for {host_key()}")
    env, algo, steps = SCENARIOS[name]
    trainer = Trainer(resolve(env, algo, {**SMALL, "steps": steps}, MEMBERS),
                      runtime=Runtime(device="cpu", replay="device", acting="host"))
    trainer.run()
    assert sha256(state_blocks(trainer)) == exact  # a device copy of the replay gathers the same batches


@no_cuda
@pytest.mark.parametrize("command", [
    ["train", "--env", "drawbridge", "--algo", "hac", "--quiet"],
    ["sweep", "paper/table1.yaml", "--budget", "smoke"],
    ["tune-q", "--env", "drawbridge", "--algo", "hac"],
])
def test_device_cuda_without_cuda_is_one_line_and_writes_nothing(tmp_path: Path, command: list[str]) -> None:
    out = tmp_path / "out"
    result = CliRunner().invoke(app, [*command, "--out", str(out), "--device", "cuda"])
    assert result.exit_code == 2
    assert result.output.strip() == NO_CUDA_LINE
    assert not out.exists()


def test_device_auto_resolves_to_what_the_machine_has(monkeypatch: pytest.MonkeyPatch) -> None:
    assert devices.resolve_device("auto") == ("cuda" if torch.cuda.is_available() else "cpu")
    monkeypatch.setattr(devices, "cuda_available", lambda: True)
    assert devices.resolve_device("auto") == "cuda"
    monkeypatch.setattr(devices, "cuda_available", lambda: False)
    assert devices.resolve_device("auto") == "cpu"
    with pytest.raises(DeviceError, match="CUDA is not available"):
        devices.resolve_device("cuda")
    with pytest.raises(DeviceError, match="expected one of cpu, cuda, auto"):
        devices.check_runtime("tpu")
    assert devices.check_runtime("cuda", here=False).device == "cuda"  # checked where the jobs run


@no_cuda
def test_the_run_folder_records_the_device_and_a_resume_keeps_it(tmp_path: Path) -> None:
    run = tmp_path / "run"
    result = _train(run, "--device", "auto", "--set=steps=300")
    assert result.exit_code == 0, result.output
    start = _last_start(run)
    assert start["runtime"]["device"] == "cpu"
    assert start["runtime"]["device_name"] == devices.device_name("cpu") != ""
    assert {"replay": "host", "acting": "host", "env_workers": 0}.items() <= start["runtime"].items()
    for library in ("torch", "numpy", "gymnasium", "mujoco", "pymunk"):
        assert start["versions"][library]
    # as if the first start had trained on a GPU: a resume keeps cuda, which this machine lacks
    path = run / "starts.jsonl"
    path.write_text(json.dumps({**start, "runtime": {**start["runtime"], "device": "cuda"}}) + "\n")
    (run / "DONE").unlink()
    resumed = CliRunner().invoke(app, ["train", "--resume", str(run), "--quiet"])
    assert resumed.exit_code == 2
    assert resumed.output.strip() == ("error: device: the run was trained on cuda and CUDA is not available on this "
                                      "machine (torch.cuda.is_available() is False); pass --device cpu to go on on "
                                      "the CPU")
    assert len(path.read_text().splitlines()) == 1  # nothing was written
    resumed = CliRunner().invoke(app, ["train", "--resume", str(run), "--quiet", "--device", "cpu"])
    assert resumed.exit_code == 0, resumed.output
    assert _last_start(run)["runtime"]["device"] == "cpu"


def test_a_start_keeps_the_recorded_settings_it_does_not_name() -> None:
    recorded = {"device": "cpu", "replay": "device", "acting": "device", "env_workers": 3}
    kept = devices.for_start(Runtime(), recorded)
    assert (kept.device, kept.replay, kept.acting, kept.env_workers) == ("cpu", "device", "device", 0)
    named = devices.for_start(Runtime(replay="host"), recorded)
    assert (named.replay, named.acting) == ("host", "device")
    moved = devices.for_start(Runtime(device="cpu"), {**recorded, "device": "cuda"})  # another device: defaults
    assert (moved.device, moved.replay, moved.acting) == ("cpu", "host", "host")
    assert devices.for_start(None, None) == devices.DEFAULT


def _sac(k: int, device: torch.device | None, acting: str = "host") -> BatchedSAC:
    cfg = resolve("drawbridge", "hits").low
    gens = [torch.Generator().manual_seed(100 + i) for i in range(k)]
    if device is None:
        return BatchedSAC(k, 7, 2, cfg, gens)
    return BatchedSAC(k, 7, 2, cfg, gens, device=device, acting=acting)


def _batch(k: int, b: int, seed: int) -> tuple[dict[str, torch.Tensor], torch.Tensor, torch.Tensor]:
    g = torch.Generator().manual_seed(seed)
    batch = {"obs": torch.randn(k, b, 7, generator=g), "act": torch.rand(k, b, 2, generator=g) * 2 - 1,
             "rew": -torch.rand(k, b, generator=g), "done": (torch.rand(k, b, generator=g) < 0.1).float(),
             "obs_next": torch.randn(k, b, 7, generator=g)}
    return batch, torch.randn(k, b, 2, generator=g), torch.randn(k, b, 2, generator=g)


def _tensors(sac: BatchedSAC) -> dict[str, torch.Tensor]:
    state = sac.state_dict()
    return {**{k: v for k, v in state.items() if isinstance(v, torch.Tensor)},
            **{f"{k}.{j}": w for k, v in state.items() if isinstance(v, dict) for j, w in v.items()}}


def test_batched_sac_on_the_cpu_device_is_the_old_one_bit_for_bit() -> None:
    old, new = _sac(3, None), _sac(3, torch.device("cpu"))
    assert new.device == torch.device("cpu") and old.device == torch.device("cpu")
    for step in range(4):
        batch, n1, n2 = _batch(3, 16, step)
        mask = np.array([True, step % 2 == 0, True])
        old.update(batch, n1, n2, mask)
        new.update(batch, n1, n2, mask)
    a, b = _tensors(old), _tensors(new)
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)
    obs, noise = np.random.default_rng(0).standard_normal((3, 7)), np.random.default_rng(1).standard_normal((3, 2))
    assert np.array_equal(old.act(obs, noise), new.act(obs, noise))
    assert old.take_stats([0, 1, 2]) == new.take_stats([0, 1, 2])


def test_acting_on_the_device_agrees_with_acting_from_the_host_copy() -> None:
    host, device = _sac(4, torch.device("cpu")), _sac(4, torch.device("cpu"), acting="device")
    batch, n1, n2 = _batch(4, 16, 0)
    for sac in (host, device):
        sac.update(batch, n1, n2, np.ones(4, bool))
    rng = np.random.default_rng(2)
    obs, noise = rng.standard_normal((4, 7)), rng.standard_normal((4, 2))
    for eps in (noise, None):
        a, b = host.act(obs, eps), device.act(obs, eps)
        assert a.shape == b.shape == (4, 2) and a.dtype == b.dtype == np.float32
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-5)


def _filled(buffer: ReplayBuffer | LowLevelReplay, rng: np.random.Generator, episodes: int) -> None:
    for _ in range(episodes):
        n = int(rng.integers(3, 9))
        if isinstance(buffer, LowLevelReplay):
            src = np.arange(n)
            obs = np.concatenate([rng.standard_normal((n, 1)), rng.standard_normal((n, 2)),
                                  rng.standard_normal((n, 3))], axis=1).astype(np.float32)
            buffer.add_episode(rng.standard_normal((n + 1, 3)).astype(np.float32),
                               {"src": src, "obs": obs, "act": rng.standard_normal((n, 2)).astype(np.float32),
                                "rew": (rng.random(n) < 0.5).astype(np.float32), "done": (rng.random(n) < 0.3).astype(np.float32)})
        else:
            buffer.add({k: rng.standard_normal((n, *shape)).astype(dtype) for k, (shape, dtype) in buffer.fields.items()})


@pytest.mark.parametrize("kind", ["top", "low"])
def test_a_device_copy_of_the_replay_samples_the_host_batches_bit_for_bit(kind: str) -> None:
    def make() -> ReplayBuffer | LowLevelReplay:
        if kind == "top":
            return ReplayBuffer(40, transition_fields(5, 3))  # small: the ring wraps
        return LowLevelReplay(40, partial_dim=3, goal_dim=2, act_dim=2, delta_t_max=7.0)

    host, copy = make(), make()
    copy.keep_on(torch.device("cpu"))
    _filled(host, np.random.default_rng(0), 12)
    _filled(copy, np.random.default_rng(0), 12)
    restored = make()
    restored.keep_on(torch.device("cpu"))
    restored.load_state_dict(copy.state_dict())  # the copy is made again from a checkpoint
    for buffer in (copy, restored):
        r1, r2 = np.random.default_rng(7), np.random.default_rng(7)
        obs_dim, act_dim = host.obs_dim, (3 if kind == "top" else 2)
        out = {"obs": np.empty((16, obs_dim), np.float32), "act": np.empty((16, act_dim), np.float32),
               "rew": np.empty(16, np.float32), "done": np.empty(16, np.float32),
               "obs_next": np.empty((16, obs_dim), np.float32)}
        host.sample(r1, out)
        got = buffer.sample_on_device(r2, 16)
        for key, value in out.items():
            assert got[key].dtype == torch.float32 and np.array_equal(got[key].numpy(), value), key
        assert r1.bit_generator.state == r2.bit_generator.state  # the same draw


@pytest.mark.parametrize("placement", ["host", "device"])
def test_a_batch_for_another_device_holds_the_cpu_batch_and_draws_alike(placement: str) -> None:
    """``learner._device_batch`` (the path of a GPU: gathered on the host and copied over, or gathered
    from a device copy of the replays), run here for the CPU, equals the CPU batch bit for bit."""
    from asrd.learner import _batch, _device_batch

    trainer = Trainer(resolve("drawbridge", "hits", {**TINY, "steps": 10_000}, MEMBERS))
    for _ in range(2):
        trainer.collector.run(trainer.members, training=True)
    for replay_of, act_dim in ((lambda m: m.replay_low, trainer.low.act_dim), (lambda m: m.replay_top, trainer.top.act_dim)):
        states = [m.rng.bit_generator.state for m in trainer.members]
        want = _batch(trainer.members, replay_of, 8, act_dim)
        after = [m.rng.bit_generator.state for m in trainer.members]
        for m, state in zip(trainer.members, states):
            m.rng.bit_generator.state = state
            if placement == "device":
                replay_of(m).keep_on(torch.device("cpu"))
        got = _device_batch(trainer.members, replay_of, 8, act_dim, torch.device("cpu"))
        assert [m.rng.bit_generator.state for m in trainer.members] == after
        assert all(torch.equal(w, g) for w, g in zip((*want[0].values(), *want[1:]), (*got[0].values(), *got[1:])))
        assert want[0].keys() == got[0].keys()
