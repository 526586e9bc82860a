"""asrd ablate final-eps: the control's ε, its fixed threshold, the table, and one-line errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from asrd import runs
from asrd.config import ConfigError, resolve
from asrd.experiments.studies import ablate
from asrd.experiments.sweeps import grid
from asrd.experiments import reproduce
from asrd.experiments.results.aggregate import discover
from asrd.experiments.results.significance import permutation_p
from asrd.experiments.sweeps.spec import SpecError, load_spec
from asrd.trainer import Trainer, train
from asrd_cli.main import app

SMALL = {"steps": 3000, "test_frequency": 1, "n_test_episodes": 1, "checkpoint_every": 4,
         "low.batch_size": 64, "top.batch_size": 32, "low.grad_steps_per_env_step": 0.05,
         "top.grad_steps_per_env_step": 0.05}


def test_final_epsilon_is_the_median_over_the_last_tenth_of_the_steps() -> None:
    rng = np.random.default_rng(0)
    steps = np.sort(rng.integers(0, 1000, 400))
    eps = rng.uniform(0.01, 0.5, (400, 2)).astype(np.float32)
    record = {"env_step": steps, "epsilon": eps}
    last = steps >= 900
    expected = [float(np.median(eps[last, j])) for j in range(2)]
    assert ablate.final_epsilon(record, 1000) == pytest.approx(expected, rel=0, abs=0)
    assert ablate.final_epsilon({"env_step": steps[~last], "epsilon": eps[~last]}, 1000) is None


@pytest.mark.parametrize("member,message", [
    ({"seed": 0, "quantile": 0.1, "srd_epsilon": [0.1]}, "members[0].srd_epsilon: expected null with a quantile"),
    ({"seed": 0, "srd_epsilon": [0.1, 0.2]}, "members[0].srd_epsilon: expected 3 positive numbers (one per norm group of drawbridge"),
    ({"seed": 0, "srd_epsilon": [0.0]}, "members[0].srd_epsilon: expected null or a list of positive numbers"),
    ({"seed": 0, "srd_epsilon": 0.1}, "members[0].srd_epsilon: expected null or a list of positive numbers"),
])
def test_bad_srd_epsilon_is_a_one_line_config_error(member: dict, message: str) -> None:
    with pytest.raises(ConfigError) as err:
        resolve("drawbridge", "hac", {}, [member])
    assert str(err.value).startswith(message) and "\n" not in str(err.value)


@pytest.fixture(scope="module")
def source(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A finished run folder: an ASRD member (small window, so ε adapts) and its fixed-SRD baseline."""
    run_dir = tmp_path_factory.mktemp("src") / "run"
    train(resolve("drawbridge", "hac", SMALL, [{"seed": 1, "quantile": 0.3, "window": 5}, {"seed": 1}]), run_dir)
    return run_dir


def test_the_control_is_fixed_at_the_asrd_members_final_epsilon(source: Path) -> None:
    found, refs = ablate.sources_of(source)
    assert len(found) == 1 and len(refs) == 2
    record = runs.read_subgoals(source)
    mine = record["member"] == 0
    last = mine & (record["env_step"] >= 0.9 * SMALL["steps"])
    expected = [float(v) for v in np.median(record["epsilon"][last], axis=0)]
    assert list(found[0].epsilon) == expected
    eps0 = Trainer(resolve("drawbridge", "hac", SMALL, [{"seed": 1}])).criterion.epsilon0
    assert not np.allclose(expected, eps0), "ASRD must have moved ε in this test"
    control = found[0].control
    assert control.member["srd_epsilon"] == expected and control.member["quantile"] is None
    assert control.member["seed"] == 1 and control.overrides["steps"] == SMALL["steps"]
    # trained, the control keeps exactly that ε for the whole run
    trainer = Trainer(resolve("drawbridge", "hac", {**control.overrides, "steps": 1500}, [control.member]))
    trainer.run()
    assert trainer.members[0].srd.epsilon().tolist() == expected
    assert {tuple(r[3]) for r in trainer.members[0].subgoal_log} == {tuple(expected)}


