"""REPORT.md's section on envs outside the paper, on real run folders of a small goal env."""

from __future__ import annotations

import importlib.util
import shutil
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from asrd import runs
from asrd.config import resolve
from asrd.experiments.report import other_envs, build as report
from asrd.experiments.results.aggregate import discover
from asrd.experiments.results.significance import permutation_p
from asrd.trainer import train
from asrd_cli.main import app

ROOT = Path(__file__).resolve().parents[1]
ENV = "goal_envs:PointGoal-v0"
TINY = {"steps": 120, "test_frequency": 1, "n_test_episodes": 2, "checkpoint_every": 2, "low.batch_size": 32,
        "top.batch_size": 16, "low.grad_steps_per_env_step": 0.1, "top.grad_steps_per_env_step": 0.1}


def test_no_committed_run_says_not_run(tmp_path: Path) -> None:
    lines = other_envs.section(tmp_path)
    assert lines[0] == "## ASRD on envs outside the paper" and lines[-2].startswith("Not run yet")


def test_the_section_tabulates_each_method_and_tests_asrd_against_fixed_srd(tmp_path: Path) -> None:
    pytest.importorskip("stable_baselines3")
    folder = tmp_path / "results" / other_envs.FOLDER
    members = {"hits-fixed": [{"seed": 0}, {"seed": 1}],
               "hits-q0.3": [{"seed": 0, "quantile": 0.3, "window": 3}, {"seed": 1, "quantile": 0.3, "window": 3}]}
    for name, member_list in members.items():
        train(resolve(ENV, "hits", TINY, member_list), folder / "runs" / name)
    spec = importlib.util.spec_from_file_location("flat_baseline", ROOT / "benchmarks" / "flat_baseline.py")
    flat = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(flat)
    flat.run(ENV, [0], folder / "runs" / "sac_her-s0", 60, {"test_frequency": 2, "n_test_episodes": 2})
    shutil.copytree(folder / "runs" / "hits-fixed", folder / "runs" / "hits-more")
    (folder / "runs" / "hits-more" / "DONE").unlink()  # a run still training
    (folder / "pointgoal-curves-steps.png").write_bytes(b"png")

    lines = other_envs.section(tmp_path / "results", findings="What ASRD did.")
    text = "\n".join(lines)
    assert f"### {ENV}" in lines
    assert "3 finished run folders" in text and "env steps per seed: 60, 120." in text
    assert "Unfinished, not in the table: hits-more." in lines
    rows = {ln.split("|")[1].strip(): ln for ln in lines if ln.startswith(f"| {ENV}") and " vs " not in ln}
    assert set(rows) == {f"{ENV} HiTS fixed SRD", f"{ENV} HiTS ASRD q = 0.3, N 3", f"{ENV} SAC+HER (flat)"}
    finals = {name: 100 * np.array(runs.read_summary(folder / "runs" / name)["final_success"], dtype=float)
              for name in members}
    [vs] = [ln for ln in lines if ln.startswith(f"| {ENV} HiTS ASRD q = 0.3, N 3 vs {ENV} HiTS fixed SRD |")]
    p = permutation_p(finals["hits-q0.3"], finals["hits-fixed"])
    assert vs.endswith(f"| {finals['hits-q0.3'].mean():.1f} vs {finals['hits-fixed'].mean():.1f} (n = 2, 2) | {p:.3f} |")
    # each hierarchy against the flat agent, either side higher
    flat_final = 100 * np.array(runs.read_summary(folder / "runs" / "sac_her-s0")["final_success"], dtype=float)
    versus_flat = [ln for ln in lines if ln.count("|") == 5 and f" vs {ENV} SAC+HER (flat) |" in ln]
    assert len(versus_flat) == 2
    for name, label in (("hits-fixed", "HiTS fixed SRD"), ("hits-q0.3", "HiTS ASRD q = 0.3, N 3")):
        [row] = [ln for ln in versus_flat if ln.startswith(f"| {ENV} {label} vs ")]
        a = finals[name]
        assert row.endswith(f"| {a.mean():.1f} vs {flat_final.mean():.1f} (n = 2, 1) | "
                            f"{permutation_p(a, flat_final):.3f} | {permutation_p(flat_final, a):.3f} |")
    assert "`external/pointgoal-curves-steps.png`" in text
    assert lines[-2] == "What ASRD did."
    assert not [ln for ln in lines if ln.startswith("| ASRD vs fixed SRD at its final ε")]  # no controls yet

    # the final-ε controls of the ASRD folder, its fixed-SRD baselines taken from the other folder
    sources = [str(folder / "runs" / "hits-q0.3"), str(folder / "runs" / "hits-fixed"), str(folder / "runs" / "sac_her-s0")]
    no_out = CliRunner().invoke(app, ["ablate", "final-eps", *sources])
    assert no_out.exit_code == 2 and no_out.output == "error: --out: expected with several source folders (its default is named after one)\n"
    out = tmp_path / "results" / other_envs.ABLATE / "pointgoal-hits"
    result = CliRunner().invoke(app, ["ablate", "final-eps", *sources, "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "not run" not in (out / "final_eps.md").read_text()  # the fixed-SRD column is filled from hits-fixed
    controls = [100 * r.final_success() for r in sorted(discover([out / "sweep"]), key=lambda r: r.member["seed"])]
    lines = other_envs.section(tmp_path / "results")
    [eps] = [ln for ln in lines if ln.startswith(f"| {ENV} HiTS ASRD q = 0.3, N 3 | ")
             and ln.count("|") == 7]
    cells = [c.strip() for c in eps.strip("|").split("|")]
    assert cells[2].startswith(f"{finals['hits-q0.3'].mean():.1f} ± ")
    assert cells[3].startswith(f"{finals['hits-fixed'].mean():.1f} ± ")
    assert cells[4].startswith(f"{np.mean(controls):.1f} ± ")
    assert cells[5] == f"{permutation_p(finals['hits-q0.3'], np.array(controls)):.3f}"


def test_the_findings_heading_of_the_section(tmp_path: Path) -> None:
    (tmp_path / "findings.md").write_text("## H0\n\nabout H0\n\n## Other envs\n\nabout the mazes\n")
    assert report.read_findings(tmp_path / "findings.md")[report.OTHER_ENVS_FINDINGS] == "about the mazes"
