"""The constructor contract every env shares: bad arguments raise errors that name the argument."""

from __future__ import annotations

import pytest

import envs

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
