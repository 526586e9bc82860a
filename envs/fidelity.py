"""Reference-value checks of our envs against values measured on the original implementations.

Each env has a module ``envs.checks.<env>`` with a function ``rows() -> list[FidelityRow]``
that runs the reference scenario on our env and reports one row per reference value. The
tests assert every row is within tolerance, and ``asrd envs check`` renders the same rows
into ``results/envs/fidelity.md``, so the table and the tests can never disagree.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

CHECK_MODULES: dict[str, str] = {
    "drawbridge": "envs.checks.drawbridge",
    "platforms": "envs.checks.platforms",
    "pendulum": "envs.checks.pendulum",
    "ur5reacher": "envs.checks.ur5_reacher",
}


@dataclass(frozen=True)
class FidelityRow:
    """One reference value: what the original gave, what we give, and the accepted tolerance.

    ``tolerance`` is an absolute bound on ``|ours − reference|``; 0 means exact equality.
    ``why`` justifies a non-zero tolerance in one short sentence.
    """

    env: str
    quantity: str
    reference: float
    ours: float
    tolerance: float
    why: str = ""

    @property
    def error(self) -> float:
        return abs(self.ours - self.reference)

    @property
    def ok(self) -> bool:
        return self.error <= self.tolerance


def rows_for(env: str) -> list[FidelityRow]:
    """Run the reference scenarios of one env."""
    return importlib.import_module(CHECK_MODULES[env]).rows()


def all_rows() -> list[FidelityRow]:
    return [row for env in CHECK_MODULES for row in rows_for(env)]


def markdown_table(rows: list[FidelityRow]) -> str:
    """The fidelity table in Markdown, one line per reference value."""
    lines = [
        "| env | quantity | reference | ours | tolerance | ok | why this tolerance |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r.env} | {r.quantity} | {r.reference:.6g} | {r.ours:.6g} | {r.tolerance:.3g} | "
            f"{'yes' if r.ok else '**no**'} | {r.why} |"
        )
    return "\n".join(lines) + "\n"
