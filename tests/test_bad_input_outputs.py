"""Bad input and failed writes of the output commands, through the CLI (issue 34, classes 5, 8 and 10).

- Writes that tear: a figure (``asrd plot``) or a GIF (``asrd evaluate --gif``) whose write fails
  (disk full) leaves the earlier file as it was and no temporary file, in one line naming the file;
  an output path that cannot be written (a folder where no file can be created, a name or path too
  long for the file system, a GIF name of another format) is refused before any work starts.
- Small wrongs: ``--episodes`` below 1, ``--from-step`` past ``--to-step``, a run folder with no
  evaluation rows to plot.
- Did you mean: a mistyped ``--env``, ``--env-id`` and artefact name.

Each bad input ends in one line ``error: ...`` naming the option, field or file, with exit code 2.
One small run folder (one member, 1200 env steps) is trained once for the module.
"""

from __future__ import annotations

import errno
import os
import shutil
from pathlib import Path
from typing import Any

import pytest

import envs
from asrd import runs
from asrd_cli.errors import FOLDER_ROOM, NAME_ROOM, WRITE_CHECK
from test_failures import assert_one_line_error, cli

TRAIN = ["train", "--env", "drawbridge", "--algo", "hac", "--steps", 600, "--quiet"]
UNWRITABLE = ("/proc/self", "/sys")  # no file can be created there, not even by root


def assert_ends_in_one_line_error(result, *needles: str) -> str:
    """As ``assert_one_line_error`` for a command that printed its results before the write failed:
    its last line is the only ``error:`` line."""
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert [ln for ln in lines if ln.startswith("error: ")] == lines[-1:], lines
    for needle in needles:
        assert needle in lines[-1], (needle, lines[-1])
    return lines[-1]


