"""The paper-artefact spec: one YAML file per table or figure, validated into a frozen ``Spec``.

Schema (every key is checked; unknown keys are errors, with a did-you-mean hint)::

    artefact: table1                 # name, also the results folder
    title: "..."                     # what the artefact shows
    paper_ref: "Table 1"             # optional: where it is in the paper
    seeds: [0, 1, 2, 3, 4]           # member seeds of every cell
    overrides: {}                    # optional dotted config keys applied to every run
    blocks:                          # the grid: union of cartesian products
      - env: [drawbridge, pendulum]  # a value or a list of values per axis
        algo: [hac, hits]
        quantile: [null, 0.1]        # null = fixed SRD; a float in (0, 1) = ASRD (paper eq. for q-quantile)
        srd_multiplier: [1]          # > 0, scales the authors' SRD (paper §5.3)
        window: [1000]               # positive int, ASRD window length (paper §5.4)
        goal_tolerance_scale: [1]    # > 0, scales the env goal tolerance (paper §5.2)
    render:
      kind: table                    # table | curves | histograms
      rows: [env, algo, quantile]    # table: axes of the rows ...
      columns: srd_multiplier        # ... and of the columns
      final_eps_control: false       # table: also compare ASRD with a fixed SRD at its final ε (asrd ablate)
      # curves:      panels: algo, lines: [quantile, goal_tolerance_scale]
      # histograms:  panels: algo, compare: quantile, phases: 3
    reported:                        # table only: the paper's numbers, "mean ± std" in percent
      - {env: drawbridge, algo: hac, quantile: null, values: ["97.5 ± 1.7", ...]}
    budgets: {smoke: {steps: 200}}   # optional: per-spec changes to the named budgets

Errors are ``SpecError``; their text is one line ``<file>: <field>: expected ..., got ...``.
"""

from __future__ import annotations

import itertools
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

import envs
from asrd import config as asrd_config
from asrd import yamlio
from asrd.experiments.sweeps import budgets as budgets_mod
from asrd.experiments.sweeps.budgets import AXES, Budget, BudgetError
from asrd.validation import is_int, is_num, suggest

TOP_KEYS = ("artefact", "title", "paper_ref", "seeds", "overrides", "blocks", "render", "reported", "budgets", "notes")
REQUIRED_TOP = ("artefact", "title", "seeds", "blocks", "render")
RENDER_KINDS = ("table", "curves", "histograms")
RENDER_KEYS = {
    "table": ("kind", "rows", "columns", "final_eps_control"),
    "curves": ("kind", "panels", "lines"),
    "histograms": ("kind", "panels", "compare", "phases"),
}
AXIS_DEFAULTS: dict[str, Any] = {"quantile": None, "srd_multiplier": 1.0, "window": 1000, "goal_tolerance_scale": 1.0}
_PM = re.compile(r"^\s*(-?\d+(?:\.\d+)?)\s*(?:±|\+-|\+/-)\s*(\d+(?:\.\d+)?)\s*$")


class SpecError(ValueError):
    """A malformed spec. ``str(err)`` is one line: ``<file>: <field>: expected ..., got ...``."""

    def __init__(self, file: str | Path, fieldname: str, expected: str, got: Any) -> None:
        self.file, self.field, self.expected, self.got = str(file), fieldname, expected, got
        got_text = got if isinstance(got, str) and got.startswith("<") else repr(got)
        super().__init__(f"{self.file}: {fieldname}: expected {expected}, got {_short(got_text)}")


def _short(text: str, limit: int = 120) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


@dataclass(frozen=True)
class Block:
    """One cartesian product of axis values (``values[axis]`` is a tuple)."""

    values: dict[str, tuple[Any, ...]]

    def cells(self) -> list[dict[str, Any]]:
        names = list(AXES)
        return [dict(zip(names, combo)) for combo in itertools.product(*(self.values[a] for a in names))]


