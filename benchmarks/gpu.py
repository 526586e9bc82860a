"""``--device cuda`` measured on one GPU (issue 36): a prepared run of at most ten minutes.

1. **Tolerance.** One batched SAC step of both Platforms HiTS levels (K = 4, original sizes) on
   cuda and on cpu from the same parameters and batches: the gradients, the Adam moments and the
   parameters after it agree within float tolerance.
2. **Placements.** Where ``asrd.device`` chose its defaults without a GPU: at K = 25 and 100 on
   Platforms HiTS, one low-level gradient step with its batch gathered on the host (pinned) vs
   gathered from a device copy of the replays, and one acting call from the host copy vs one
   device forward pass. The faster of each is named.
3. **Learning.** Drawbridge HAC on cuda, the budget and criteria of ``tests/test_learning.py``
   (four seeds, 20 000 env steps: every member reaches the goal in some evaluation and the mean
   eval success is at least 0.4).
4. **Throughput.** Agent-env-steps/s while training (collection and learning bursts, no
   evaluation) of Platforms HiTS and Drawbridge HAC at K = 1, 25 and 100 members, each a fresh
   process with one torch thread: on cpu (those processes side by side, one core each, as a sweep
   runs them) and on cuda (one at a time, alone), and at K = 100 on cuda with env workers. Each
   process starts from replays filled by one warmed-up member (copied to every member), so the
   measurement starts with learning on; it times whole rounds, at least one and as many as fit in
   the window.

It writes ``results/benchmarks/gpu.md`` (``--out``). Measurements that would run past the budget
(``--budget-s``, default 540 s) are skipped and listed as skipped. ``--smoke`` checks the script
anywhere in about a minute: tiny member counts and windows, cpu standing in for cuda where there is
no GPU, and the table written to a temporary file (never to results/):

    python benchmarks/gpu.py                # on a machine with one GPU
    python benchmarks/gpu.py --smoke        # anywhere
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import shutil  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from concurrent.futures import ThreadPoolExecutor  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402
import torch  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_OUT = ROOT / "results" / "benchmarks" / "gpu.md"
THROUGHPUT = (("platforms", "hits"), ("drawbridge", "hac"))
LEARN_SEEDS = [1, 2, 6, 7]
LEARN_BUDGET = {"steps": 20_000, "n_test_episodes": 1, "test_frequency": 2}  # tests/test_learning.py
MAX_LEARNING_STARTS = 2000  # the warm-up member's wait (Platforms' presets wait 20 000 steps)


def _sync() -> None:
    if torch.cuda.is_available():
        torch.cuda.synchronize()


# ----- 1. tolerance -----

def tolerance(device: str) -> list[dict[str, Any]]:
    """Per level: the largest |cuda − cpu| relative to the largest |cpu| of the critic, actor and α
    gradients, of Adam's first moment and of the parameters after one step, and the time of one step."""
    from asrd.config import resolve
    from asrd.sac import BatchedSAC
    from asrd.trainer import Trainer

    cfg = resolve("platforms", "hits", {"steps": 10_000}, [{"seed": 0}])
    lv = Trainer(cfg).levels
    rows = []
    for name, obs_dim, act_dim, level in (("low", lv.low_obs_dim, lv.low_act_dim, cfg.low),
                                          ("top", lv.top_obs_dim, lv.top_act_dim, cfg.top)):
        k, b = 4, level.batch_size
        sacs = [BatchedSAC(k, obs_dim, act_dim, level, [torch.Generator().manual_seed(i) for i in range(k)],
                           device=torch.device(d)) for d in ("cpu", device)]
        g = torch.Generator().manual_seed(1)
        batch = {"obs": torch.randn(k, b, obs_dim, generator=g), "act": torch.rand(k, b, act_dim, generator=g) * 2 - 1,
                 "rew": -torch.rand(k, b, generator=g), "done": (torch.rand(k, b, generator=g) < 0.1).float(),
                 "obs_next": torch.randn(k, b, obs_dim, generator=g)}
        noise = (torch.randn(k, b, act_dim, generator=g), torch.randn(k, b, act_dim, generator=g))
        found: list[dict[str, torch.Tensor]] = []
        seconds = []
        for sac in sacs:
            on = {key: v.to(sac.device) for key, v in batch.items()}
            nn, nw = noise[0].to(sac.device), noise[1].to(sac.device)
            grad_c, _, _ = sac.critic_grad(on, nn)
            grad_a, log_prob = sac.actor_grad(on["obs"], nw)
            values = {"critic gradient": grad_c, "actor gradient": grad_a}
            if sac.alpha_opt is not None:
                values["α gradient"] = sac.alpha_grad(log_prob)
            sac._step(on, nn, nw)
            values.update({"critic Adam m": sac.critic_opt.m, "actor Adam m": sac.actor_opt.m,
                           "critic after the step": sac.critic.flat, "actor after the step": sac.actor.flat})
            found.append({key: v.detach().double().cpu() for key, v in values.items()})
            _sync()
            start = time.perf_counter()
            for _ in range(20):
                sac._step(on, nn, nw)
                sac.nonfinite()
            _sync()
            seconds.append((time.perf_counter() - start) / 20)
        for key in found[0]:
            ref, got = found[0][key], found[1][key]
            rows.append({"level": name, "what": key, "rel": float((got - ref).abs().max() / ref.abs().max().clamp_min(1e-30)),
                         "cpu_ms": 1e3 * seconds[0], "device_ms": 1e3 * seconds[1]})
    return rows


