"""What the ``asrd`` app imports before a command runs: ``asrd --help`` and the env listing import
typer, rich and the command modules, not scipy, matplotlib, torch or the envs (whose import is most
of a command's start-up time). Each check runs in a fresh interpreter, so that what this test
process has imported does not count. ``benchmarks/cli_startup.py`` times the start-up itself."""

from __future__ import annotations

import importlib
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
HEAVY = ("scipy", "matplotlib", "torch")
ENVS = ("gymnasium", "mujoco", "pymunk", "envs")

INVOKE = """
import json, sys
from typer.testing import CliRunner
from asrd_cli.main import app
result = CliRunner().invoke(app, json.loads(sys.argv[1]))
assert result.exit_code == 0, result.output
print(json.dumps(sorted({name.split(".")[0] for name in sys.modules})))
"""


def imported_by(args: list[str]) -> set[str]:
    """The top-level packages imported by ``import asrd_cli.main`` and running ``asrd ARGS`` through CliRunner."""
    done = subprocess.run([sys.executable, "-c", INVOKE, json.dumps(args)], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return set(json.loads(done.stdout.splitlines()[-1]))


@pytest.mark.parametrize("args", [["--help"], ["train", "--help"], ["sweep", "--help"], ["plot", "curves", "--help"]])
def test_help_imports_neither_scipy_matplotlib_nor_torch(args: list[str]) -> None:
    imported = imported_by(args)
    assert "asrd_cli" in imported
    assert [m for m in HEAVY + ENVS if m in imported] == []


def test_the_env_listing_imports_no_env() -> None:
    imported = imported_by(["envs"])
    assert [m for m in HEAVY + ENVS if m in imported] == []


def test_every_error_type_of_the_one_line_path_is_where_it_is_looked_up() -> None:
    from asrd_cli.errors import USER_ERRORS

    for module, name in USER_ERRORS:
        error = getattr(importlib.import_module(module), name)
        assert isinstance(error, type) and issubclass(error, Exception), (module, name)
