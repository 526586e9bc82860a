"""The contract every env shares: bad constructor arguments raise errors that name the argument, and
the hierarchy view states the episode length and budgets that training uses."""

from __future__ import annotations

import pytest

import envs
from asrd.config import resolve

ENV_NAMES = ["drawbridge", "platforms", "pendulum", "ur5reacher"]


@pytest.mark.parametrize("name", ENV_NAMES)
@pytest.mark.parametrize("scale", [0, 0.0, -0.5, -1.0, -2.0])
def test_non_positive_goal_tolerance_scale_is_rejected(name: str, scale: float) -> None:
    with pytest.raises(ValueError, match="goal_tolerance_scale"):
        envs.env_class(name)(goal_tolerance_scale=scale)


@pytest.mark.parametrize("name", ENV_NAMES)
def test_unsupported_render_mode_is_rejected(name: str) -> None:
    with pytest.raises(ValueError, match="render_mode"):
        envs.env_class(name)(render_mode="human")


@pytest.mark.parametrize("name", ENV_NAMES)
@pytest.mark.parametrize("kwargs", [{"foo": 1}, {"bar": 2}])
def test_unknown_keyword_is_rejected(name: str, kwargs: dict) -> None:
    with pytest.raises(TypeError):
        envs.env_class(name)(**kwargs)


@pytest.mark.parametrize("name", ENV_NAMES)
def test_the_view_states_the_episode_length_and_budgets_training_uses(name: str) -> None:
    view = envs.hierarchy_view(name)
    assert envs.entry(name).episode_length == view.episode_length
    for algo in ("hac", "hits"):
        assert resolve(name, algo).top_budget == view.top_budget[algo]
