"""Any gymnasium goal env as an asrd env: what asrd derives from it, and the adapter the trainer steps.

An env qualifies when its observation space is a ``Dict`` of 1-D ``Box`` spaces ``observation``,
``achieved_goal`` and ``desired_goal``, its action space is a bounded 1-D ``Box``, and it has
``compute_reward(achieved_goal, desired_goal, info)``. It is named by a registered gymnasium id
(``PointMaze_UMaze-v3``; Gymnasium-Robotics is imported when an id is not registered yet), by
``module:Id`` (the module registers the id), or by ``module:Class``; the module is imported from
the working directory or the Python path.

What asrd derives (``describe``), each overridable in ``env_settings`` of a preset or ``--set``:
- the subgoal space is the ``achieved_goal`` space, one norm group per dimension; infinite bounds
  must be given (``subgoal_low``, ``subgoal_high``);
- ε0 of every dimension is the env's ``distance_threshold`` (on the env or its unwrapped env)
  where it has one, else ``epsilon0`` must be given;
- the episode length is the spec's ``max_episode_steps``, else ``episode_length`` must be given;
- ``kwargs`` are passed to the env's constructor.

The adapter (``adapter_class``) presents the env the way the built-in envs are:
- the flat observation is ``concat(achieved_goal, observation)``, so the achieved subgoal is its
  first ``goal_dim`` entries (the env's own observation need not contain the achieved goal);
- the goal test of a pair (achieved, desired) is ``compute_reward(achieved, desired) ==
  compute_reward(desired, desired)``: the reward at the goal itself marks success, whichever
  sparse convention the env uses (0/−1 or 1/0);
- a step succeeds when ``info["is_success"]`` says so where the env gives it, else by the goal
  test; the adapter's reward and ``compute_reward`` are 0 at success and −1 otherwise, and it
  terminates exactly at success (an env that terminates otherwise ends the episode as truncated);
- ``goal_tolerance_scale`` scales ``distance_threshold`` and needs one;
- ``get_state``/``set_state`` carry the random generators of the env and of every gymnasium env it
  holds. The trainer checkpoints between episodes only, so a resumed run is bit-identical to an
  uninterrupted one wherever the next reset depends only on those generators, as in the MuJoCo
  envs of Gymnasium-Robotics (every reset starts from ``mj_resetData``). State an env carries from
  one episode to the next (a curriculum, a counter) is not restored;
- where the env renders ``rgb_array`` with gymnasium's MuJoCo renderer and the goal has 2 or 3
  dimensions (a position), ``set_render_subgoal`` draws the subgoal as a box of half-sizes ε0.
"""

from __future__ import annotations

import contextlib
import importlib
import io
import math
import os
import sys
from dataclasses import dataclass, field
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from envs.common import restore_rng, rng_state
from envs.hierarchy import HierarchyView

PLUGINS = ("gymnasium_robotics",)  # packages that register goal envs when imported


class GoalEnvError(ValueError):
    """An env asrd cannot use, or a setting it needs; the message is one line naming what is missing."""


@dataclass(frozen=True)
class EnvSettings:
    """The ``env_settings`` of a run: overrides of what asrd derives from an external env (None: derive)."""

    kwargs: dict[str, Any] = field(default_factory=dict)
    subgoal_low: tuple[float, ...] | None = None
    subgoal_high: tuple[float, ...] | None = None
    epsilon0: tuple[float, ...] | None = None
    episode_length: int | None = None


@dataclass(frozen=True)
class GoalEnvInfo:
    """What asrd derived from one external env."""

    env_id: str
    obs_dim: int
    goal_dim: int
    act_dim: int
    episode_length: int
    subgoal_low: np.ndarray
    subgoal_high: np.ndarray
    epsilon0: np.ndarray
    epsilon0_source: str  # "distance_threshold" or "env_settings.epsilon0"
    success_source: str  # 'info["is_success"]' or "compute_reward"
    distance_threshold: float | None
    renders_rgb_array: bool

    def default_top_budget(self) -> int:
        """⌈√L⌉ subgoals per episode, so both levels act about √L times (the built-in presets use 5 to 27)."""
        return math.ceil(math.sqrt(self.episode_length) - 1e-9)

    def hierarchy_view(self, top_budget: int) -> HierarchyView:
        goal_dim = self.goal_dim
        return HierarchyView(
            name=self.env_id, episode_length=self.episode_length,
            low_obs_indices=tuple(range(goal_dim + self.obs_dim)),
            subgoal_low=self.subgoal_low, subgoal_high=self.subgoal_high,
            achieved_subgoal=lambda obs: np.array(np.asarray(obs, np.float64)[..., :goal_dim]),
            norm_groups=tuple((i,) for i in range(goal_dim)), epsilon0=self.epsilon0,
            top_budget={"hac": top_budget, "hits": top_budget},
            group_names=tuple(f"goal_{i}" for i in range(goal_dim)),
        )


