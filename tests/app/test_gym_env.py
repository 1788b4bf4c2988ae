"""The Gymnasium environment ``apprentice/CleanTable-v0``."""

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from apprentice import gym_env
from apprentice.systems.task import task_model

OPTIMAL_PLAN = [task_model.action_code(name) for name in (
    "get sponge", "go right", "clean", "go home", "drop sponge", "go left", "get cup",
    "go right", "drop cup", "go home", "get sponge", "go left", "clean")]


def test_gymnasium_check_env_passes_without_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(gymnasium.make(gym_env.ENV_ID).unwrapped)
        check_env(gymnasium.make(gym_env.ENV_ID, render_mode="ansi").unwrapped)


@pytest.mark.parametrize("env_id", [gym_env.ENV_ID, "apprentice.gym_env:" + gym_env.ENV_ID])
def test_registered_id_makes_the_environment(env_id):
    env = gymnasium.make(env_id)
    assert isinstance(env.unwrapped, gym_env.CleanTableEnv)
    assert env.observation_space == gymnasium.spaces.Discrete(46)
    assert env.action_space == gymnasium.spaces.Discrete(8)
    observation, info = env.reset(seed=3)
    assert observation == task_model.START


def test_masks_match_the_afforded_table_along_a_random_walk():
    env = gym_env.CleanTableEnv(max_episode_steps=400)
    observation, info = env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(400):
        assert info["action_mask"].dtype == np.int8 and info["action_mask"].shape == (8,)
        np.testing.assert_array_equal(info["action_mask"], task_model.AFFORDED[observation])
        action = int(rng.integers(8))
        previous = observation
        observation, reward, terminated, truncated, info = env.step(action)
        assert info["afforded"] == bool(task_model.AFFORDED[previous, action])
        expected = task_model.TRANSITIONS[previous, action] if info["afforded"] else previous
        assert observation == expected
        if not info["afforded"]:
            assert reward == 0.0
        if terminated or truncated:
            observation, info = env.reset()


def test_the_13_action_optimal_plan_terminates_with_reward_1():
    env = gym_env.CleanTableEnv()
    env.reset(seed=1)
    rewards = []
    for i, action in enumerate(OPTIMAL_PLAN):
        observation, reward, terminated, truncated, info = env.step(action)
        rewards.append(reward)
        assert info["afforded"] and not truncated
        assert terminated == (i == len(OPTIMAL_PLAN) - 1)
    assert observation == task_model.FINAL and rewards == [0.0] * 12 + [1.0]
    assert not info["action_mask"].any()
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(0)


def test_truncation_is_kept_apart_from_termination():
    env = gym_env.CleanTableEnv(max_episode_steps=3)
    env.reset()
    outcomes = [env.step(task_model.CLEAN)[1:4] for _ in range(3)]  # never afforded at start
    assert outcomes == [(0.0, False, False), (0.0, False, False), (0.0, False, True)]
    # The plan reaches FINAL exactly on the last allowed step: terminated, not truncated.
    env = gym_env.CleanTableEnv(max_episode_steps=len(OPTIMAL_PLAN))
    env.reset()
    for action in OPTIMAL_PLAN:
        _, _, terminated, truncated, _ = env.step(action)
    assert terminated and not truncated


def test_gymnasium_time_limit_truncates_the_same_way():
    env = gymnasium.make(gym_env.ENV_ID, max_episode_steps=2)
    env.reset(seed=0)
    assert env.step(task_model.CLEAN)[3] is False
    assert env.step(task_model.CLEAN)[3] is True


def test_bad_arguments_are_refused_with_their_value():
    with pytest.raises(ValueError, match="max_episode_steps=0"):
        gym_env.CleanTableEnv(max_episode_steps=0)
    env = gym_env.CleanTableEnv()
    env.reset()
    with pytest.raises(ValueError, match="action 9"):
        env.step(9)