@dataclass(frozen=True)
class Render:
    kind: str
    rows: tuple[str, ...] = ()
    columns: str | None = None
    panels: str | None = None
    lines: tuple[str, ...] = ()
    compare: str | None = None
    phases: int = 3
    final_eps_control: bool = False


@dataclass(frozen=True)
class Reported:
    """The paper's number of one cell: mean and std of the final success rate in percent, and where the
    paper prints it (the spec's ``paper_ref``, e.g. "Table 1"; equal numbers are equal wherever printed)."""

    mean: float
    std: float
    source: str = field(default="", compare=False)

    def text(self) -> str:
        return f"{self.mean:.1f} ± {self.std:.1f}"


@dataclass(frozen=True)
class Spec:
    path: Path
    artefact: str
    title: str
    paper_ref: str
    seeds: tuple[int, ...]
    overrides: dict[str, Any]
    blocks: tuple[Block, ...]
    render: Render
    reported: dict[tuple[Any, ...], Reported] = field(default_factory=dict)
    budget_data: dict[str, dict[str, Any]] = field(default_factory=dict)
    notes: str = ""

    def cells(self) -> list[dict[str, Any]]:
        """Every grid point (without seed), in block order, duplicates removed."""
        seen: set[tuple[Any, ...]] = set()
        out = []
        for block in self.blocks:
            for cell in block.cells():
                key = tuple(cell[a] for a in AXES)
                if key not in seen:
                    seen.add(key)
                    out.append(cell)
        return out

    def axis_values(self, axis: str) -> list[Any]:
        """Distinct values of one axis in order of first appearance."""
        out: list[Any] = []
        for cell in self.cells():
            if cell[axis] not in out:
                out.append(cell[axis])
        return out

    @property
    def budget_names(self) -> list[str]:
        return list(self.budget_data)

    def budget(self, name: str) -> Budget:
        if name not in self.budget_data:
            raise SpecError(self.path, "budget", f"one of {', '.join(self.budget_data)}{suggest(name, list(self.budget_data))}", name)
        try:
            return budgets_mod.parse_budget(name, self.budget_data[name], f"budgets.{name}")
        except BudgetError as err:
            raise SpecError(self.path, err.field, err.expected, err.got) from None


# ----------------------------------------------------------------------------- validation helpers


class _Checker:
    def __init__(self, path: Path) -> None:
        self.path = path

    def fail(self, fieldname: str, expected: str, got: Any) -> None:
        raise SpecError(self.path, fieldname, expected, got)

    def check(self, cond: bool, fieldname: str, expected: str, got: Any) -> None:
        if not cond:
            self.fail(fieldname, expected, got)

    def keys(self, data: dict[str, Any], allowed: tuple[str, ...], prefix: str) -> None:
        for key in data:
            if key not in allowed:
                name = f"{prefix}.{key}" if prefix else str(key)
                self.fail(name, f"one of {', '.join(allowed)}{suggest(str(key), list(allowed))}", key)

    def axis_value(self, axis: str, value: Any, fieldname: str) -> Any:
        """Validate and normalise one value of one axis."""
        if axis == "env":
            self.check(isinstance(value, str), fieldname, f"an env name ({', '.join(envs.ENV_TABLE)})", value)
            try:
                return envs.entry(value).name
            except envs.UnknownEnvError:
                self.fail(fieldname, f"one of {', '.join(envs.ENV_TABLE)}{suggest(str(value), list(envs.ENV_TABLE))}", value)
        if axis == "algo":
            self.check(value in asrd_config.ALGOS, fieldname,
                       f"one of {', '.join(asrd_config.ALGOS)}{suggest(str(value), list(asrd_config.ALGOS))}", value)
            return value
        if axis == "quantile":
            if value is None:
                return None
            self.check(is_num(value) and 0 < value < 1, fieldname,
                       "null (fixed SRD) or a quantile order strictly between 0 and 1", value)
            return float(value)
        if axis == "window":
            self.check(is_int(value) and value > 0, fieldname, "a positive integer", value)
            return int(value)
        # srd_multiplier, goal_tolerance_scale
        self.check(is_num(value) and value > 0, fieldname, "a positive number", value)
        return float(value)