# ----- making the env -----

def _import(module: str) -> Any:
    if os.getcwd() not in sys.path:
        sys.path.insert(0, os.getcwd())
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise GoalEnvError(f"env: cannot import module '{module}' ({exc})") from None


def _env_class(env_id: str) -> type | None:
    """The class named by ``module:Class``, or None for a gymnasium id."""
    module, sep, name = env_id.partition(":")
    if not sep:
        return None
    target = getattr(_import(module), name, None)
    return target if isinstance(target, type) else None


def _registered_id(env_id: str) -> str:
    """The gymnasium id, after importing the plugin packages or ``module`` of ``module:Id`` if needed."""
    module, sep, name = env_id.partition(":")
    if sep:
        _import(module)
        env_id = name
    missing = []
    for plugin in PLUGINS:
        if env_id in gymnasium.registry:
            break
        try:
            with contextlib.redirect_stderr(io.StringIO()):  # the plugin's import-time release notes
                gymnasium.register_envs(importlib.import_module(plugin))
        except ImportError:
            missing.append(plugin)
    if env_id not in gymnasium.registry:
        from envs import ENV_TABLE, suggest_env

        hint = "; Gymnasium-Robotics ids need pip install 'asrd[robotics]'" if missing and not sep else ""
        raise GoalEnvError(f"env: unknown env '{env_id}': not a built-in env ({', '.join(ENV_TABLE)}), "
                           f"a registered gymnasium id or module:Class{suggest_env(env_id)}{hint}")
    return env_id


def make_env(env_id: str, settings: EnvSettings, render_mode: str | None = None) -> gymnasium.Env:
    """The env itself (with its time limit), built with ``settings.kwargs``."""
    from envs import _mujoco_common  # noqa: F401  (the headless GL backend, before any env imports mujoco)

    kwargs = dict(settings.kwargs)
    if render_mode is not None:
        kwargs["render_mode"] = render_mode
    cls = _env_class(env_id)
    try:
        if cls is None:
            if settings.episode_length is not None:
                kwargs["max_episode_steps"] = settings.episode_length
            return gymnasium.make(_registered_id(env_id), **kwargs)
        env = cls(**kwargs)
    except TypeError as exc:
        raise GoalEnvError(f"env_settings.kwargs: {env_id} rejects {sorted(kwargs)} ({exc})") from None
    if settings.episode_length is not None:
        env = gymnasium.wrappers.TimeLimit(env, settings.episode_length)
    return env


def _envs_within(env: gymnasium.Env) -> list[gymnasium.Env]:
    """The unwrapped envs inside ``env``: the innermost one and every gymnasium env held as an attribute."""
    found: list[gymnasium.Env] = []
    stack = [env.unwrapped]
    while stack:
        item = stack.pop(0)
        if any(item is f for f in found):
            continue
        found.append(item)
        stack += [v.unwrapped for v in vars(item).values() if isinstance(v, gymnasium.Env)]
    return found


def _distance_threshold(env: gymnasium.Env) -> float | None:
    for holder in (env, env.unwrapped):
        value = getattr(holder, "distance_threshold", None)
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            return float(value)
    return None


# ----- what asrd derives -----

def _flat_box(space: Any, key: str, env_id: str) -> spaces.Box:
    if not isinstance(space, spaces.Box) or len(space.shape) != 1:
        raise GoalEnvError(f"env: {env_id}: '{key}' must be a 1-D Box space, got {space}")
    return space


def _per_dim(values: tuple[float, ...] | None, dim: int, key: str, env_id: str) -> np.ndarray | None:
    if values is None:
        return None
    arr = np.asarray(values, np.float64)
    if arr.size == 1:
        arr = np.full(dim, float(arr.reshape(-1)[0]))
    if arr.shape != (dim,):
        raise GoalEnvError(f"env_settings.{key}: expected 1 or {dim} values (the goal dimensions of {env_id}), "
                           f"got {len(values)}")
    return arr


