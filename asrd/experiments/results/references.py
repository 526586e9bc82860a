"""The paper's final success of a grid cell, wherever a spec reports it.

A cell is named by its values on every grid axis (``AXES``). A figure's cell thus finds the number
a table reports for the same env, algorithm, SRD variant, multiplier, window and goal tolerance:
Figure 5's Platforms runs at multiplier 1 find Table 1's, Figure 4's UR5Reacher runs at goal
tolerance × 1 find Table 1's, and its runs at × 0.25 and × 0.1 find none (no table reports them).
"""

from __future__ import annotations

from typing import Any, Mapping, Sequence

from asrd.experiments.sweeps.budgets import AXES
from asrd.experiments.sweeps.spec import Reported, Spec, cell_key

CellValues = tuple[Any, ...]  # a cell's value on every axis of AXES, in that order


def cell_values(cell: Mapping[str, Any]) -> CellValues:
    return tuple(cell[a] for a in AXES)


def reported_cells(spec: Spec) -> dict[CellValues, Reported]:
    """The cells of ``spec`` for which it reports the paper's number."""
    out = {}
    for cell in spec.cells():
        reported = spec.reported.get(cell_key(spec, cell))
        if reported is not None:
            out[cell_values(cell)] = reported
    return out


def paper_finals(spec: Spec, reporting: Sequence[Spec]) -> dict[CellValues, Reported]:
    """The paper's final success of every cell of ``spec`` that ``spec`` or one of ``reporting`` reports.

    ``spec``'s own numbers come first, then those of ``reporting`` in order. A reporting spec counts
    only where its ``overrides`` equal ``spec``'s: its runs must train what ``spec``'s runs train.
    """
    cells = {cell_values(c) for c in spec.cells()}
    out: dict[CellValues, Reported] = {}
    for source in (spec, *reporting):
        if source.overrides != spec.overrides:
            continue
        for key, value in reported_cells(source).items():
            if key in cells:
                out.setdefault(key, value)
    return out
