"""The parsers of option values that several commands share: seeds, quantile orders, number lists,
``--where`` filters and ``--slurm-param`` settings.

A value that does not parse ends the command with one line ``error: <option>: expected ..., got
...`` and exit code 2 (``asrd_cli.errors.fail``). The library is imported only where a parser
checks against it.
"""

from __future__ import annotations

from typing import Any

from asrd_cli.errors import fail


def parse_seeds(seed: int, seeds: str | None, option: str = "--seeds") -> list[int]:
    """``--seeds 0-4`` or ``--seeds 0,3,7`` (or another ``option`` of that form); otherwise the single ``--seed``."""
    if not seeds:
        return [seed]
    out: list[int] = []
    try:
        for part in seeds.split(","):
            if "-" in part:
                lo, hi = part.split("-")
                out += list(range(int(lo), int(hi) + 1))
            else:
                out.append(int(part))
    except ValueError:
        fail(f"{option}: expected a range like 0-4 or a list like 0,3,7, got '{seeds}'")
    if not out or min(out) < 0:
        fail(f"{option}: expected non-negative seeds, got '{seeds}'")
    repeated = sorted({s for s in out if out.count(s) > 1}) if len(set(out)) < len(out) else []
    if repeated:
        fail(f"{option}: seed {', '.join(map(str, repeated))} given twice in '{seeds}' (two members with one seed "
             "are one run twice)")
    return out


def parse_quantile(text: str | None) -> Any:
    """``--quantile 0.1`` or one order per norm group, ``--quantile 0.1,0.25``."""
    if text is None:
        return None
    from asrd.config import validate_quantile

    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        fail(f"--quantile: expected a number in (0, 1) or a comma list of them, got '{text}'")
    return validate_quantile(values[0] if len(values) == 1 else values, "--quantile")


def parse_floats(text: str, option: str) -> list[float]:
    """A comma list of numbers."""
    try:
        return [float(v) for v in text.split(",")]
    except ValueError:
        fail(f"{option}: expected a comma list of numbers, got '{text}'")


def parse_where(text: str) -> tuple[str, list[Any]]:
    """``AXIS=V1,V2`` -> (axis, values): numbers for the member axes, where ``none`` is the unset
    value (a fixed-SRD member's quantile)."""
    from asrd.experiments.studies.ablate import CELL_AXES

    axis, _, raw = text.partition("=")
    if axis not in CELL_AXES or not raw:
        fail(f"--where: expected AXIS=V1,V2 with AXIS one of {', '.join(CELL_AXES)}, got '{text}'")
    if axis in ("env", "algo"):
        return axis, raw.split(",")
    return axis, [None if v == "none" else parse_floats(v, "--where")[0] for v in raw.split(",")]


def parse_params(items: list[str]) -> dict[str, Any]:
    """``--slurm-param key=value`` settings, each value read as YAML (numbers, booleans, strings)."""
    import yaml

    out = {}
    for item in items:
        if "=" not in item:
            fail(f"--slurm-param: expected key=value, got '{item}'")
        k, v = item.split("=", 1)
        out[k.strip()] = yaml.safe_load(v)
    return out
