"""The memory estimate (``asrd.experiments.sweeps.memory``) against real buffers, a real process's peak
RSS, and ``asrd sweep --max-mem-per-process``."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from asrd.config import resolve
from asrd.experiments.sweeps import memory
from asrd.trainer import Trainer

ROOT = Path(__file__).resolve().parents[1]
ASRD = [sys.executable, "-m", "asrd_cli.main"]
FAST = {"low.learning_starts": 100, "top.learning_starts": 100, "low.batch_size": 64, "top.batch_size": 32,
        "low.grad_steps_per_env_step": 0.05, "top.grad_steps_per_env_step": 0.05,
        "test_frequency": 1000, "n_test_episodes": 1}


def test_replay_estimate_matches_buffers_filled_to_their_capacity() -> None:
    """With capacities for 1000 steps and 3000 steps trained, both transition buffers are full:
    their bytes are exactly the estimate's (capacity x row layout), and the table fits in its share."""
    cfg = resolve("drawbridge", "hac", {**FAST, "steps": 3000, "capacity_steps": 1000}, [{"seed": 0}])
    trainer = Trainer(cfg)
    trainer.run()
    member = trainer.members[0]
    cap_low, cap_top = cfg.derived.buffer_sizes
    low, top, table = member.replay_low.transitions, member.replay_top, member.replay_low.table
    assert len(low) == cap_low and len(top) == cap_top  # full: the FIFO wrapped
    fields = memory.field_bytes(cfg)
    rows = memory.replay_rows(cfg, cfg.steps)
    assert rows["low"] == (cap_low, cap_low) and rows["top"] == (cap_top, cap_top)
    assert low.nbytes() == sum(fields["low"]) * cap_low
    assert top.nbytes() == sum(fields["top"]) * cap_top
    assert len(table) <= rows["table"][0]
    assert table.nbytes() <= sum(fields["table"]) * memory.allocated_rows(*rows["table"])
    estimate = memory.estimate(cfg)
    assert low.nbytes() + top.nbytes() + table.nbytes() <= estimate.replay_bytes


def test_growing_buffers_hold_no_more_than_the_estimate() -> None:
    """Part way to the capacities: every array's allocation is within the estimate's."""
    cfg = resolve("platforms", "hits", {**FAST, "steps": 3000}, [{"seed": 0}, {"seed": 1}])
    trainer = Trainer(cfg)
    trainer.run()
    fields = memory.field_bytes(cfg)
    rows = memory.replay_rows(cfg, cfg.steps)
    for m in trainer.members:
        arrays = {"low": m.replay_low.transitions, "table": m.replay_low.table, "top": m.replay_top}
        for name, buf in arrays.items():
            assert len(buf) <= rows[name][0], name
            assert buf.nbytes() <= sum(fields[name]) * memory.allocated_rows(*rows[name]), name
    assert abs(rows["low"][0] - 1.1 * 3000 * (cfg.low.n_hindsight_goals + 1)) <= 1  # HiTS low: s (k + 1) + 10 %


def test_peak_rss_of_a_process_leaves_out_its_parents_memory() -> None:
    """A trainer started by a large process (a test run, a sweep driver) reports its own peak only."""
    held = bytearray(600 * memory.MB)
    held[::4096] = b"\x01" * len(held[::4096])  # resident, not only reserved
    child = subprocess.run([sys.executable, "-c", "from asrd.provenance import peak_rss_mb; print(peak_rss_mb())"],
                           cwd=ROOT, check=True, capture_output=True, text=True, timeout=120)
    assert float(child.stdout) < 500, f"the child reports {child.stdout.strip()} MB with its parent holding 600 MB"
    del held