def _load_yaml(path: Path) -> Any:
    if not path.exists():
        raise SpecError(path, "file", "an existing spec file", "<missing>")
    try:
        return yamlio.load(path.read_text())
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark is not None else "yaml"
        raise SpecError(path, where, "valid YAML", f"<{getattr(err, 'problem', None) or err}>") from None


def load_spec(path: str | Path) -> Spec:
    """Read and validate one spec file; raises ``SpecError`` with a one-line message."""
    path = Path(path)
    return parse_spec(_load_yaml(path), path)


def parse_spec(data: Any, path: Path) -> Spec:
    c = _Checker(path)
    c.check(isinstance(data, dict), "spec", "a mapping with keys " + ", ".join(REQUIRED_TOP), type(data).__name__)
    c.keys(data, TOP_KEYS, "")
    for key in REQUIRED_TOP:
        c.check(key in data, key, "a value (missing key)", "<missing>")
    for key in ("artefact", "title"):
        c.check(isinstance(data[key], str) and data[key].strip() != "", key, "a non-empty string", data[key])
    c.check(re.fullmatch(r"[A-Za-z0-9_.-]+", data["artefact"]) is not None, "artefact",
            "a name of letters, digits, '_', '-' or '.'", data["artefact"])
    paper_ref = data.get("paper_ref", "")
    c.check(isinstance(paper_ref, str), "paper_ref", "a string", paper_ref)
    notes = data.get("notes", "")
    c.check(isinstance(notes, str), "notes", "a string", notes)

    seeds = data["seeds"]
    c.check(isinstance(seeds, list) and len(seeds) > 0, "seeds", "a non-empty list of non-negative integers", seeds)
    for i, s in enumerate(seeds):
        c.check(is_int(s) and s >= 0, f"seeds[{i}]", "a non-negative integer", s)
    c.check(len(set(seeds)) == len(seeds), "seeds", "distinct seeds", seeds)

    overrides = data.get("overrides") or {}
    c.check(isinstance(overrides, dict), "overrides", "a mapping of dotted config keys to values", overrides)
    _check_overrides(c, overrides, "overrides")

    raw_blocks = data["blocks"]
    c.check(isinstance(raw_blocks, list) and len(raw_blocks) > 0, "blocks", "a non-empty list of grid blocks", raw_blocks)
    blocks = []
    for bi, raw in enumerate(raw_blocks):
        prefix = f"blocks[{bi}]"
        c.check(isinstance(raw, dict), prefix, "a mapping of axis to value(s)", raw)
        c.keys(raw, AXES, prefix)
        for axis in ("env", "algo"):
            c.check(axis in raw, f"{prefix}.{axis}", "a value (missing key)", "<missing>")
        values: dict[str, tuple[Any, ...]] = {}
        for axis in AXES:
            raw_v = raw.get(axis, AXIS_DEFAULTS.get(axis))
            items = raw_v if isinstance(raw_v, list) else [raw_v]
            c.check(len(items) > 0, f"{prefix}.{axis}", "a value or a non-empty list", raw_v)
            normalised = []
            for i, v in enumerate(items):
                name = f"{prefix}.{axis}[{i}]" if isinstance(raw_v, list) else f"{prefix}.{axis}"
                normalised.append(c.axis_value(axis, v, name))
            c.check(len(set(normalised)) == len(normalised), f"{prefix}.{axis}", "distinct values", raw_v)
            values[axis] = tuple(normalised)
        blocks.append(Block(values))

    render = _parse_render(c, data["render"])
    spec = Spec(path=path, artefact=data["artefact"], title=data["title"], paper_ref=paper_ref,
                seeds=tuple(seeds), overrides=dict(overrides), blocks=tuple(blocks), render=render, notes=notes)

    _check_cells_unique(c, spec)
    reported = _parse_reported(c, spec, data.get("reported"))
    raw_budgets = data.get("budgets") or {}
    c.check(isinstance(raw_budgets, dict), "budgets", "a mapping of budget name to budget fields", raw_budgets)
    budget_data = budgets_mod.merged(raw_budgets)
    spec = Spec(path=path, artefact=spec.artefact, title=spec.title, paper_ref=paper_ref, seeds=spec.seeds,
                overrides=spec.overrides, blocks=spec.blocks, render=render, reported=reported,
                budget_data=budget_data, notes=notes)
    for name in budget_data:
        budget = spec.budget(name)
        _check_overrides(c, budget.overrides, f"budgets.{name}.overrides")
        for axis, vals in budget.restrict.items():
            known = spec.axis_values(axis)
            for i, v in enumerate(vals):
                norm = c.axis_value(axis, v, f"budgets.{name}.restrict.{axis}[{i}]")
                c.check(norm in known, f"budgets.{name}.restrict.{axis}[{i}]",
                        f"one of the spec's values {[_plain(k) for k in known]}", v)
    return spec


