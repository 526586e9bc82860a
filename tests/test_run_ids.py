"""Run ids are stable: the committed runs are found by the ids their spec's plan gives today.

Every committed sweep process (``results/*/*/sweep/procs/*/process.json``) names the run id and
member fields of each of its runs. Recomputing the plans of the paper specs, under every budget
the sweep folder records, must give exactly those ids and member fields, so a change of the
config schema (a new member field) cannot silently orphan committed results or a running campaign.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from asrd import config
from asrd.experiments.sweeps import grid
from asrd.experiments.sweeps.spec import SpecError, load_spec

ROOT = Path(__file__).resolve().parents[1]
MANIFESTS = sorted(ROOT.glob("results/*/*/sweep/procs/*/process.json"))


@pytest.fixture(scope="module")
def planned() -> dict[str, grid.Run]:
    """Run id -> run, over every paper spec under every budget that a committed sweep folder names."""
    out: dict[str, grid.Run] = {}
    for sweep_json in sorted(ROOT.glob("results/*/*/sweep/sweep.json")):
        info = json.loads(sweep_json.read_text())
        spec = load_spec(ROOT / "paper" / f"{info['artefact']}.yaml")
        for name in info["budgets"]:
            if name in spec.budget_names:
                out.update({r.run_id: r for r in grid.expand(spec, spec.budget(name)).runs})
    # a campaign's progress snapshot (results/progress) holds processes of several specs in one folder:
    # each process names its budget, and every paper spec that has a budget of that name plans it
    budgets = {json.loads(m.read_text()).get("budget") for m in MANIFESTS}
    for spec_file in sorted((ROOT / "paper").glob("*.yaml")):
        try:
            spec = load_spec(spec_file)
        except SpecError:  # claims and criteria files sit beside the specs
            continue
        for name in sorted(budgets & set(spec.budget_names)):
            out.update({r.run_id: r for r in grid.expand(spec, spec.budget(name)).runs})
    # the final-ε controls of `asrd ablate`: derived from the committed ASRD runs they control
    from asrd.experiments.studies import ablate
    from asrd.experiments.sweeps import committed
    from asrd.experiments.report import other_envs
    from asrd.experiments.results.aggregate import discover

    if any(ROOT.glob("results/ablate/*/sweep")):
        sources = [d for d in committed.committed_sweeps(ROOT / "results") if d.parts[-3] != "ablate"]
        sources += [d for done, unfinished in other_envs.run_folders(ROOT / "results").values() for d in done + unfinished]
        out.update({s.control.run_id: s.control for s in ablate.sources(discover(sources), strict=False)})
    return out


def test_there_are_committed_runs_to_check() -> None:
    assert len(MANIFESTS) >= 5


@pytest.mark.parametrize("manifest", MANIFESTS, ids=lambda p: f"{p.parts[-6]}/{p.parts[-5]}/{p.parent.name}")
def test_committed_run_ids_are_unchanged(manifest: Path, planned: dict[str, grid.Run]) -> None:
    data = json.loads(manifest.read_text())
    for run in data["runs"]:
        assert run["run_id"] in planned, f"{manifest}: run {run['run_id']} is no longer in any plan"
        ours = planned[run["run_id"]]
        assert ours.member == run["member"]
        assert grid.run_id(data["env"], data["algo"], data["overrides"], run["member"]) == run["run_id"]


def test_an_explicit_epsilon_changes_the_id_and_its_default_does_not() -> None:
    member = {"seed": 0, "quantile": None, "window": 1000, "srd_multiplier": 1.0, "goal_tolerance_scale": 1.0}
    base = grid.run_id("drawbridge", "hac", {"steps": 500}, member)
    normalised = grid.member_fields(config.member(member))
    assert "srd_epsilon" not in normalised
    assert grid.run_id("drawbridge", "hac", {"steps": 500}, normalised) == base
    with_eps = grid.member_fields(config.member({**member, "srd_epsilon": [0.01]}))
    assert with_eps["srd_epsilon"] == [0.01]
    assert grid.run_id("drawbridge", "hac", {"steps": 500}, with_eps) != base