def test_estimate_bounds_the_peak_rss_of_a_real_process(tmp_path: Path) -> None:
    """On UR5Reacher HiTS, the env and algorithm whose overhead sets BASE, at the batch sizes BASE was
    measured with (its presets', as in benchmarks/memory.py): the estimate is at least the peak and not
    far above it."""
    out = tmp_path / "run"
    overrides = {k: v for k, v in FAST.items() if not k.endswith("batch_size")}
    cmd = ASRD + ["train", "--env", "ur5reacher", "--algo", "hits", "--seeds", "0-1", "--steps", "1000",
                  "--out", str(out)] + [a for k, v in overrides.items() for a in ("--set", f"{k}={v}")]
    subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True, timeout=300)
    measured = json.loads((out / "summary.json").read_text())["peak_rss_mb"] * memory.MB
    cfg = resolve("ur5reacher", "hits", {**overrides, "steps": 1000}, [{"seed": 0}, {"seed": 1}])
    estimated = memory.estimate(cfg).peak_bytes
    # the freed heap the allocator keeps may or may not be in the peak; beyond it, within 1.5x
    assert measured <= estimated <= 1.5 * measured + memory.RETAINED_BYTES


def test_members_that_fit_and_sizes() -> None:
    one = memory.ProcessMemory(members=1, replay_bytes=300 * memory.MB, resume_bytes=100 * memory.MB)
    fixed = memory.BASE_BYTES + memory.RETAINED_BYTES
    assert memory.members_that_fit(one, fixed + 3 * one.member_bytes) == 3
    assert memory.members_that_fit(one, fixed + 4 * one.member_bytes - 1) == 3
    assert memory.members_that_fit(one, fixed) == 0
    assert one.request_bytes % memory.REQUEST_STEP_BYTES == 0 and 0 <= one.request_bytes - one.peak_bytes < 256 * memory.MB
    assert memory.parse_size("4G") == memory.parse_size("4GiB") == memory.parse_size("4096M") == 4 * 2**30
    assert memory.parse_size("1.5G") == 3 * 2**29
    for bad in ("4", "G", "-1G", "4X", ""):
        with pytest.raises(ValueError):
            memory.parse_size(bad)
    assert memory.format_size(3 * 2**29) == "1.5 GB" and memory.format_size(380 * memory.MB) == "380 MB"


def test_the_paper_budget_of_platforms_needs_about_a_gigabyte_per_member() -> None:
    cfg = resolve("platforms", "hits", {}, [{"seed": s} for s in range(10)])
    est = memory.estimate(cfg)
    assert 0.8 * 2**30 < est.replay_bytes < 1.2 * 2**30
    assert 10 * 2**30 < est.peak_bytes < 16 * 2**30


def _dry_run(*extra: str) -> subprocess.CompletedProcess:
    return subprocess.run(ASRD + ["sweep", "paper/figure5.yaml", "--dry-run", "--out", "/nonexistent/sweep", *extra],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)


def test_max_mem_per_process_packs_fewer_members() -> None:
    plain, limited = _dry_run(), _dry_run("--max-mem-per-process", "4G")
    assert plain.returncode == 0 and limited.returncode == 0, limited.stderr
    count = re.compile(r"(\d+) runs in (\d+) processes")
    runs_plain, procs_plain = map(int, count.search(plain.stdout).groups())
    runs_limited, procs_limited = map(int, count.search(limited.stdout).groups())
    assert runs_plain == runs_limited and procs_limited > procs_plain
    peaks = re.findall(r"│ (\d+\.\d) GB", limited.stdout)
    assert peaks and all(float(p) <= 4.0 for p in peaks)
    assert any(float(p) > 4.0 for p in re.findall(r"│ (\d+\.\d) GB", plain.stdout))
    assert "expected peak memory per process: up to" in limited.stdout


def test_max_mem_per_process_too_small_is_one_line() -> None:
    for value, words in (("1G", "expected at least"), ("lots", "expected a size")):
        result = _dry_run("--max-mem-per-process", value)
        assert result.returncode == 2 and "Traceback" not in result.stderr
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("error: --max-mem-per-process:") and words in lines[0]
