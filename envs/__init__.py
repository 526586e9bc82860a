"""The four benchmark envs of the paper as gymnasium goal envs, registered under the ``asrd/`` namespace,
and any other gymnasium goal env through ``envs.external``.

Importing this package registers ``asrd/Drawbridge-v1``, ``asrd/Platforms-v1``, ``asrd/Pendulum-v1``
and ``asrd/UR5Reacher-v1`` with the original episode lengths; ``gymnasium.register_envs(envs)``
works as well. ``env_class``, ``hierarchy_view`` and ``episode_length`` take a built-in name or an
external env's id with its ``EnvSettings``.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

import gymnasium

from asrd.validation import suggest
from envs import external
from envs.external import EnvSettings, GoalEnvInfo
from envs.hierarchy import HierarchyView


@dataclass(frozen=True)
class EnvEntry:
    """One registered env: its command-line name, gymnasium id, module and episode length."""

    name: str
    gym_id: str
    module: str
    class_name: str
    episode_length: int


ENV_TABLE: dict[str, EnvEntry] = {
    "drawbridge": EnvEntry("drawbridge", "asrd/Drawbridge-v1", "envs.drawbridge", "DrawbridgeEnv", 1000),
    "platforms": EnvEntry("platforms", "asrd/Platforms-v1", "envs.platforms", "PlatformsEnv", 500),
    "pendulum": EnvEntry("pendulum", "asrd/Pendulum-v1", "envs.pendulum", "PendulumEnv", 1000),
    "ur5reacher": EnvEntry("ur5reacher", "asrd/UR5Reacher-v1", "envs.ur5_reacher", "UR5ReacherEnv", 600),
}


class UnknownEnvError(ValueError):
    """Raised for an env name that is not one of the registered ones."""


def entry(name: str) -> EnvEntry:
    """Look an env up by its short name (case-insensitive) or its gymnasium id."""
    key = name.lower().replace("-", "").replace("_", "")
    for item in ENV_TABLE.values():
        if key in (item.name, item.gym_id.lower().replace("-", "").replace("_", "")):
            return item
    raise UnknownEnvError(f"env: unknown env '{name}'; expected one of {', '.join(ENV_TABLE)}"
                          f"{suggest(name, list(ENV_TABLE), fold_case=True)}")


def suggest_env(name: str) -> str:
    """`` (did you mean 'x'?)`` for the built-in env or registered gymnasium id closest to a mistyped
    ``name`` (case aside), else the empty string."""
    return suggest(name, [*ENV_TABLE, *gymnasium.registry], fold_case=True)


def is_builtin(name: str) -> bool:
    """Whether ``name`` is one of the four built-in envs (by short name or gymnasium id)."""
    try:
        entry(name)
    except UnknownEnvError:
        return False
    return True


_EXTERNAL: dict[tuple[str, str], GoalEnvInfo] = {}


def describe_external(env_id: str, settings: EnvSettings) -> GoalEnvInfo:
    """``external.describe``, once per env and settings in a process (it builds and steps the env)."""
    key = (env_id, repr(settings))
    if key not in _EXTERNAL:
        _EXTERNAL[key] = external.describe(env_id, settings)
    return _EXTERNAL[key]


def env_class(name: str, settings: EnvSettings | None = None) -> type:
    """The env class; an external env's is its adapter, built as the built-in classes are."""
    if settings is not None:
        return external.adapter_class(name, settings, describe_external(name, settings))
    item = entry(name)
    return getattr(importlib.import_module(item.module), item.class_name)


def hierarchy_view(name: str, settings: EnvSettings | None = None) -> HierarchyView:
    """The hierarchy view of an env (see ``envs.hierarchy``); an external env's with its default top budget."""
    if settings is not None:
        info = describe_external(name, settings)
        return info.hierarchy_view(info.default_top_budget())
    return importlib.import_module(entry(name).module).HIERARCHY


def episode_length(name: str, settings: EnvSettings | None = None) -> int:
    if settings is not None:
        return describe_external(name, settings).episode_length
    return entry(name).episode_length


def make(name: str, **kwargs) -> gymnasium.Env:
    """Make an env by short name, wrapped with its time limit like ``gymnasium.make``."""
    return gymnasium.make(entry(name).gym_id, **kwargs)


def _register() -> None:
    for item in ENV_TABLE.values():
        if item.gym_id not in gymnasium.registry:
            gymnasium.register(
                id=item.gym_id,
                entry_point=f"{item.module}:{item.class_name}",
                max_episode_steps=item.episode_length,
            )


_register()
