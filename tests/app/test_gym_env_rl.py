"""``apprentice/CleanTable-v0`` with Stable-Baselines3 and sb3-contrib's MaskablePPO, as a user
would use them (the ``rl`` extra; skipped where sb3-contrib is not installed)."""

import re
import warnings
from pathlib import Path

import gymnasium
import numpy as np
import pytest

pytest.importorskip("sb3_contrib")

from sb3_contrib.common.maskable.utils import get_action_masks, is_masking_supported  # noqa: E402
from stable_baselines3.common.env_checker import check_env  # noqa: E402
from stable_baselines3.common.env_util import make_vec_env  # noqa: E402

from apprentice import gym_env  # noqa: E402
from apprentice.systems.task import task_model  # noqa: E402

README = Path(__file__).resolve().parents[2] / "README.md"


def readme_example() -> str:
    """The Python block of the README's Gymnasium section (before its subsections)."""
    text = README.read_text()
    section = text[text.index("## Gymnasium\n") :]
    section = section[: re.search(r"\n##+ ", section[1:]).start() + 1]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    assert len(blocks) == 1, "the README's Gymnasium section should hold one Python block"
    return blocks[0]


def test_stable_baselines3_check_env_passes_without_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(gymnasium.make(gym_env.ENV_ID))


def test_maskable_ppo_finds_the_masks_through_plain_make_and_sb3_vec_envs():
    env = gymnasium.make(gym_env.ENV_ID)
    assert is_masking_supported(env)
    _, info = env.reset(seed=0)
    np.testing.assert_array_equal(get_action_masks(env), info["action_mask"].astype(bool))
    vec_env = make_vec_env(gym_env.ENV_ID, n_envs=2, seed=0, env_kwargs={"render_mode": None})
    assert is_masking_supported(vec_env)
    vec_env.reset()
    np.testing.assert_array_equal(
        get_action_masks(vec_env), np.stack([task_model.AFFORDED[task_model.START]] * 2)
    )


def test_make_vec_env_default_render_mode_is_refused_with_the_way_out():
    with (
        pytest.raises(gym_env.CleanTableError, match="env_kwargs=.'render_mode': None"),
        pytest.warns(UserWarning, match="render_mode='rgb_array'"),
    ):
        make_vec_env(gym_env.ENV_ID, n_envs=1)


def test_the_readme_maskable_ppo_example_learns_a_few_steps_and_reaches_final():
    namespace: dict = {}
    exec(compile(readme_example(), str(README), "exec"), namespace)
    model, env = namespace["model"], namespace["env"]
    assert model.num_timesteps >= 512
    assert namespace["terminated"] and not namespace["truncated"]
    assert namespace["obs"] == task_model.FINAL and namespace["reward"] == 1.0
    # A second evaluation: with the masks, the policy only ever picks afforded actions.
    obs, info = env.reset(seed=1)
    for _ in range(env.spec.max_episode_steps):
        action, _ = model.predict(obs, action_masks=info["action_mask"])
        obs, reward, terminated, truncated, info = env.step(action)
        assert info["afforded"]
        if terminated or truncated:
            break
    assert terminated and reward == 1.0


def test_stable_baselines3_check_env_passes_with_the_teacher_and_the_advice_observed():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(gymnasium.make(gym_env.TEACHER_ENV_ID))
        check_env(gymnasium.make(gym_env.ENV_ID, teacher="advise", observe_advice=True))


def test_maskable_ppo_follows_heard_advice_through_follow_advice_in_make_vec_env():
    from sb3_contrib import MaskablePPO

    from apprentice import FollowAdvice

    vec_env = make_vec_env(
        gym_env.ENV_ID,
        n_envs=2,
        seed=0,
        wrapper_class=FollowAdvice,
        env_kwargs={"render_mode": None, "teacher": {"L": 0.5, "C": 1.0}},
    )
    model = MaskablePPO("MlpPolicy", vec_env, n_steps=64, batch_size=64, seed=0)
    model.learn(total_timesteps=128)
    obs = vec_env.reset()
    infos = vec_env.reset_infos
    followed = 0
    for _ in range(200):
        masks = get_action_masks(vec_env)
        own = np.array(vec_env.env_method("get_wrapper_attr", "unwrapped"), dtype=object)
        actions, _ = model.predict(obs, action_masks=masks)
        for i in range(2):
            heard = infos[i]["heard"]
            if heard >= 0 and own[i].action_masks()[heard]:
                assert masks[i].sum() == 1 and actions[i] == heard  # the advice is carried out
                followed += 1
            else:
                np.testing.assert_array_equal(masks[i], own[i].action_masks())
        obs, _, dones, infos = vec_env.step(actions)
        # After an episode's end SB3 returns the reset observation, and its info apart.
        infos = [vec_env.reset_infos[i] if dones[i] else infos[i] for i in range(2)]
    assert followed > 20
