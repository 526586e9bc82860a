"""``asrd.env_catalogue`` lists the built-in envs without importing them: every value it holds is
the env's own (its spaces, episode length and hierarchy view), for every env of ``envs.ENV_TABLE``."""

from __future__ import annotations

import envs
from asrd.env_catalogue import CATALOGUE


def test_the_catalogue_lists_the_env_table_in_its_order() -> None:
    assert [(e.name, e.gym_id, e.episode_length) for e in CATALOGUE] == [
        (item.name, item.gym_id, item.episode_length) for item in envs.ENV_TABLE.values()]


def test_every_value_of_the_catalogue_is_the_envs_own() -> None:
    for listed in CATALOGUE:
        env = envs.env_class(listed.name)()
        view = envs.hierarchy_view(listed.name)
        try:
            spaces = env.observation_space
            assert (listed.obs_dim, listed.goal_dim, listed.act_dim) == (
                spaces["observation"].shape[0], spaces["desired_goal"].shape[0], env.action_space.shape[0])
        finally:
            env.close()
        assert listed.episode_length == view.episode_length
        assert listed.subgoal_dim == view.subgoal_dim
        assert listed.epsilon0 == tuple(float(e) for e in view.epsilon0)
        assert listed.top_budget == view.top_budget