def _bounds(env_id: str, space: spaces.Box, settings: EnvSettings) -> tuple[np.ndarray, np.ndarray]:
    dim = space.shape[0]
    low = _per_dim(settings.subgoal_low, dim, "subgoal_low", env_id)
    high = _per_dim(settings.subgoal_high, dim, "subgoal_high", env_id)
    for key, given, derived in (("subgoal_low", low, space.low), ("subgoal_high", high, space.high)):
        if given is None and not np.all(np.isfinite(derived)):
            unbounded = ", ".join(str(i) for i in np.flatnonzero(~np.isfinite(derived)))
            raise GoalEnvError(f"env_settings.{key}: the achieved_goal space of {env_id} is unbounded (dims "
                               f"{unbounded}); give the subgoal bounds in a preset or with --set "
                               f"env_settings.subgoal_low=[...] --set env_settings.subgoal_high=[...]")
    low = np.asarray(space.low, np.float64) if low is None else low
    high = np.asarray(space.high, np.float64) if high is None else high
    if not np.all(low < high):
        raise GoalEnvError(f"env_settings.subgoal_low: expected every bound below subgoal_high, got {low.tolist()} "
                           f"and {high.tolist()}")
    return low, high


def describe(env_id: str, settings: EnvSettings) -> GoalEnvInfo:
    """Build the env once, check that asrd can use it and derive its hierarchy view's ingredients."""
    env = make_env(env_id, settings)
    try:
        obs_space = env.observation_space
        keys = ("observation", "achieved_goal", "desired_goal")
        if not isinstance(obs_space, spaces.Dict) or any(k not in obs_space.spaces for k in keys):
            raise GoalEnvError(f"env: {env_id} is not a goal env: its observation must be a Dict with "
                               f"'observation', 'achieved_goal' and 'desired_goal', got {type(obs_space).__name__}")
        obs_box, goal_box = (_flat_box(obs_space[k], k, env_id) for k in ("observation", "achieved_goal"))
        if _flat_box(obs_space["desired_goal"], "desired_goal", env_id).shape != goal_box.shape:
            raise GoalEnvError(f"env: {env_id}: 'desired_goal' and 'achieved_goal' must have one shape")
        act = env.action_space
        if not isinstance(act, spaces.Box) or len(act.shape) != 1 or not np.all(np.isfinite([act.low, act.high])):
            raise GoalEnvError(f"env: {env_id}: the action space must be a bounded 1-D Box, got {act}")
        if not callable(getattr(env.unwrapped, "compute_reward", None)):
            raise GoalEnvError(f"env: {env_id} has no compute_reward(achieved_goal, desired_goal, info)")
        length = settings.episode_length or (env.spec.max_episode_steps if env.spec is not None else None)
        if length is None:
            raise GoalEnvError(f"env_settings.episode_length: {env_id} has no max_episode_steps; give the episode "
                               f"length in a preset or with --set env_settings.episode_length=N")
        low, high = _bounds(env_id, goal_box, settings)
        threshold = _distance_threshold(env)
        eps = _per_dim(settings.epsilon0, goal_box.shape[0], "epsilon0", env_id)
        if eps is None and threshold is None:
            raise GoalEnvError(f"env_settings.epsilon0: {env_id} has no distance_threshold; give the subgoal "
                               f"threshold in a preset or with --set env_settings.epsilon0=[...]")
        env.reset(seed=0)
        info = env.step((act.low + act.high) / 2)[-1]
        modes = (env.metadata or {}).get("render_modes", [])
    finally:
        env.close()
    return GoalEnvInfo(
        env_id=env_id, obs_dim=obs_box.shape[0], goal_dim=goal_box.shape[0], act_dim=act.shape[0],
        episode_length=int(length), subgoal_low=low, subgoal_high=high,
        epsilon0=np.full(goal_box.shape[0], threshold) if eps is None else eps,
        epsilon0_source="env_settings.epsilon0" if eps is not None else "distance_threshold",
        success_source='info["is_success"]' if "is_success" in info else "compute_reward",
        distance_threshold=threshold, renders_rgb_array="rgb_array" in modes,
    )


# ----- the adapter -----

