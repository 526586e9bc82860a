"""The four benchmark envs of the paper as gymnasium goal envs, registered under the ``asrd/`` namespace.

Importing this package registers ``asrd/Drawbridge-v1``, ``asrd/Platforms-v1``, ``asrd/Pendulum-v1``
and ``asrd/UR5Reacher-v1`` with the original episode lengths; ``gymnasium.register_envs(envs)``
works as well.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

import gymnasium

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
    raise UnknownEnvError(f"env: unknown env '{name}'; expected one of {', '.join(ENV_TABLE)}")


def env_class(name: str) -> type:
    item = entry(name)
    return getattr(importlib.import_module(item.module), item.class_name)


def hierarchy_view(name: str) -> HierarchyView:
    """The hierarchy view of an env (see ``envs.hierarchy``)."""
    return importlib.import_module(entry(name).module).HIERARCHY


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