def test_ablate_trains_the_controls_and_writes_the_table(source: Path, tmp_path: Path) -> None:
    out = tmp_path / "ablation"
    dry = CliRunner().invoke(app, ["ablate", "final-eps", str(source), "--out", str(out), "--dry-run"])
    assert dry.exit_code == 0, dry.output
    assert "1 controls to train" in dry.output and not out.exists()
    only = CliRunner().invoke(app, ["ablate", "final-eps", str(source), "--out", str(out), "--dry-run",
                                    "--where", "quantile=0.3", "--where", "algo=hac"])
    assert "1 controls to train" in only.output
    none = CliRunner().invoke(app, ["ablate", "final-eps", str(source), "--out", str(out), "--where", "quantile=0.5"])
    assert none.exit_code == 2 and none.output.startswith("error: ") and "with {'quantile': [0.5]}" in none.output
    bad = CliRunner().invoke(app, ["ablate", "final-eps", str(source), "--where", "q=0.5"])
    assert bad.exit_code == 2 and bad.output.startswith("error: --where: expected AXIS=V1,V2")
    result = CliRunner().invoke(app, ["ablate", "final-eps", str(source), "--out", str(out), "--steps", "1500"])
    assert result.exit_code == 0, result.output
    table = (out / ablate.TABLE_MD).read_text()
    assert "fixed at ASRD's final ε" in table and "not run" not in table
    lines = (out / ablate.TABLE_CSV).read_text().splitlines()
    assert [ln.split(",")[7] for ln in lines[1:]] == ["asrd", "fixed_eps0", "fixed_final_eps"]
    controls = discover([out / ablate.SWEEP])
    assert len(controls) == 1 and controls[0].done and controls[0].steps == 1500
    # run again: nothing left to train
    again = CliRunner().invoke(app, ["ablate", "final-eps", str(source), "--out", str(out), "--steps", "1500",
                                     "--dry-run"])
    assert "0 controls to train" in again.output
    # REPORT.md's section finds a control of the source's own length in the sweep folders it is given
    from asrd.experiments.results import aggregate
    from asrd.experiments.report import build as report

    same_length = tmp_path / "same-length"
    assert CliRunner().invoke(app, ["ablate", "final-eps", str(source), "--out", str(same_length)]).exit_code == 0

    _, refs = ablate.sources_of(source)
    asrd_ref = next(r for r in refs if r.member["quantile"] is not None)
    cell = aggregate.CellResult(key=(), cell=ablate.cell_of(asrd_ref), stats=aggregate.summarise([0.0], [1]),
                                expected_seeds=(1,), reported=None, members=tuple(refs))
    spec = load_spec(Path(__file__).resolve().parents[1] / "paper" / "table1.yaml")
    block = report.TableBlock("table1", "smoke", grid.expand(spec, spec.budget("smoke")), [cell])
    def section(sources: list[Path]) -> list[str]:
        return report.final_eps_section(report.final_eps_rows([block], sources, 0.05), 0.05)

    assert section([out / ablate.SWEEP])[-2].startswith("| not run")  # 1500 steps
    lines = section([same_length / ablate.SWEEP])
    rows = [ln for ln in lines if ln.startswith("| Drawbridge HAC q = 0.3")]
    assert len(rows) == 1, lines
    cells = [c.strip() for c in rows[0].strip("|").split("|")]
    control = discover([same_length / ablate.SWEEP])[0]
    assert cells[4].startswith(f"{100 * control.final_success():.1f} ± 0.0")
    asrd_pct, control_pct = 100 * asrd_ref.final_success(), 100 * control.final_success()
    assert cells[3].startswith(f"{asrd_pct:.1f} ± 0.0")
    p = permutation_p(np.array([asrd_pct]), np.array([control_pct]))
    assert cells[5] == f"{p:.3f}"
    # one seed each: p is 0.5 at best, so a higher ASRD mean is "not shown", an equal or lower one "no"
    assert cells[6] == ("**not shown**" if asrd_pct > control_pct else "**no**")
    assert section([])[-2].startswith("| not run")


def test_ablate_refuses_an_unknown_folder_and_a_fixed_srd_run(tmp_path: Path) -> None:
    fixed = tmp_path / "fixed"
    runs.write_config(fixed, resolve("drawbridge", "hac", {"steps": 100}, [{"seed": 0}]).to_dict())
    for path, message in ((tmp_path / "nowhere", "missing"), (fixed, "got only fixed-SRD members")):
        result = CliRunner().invoke(app, ["ablate", "final-eps", str(path), "--out", str(tmp_path / "o")])
        assert result.exit_code == 2
        lines = result.output.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0], result.output
    assert not (tmp_path / "o").exists()


CONTROL_LINE = "  final_eps_control: true"


def test_a_spec_can_ask_for_the_final_eps_rows_beside_its_table(tmp_path: Path) -> None:
    root = Path(__file__).resolve().parents[1]
    spec = load_spec(root / "paper" / "table1.yaml")  # Table 1's spec asks for them
    assert spec.render.final_eps_control
    plan = grid.expand(spec, spec.budget("smoke"))
    rendered = reproduce.render(plan, [root / "results" / "table1" / "smoke" / "sweep"], tmp_path / "out")
    rows = ablate.spec_rows(rendered.results, [root / "results" / "table1" / "smoke" / "sweep"])
    # every ASRD cell with a member whose subgoals reach its last 10 % of steps (500 steps: not all do)
    asrd_cells = {(r.cell["env"], r.cell["algo"], r.cell["quantile"]) for r in rendered.results
                  if r.cell["quantile"] is not None and any(
                      ablate.final_epsilon(m.subgoals(), m.steps) is not None for m in r.members)}
    assert asrd_cells and {(r.cell["env"], r.cell["algo"], r.cell["quantile"]) for r in rows} == asrd_cells
    assert all(r.fixed is not None and r.control.n == 0 for r in rows)  # no control trained for the smoke runs
    table = (tmp_path / "out" / "table.md").read_text()
    assert "## Table 1: ASRD against a fixed SRD at its final ε" in table
    assert (tmp_path / "out" / ablate.TABLE_CSV).exists()
    # without the option, the table stands alone
    text = (root / "paper" / "table1.yaml").read_text()
    assert CONTROL_LINE in text
    (tmp_path / "plain.yaml").write_text(text.replace(CONTROL_LINE, "  final_eps_control: false", 1))
    plain = load_spec(tmp_path / "plain.yaml")
    reproduce.render(grid.expand(plain, plain.budget("smoke")), [root / "results" / "table1" / "smoke" / "sweep"],
                     tmp_path / "plain")
    assert "final ε" not in (tmp_path / "plain" / "table.md").read_text()
    assert not (tmp_path / "plain" / ablate.TABLE_CSV).exists()


def test_final_eps_control_must_be_a_boolean(tmp_path: Path) -> None:
    root = Path(__file__).resolve().parents[1]
    text = (root / "paper" / "table1.yaml").read_text()
    assert CONTROL_LINE in text
    (tmp_path / "t.yaml").write_text(text.replace(CONTROL_LINE, "  final_eps_control: 1", 1))
    with pytest.raises(SpecError, match="render.final_eps_control: expected true or false, got 1"):
        load_spec(tmp_path / "t.yaml")
