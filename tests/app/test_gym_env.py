"""The Gymnasium environment ``apprentice/CleanTable-v0``: spaces, masks, the registered episode
limit, registration, and a vector-env rollout under NEXT_STEP autoreset."""

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.vector import AutoresetMode, SyncVectorEnv

from apprentice import gym_env
from apprentice.systems.errors import ApprenticeError
from apprentice.systems.task import task_model

OPTIMAL_PLAN = [
    task_model.action_code(name)
    for name in (
        "get sponge",
        "go right",
        "clean",
        "go home",
        "drop sponge",
        "go left",
        "get cup",
        "go right",
        "drop cup",
        "go home",
        "get sponge",
        "go left",
        "clean",
    )
]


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


def test_the_registered_spec_carries_the_episode_limit_and_entry_point():
    spec = gymnasium.spec(gym_env.ENV_ID)
    assert spec.entry_point == "apprentice.gym_env:CleanTableEnv"
    assert spec.max_episode_steps == gym_env.DEFAULT_MAX_EPISODE_STEPS == 1000
    env = gymnasium.make(gym_env.ENV_ID)
    assert env.spec.max_episode_steps == 1000
    assert isinstance(env, gymnasium.wrappers.TimeLimit)


@pytest.mark.parametrize("limit", [1, 7, 1500])
def test_make_with_max_episode_steps_truncates_at_exactly_that_step(limit):
    env = gymnasium.make(gym_env.ENV_ID, max_episode_steps=limit)
    assert env.spec.max_episode_steps == limit
    env.reset(seed=0)
    # "clean" is never afforded at the start, so the state never changes and FINAL is never
    # reached: only the limit can end the episode.
    flags = [env.step(task_model.CLEAN)[2:4] for _ in range(limit)]
    assert flags == [(False, False)] * (limit - 1) + [(False, True)]


def test_the_env_itself_has_no_hidden_cap():
    env = gymnasium.make(gym_env.ENV_ID, max_episode_steps=-1)
    assert not isinstance(env, gymnasium.wrappers.TimeLimit)
    env.reset(seed=0)
    for _ in range(3 * gym_env.DEFAULT_MAX_EPISODE_STEPS):
        _, _, terminated, truncated, _ = env.step(task_model.CLEAN)
        assert not terminated and not truncated


def test_truncation_is_kept_apart_from_termination():
    env = gymnasium.make(gym_env.ENV_ID, max_episode_steps=len(OPTIMAL_PLAN) + 1)
    env.reset(seed=0)
    for i, action in enumerate(OPTIMAL_PLAN):
        _, reward, terminated, truncated, _ = env.step(action)
        assert not truncated and terminated == (i == len(OPTIMAL_PLAN) - 1)
    assert reward == 1.0
    # One step short of the plan: truncated, not terminated, so a learner bootstraps.
    env = gymnasium.make(gym_env.ENV_ID, max_episode_steps=len(OPTIMAL_PLAN) - 1)
    env.reset(seed=0)
    for action in OPTIMAL_PLAN[:-1]:
        _, _, terminated, truncated, _ = env.step(action)
    assert truncated and not terminated
    # FINAL on the limit's last step: Gymnasium's TimeLimit sets both flags.
    env = gymnasium.make(gym_env.ENV_ID, max_episode_steps=len(OPTIMAL_PLAN))
    env.reset(seed=0)
    for action in OPTIMAL_PLAN:
        _, _, terminated, truncated, _ = env.step(action)
    assert terminated and truncated


def test_action_masks_equal_the_info_mask_through_the_make_wrappers():
    env = gymnasium.make(gym_env.ENV_ID, max_episode_steps=400)
    action_masks = env.get_wrapper_attr("action_masks")
    observation, info = env.reset(seed=0)
    rng = np.random.default_rng(0)
    finals = 0
    for _ in range(2000):
        mask = action_masks()
        assert mask.dtype == bool and info["action_mask"].dtype == np.int8
        np.testing.assert_array_equal(mask, info["action_mask"].astype(bool))
        if observation == task_model.FINAL:
            assert mask.all()
        else:
            np.testing.assert_array_equal(mask, task_model.AFFORDED[observation])
        action = int(rng.choice(np.flatnonzero(mask)) if rng.random() < 0.8 else rng.integers(8))
        previous = observation
        observation, reward, terminated, truncated, info = env.step(action)
        assert info["afforded"] == bool(task_model.AFFORDED[previous, action])
        expected = task_model.TRANSITIONS[previous, action] if info["afforded"] else previous
        assert observation == expected
        assert reward == (1.0 if terminated else 0.0)
        if terminated or truncated:
            finals += terminated
            observation, info = env.reset()
    assert finals >= 3