def _plain(v: Any) -> Any:
    return v


def _check_overrides(c: _Checker, overrides: dict[str, Any], prefix: str) -> None:
    """Every override key must exist in every preset (checked against drawbridge/hac as the schema)."""
    preset = asrd_config.load_preset("drawbridge", "hac")
    for key in overrides:
        c.check(isinstance(key, str), prefix, "string keys", key)
        if key in ("env", "algo", "members"):
            c.fail(f"{prefix}.{key}", "a training hyperparameter (env, algo and members come from the grid)", key)
        try:
            asrd_config.apply_overrides(preset, {key: overrides[key]})
        except asrd_config.ConfigError:
            flat = _flat_keys(preset) + sorted(asrd_config._OPTIONAL_KEYS)
            c.fail(f"{prefix}.{key}", f"a known configuration key{suggest(key, flat)}", key)


def _flat_keys(d: dict[str, Any], prefix: str = "") -> list[str]:
    out = []
    for k, v in d.items():
        out.append(prefix + k)
        if isinstance(v, dict):
            out.extend(_flat_keys(v, prefix + k + "."))
    return out


def _parse_render(c: _Checker, raw: Any) -> Render:
    c.check(isinstance(raw, dict), "render", "a mapping with a 'kind'", raw)
    kind = raw.get("kind")
    c.check(kind in RENDER_KINDS, "render.kind", f"one of {', '.join(RENDER_KINDS)}{suggest(str(kind), list(RENDER_KINDS))}", kind)
    c.keys(raw, RENDER_KEYS[kind], "render")

    def axis(name: str, required: bool = True) -> str | None:
        v = raw.get(name)
        if v is None and not required:
            return None
        c.check(v in AXES, f"render.{name}", f"one of the axes {', '.join(AXES)}{suggest(str(v), list(AXES))}", v)
        return v

    def axis_list(name: str) -> tuple[str, ...]:
        v = raw.get(name)
        c.check(v is not None, f"render.{name}", "a value (missing key)", "<missing>")
        items = v if isinstance(v, list) else [v]
        for i, a in enumerate(items):
            c.check(a in AXES, f"render.{name}[{i}]", f"one of the axes {', '.join(AXES)}{suggest(str(a), list(AXES))}", a)
        c.check(len(set(items)) == len(items), f"render.{name}", "distinct axes", v)
        return tuple(items)

    if kind == "table":
        rows = axis_list("rows")
        columns = axis("columns")
        c.check(columns not in rows, "render.columns", "an axis that is not also a row axis", columns)
        control = raw.get("final_eps_control", False)
        c.check(isinstance(control, bool), "render.final_eps_control", "true or false", control)
        return Render(kind=kind, rows=rows, columns=columns, final_eps_control=control)
    if kind == "curves":
        panels = axis("panels")
        lines = axis_list("lines")
        c.check(panels not in lines, "render.lines", "axes other than the panel axis", list(lines))
        return Render(kind=kind, panels=panels, lines=lines)
    panels = axis("panels")
    compare = axis("compare")
    c.check(compare != panels, "render.compare", "an axis other than the panel axis", compare)
    phases = raw.get("phases", 3)
    c.check(is_int(phases) and phases > 0, "render.phases", "a positive integer", phases)
    return Render(kind=kind, panels=panels, compare=compare, phases=phases)