class GoalEnvAdapter(gymnasium.Env):
    """An external goal env as the trainer steps the built-in ones (see the module docstring).

    ``adapter_class`` makes one subclass per env and settings; its constructor takes the built-in
    envs' arguments ``render_mode`` and ``goal_tolerance_scale``.
    """

    env_id: str = ""
    settings: EnvSettings = EnvSettings()
    info: GoalEnvInfo

    def __init__(self, render_mode: str | None = None, goal_tolerance_scale: float = 1.0) -> None:
        self.env = make_env(self.env_id, self.settings, render_mode)
        self.render_mode = render_mode
        self.metadata = self.env.metadata
        if goal_tolerance_scale != 1.0:
            threshold = self.info.distance_threshold
            if threshold is None:
                raise ValueError(f"goal_tolerance_scale: {self.env_id} has no distance_threshold to scale")
            self.env.unwrapped.distance_threshold = threshold * goal_tolerance_scale
        inner = self.env.observation_space
        goal = inner["achieved_goal"]
        self.observation_space = spaces.Dict({
            "observation": spaces.Box(np.concatenate([goal.low, inner["observation"].low]),
                                      np.concatenate([goal.high, inner["observation"].high]), dtype=np.float64),
            "achieved_goal": spaces.Box(goal.low, goal.high, dtype=np.float64),
            "desired_goal": spaces.Box(inner["desired_goal"].low, inner["desired_goal"].high, dtype=np.float64),
        })
        self.action_space = self.env.action_space
        self._subgoal: np.ndarray | None = None

    def _obs(self, obs: dict) -> dict[str, np.ndarray]:
        achieved = np.asarray(obs["achieved_goal"], np.float64)
        return {"observation": np.concatenate([achieved, np.asarray(obs["observation"], np.float64)]),
                "achieved_goal": achieved.copy(), "desired_goal": np.array(obs["desired_goal"], np.float64)}

    def reached(self, achieved_goal: Any, desired_goal: Any) -> np.ndarray:
        """The goal test, vectorised: the env's reward equals its reward at the desired goal itself."""
        inner = self.env.unwrapped
        desired = np.asarray(desired_goal, np.float64)
        return np.asarray(inner.compute_reward(np.asarray(achieved_goal, np.float64), desired, {})
                          == inner.compute_reward(desired, desired.copy(), {}))

    def compute_reward(self, achieved_goal: Any, desired_goal: Any, info: Any = None) -> Any:
        """0.0 where the goal is reached, else −1.0 (vectorised)."""
        r = np.where(self.reached(achieved_goal, desired_goal), 0.0, -1.0)
        return float(r) if r.ndim == 0 else r

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        obs, info = self.env.reset(seed=seed, options=options)
        return self._obs(obs), info

    def step(self, action):
        obs, _, terminated, truncated, info = self.env.step(action)
        if "is_success" in info:
            success = bool(info["is_success"])
        else:
            success = bool(self.reached(obs["achieved_goal"], obs["desired_goal"]))
        return (self._obs(obs), 0.0 if success else -1.0, success,
                bool(truncated or (terminated and not success)), {**info, "is_success": success})

    def get_state(self) -> dict:
        """The random generators of every env inside; enough between episodes (see the module docstring)."""
        return {"np_random": [rng_state(e.np_random) for e in _envs_within(self.env)]}

    def set_state(self, state: dict) -> None:
        for env, rng in zip(_envs_within(self.env), state["np_random"], strict=True):
            env.np_random = restore_rng(rng)

    def set_render_subgoal(self, subgoal: np.ndarray | None, time_left: float | None = None) -> None:
        """Draw this subgoal in later frames where the env allows it (the time left is not drawn)."""
        self._subgoal = None if subgoal is None else np.asarray(subgoal, np.float64).copy()

    def render(self):
        renderers = [e.mujoco_renderer for e in _envs_within(self.env) if hasattr(e, "mujoco_renderer")]
        if self._subgoal is not None and renderers and self.info.goal_dim in (2, 3):
            import mujoco

            centre, half = np.zeros(3), np.full(3, 0.05)
            centre[:self.info.goal_dim] = self._subgoal
            half[:self.info.goal_dim] = self.info.epsilon0
            renderers[0]._get_viewer(self.render_mode).add_marker(
                type=mujoco.mjtGeom.mjGEOM_BOX, pos=centre, size=half, rgba=np.array([1.0, 0.0, 1.0, 0.4]))
        return self.env.render()

    def close(self) -> None:
        self.env.close()


def adapter_class(env_id: str, settings: EnvSettings, info: GoalEnvInfo) -> type[GoalEnvAdapter]:
    """The adapter class of one env and its settings (what ``envs.env_class`` returns for it)."""
    name = "".join(c if c.isalnum() else "_" for c in env_id)
    return type(f"GoalEnvAdapter_{name}", (GoalEnvAdapter,), {"env_id": env_id, "settings": settings, "info": info})