def tolerance_lines(device: str, tol: list[dict[str, Any]]) -> list[str]:
    within = all(r["rel"] < 1e-4 for r in tol if not r["what"].endswith("after the step"))
    lines = [f"## One SAC step, {device} vs cpu", "",
             "Both Platforms HiTS levels, K = 4, original sizes, the same parameters and batch: the largest "
             f"|{device} − cpu| over the largest |cpu| of each tensor. Adam's first step moves every parameter by "
             "±lr, so the parameters differ where a gradient near 0 has another sign.", "",
             "| level | tensor | max rel. difference |", "|---|---|---|"]
    lines += [f"| {r['level']} | {r['what']} | {r['rel']:.2e} |" for r in tol]
    lines += ["", f"Gradients and Adam moments within 1e-4 of the largest value: **{'yes' if within else 'NO'}**. "
              "One step with the non-finite check (ms): "
              + "; ".join(f"{r['level']} level {r['cpu_ms']:.2f} on cpu, {r['device_ms']:.2f} on {device}"
                          for r in tol if r["what"] == "critic gradient"), ""]
    return lines


# ----- shared: a trainer whose members start with filled replays -----

def _config(env: str, algo: str, k: int):
    from asrd.config import resolve

    probe = resolve(env, algo)
    overrides = {"steps": 10**9, "test_frequency": 10**9,
                 "low.learning_starts": min(probe.low.learning_starts, MAX_LEARNING_STARTS),
                 "top.learning_starts": min(probe.top.learning_starts, MAX_LEARNING_STARTS)}
    return resolve(env, algo, overrides, [{"seed": s} for s in range(k)])


def warm_state(env: str, algo: str, path: Path) -> None:
    """One member trained until both its buffers feed a batch and learning has started; its replays
    and step count saved to ``path``."""
    from asrd.trainer import Trainer

    cfg = _config(env, algo, 1)
    trainer = Trainer(cfg)
    m = trainer.members[0]
    while not (len(m.replay_low) >= cfg.low.batch_size and len(m.replay_top) >= cfg.top.batch_size
               and m.total_step > max(cfg.low.learning_starts, cfg.top.learning_starts)):
        trainer.collector.run(trainer.members, training=True)
    torch.save({"replay_low": m.replay_low.state_dict(), "replay_top": m.replay_top.state_dict(),
                "total_step": m.total_step}, path)


def warmed_trainer(env: str, algo: str, k: int, runtime: Any, warm_file: Path) -> Any:
    """A trainer of k members, each with the warm member's replays and step count (learning on)."""
    from asrd.trainer import Trainer

    trainer = Trainer(_config(env, algo, k), runtime=runtime)
    for m in trainer.members:
        state = torch.load(warm_file, weights_only=False)  # load_state_dict consumes what it loads
        m.replay_low.load_state_dict(state["replay_low"])
        m.replay_top.load_state_dict(state["replay_top"])
        m.total_step = m.last_learn_step = int(state["total_step"])
    return trainer