def test_the_optimal_plan_terminates_with_reward_1_and_the_final_mask_allows_every_action():
    env = gym_env.CleanTableEnv()
    env.reset(seed=1)
    rewards = []
    for i, action in enumerate(OPTIMAL_PLAN):
        observation, reward, terminated, truncated, info = env.step(action)
        rewards.append(reward)
        assert info["afforded"] and not truncated
        assert terminated == (i == len(OPTIMAL_PLAN) - 1)
    assert observation == task_model.FINAL and rewards == [0.0] * 12 + [1.0]
    assert not task_model.AFFORDED[task_model.FINAL].any()
    assert info["action_mask"].all() and env.action_masks().all()
    with pytest.raises(gym_env.CleanTableError, match="call reset"):
        env.step(0)


def masked_softmax(logits: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """A policy's action probabilities with the masked logits set to -inf (as many users write)."""
    masked = np.where(mask.astype(bool), logits, -np.inf)
    with np.errstate(invalid="ignore"):
        exp = np.exp(masked - masked.max(axis=-1, keepdims=True))
        return exp / exp.sum(axis=-1, keepdims=True)


def test_masked_softmax_of_an_all_zero_mask_is_nan():
    """Why the mask at FINAL is not all zeros."""
    assert np.isnan(masked_softmax(np.zeros((1, 8)), np.zeros((1, 8)))).all()


def test_vector_rollout_with_next_step_autoreset_never_gives_nan_probabilities():
    num_envs = 3
    envs = SyncVectorEnv(
        [lambda: gymnasium.make(gym_env.ENV_ID)] * num_envs, autoreset_mode=AutoresetMode.NEXT_STEP
    )
    observations, infos = envs.reset(seed=0)
    rng = np.random.default_rng(0)
    finals = autoresets = 0
    for _ in range(1500):
        masks = infos["action_mask"]
        np.testing.assert_array_equal(np.stack(envs.call("action_masks")), masks.astype(bool))
        probabilities = masked_softmax(rng.normal(size=(num_envs, 8)), masks)
        assert np.isfinite(probabilities).all()
        actions = np.array([rng.choice(8, p=p) for p in probabilities])
        at_final = observations == task_model.FINAL
        observations, rewards, terminated, truncated, infos = envs.step(actions)
        # The step after FINAL is the reset: its action is ignored.
        assert (observations[at_final] == task_model.START).all()
        assert (rewards[at_final] == 0).all()
        finals += int(terminated.sum())
        autoresets += int(at_final.sum())
    assert finals >= 5 and autoresets >= 5
    envs.close()


def test_make_vec_passes_max_episode_steps_to_every_sub_env():
    envs = gymnasium.make_vec(
        gym_env.ENV_ID, num_envs=2, vectorization_mode="sync", max_episode_steps=5
    )
    assert envs.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    envs.reset(seed=0)
    truncated = [envs.step(np.full(2, task_model.CLEAN))[3].tolist() for _ in range(5)]
    assert truncated == [[False, False]] * 4 + [[True, True]]
    envs.close()


def test_bad_arguments_are_refused_with_their_value():
    with pytest.raises(gym_env.CleanTableError, match="render_mode='human'"):
        gym_env.CleanTableEnv(render_mode="human")
    env = gym_env.CleanTableEnv()
    with pytest.raises(ApprenticeError, match="call reset"):
        env.step(0)
    env.reset()
    with pytest.raises(gym_env.CleanTableError, match="action 9"):
        env.step(9)


def test_the_env_gives_the_task_models_reward(monkeypatch):
    """The env's symbolic robot is ``symbolic_robot.execute_commands``, so it gives the one
    reward, ``task_model.reward``: a changed reward changes the env's."""

    def step_cost(next_state, succeeded=True):
        return np.where(np.asarray(next_state) == task_model.FINAL, 1.0, -0.25) + 0 * succeeded

    monkeypatch.setattr(task_model, "reward", step_cost)
    env = gym_env.CleanTableEnv()
    env.reset(seed=0)
    assert env.step(task_model.CLEAN)[1] == -0.25  # not afforded: the reward still decides
    rewards = [env.step(action)[1] for action in OPTIMAL_PLAN]
    assert rewards == [-0.25] * 12 + [1.0]