def files_in(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A finished one-member run folder with evaluation rows."""
    out = tmp_path_factory.mktemp("trained") / "run"
    result = cli("train", "--env", "drawbridge", "--algo", "hac", "--steps", 1200, "--seed", 0, "--set",
                 "test_frequency=1", "--set", "n_test_episodes=1", "--quiet", "--out", out)
    assert result.exit_code == 0, result.output
    assert runs.is_done(out) and runs.read_metrics(out)
    return out


@pytest.fixture()
def no_work(monkeypatch: pytest.MonkeyPatch) -> None:
    """Fail the test if ``evaluate`` loads the trainer or ``plot`` draws: the input was to be refused first."""
    def refuse(*_: Any, **__: Any) -> None:
        raise AssertionError("the command started its work before refusing its input")

    monkeypatch.setattr("asrd_cli.train_commands.load_trainer", refuse)
    monkeypatch.setattr("asrd.evaluation.evaluate_run", refuse)
    for name in ("plot_curves", "plot_histograms", "plot_learner"):
        monkeypatch.setattr(f"asrd.experiments.results.plots.{name}", refuse)


def _disk_full_after_some_bytes(original):
    """A writer (``savefig``, PIL's ``save``) that writes the first bytes of its target, then finds the disk full."""
    def write(self: Any, target: Any, *args: Any, **kwargs: Any) -> None:
        if isinstance(target, (str, os.PathLike)):  # a writer given the path itself would tear the old file
            with open(target, "wb") as f:
                f.write(b"\x89PNG torn")
        else:
            target.write(b"\x89PNG torn")
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    return write


# ----------------------------------------------------------------------------- 5: writes that tear

def test_a_figure_written_on_a_full_disk_keeps_the_old_one(run_dir: Path, tmp_path: Path,
                                                            monkeypatch: pytest.MonkeyPatch) -> None:
    import matplotlib.figure

    out = tmp_path / "figs"
    out.mkdir()
    (out / "c.png").write_bytes(b"old png")
    (out / "c.pdf").write_bytes(b"old pdf")
    before = files_in(out)
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig",
                        _disk_full_after_some_bytes(matplotlib.figure.Figure.savefig))
    line = assert_one_line_error(cli("plot", "curves", run_dir, "--out", out / "c.png"),
                                 f"{out / 'c.png'}: ", "No space left on device")
    assert "intact" in line
    assert files_in(out) == before  # the old figure whole, no temporary file left


def test_a_gif_written_on_a_full_disk_keeps_the_old_one(run_dir: Path, tmp_path: Path,
                                                        monkeypatch: pytest.MonkeyPatch) -> None:
    from PIL import Image

    gif = tmp_path / "gifs" / "episode.gif"
    gif.parent.mkdir()
    gif.write_bytes(b"GIF89a old")
    before = files_in(gif.parent)
    monkeypatch.setattr(Image.Image, "save", _disk_full_after_some_bytes(Image.Image.save))
    assert_ends_in_one_line_error(cli("evaluate", run_dir, "--episodes", 1, "--gif", gif),
                                  f"error: {gif}: ", "No space left on device")
    assert files_in(gif.parent) == before


def test_figures_and_gifs_still_write_and_leave_no_temporary_files(run_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "c.png"
    out.write_bytes(b"old")
    result = cli("plot", "curves", run_dir, "--out", out)
    assert result.exit_code == 0, result.output
    assert out.read_bytes()[:4] == b"\x89PNG" and (tmp_path / "c.pdf").read_bytes()[:4] == b"%PDF"
    gif = tmp_path / "e.gif"
    result = cli("evaluate", run_dir, "--episodes", 1, "--gif", gif)
    assert result.exit_code == 0, result.output
    assert gif.read_bytes()[:6] == b"GIF89a"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.pdf", "c.png", "e.gif"]


@pytest.mark.parametrize("folder", UNWRITABLE)
def test_plot_where_no_file_can_be_created_is_refused_before_drawing(run_dir: Path, folder: str,
                                                                     no_work: None) -> None:
    out = Path(folder) / "curves.png"
    assert_one_line_error(cli("plot", "curves", run_dir, "--out", out),
                          f"--out: {out}: cannot create files in {folder}")
    assert_one_line_error(cli("plot", "histograms", run_dir, "--out", Path(folder) / "new" / "h.png"),
                          "--out: ", f"cannot create files in {folder}")


@pytest.mark.parametrize("folder", UNWRITABLE)
def test_gif_where_no_file_can_be_created_is_refused_before_evaluating(run_dir: Path, folder: str,
                                                                       no_work: None) -> None:
    gif = Path(folder) / "episode.gif"
    assert_one_line_error(cli("evaluate", run_dir, "--gif", gif), f"--gif: {gif}: cannot create files in {folder}")


def test_gif_of_another_format_is_refused_before_evaluating(run_dir: Path, tmp_path: Path, no_work: None) -> None:
    for name in ("episode.mp4", "episode"):
        assert_one_line_error(cli("evaluate", run_dir, "--gif", tmp_path / name),
                              "--gif: expected a file name ending in .gif", name)
    assert list(tmp_path.iterdir()) == []


def test_over_long_output_paths_are_refused_naming_the_option(run_dir: Path, tmp_path: Path, no_work: None) -> None:
    name_max = os.pathconf(tmp_path, "PC_NAME_MAX")
    path_max = os.pathconf(tmp_path, "PC_PATH_MAX")
    # a name over the file system's limit, and one that fits but leaves no room for the temporary file beside it
    for length in (name_max + 20, name_max - NAME_ROOM + 1):
        out = tmp_path / ("c" * (length - 4) + ".png")
        assert_one_line_error(cli("plot", "curves", run_dir, "--out", out), "--out: ", f"is {length} bytes long")
        assert_one_line_error(cli("summarize", run_dir, "--out", out.with_suffix(".txt")), "--out: ", "bytes long")
    long_name = tmp_path / ("r" * (name_max - 1))
    assert_one_line_error(cli(*TRAIN, "--out", long_name), "--out: ", f"is {name_max - 1} bytes long")
    # a path over the system's limit, and one that fits but leaves no room for the files written inside it
    def deep(length: int) -> Path:  # about ``length`` bytes in folders of 99-byte names
        below = len(os.fsencode(tmp_path)) + 1
        return tmp_path / "/".join(["d" * 99] * ((length - below) // 100)) / ("e" * ((length - below) % 100 or 1))

    for length in (path_max + 50, path_max - FOLDER_ROOM + 10):
        folder = deep(length)
        assert_one_line_error(cli(*TRAIN, "--out", folder), "--out: ",
                              f"the path is {len(os.fsencode(folder))} bytes long", "for the files written inside it")
        assert_one_line_error(cli("envs", "render", "--out-dir", folder), "--out-dir: ", "bytes long")
    # a file leaves room only for the temporary file written beside it
    assert_one_line_error(cli("evaluate", run_dir, "--gif", deep(path_max + 50) / "e.gif"), "--gif: ", "bytes long",
                          "for the files written beside it")
    assert list(tmp_path.iterdir()) == []


def test_the_write_check_leaves_nothing_and_does_not_count_as_files(tmp_path: Path) -> None:
    """The file created to find out whether a folder is writable is gone at once, and one left by a
    command checking the same folder at the same moment does not make the folder someone else's."""
    spec = tmp_path / "s.yaml"
    spec.write_text("artefact: s\ntitle: s\nseeds: [0]\nblocks:\n  - {env: drawbridge, algo: hac, quantile: [null]}\n"
                    "render: {kind: table, rows: [env, algo, quantile], columns: srd_multiplier}\n"
                    "budgets:\n  tiny: {steps: 600}\n")
    sweep = tmp_path / "sweep"
    sweep.mkdir()
    (sweep / f"{WRITE_CHECK}abc123").write_bytes(b"")  # another command's, between its creation and removal
    result = cli("sweep", spec, "-b", "tiny", "--dry-run", "--out", sweep)
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in sweep.iterdir()) == [f"{WRITE_CHECK}abc123"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.yaml", "sweep"]


# ----------------------------------------------------------------------------- 8: small wrongs

@pytest.mark.parametrize("episodes", [0, -3])
def test_evaluate_refuses_fewer_than_one_episode(run_dir: Path, episodes: int, no_work: None) -> None:
    assert_one_line_error(cli("evaluate", run_dir, "--episodes", episodes),
                          f"--episodes: expected a positive number of episodes per member, got {episodes}")


def test_summarize_refuses_a_window_that_ends_before_it_starts(run_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "table.md"
    assert_one_line_error(cli("summarize", run_dir, "--from-step", 9000, "--to-step", 100, "--out", out),
                          "--from-step: expected at most --to-step (100), got 9,000")
    assert not out.exists()
    result = cli("summarize", run_dir, "--from-step", 100, "--to-step", 100)  # one step is a window
    assert result.exit_code == 0, result.output


@pytest.mark.parametrize("metrics", ["none", "header only"])
def test_plot_curves_of_a_run_without_evaluations_is_refused(run_dir: Path, tmp_path: Path, metrics: str) -> None:
    """A run folder before its first checkpoint: config.yaml, no metric rows."""
    fresh = tmp_path / "fresh"
    fresh.mkdir()
    shutil.copy(run_dir / "config.yaml", fresh / "config.yaml")
    if metrics == "header only":
        runs.write_metrics(fresh, [], 1)
    out = tmp_path / "c.png"
    assert_one_line_error(cli("plot", "curves", fresh, "--out", out),
                          f"error: {fresh}: metrics.csv: expected at least one evaluation row")
    assert not out.exists() and not out.with_suffix(".pdf").exists()


# ----------------------------------------------------------------------------- 10: did you mean

def test_mistyped_env_names_get_a_suggestion(no_work: None) -> None:
    assert_one_line_error(cli(*TRAIN, "--env", "drawbrige"), "env: unknown env 'drawbrige'",
                          "(did you mean 'drawbridge'?)")
    assert_one_line_error(cli("envs", "inspect", "Platfroms"), "(did you mean 'platforms'?)")
    assert_one_line_error(cli(*TRAIN, "--env-id", "CartPol-v1"), "env: unknown env 'CartPol-v1'",
                          "(did you mean 'CartPole-v1'?)")
    line = assert_one_line_error(cli(*TRAIN, "--env-id", "Qwxyz-v9"), "env: unknown env 'Qwxyz-v9'")
    assert "did you mean" not in line
    with pytest.raises(envs.UnknownEnvError, match=r"\(did you mean 'ur5reacher'\?\)"):
        envs.entry("ur5reacer")


def test_mistyped_gymnasium_robotics_id_gets_a_suggestion(no_work: None) -> None:
    pytest.importorskip("gymnasium_robotics")
    assert_one_line_error(cli(*TRAIN, "--env-id", "pointmaze_umaz-v3"), "(did you mean 'PointMaze_UMaze-v3'?)")


def test_mistyped_artefact_gets_a_suggestion(tmp_path: Path) -> None:
    assert_one_line_error(cli("reproduce", "tabel1", "--sweep-dir", tmp_path / "s", "--results-dir", tmp_path / "r"),
                          "artefact: expected one of table1, table2, figure4, figure5 or a spec file, got 'tabel1'",
                          "(did you mean 'table1'?)")
    assert list(tmp_path.iterdir()) == []