# ----- 2. placements -----

def placements(device: str, ks: list[int], warm_file: Path, repeats: int) -> list[dict[str, Any]]:
    """Per K: ms of one low-level gradient step with its batch (host-pinned vs device replay) and
    of one acting call of the low level (host copy vs device forward pass), on Platforms HiTS."""
    from asrd.device import Runtime
    from asrd.learner import update_once

    rows = []
    for k in ks:
        trainer = warmed_trainer("platforms", "hits", k, Runtime(device=device), warm_file)
        members, sac, level = trainer.members, trainer.low, trainer.cfg.low
        active = np.ones(k, bool)

        def step_ms() -> float:
            update_once(members, active, sac, level, lambda m: m.replay_low)
            _sync()
            start = time.perf_counter()
            for _ in range(repeats):
                update_once(members, active, sac, level, lambda m: m.replay_low)
            _sync()
            return 1e3 * (time.perf_counter() - start) / repeats

        def act_ms(acting: str) -> float:
            sac.acting = acting
            rng = np.random.default_rng(0)
            obs = rng.standard_normal((k, sac.obs_dim)).astype(np.float32)
            noise = rng.standard_normal((k, sac.act_dim)).astype(np.float32)
            sac.act(obs, noise)
            start = time.perf_counter()
            for i in range(20 * repeats):
                if i % 50 == 0:
                    sac._numpy_actor = None  # the host copy is made again after each learning burst
                sac.act(obs, noise)
            return 1e3 * (time.perf_counter() - start) / (20 * repeats)

        host_step = step_ms()
        for m in members:
            m.replay_low.keep_on(sac.device)
        device_step = step_ms()
        rows.append({"k": k, "replay_host_ms": host_step, "replay_device_ms": device_step,
                     "act_host_ms": act_ms("host"), "act_device_ms": act_ms("device")})
        trainer.close()
    return rows


# ----- 3. learning -----

def learning(device: str, steps: int | None) -> dict[str, Any]:
    """Drawbridge HAC on ``device`` with ``tests/test_learning.py``'s budget and criteria."""
    from asrd.config import resolve
    from asrd.device import Runtime
    from asrd.trainer import Trainer

    budget = {**LEARN_BUDGET, **({} if steps is None else {"steps": steps})}
    trainer = Trainer(resolve("drawbridge", "hac", budget, [{"seed": s} for s in LEARN_SEEDS]),
                      runtime=Runtime(device=device))
    start = time.perf_counter()
    trainer.run()
    seconds = time.perf_counter() - start
    history = [[r["eval_success"] for r in trainer.metrics if r["member"] == i] for i in range(len(LEARN_SEEDS))]
    learned = all(max(h, default=0.0) == 1.0 for h in history) and np.mean([v for h in history for v in h]) >= 0.4
    return {"steps": budget["steps"], "seconds": seconds, "history": history, "learned": bool(learned)}


# ----- 4. throughput (one fresh process each) -----

def measure(spec: dict[str, Any]) -> dict[str, Any]:
    """Aggregate agent-env-steps/s of whole training rounds (at least one, then while the window lasts)."""
    from asrd.device import Runtime
    from asrd.learner import update_once
    from asrd.process import configure_training_process
    from asrd.provenance import peak_rss_mb

    configure_training_process()
    runtime = Runtime(device=spec["device"], env_workers=spec["env_workers"])
    trainer = warmed_trainer(spec["env"], spec["algo"], spec["k"], runtime, Path(spec["warm_file"]))
    try:
        everyone = np.ones(spec["k"], bool)  # one step of each level first: CUDA's and cuBLAS's start-up
        update_once(trainer.members, everyone, trainer.low, trainer.cfg.low, lambda m: m.replay_low)
        update_once(trainer.members, everyone, trainer.top, trainer.cfg.top, lambda m: m.replay_top)
        before = sum(m.total_step for m in trainer.members)
        _sync()
        start = time.perf_counter()
        rounds = 0
        while rounds < 1 or time.perf_counter() - start < spec["window_s"]:
            trainer.train_round()
            rounds += 1
        _sync()
        elapsed = time.perf_counter() - start
        steps = sum(m.total_step for m in trainer.members) - before
    finally:
        trainer.close()
    gpu_gb = torch.cuda.max_memory_allocated() / 2**30 if spec["device"] == "cuda" else 0.0
    return {**spec, "steps_per_s": steps / elapsed, "rounds": rounds, "seconds": elapsed,
            "peak_rss_gb": peak_rss_mb() / 1024, "gpu_gb": gpu_gb}