def cell_axes(spec: Spec) -> tuple[str, ...]:
    """The axes that identify one cell (one aggregated number, line or histogram) of the artefact."""
    r = spec.render
    if r.kind == "table":
        return tuple(r.rows) + (r.columns,)  # type: ignore[operator]
    if r.kind == "curves":
        return (r.panels,) + tuple(r.lines)  # type: ignore[operator]
    return (r.panels, r.compare)  # type: ignore[return-value]


def cell_key(spec: Spec, cell: dict[str, Any]) -> tuple[Any, ...]:
    return tuple(cell[a] for a in cell_axes(spec))


def _check_cells_unique(c: _Checker, spec: Spec) -> None:
    """Each cell must hold exactly one configuration per seed, else its axes are underspecified."""
    axes = cell_axes(spec)
    seen: dict[tuple[Any, ...], dict[str, Any]] = {}
    for cell in spec.cells():
        key = cell_key(spec, cell)
        if key in seen:
            other = seen[key]
            differing = [a for a in AXES if other[a] != cell[a]]
            c.fail("render", f"cell axes that separate every grid point (add {', '.join(differing)} to {list(axes)})",
                   {a: cell[a] for a in axes})
        seen[key] = cell


def _parse_reported(c: _Checker, spec: Spec, raw: Any) -> dict[tuple[Any, ...], Reported]:
    if raw is None:
        return {}
    c.check(spec.render.kind == "table", "reported", "no reported numbers for a figure (render.kind is not table)", "<list>")
    c.check(isinstance(raw, list), "reported", "a list of rows {<row axes>..., values: [...]}", raw)
    rows_axes = spec.render.rows
    columns = spec.axis_values(spec.render.columns)  # type: ignore[arg-type]
    known_rows = {tuple(cell[a] for a in rows_axes) for cell in spec.cells()}
    out: dict[tuple[Any, ...], Reported] = {}
    for i, entry in enumerate(raw):
        prefix = f"reported[{i}]"
        c.check(isinstance(entry, dict), prefix, "a mapping", entry)
        c.keys(entry, tuple(rows_axes) + ("values", "note"), prefix)
        for a in rows_axes:
            c.check(a in entry, f"{prefix}.{a}", "a value (missing key)", "<missing>")
        c.check("values" in entry, f"{prefix}.values", "a value (missing key)", "<missing>")
        row = tuple(c.axis_value(a, entry[a], f"{prefix}.{a}") for a in rows_axes)
        c.check(row in known_rows, prefix, "a row that exists in the grid", {a: entry[a] for a in rows_axes})
        values = entry["values"]
        c.check(isinstance(values, list) and len(values) == len(columns), f"{prefix}.values",
                f"a list of {len(columns)} values (one per {spec.render.columns} {columns})", values)
        for j, v in enumerate(values):
            if v is None:
                continue
            m = _PM.match(str(v))
            c.check(m is not None, f"{prefix}.values[{j}]", "'mean ± std' (in percent) or null", v)
            mean, std = float(m.group(1)), float(m.group(2))  # type: ignore[union-attr]
            c.check(0 <= mean <= 100, f"{prefix}.values[{j}]", "a mean success rate in [0, 100] percent", v)
            key = row + (columns[j],)
            c.check(key not in out, prefix, "each row reported once", {a: entry[a] for a in rows_axes})
            out[key] = Reported(mean, std, spec.paper_ref or spec.artefact)
    return out
