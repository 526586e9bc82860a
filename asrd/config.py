"""Run configuration: packaged presets + overrides -> one validated, frozen ``RunConfig``.

Every env x algorithm has a preset in ``asrd/presets/<env>_<algo>.yaml`` holding the original
hyperparameters. A run is a preset, optional ``key=value`` overrides, and a list of members
(independent agents that share env, algorithm and network shapes; see ``asrd.trainer``).

An external goal env (any other gymnasium id or ``module:Class``, see ``envs.external``) takes its
preset from ``asrd/presets/<id>_<algo>.yaml`` (the id lower-cased, other characters as ``_``) where
one exists, else from ``goal_env_<algo>.yaml``; its ``env_settings`` override what asrd derives
from the env, and a null ``top_budget`` (``child_failure_penalty``) becomes ⌈√L⌉ (−top budget).

The numbers the original derives from a configuration and its env (episode length, HAC low-level
budget, HiTS Δt_max, replay capacities) are worked out once, when a ``RunConfig`` is built, into
its ``derived`` (``Derived``, ``derive``); they are not part of the configuration (``to_dict``,
equality, run ids). Each preset file is read once per process.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import math
import re
from dataclasses import dataclass
from importlib import resources
from typing import Any, Sequence

import yaml

import envs
from envs.external import EnvSettings, GoalEnvError, GoalEnvInfo
from asrd import yamlio
from asrd.srd import SRD_RULES
from asrd.validation import is_int, is_num, suggest

ALGOS = ("hac", "hits")
HER_STRATEGIES = ("future", "episode", "final")
SRD_CRITERIA = ("grouped", "box")


class ConfigError(ValueError):
    """A bad configuration value; the message is one line that names the field."""


@dataclass(frozen=True)
class LevelConfig:
    """SAC + HER hyperparameters of one level.

    ``alpha`` is a fixed entropy coefficient, or ``(target_entropy, initial_log_alpha, alpha_lr)``
    for automatic tuning, as in the original parameter files.
    """

    gamma: float
    alpha: float | tuple[float, float, float]
    tau: float
    lr: float
    hidden: tuple[int, ...]
    batch_size: int
    grad_steps_per_env_step: float
    learning_starts: int
    her_strategy: str
    n_hindsight_goals: int
    force_negative: bool
    buffer_size: int | None = None


@dataclass(frozen=True)
class MemberConfig:
    """What may differ between the members of one run.

    ``quantile`` None is the fixed-SRD baseline; a float is ASRD with one quantile order; a
    tuple gives one order per norm group (the per-dimension extension of the paper's §6).
    ``srd_epsilon`` (fixed SRD only) is an explicit ε per norm group that replaces ε0 × multiplier.
    """

    seed: int
    quantile: float | tuple[float, ...] | None = None
    window: int = 1000
    srd_multiplier: float = 1.0
    goal_tolerance_scale: float = 1.0
    srd_epsilon: tuple[float, ...] | None = None


@dataclass(frozen=True)
class Derived:
    """The numbers the original derives from a configuration and its env where the presets leave
    them null (``derive`` states how), as plain numbers for the levels, the trainer and the buffers."""

    episode_length: int  # the env's episode length L
    low_budget: int  # HAC low-level budget (0 without a top budget or low_budget: HiTS with an explicit Δt_max)
    delta_t_max: float  # HiTS Δt_max in env steps
    capacity_steps: int  # env steps S the replay capacities derive from
    buffer_sizes: tuple[int, int]  # (low, top) replay capacities


@dataclass(frozen=True)
class RunConfig:
    env: str
    algo: str
    steps: int
    test_frequency: int
    n_test_episodes: int
    seed: int
    top_budget: int | None
    child_failure_penalty: float
    delta_t_aux_weight: float
    testing_fraction: float
    fully_random_fraction: float
    low: LevelConfig
    top: LevelConfig
    members: tuple[MemberConfig, ...] = ()
    low_budget: int | None = None
    delta_t_max: float | None = None
    deterministic_subgoal_tests: bool = False
    bootstrap_testing_transitions: bool = True  # false: a penalty transition ends its target (the HAC paper's γ = 0)
    srd_criterion: str = "grouped"
    srd_rule: str = "per_group"  # per_group (Algorithm 1 per group) or joint (one fraction q over all groups)
    srd_floor: float = 1e-6
    checkpoint_every: int = 20
    checkpoint_minutes: float = 10.0  # also checkpoint once this much wall time passed since the last one (0: off)
    eval_first: bool = False  # also evaluate the untrained members, at env step 0
    capacity_steps: int | None = None  # env steps the replay capacities derive from (None: see derive())
    env_settings: EnvSettings | None = None  # an external env's settings; None for the built-in envs

    def __post_init__(self) -> None:
        # an attribute, not a field: to_dict, equality and repr (and so config.yaml and run ids) leave it out
        object.__setattr__(self, "_derived", derive(self))

    @property
    def derived(self) -> Derived:
        """The derived numbers of this configuration, worked out when it was built (``derive``)."""
        return self.__dict__["_derived"]

    @property
    def n_members(self) -> int:
        return len(self.members)

    def to_dict(self) -> dict[str, Any]:
        """The configuration as plain nested values (its fields only: no ``derived``)."""
        return _plain(dataclasses.asdict(self))


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def preset_file(env: str, algo: str) -> str:
    """The preset file of ``algo`` on ``env`` in ``asrd/presets`` (see the module docstring)."""
    if envs.is_builtin(env):
        return f"{envs.entry(env).name}_{algo}.yaml"
    stem = "".join(c if c.isalnum() else "_" for c in env.lower())
    own = f"{stem}_{algo}.yaml"
    return own if resources.files("asrd.presets").joinpath(own).is_file() else f"goal_env_{algo}.yaml"


@functools.lru_cache(maxsize=None)
def _read_preset(file: str) -> dict[str, Any]:
    """A preset file of ``asrd/presets``, read and parsed once per process (presets are read-only
    package data). The dict is shared: callers get copies (``load_preset``) or only read it."""
    return yamlio.load(resources.files("asrd.presets").joinpath(file).read_text())


def load_preset(env: str, algo: str) -> dict[str, Any]:
    """The original hyperparameters of ``algo`` on ``env`` as a plain nested dict (a fresh copy)."""
    if algo not in ALGOS:
        raise ConfigError(f"algo: unknown algorithm '{algo}'; expected one of {', '.join(ALGOS)}{suggest(str(algo), list(ALGOS))}")
    data = copy.deepcopy(_read_preset(preset_file(env, algo)))
    data["env"] = envs.entry(env).name if envs.is_builtin(env) else env
    return data


_EXPONENT_NUMBER = re.compile(r"\s*[-+]?(\d+\.?\d*|\.\d+)[eE][-+]?\d+\s*")


# keys that choose the experiment rather than a value of it, and the options that choose them
CHOOSING_KEYS = {
    "env": "--env (or --env-id)",
    "algo": "--algo",
    "members": "--seeds, --quantile, --window, --srd-multiplier and --goal-tolerance-scale",
}


def parse_override(text: str) -> tuple[str, Any]:
    """Parse ``key.sub=value``; the value is read as YAML (numbers, lists, null, true), and a
    number in exponent notation is a number even without YAML's dot and sign (``1e6``)."""
    if "=" not in text:
        raise ConfigError(f"--set: expected key=value, got '{text}'")
    key, raw = text.split("=", 1)
    key = key.strip()
    if key in CHOOSING_KEYS:
        raise ConfigError(f"--set {key}: {key} chooses the preset or the members, not a value of them; "
                          f"use {CHOOSING_KEYS[key]}")
    if _EXPONENT_NUMBER.fullmatch(raw):
        return key, float(raw)
    try:
        return key, yamlio.load(raw)
    except yaml.YAMLError as err:
        problem = getattr(err, "problem", None) or type(err).__name__
        raise ConfigError(f"--set {key}: expected a YAML value, got {raw!r} ({problem})") from None


def apply_overrides(data: dict[str, Any], overrides: dict[str, Any]) -> dict[str, Any]:
    """Return a copy of ``data`` with dotted-key overrides applied; unknown keys are errors (with the
    closest known key), and so are the keys that choose the preset (``env``, ``algo``) or the members."""
    out = yaml.safe_load(yaml.safe_dump(data))
    for key, value in overrides.items():
        if key in CHOOSING_KEYS:
            raise ConfigError(f"{key}: chooses the preset or the members, not a value of them; use {CHOOSING_KEYS[key]}")
        node = out
        parts = key.split(".")
        for depth, part in enumerate(parts[:-1]):
            if not isinstance(node.get(part), dict):
                raise ConfigError(f"{key}: unknown configuration key{_closest_key(out, parts[:depth + 1])}")
            node = node[part]
        if parts[-1] not in node and parts[-1] not in _OPTIONAL_KEYS:
            raise ConfigError(f"{key}: unknown configuration key{_closest_key(out, parts)}")
        node[parts[-1]] = value
    return out


def _closest_key(data: dict[str, Any], parts: list[str]) -> str:
    """The did-you-mean hint for a dotted key whose last part is unknown at its level."""
    node: Any = data
    for part in parts[:-1]:
        node = node.get(part, {}) if isinstance(node, dict) else {}
    known = set(node) if isinstance(node, dict) else set()
    if len(parts) == 1:
        known = (known | {f.name for f in dataclasses.fields(RunConfig)}) - set(CHOOSING_KEYS)
    elif parts[0] in ("low", "top"):
        known |= {f.name for f in dataclasses.fields(LevelConfig)}
    hint = suggest(parts[-1], sorted(str(k) for k in known))
    prefix = ".".join(parts[:-1])
    return hint.replace("did you mean '", f"did you mean '{prefix}.") if hint and prefix else hint


_OPTIONAL_KEYS = {f.name for cls in (RunConfig, LevelConfig) for f in dataclasses.fields(cls)
                  if f.default is not dataclasses.MISSING}


def _check(cond: bool, fieldname: str, expected: str, value: Any) -> None:
    if not cond:
        raise ConfigError(f"{fieldname}: expected {expected}, got {value!r}")


def _level(data: Any, prefix: str) -> LevelConfig:
    _check(isinstance(data, dict), prefix, "a mapping of level hyperparameters", data)
    names = {f.name for f in dataclasses.fields(LevelConfig)}
    for key in data:
        _check(key in names, f"{prefix}.{key}", f"one of {sorted(names)}", key)
    for name in names - _OPTIONAL_KEYS:
        _check(name in data, f"{prefix}.{name}", "a value (missing key)", None)
    alpha = data["alpha"]
    if isinstance(alpha, (list, tuple)):
        _check(len(alpha) == 3 and all(is_num(a) for a in alpha), f"{prefix}.alpha",
               "a number or [target_entropy, initial_log_alpha, alpha_lr]", alpha)
        alpha = tuple(float(a) for a in alpha)
    else:
        _check(is_num(alpha) and alpha >= 0, f"{prefix}.alpha", "a non-negative number", alpha)
        alpha = float(alpha)
    _check(is_num(data["gamma"]) and 0 <= data["gamma"] <= 1, f"{prefix}.gamma", "a number in [0, 1]", data["gamma"])
    _check(is_num(data["tau"]) and 0 < data["tau"] <= 1, f"{prefix}.tau", "a number in (0, 1]", data["tau"])
    _check(is_num(data["lr"]) and data["lr"] > 0, f"{prefix}.lr", "a positive number", data["lr"])
    hidden = data["hidden"]
    _check(isinstance(hidden, (list, tuple)) and len(hidden) > 0 and all(is_int(h) and h > 0 for h in hidden),
           f"{prefix}.hidden", "a non-empty list of positive integers", hidden)
    _check(is_int(data["batch_size"]) and data["batch_size"] > 0, f"{prefix}.batch_size", "a positive integer", data["batch_size"])
    g = data["grad_steps_per_env_step"]
    _check(is_num(g) and g >= 0, f"{prefix}.grad_steps_per_env_step", "a non-negative number", g)
    _check(is_int(data["learning_starts"]) and data["learning_starts"] >= 0, f"{prefix}.learning_starts",
           "a non-negative integer", data["learning_starts"])
    _check(data["her_strategy"] in HER_STRATEGIES, f"{prefix}.her_strategy", f"one of {HER_STRATEGIES}", data["her_strategy"])
    _check(is_int(data["n_hindsight_goals"]) and data["n_hindsight_goals"] >= 0, f"{prefix}.n_hindsight_goals",
           "a non-negative integer", data["n_hindsight_goals"])
    _check(isinstance(data["force_negative"], bool), f"{prefix}.force_negative", "true or false", data["force_negative"])
    buf = data.get("buffer_size")
    _check(buf is None or (is_int(buf) and buf > 0), f"{prefix}.buffer_size", "null or a positive integer", buf)
    return LevelConfig(
        gamma=float(data["gamma"]), alpha=alpha, tau=float(data["tau"]), lr=float(data["lr"]),
        hidden=tuple(hidden), batch_size=int(data["batch_size"]), grad_steps_per_env_step=float(g),
        learning_starts=int(data["learning_starts"]), her_strategy=data["her_strategy"],
        n_hindsight_goals=int(data["n_hindsight_goals"]), force_negative=bool(data["force_negative"]),
        buffer_size=buf,
    )


def validate_quantile(q: Any, fieldname: str = "quantile") -> float | tuple[float, ...] | None:
    """A quantile order lies strictly inside (0, 1); a list gives one order per norm group."""
    if q is None:
        return None
    if isinstance(q, (list, tuple)):
        _check(len(q) > 0, fieldname, "a non-empty list of quantile orders in (0, 1)", q)
        return tuple(validate_quantile(v, fieldname) for v in q)  # type: ignore[misc]
    _check(is_num(q) and 0 < q < 1, fieldname, "a quantile order strictly between 0 and 1", q)
    return float(q)


def member(data: dict[str, Any], index: int = 0) -> MemberConfig:
    prefix = f"members[{index}]"
    _check(isinstance(data, dict), prefix, "a mapping of member fields", data)
    names = {f.name for f in dataclasses.fields(MemberConfig)}
    for key in data:
        _check(key in names, f"{prefix}.{key}", f"one of {sorted(names)}", key)
    _check("seed" in data and is_int(data["seed"]) and data["seed"] >= 0, f"{prefix}.seed", "a non-negative integer", data.get("seed"))
    window = data.get("window", 1000)
    _check(is_int(window) and window > 0, f"{prefix}.window", "a positive integer", window)
    mult = data.get("srd_multiplier", 1.0)
    _check(is_num(mult) and mult > 0, f"{prefix}.srd_multiplier", "a positive number", mult)
    scale = data.get("goal_tolerance_scale", 1.0)
    _check(is_num(scale) and scale > 0, f"{prefix}.goal_tolerance_scale", "a positive number", scale)
    quantile = validate_quantile(data.get("quantile"), f"{prefix}.quantile")
    eps = data.get("srd_epsilon")
    if eps is not None:
        _check(isinstance(eps, (list, tuple)) and len(eps) > 0 and all(is_num(e) and e > 0 for e in eps),
               f"{prefix}.srd_epsilon", "null or a list of positive numbers (one per norm group)", eps)
        _check(quantile is None, f"{prefix}.srd_epsilon",
               "null with a quantile (an explicit ε is for fixed SRD, quantile null)", eps)
        eps = tuple(float(e) for e in eps)
    return MemberConfig(
        seed=int(data["seed"]), quantile=quantile, window=int(window), srd_multiplier=float(mult),
        goal_tolerance_scale=float(scale), srd_epsilon=eps,
    )


def _numbers(value: Any, fieldname: str, positive: bool = False) -> tuple[float, ...] | None:
    values = [value] if is_num(value) else value
    _check(value is None or (isinstance(values, list) and len(values) > 0 and
                             all(is_num(v) and (v > 0 or not positive) for v in values)),
           fieldname, f"null, a {'positive ' if positive else ''}number or a list of them", value)
    return None if value is None else tuple(float(v) for v in values)


def env_settings(data: Any) -> EnvSettings:
    """Validate the ``env_settings`` mapping of an external env (missing keys: derive from the env)."""
    data = {} if data is None else data
    _check(isinstance(data, dict), "env_settings", "a mapping", data)
    names = {f.name for f in dataclasses.fields(EnvSettings)}
    for key in data:
        _check(key in names, f"env_settings.{key}", f"one of {sorted(names)}", key)
    kwargs = data.get("kwargs") or {}
    _check(isinstance(kwargs, dict) and all(isinstance(k, str) for k in kwargs), "env_settings.kwargs",
           "a mapping of constructor arguments", kwargs)
    length = data.get("episode_length")
    _check(length is None or (is_int(length) and length > 0), "env_settings.episode_length",
           "null or a positive integer", length)
    return EnvSettings(
        kwargs=dict(kwargs), subgoal_low=_numbers(data.get("subgoal_low"), "env_settings.subgoal_low"),
        subgoal_high=_numbers(data.get("subgoal_high"), "env_settings.subgoal_high"),
        epsilon0=_numbers(data.get("epsilon0"), "env_settings.epsilon0", positive=True), episode_length=length,
    )


def external_env(env: str, settings: EnvSettings) -> GoalEnvInfo:
    """What asrd derives from an external env; an env it cannot use is a ``ConfigError``."""
    try:
        return envs.describe_external(env, settings)
    except GoalEnvError as exc:
        raise ConfigError(str(exc)) from None


def from_dict(data: dict[str, Any]) -> RunConfig:
    """Validate a plain nested dict (a preset with overrides and members) into a ``RunConfig``."""
    _check(isinstance(data, dict), "config", "a mapping", type(data).__name__)
    names = {f.name for f in dataclasses.fields(RunConfig)}
    for key in data:
        _check(key in names or key == "versions", key, "a known configuration key", key)
    for name in names - _OPTIONAL_KEYS:
        _check(name in data, name, "a value (missing key)", None)
    builtin = envs.is_builtin(str(data["env"]))
    env = envs.entry(str(data["env"])).name if builtin else str(data["env"])
    _check(not builtin or data.get("env_settings") is None, "env_settings", "null for a built-in env",
           data.get("env_settings"))
    settings = None if builtin else env_settings(data.get("env_settings"))
    info = None if settings is None else external_env(env, settings)
    if info is not None:
        data = {**data}
        if data["top_budget"] is None:
            data["top_budget"] = info.default_top_budget()
        if data["child_failure_penalty"] is None:
            data["child_failure_penalty"] = -float(data["top_budget"])
    _check(data["algo"] in ALGOS, "algo", f"one of {ALGOS}", data["algo"])
    for key in ("steps", "test_frequency", "n_test_episodes", "checkpoint_every"):
        if key in data:
            _check(is_int(data[key]) and data[key] > 0, key, "a positive integer", data[key])
    _check(is_int(data["seed"]) and data["seed"] >= 0, "seed", "a non-negative integer", data["seed"])
    for key in ("deterministic_subgoal_tests", "bootstrap_testing_transitions", "eval_first"):
        _check(isinstance(data.get(key, False), bool), key, "true or false", data.get(key))
    budget = data["top_budget"]
    _check(budget is None or (is_int(budget) and budget > 0), "top_budget", "null or a positive integer", budget)
    for key in ("testing_fraction", "fully_random_fraction"):
        _check(is_num(data[key]) and 0 <= data[key] <= 1, key, "a number in [0, 1]", data[key])
    _check(is_num(data["child_failure_penalty"]), "child_failure_penalty", "a number", data["child_failure_penalty"])
    _check(is_num(data["delta_t_aux_weight"]) and data["delta_t_aux_weight"] >= 0, "delta_t_aux_weight",
           "a non-negative number", data["delta_t_aux_weight"])
    crit = data.get("srd_criterion", "grouped")
    _check(crit in SRD_CRITERIA, "srd_criterion", f"one of {SRD_CRITERIA}", crit)
    rule = data.get("srd_rule", "per_group")
    _check(rule in SRD_RULES, "srd_rule", f"one of {SRD_RULES}", rule)
    ckpt_minutes = data.get("checkpoint_minutes", 10.0)
    _check(is_num(ckpt_minutes) and ckpt_minutes >= 0, "checkpoint_minutes", "a non-negative number (0: by rounds only)",
           ckpt_minutes)
    floor = data.get("srd_floor", 1e-6)
    _check(is_num(floor) and floor > 0, "srd_floor", "a positive number", floor)
    low_budget = data.get("low_budget")
    _check(low_budget is None or (is_int(low_budget) and low_budget > 0), "low_budget", "null or a positive integer", low_budget)
    dtm = data.get("delta_t_max")
    _check(dtm is None or (is_num(dtm) and dtm > 0), "delta_t_max", "null or a positive number", dtm)
    cap_steps = data.get("capacity_steps")
    _check(cap_steps is None or (is_int(cap_steps) and cap_steps > 0), "capacity_steps",
           "null or a positive integer", cap_steps)
    if budget is None:
        _check(data["algo"] == "hits" and dtm is not None, "top_budget",
               "a budget (null is allowed only for HiTS with an explicit delta_t_max)", budget)
    low, top = _level(data["low"], "low"), _level(data["top"], "top")
    _check(data["algo"] != "hits" or low.her_strategy != "episode", "low.her_strategy",
           "'future' or 'final' for HiTS (timed HER has no 'episode')", low.her_strategy)
    raw_members = data.get("members") or [{"seed": data["seed"]}]
    _check(isinstance(raw_members, (list, tuple)), "members", "a list of member mappings", raw_members)
    members = tuple(member(m, i) for i, m in enumerate(raw_members))
    view = envs.hierarchy_view(env, settings)
    n_eps = view.n_groups if crit == "grouped" else sum(len(g) for g in view.norm_groups)  # one ε per group or dimension
    for i, m in enumerate(members):
        if isinstance(m.quantile, tuple):
            _check(len(m.quantile) == n_eps, f"members[{i}].quantile",
                   f"{n_eps} quantile orders (one per {'norm group' if crit == 'grouped' else 'dimension'} of {env} "
                   f"under srd_criterion {crit})", list(m.quantile))
            _check(rule != "joint" or len(set(m.quantile)) == 1, f"members[{i}].quantile",
                   "one quantile order for all groups under srd_rule joint (equal orders in a list)", list(m.quantile))
        if info is not None and info.distance_threshold is None:
            _check(m.goal_tolerance_scale == 1.0, f"members[{i}].goal_tolerance_scale",
                   f"1 ({env} has no distance_threshold to scale)", m.goal_tolerance_scale)
        if m.srd_epsilon is not None:
            _check(len(m.srd_epsilon) == n_eps, f"members[{i}].srd_epsilon",
                   f"{n_eps} positive numbers (one per norm group of {env} under srd_criterion {crit})",
                   list(m.srd_epsilon))
    cfg = RunConfig(
        env=env, algo=data["algo"], steps=int(data["steps"]), test_frequency=int(data["test_frequency"]),
        n_test_episodes=int(data["n_test_episodes"]), seed=int(data["seed"]), top_budget=budget,
        child_failure_penalty=float(data["child_failure_penalty"]), delta_t_aux_weight=float(data["delta_t_aux_weight"]),
        testing_fraction=float(data["testing_fraction"]), fully_random_fraction=float(data["fully_random_fraction"]),
        low=low, top=top, members=members,
        low_budget=low_budget, delta_t_max=None if dtm is None else float(dtm),
        deterministic_subgoal_tests=bool(data.get("deterministic_subgoal_tests", False)),
        bootstrap_testing_transitions=bool(data.get("bootstrap_testing_transitions", True)),
        srd_criterion=crit, srd_rule=rule, srd_floor=float(floor), checkpoint_every=int(data.get("checkpoint_every", 20)),
        checkpoint_minutes=float(ckpt_minutes),
        eval_first=bool(data.get("eval_first", False)), capacity_steps=cap_steps, env_settings=settings,
    )
    return cfg


# How often a run writes its checkpoints (checkpoint_every, checkpoint_minutes) is never what it
# computes: a resumed run ends bit-identical to an uninterrupted one wherever its checkpoints fell. So
# a start may change it (``with_checkpoints``), and comparisons of configurations leave it out.
def with_checkpoints(cfg: RunConfig, every: int | None = None, minutes: float | None = None) -> RunConfig:
    """``cfg`` checkpointing every ``every`` rounds and after ``minutes`` of wall time (None: as it does)."""
    _check(every is None or (is_int(every) and every > 0), "checkpoint_every", "a positive integer", every)
    _check(minutes is None or (is_num(minutes) and minutes >= 0), "checkpoint_minutes",
           "a non-negative number (0: by rounds only)", minutes)
    return dataclasses.replace(cfg, checkpoint_every=cfg.checkpoint_every if every is None else int(every),
                               checkpoint_minutes=cfg.checkpoint_minutes if minutes is None else float(minutes))


def same_training(trained: RunConfig, cfg: RunConfig) -> bool:
    """Whether ``cfg`` trains the run ``trained`` describes: equal but for how often they checkpoint."""
    return with_checkpoints(trained, cfg.checkpoint_every, cfg.checkpoint_minutes) == cfg


def config_differences(before: RunConfig, after: RunConfig) -> list[str]:
    """``key: before -> after`` for every dotted key whose value differs between two configurations."""
    flat_before, flat_after = _flatten(before.to_dict()), _flatten(after.to_dict())
    return [f"{key}: {flat_before.get(key)!r} -> {flat_after.get(key)!r}"
            for key in sorted(set(flat_before) | set(flat_after)) if flat_before.get(key) != flat_after.get(key)]


def _flatten(value: Any, prefix: str = "") -> dict[str, Any]:
    if isinstance(value, dict):
        out: dict[str, Any] = {}
        for key, item in value.items():
            out.update(_flatten(item, f"{prefix}{key}."))
        return out
    if isinstance(value, list) and value and all(isinstance(v, dict) for v in value):  # the members
        out = {}
        for i, item in enumerate(value):
            out.update(_flatten(item, f"{prefix[:-1]}[{i}]."))
        return out
    return {prefix[:-1]: value}


def resolve(env: str, algo: str, overrides: dict[str, Any] | None = None,
            members: Sequence[dict[str, Any]] | None = None) -> RunConfig:
    """Preset of (env, algo), then overrides, then members -> a validated ``RunConfig``."""
    data = apply_overrides(load_preset(env, algo), overrides or {})
    if members is not None:
        data["members"] = [dict(m) for m in members]
    return from_dict(data)


# ----- derived quantities (the original derives them; the presets leave them null) -----

def derive(cfg: RunConfig) -> Derived:
    """The derived numbers of ``cfg`` (``RunConfig.__post_init__`` calls it once per configuration).

    - L: the env's episode length.
    - HAC low-level budget: ``low_budget``, else L / top budget, rounded up because the original
      tests ``n ≥ budget``.
    - HiTS Δt_max in env steps: ``delta_t_max``, else L / top budget.
    - S, the env steps the replay capacities are derived from: ``capacity_steps``, else the preset's
      (the original's) step count, or the run's own where it is longer, so that a run shorter than
      the original is the start of the original run: its buffers neither wrap earlier nor hold
      fewer rows than a batch.
    - (low, top) replay capacities as the original derives them from S and the budgets: HAC level i:
      int(S / L · Π_{l≥i} budget_l) · (k_i + 1); HiTS top: int(S / L · budget) · (k + 1); HiTS
      low: S · (k + 1); a level's ``buffer_size`` replaces its own. The buffers are FIFO; memory
      grows as data arrives.
    """
    length = envs.episode_length(cfg.env, cfg.env_settings)
    if cfg.low_budget is not None:
        low_budget = cfg.low_budget
    else:
        low_budget = 0 if cfg.top_budget is None else math.ceil(length / cfg.top_budget - 1e-9)
    if cfg.delta_t_max is not None:
        dt_max = cfg.delta_t_max
    else:
        assert cfg.top_budget is not None  # from_dict: a null top budget needs an explicit delta_t_max
        dt_max = length / cfg.top_budget
    steps = cfg.capacity_steps if cfg.capacity_steps is not None else max(cfg.steps, _preset_steps(cfg.env, cfg.algo))
    top_budget = cfg.top_budget if cfg.top_budget is not None else length
    low_k, top_k = cfg.low.n_hindsight_goals, cfg.top.n_hindsight_goals
    if cfg.algo == "hac":
        low_per_top = cfg.low_budget if cfg.low_budget is not None else length / top_budget
        low = int(steps / length * top_budget * low_per_top + 1e-6) * (low_k + 1)
    else:
        low = steps * (low_k + 1)
    top = int(steps / length * top_budget + 1e-6) * (top_k + 1)
    return Derived(episode_length=length, low_budget=low_budget, delta_t_max=dt_max, capacity_steps=steps,
                   buffer_sizes=(cfg.low.buffer_size or low, cfg.top.buffer_size or top))


def _preset_steps(env: str, algo: str) -> int:
    """The step count of the preset of ``algo`` on ``env`` (the original's)."""
    return int(_read_preset(preset_file(env, algo))["steps"])


# the derived numbers by function, as ``asrd envs inspect`` asks for them

def episode_length(cfg: RunConfig) -> int:
    """The env's episode length L (``Derived.episode_length``)."""
    return cfg.derived.episode_length


def low_budget(cfg: RunConfig) -> int:
    """HAC low-level budget (``Derived.low_budget``)."""
    return cfg.derived.low_budget


def delta_t_max(cfg: RunConfig) -> float:
    """HiTS Δt_max in env steps (``Derived.delta_t_max``)."""
    return cfg.derived.delta_t_max