def run_measure(spec: dict[str, Any], timeout: float) -> dict[str, Any]:
    """``measure`` in a fresh process; its result, or why there is none."""
    try:
        done = subprocess.run([sys.executable, __file__, "--measure", json.dumps(spec)], capture_output=True,
                              text=True, timeout=max(timeout, 1.0), cwd=ROOT)
    except subprocess.TimeoutExpired:
        return {**spec, "error": f"over its {timeout:.0f} s"}
    if done.returncode != 0:
        return {**spec, "error": (done.stderr.strip().splitlines() or ["failed"])[-1]}
    return json.loads(done.stdout.strip().splitlines()[-1])


# ----- the report -----

def machine(device: str) -> list[str]:
    from asrd.device import device_name
    from asrd.provenance import versions

    v = versions()
    gpu = f"{device_name(device)} (CUDA {torch.version.cuda}, cuDNN {torch.backends.cudnn.version()})" \
        if device == "cuda" else f"none: cpu stands in for cuda ({device_name('cpu')})"
    return [f"- GPU: {gpu}", f"- CPU: {device_name('cpu')}, {os.cpu_count()} cores",
            f"- asrd {v['asrd_commit']}; torch {v['torch']}, numpy {v['numpy']}, gymnasium {v['gymnasium']}, "
            f"mujoco {v['mujoco']}, pymunk {v['pymunk']}; Python {v['python']}"]


def markdown(args: argparse.Namespace, device: str, tol: list[dict], place: list[dict], learn: dict | None,
             rows: list[dict], skipped: list[str], seconds: float) -> str:
    lines = ["# `--device cuda`: many members on one GPU", "",
             f"Rebuilt by `python benchmarks/gpu.py{' --smoke' if args.smoke else ''}` in {seconds:.0f} s "
             "(issue 36; what each part measures: the script's docstring).", "", *machine(device), ""]
    lines += tolerance_lines(device, tol)
    if place:
        lines += ["## Placements (the defaults of `asrd.device`)", "",
                  "Platforms HiTS low level: one gradient step with its batch of every member (ms), and one acting "
                  "call of all members (ms; the host copy refreshed every 50 calls, about once per learning burst).", "",
                  "| K | step, replay on host (pinned) | step, replay on device | faster | act from host copy | act on device | faster |",
                  "|---|---|---|---|---|---|---|"]
        for r in place:
            lines.append(f"| {r['k']} | {r['replay_host_ms']:.2f} | {r['replay_device_ms']:.2f} | "
                         f"{'host' if r['replay_host_ms'] <= r['replay_device_ms'] else 'device'} | "
                         f"{r['act_host_ms']:.3f} | {r['act_device_ms']:.3f} | "
                         f"{'host' if r['act_host_ms'] <= r['act_device_ms'] else 'device'} |")
        lines.append("")
    if learn is not None:
        lines += [f"## Drawbridge HAC on {device}", "",
                  f"Seeds {LEARN_SEEDS}, {learn['steps']:,} env steps, {learn['seconds']:.0f} s: "
                  f"**{'learns' if learn['learned'] else 'does NOT meet the criteria'}** (every member reaches the goal "
                  "in some evaluation and the mean eval success is at least 0.4).", "",
                  "| seed | eval success, evaluation by evaluation |", "|---|---|"]
        lines += [f"| {s} | {' '.join(f'{v:.0f}' for v in h)} |" for s, h in zip(LEARN_SEEDS, learn["history"])]
        lines.append("")
    lines += ["## Training throughput", "",
              "Aggregate agent-env-steps/s of whole training rounds after learning started (no evaluation); cpu "
              f"processes side by side, one core each; {device} processes one at a time after them; 'vs cpu': over "
              "the cpu process of the same env, algorithm and K.", "",
              "| env | algo | K | device | env workers | agent-env-steps/s | vs cpu | rounds | s | peak RSS (GB) | GPU memory (GB) |",
              "|---|---|---|---|---|---|---|---|---|---|---|"]
    cpu = {(r["env"], r["algo"], r["k"]): r["steps_per_s"] for r in rows if r["role"] == "cpu" and "error" not in r}
    for r in rows:
        if "error" in r:
            lines.append(f"| {r['env']} | {r['algo']} | {r['k']} | {r['device']} | {r['env_workers']} | "
                         f"failed: {r['error']} | | | | | |")
            continue
        base = cpu.get((r["env"], r["algo"], r["k"]))
        ratio = f"{r['steps_per_s'] / base:.2f}×" if base and r["role"] != "cpu" else "–"
        lines.append(f"| {r['env']} | {r['algo']} | {r['k']} | {r['device']} | {r['env_workers']} | "
                     f"{r['steps_per_s']:.0f} | {ratio} | {r['rounds']} | {r['seconds']:.1f} | "
                     f"{r['peak_rss_gb']:.2f} | {r['gpu_gb']:.2f} |")
    lines += projection_lines(rows, device)
    if skipped:
        lines += ["", "Skipped (over the time budget): " + "; ".join(skipped)]
    return "\n".join(lines) + "\n"


def table1_steps() -> dict[tuple[str, str], tuple[int, int]]:
    """(runs, agent-env-steps) of each env and algorithm block of Table 1 at the paper's budget."""
    from asrd.experiments.sweeps import grid
    from asrd.experiments.sweeps.spec import load_spec

    spec = load_spec(ROOT / "paper" / "table1.yaml")
    out: dict[tuple[str, str], tuple[int, int]] = {}
    for run in grid.expand(spec, spec.budget("paper")).runs:
        n, steps = out.get((run.env, run.algo), (0, 0))
        out[(run.env, run.algo)] = (n + 1, steps + run.steps)
    return out


def projection_lines(rows: list[dict], device: str) -> list[str]:
    """What each Table 1 block, and the whole table, would take on one such node: on the GPU at the best
    measured rate of its env and algorithm (any K, any env workers), and on the node's CPU cores at the
    best measured one-core process rate times the cores. Blocks not measured are costed at the slower
    of the measured pairs' rates, and marked so."""
    good = [r for r in rows if "error" not in r]
    gpu = {}
    cpu = {}
    for r in good:
        table = cpu if r["role"] == "cpu" else gpu
        key = (r["env"], r["algo"])
        table[key] = max(table.get(key, 0.0), r["steps_per_s"])
    if not gpu or not cpu:
        return ["", "## One Table 1 block, and the whole table, on one such node", "", "Not computed: no throughput measured."]
    cores = os.cpu_count() or 1
    lines = ["", "## One Table 1 block, and the whole table, on one such node", "",
             f"Each block is 100 runs (4 SRD variants × 5 multipliers × 5 seeds) at the paper's steps. GPU: the best "
             f"{device} rate measured for the block's env and algorithm, one population after another; CPU: the best "
             f"one-core process rate times the node's {cores} cores. * = not measured, costed at the slower measured "
             "pair's rate.", "",
             "| block | runs | agent-env-steps | GPU rate | GPU hours | CPU-node rate | CPU-node hours |",
             "|---|---|---|---|---|---|---|"]
    total_gpu = total_cpu = 0.0
    for (env, algo), (n, steps) in table1_steps().items():
        g = gpu.get((env, algo))
        c = cpu.get((env, algo))
        mark = "" if g is not None and c is not None else " *"
        g = g if g is not None else min(gpu.values())
        c = (c if c is not None else min(cpu.values())) * cores
        total_gpu += steps / g / 3600
        total_cpu += steps / c / 3600
        lines.append(f"| {env} {algo}{mark} | {n} | {steps:,} | {g:,.0f} | {steps / g / 3600:.1f} | {c:,.0f} | "
                     f"{steps / c / 3600:.1f} |")
    lines.append(f"| **Table 1** | | | | **{total_gpu:.1f}** | | **{total_cpu:.1f}** |")
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--smoke", action="store_true", help="Tiny sizes, anywhere; writes to a temporary file.")
    parser.add_argument("--out", type=Path, default=None, help=f"Default: {DEFAULT_OUT.relative_to(ROOT)} "
                        "(with --smoke: a temporary file).")
    parser.add_argument("--budget-s", type=float, default=540.0, help="Skip what would run past this many seconds.")
    parser.add_argument("--measure", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.measure:
        print(json.dumps(measure(json.loads(args.measure))), flush=True)
        return
    from asrd.process import configure_training_process

    configure_training_process()
    t0 = time.perf_counter()
    has_cuda = torch.cuda.is_available()
    if not has_cuda and not args.smoke:
        sys.exit("error: device: CUDA is not available on this machine (torch.cuda.is_available() is False); "
                 "run with --smoke to check the script here")
    out = args.out or (Path(tempfile.gettempdir()) / "asrd-gpu-smoke.md" if args.smoke else DEFAULT_OUT)
    if args.smoke and out.resolve() == DEFAULT_OUT.resolve():
        sys.exit(f"error: --out: a smoke run does not write {DEFAULT_OUT.relative_to(ROOT)}")
    device = "cuda" if has_cuda else "cpu"
    ks = [1, 2] if args.smoke else [1, 25, 100]
    window = 0.5 if args.smoke else 10.0
    left = lambda: args.budget_s - (time.perf_counter() - t0)  # noqa: E731

    tol = tolerance(device)
    print(f"tolerance: worst {max(r['rel'] for r in tol):.2e} ({time.perf_counter() - t0:.0f} s)", flush=True)
    work = Path(tempfile.mkdtemp(prefix="asrd-gpu-"))
    warm = {pair: work / f"{pair[0]}-{pair[1]}.pt" for pair in THROUGHPUT}
    for (env, algo), path in warm.items():
        warm_state(env, algo, path)
    print(f"warm-up states ready ({time.perf_counter() - t0:.0f} s)", flush=True)
    place = placements(device, [2] if args.smoke else [25, 100], warm[("platforms", "hits")], 3 if args.smoke else 20)
    print(f"placements: {place} ({time.perf_counter() - t0:.0f} s)", flush=True)
    learn = learning(device, 1000 if args.smoke else None)
    print(f"learning: {learn['learned']} in {learn['seconds']:.0f} s ({time.perf_counter() - t0:.0f} s)", flush=True)

    def spec(env: str, algo: str, k: int, role: str, workers: int = 0) -> dict[str, Any]:
        return {"env": env, "algo": algo, "k": k, "role": role, "device": "cpu" if role == "cpu" else device,
                "env_workers": workers, "window_s": window, "warm_file": str(warm[(env, algo)])}

    cpu_specs = [spec(e, a, k, "cpu") for e, a in THROUGHPUT for k in ks]
    gpu_specs = [spec(e, a, k, "gpu") for k in ks for e, a in THROUGHPUT]  # the costly K last
    gpu_specs += [spec(e, a, ks[-1], "gpu", min(8, max(1, (os.cpu_count() or 2) - 2))) for e, a in THROUGHPUT]
    rows: list[dict[str, Any]] = []
    skipped: list[str] = []
    with ThreadPoolExecutor(max_workers=max(1, min(len(cpu_specs), (os.cpu_count() or 2) - 1))) as pool:
        rows += list(pool.map(lambda s: run_measure(s, left() - 30), cpu_specs))
    print(f"cpu processes done ({time.perf_counter() - t0:.0f} s)", flush=True)
    for s in gpu_specs:
        if left() < 45:
            skipped.append(f"{s['env']} {s['algo']} K={s['k']} {s['device']} env workers {s['env_workers']}")
            continue
        rows.append(run_measure(s, left() - 15))
        print(f"{rows[-1]} ({time.perf_counter() - t0:.0f} s)", flush=True)
    shutil.rmtree(work, ignore_errors=True)
    text = markdown(args, device, tol, place, learn, rows, skipped, time.perf_counter() - t0)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    print(text)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
