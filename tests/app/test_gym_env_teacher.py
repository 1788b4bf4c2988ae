"""The teacher in ``apprentice/CleanTable-v0``: the options, the advice in ``info`` (the project's
cores with their keyed randomness), refused options, vector envs and ``FollowAdvice``."""

import re
import warnings
from fractions import Fraction
from pathlib import Path

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from apprentice import gym_env
from apprentice.diagrams.config import ExperimentConfig, HearingConfig, SetupConfig
from apprentice.diagrams.speech_hearing import PlainSpeechHearing
from apprentice.gym_teacher import FollowAdvice
from apprentice.systems.learning.advise import AdviseParameters, advise
from apprentice.systems.speech.noisy_channel import hear_through_channel
from apprentice.systems.task import counter_rng, task_model
from apprentice.systems.task.messages import Observation

README = Path(__file__).resolve().parents[2] / "README.md"


def walk(env, steps: int, seed: int, rng_seed: int = 0):
    """(observation, info) pairs of a random afforded walk of ``steps`` actions, resetting
    (without a seed) after FINAL."""
    rng = np.random.default_rng(rng_seed)
    observation, info = env.reset(seed=seed)
    seen = [(observation, info)]
    for _ in range(steps):
        action = int(rng.choice(np.flatnonzero(info["action_mask"])))
        observation, _, terminated, truncated, info = env.step(action)
        seen.append((observation, info))
        if terminated or truncated:
            observation, info = env.reset()
            seen.append((observation, info))
    return seen


def observation_of(state: int, step: int) -> Observation:
    return Observation(
        state=np.array([state]),
        reward=np.zeros(1),
        terminated=np.array([state == task_model.FINAL]),
        succeeded=np.ones(1, bool),
        step=np.array([step]),
    )


def test_the_defaults_are_the_registered_spec_kwargs_and_the_irl_id_holds_the_paper_set_up():
    assert gymnasium.spec(gym_env.ENV_ID).kwargs == gym_env.DEFAULT_OPTIONS
    assert gym_env.DEFAULT_OPTIONS["teacher"] is None
    spec = gymnasium.spec(gym_env.TEACHER_ENV_ID)
    assert spec.kwargs["hearing"] == {"microphone": "pro1", "placement": "1m"}
    env = gymnasium.make(gym_env.TEACHER_ENV_ID)
    assert env.unwrapped.options.teacher == AdviseParameters(0.2, 0.9, "silent")
    assert env.unwrapped.options.config.hearing.mode == "speech"
    assert env.spec.max_episode_steps == gym_env.DEFAULT_MAX_EPISODE_STEPS


@pytest.mark.parametrize("reading", ["silent", "wrong_advice"])
def test_the_advice_in_info_is_the_advise_core_heard_through_the_channel_with_keyed_draws(
    reading,
):
    teacher = {"L": 0.6, "C": 0.7, "inconsistency": reading}
    env = gymnasium.make(gym_env.ENV_ID, teacher=teacher, hearing=0.75, max_episode_steps=-1)
    keys = counter_rng.run_keys(11, gym_env.KEY_LABEL, [0])
    params = AdviseParameters(0.6, 0.7, reading)
    said = heard = wrong = 0
    for state, info in walk(env, 600, seed=11):
        advice = advise(params, keys, observation_of(state, info["step"]))
        hearing = hear_through_channel(0.75, keys, advice)
        assert info["advice"] == advice.action[0]
        assert info["advice_correct"] == advice.correct[0]
        assert info["heard"] == hearing.action[0]
        assert info["heard_correct"] == hearing.correct[0]
        said += info["advice"] >= 0
        heard += info["heard"] == info["advice"] >= 0
        wrong += info["advice"] >= 0 and not info["advice_correct"]
    assert said > 200 and 0 < heard < said
    assert (wrong > 0) == (reading == "wrong_advice")


def test_the_speech_hearing_is_the_plain_speech_path_of_its_microphone():
    hearing = {"microphone": "snowflake", "placement": "1m"}
    env = gymnasium.make(gym_env.ENV_ID, teacher={"L": 1.0, "C": 1.0}, hearing=hearing)
    keys = counter_rng.run_keys(4, gym_env.KEY_LABEL, [0])
    config = ExperimentConfig(runs=1, runs_per_task=1, hearing=HearingConfig())
    setup = SetupConfig(name="gym", teacher=True, microphone="snowflake", placement="1m")
    hear = PlainSpeechHearing(config, setup, keys)
    params = AdviseParameters(1.0, 1.0)
    misheard = 0
    for state, info in walk(env, 300, seed=4):
        expected = hear(advise(params, keys, observation_of(state, info["step"])))
        assert info["heard"] == expected.action[0]
        assert info["heard_confidence"] == expected.confidence[0]
        misheard += info["heard"] != info["advice"]
    assert misheard > 0


def test_a_seed_replays_the_same_advice_and_an_unseeded_reset_goes_on_counting_steps():
    def advice_of(seed):
        env = gymnasium.make(gym_env.ENV_ID, teacher={"L": 0.5}, max_episode_steps=-1)
        return [(info["step"], info["heard"]) for _, info in walk(env, 400, seed=seed)]

    first = advice_of(3)
    assert first == advice_of(3) and first != advice_of(4)
    steps = [step for step, _ in first]
    assert steps == list(range(len(steps)))  # the reset after FINAL is a step too
    assert len(steps) > 401  # at least one episode ended within the walk


def test_perfect_hearing_of_a_teacher_who_always_speaks_names_an_optimal_action():
    env = gymnasium.make(gym_env.ENV_ID, teacher={"L": 1.0, "C": 1.0}, max_episode_steps=-1)
    for state, info in walk(env, 300, seed=0):
        if state == task_model.FINAL:
            assert info["heard"] == info["advice"] == -1
        else:
            assert info["heard"] == info["advice"] and info["heard_correct"]
            assert task_model.OPTIMAL_ACTIONS[state, info["heard"]]


def test_an_advise_parameters_is_a_teacher_and_a_disabled_one_is_none():
    params = AdviseParameters(0.3, 0.8, "wrong_advice")
    assert gymnasium.make(gym_env.ENV_ID, teacher=params).unwrapped.options.teacher == params
    disabled = AdviseParameters(enabled=False)
    assert gymnasium.make(gym_env.ENV_ID, teacher=disabled).unwrapped.options.teacher is None


def test_without_a_teacher_nothing_is_said_or_heard():
    env = gymnasium.make(gym_env.ENV_ID)
    assert env.unwrapped.options.config is None  # no Drake config for the RL env
    for _, info in walk(env, 200, seed=0):
        assert info["heard"] == info["advice"] == -1 and not info["heard_correct"]


def test_observe_advice_puts_the_heard_instruction_in_a_dict_observation():
    env = gymnasium.make(
        gym_env.ENV_ID, teacher={"L": 1.0, "C": 1.0}, observe_advice=True, max_episode_steps=-1
    )
    assert env.observation_space == gymnasium.spaces.Dict(
        {"state": gymnasium.spaces.Discrete(46), "heard": gymnasium.spaces.Discrete(9)}
    )
    for observation, info in walk(env, 100, seed=2):
        assert env.observation_space.contains(observation)
        assert observation["heard"] == info["heard"] + 1


@pytest.mark.parametrize(
    "options",
    [
        {"teacher": "advise"},
        {"teacher": {"C": 0.5, "inconsistency": "wrong_advice"}, "hearing": 0.5},
        {"teacher": "advise", "observe_advice": True},
        {"teacher": "advise", "hearing": {"microphone": "pro1", "placement": "1m"}},
    ],
)
def test_gymnasium_check_env_passes_with_a_teacher(options):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(gymnasium.make(gym_env.ENV_ID, **options).unwrapped)


@pytest.mark.parametrize(
    "options, message",
    [
        ({"L": 0.2}, r"option L=0.2 is unknown \(a teacher's: teacher=\{'L': 0.2\}\)"),
        ({"teacher": {"L": 1.5}}, "teacher option L=1.5 is invalid"),
        ({"teacher": {"X": 1}}, "teacher option 'X' is unknown"),
        ({"teacher": {"L": 0.1, "feedback_probability": 0.2}}, "'L' and 'feedback_probability'"),
        ({"teacher": {"inconsistency": "rude"}}, "inconsistency='rude' is unknown"),
        ({"teacher": "human"}, "teacher='human' is not a teacher"),
        ({"hearing": "telepathy"}, "hearing='telepathy' is not a hearing"),
        ({"hearing": {"mode": "telepathy", "sentence_accuracy": 1}}, "mode='telepathy'"),
        ({"hearing": {"sentence_accuracy": 1.2}}, "sentence_accuracy=1.2 is invalid"),
        ({"hearing": {"microphone": "pro1"}}, "microphone and placement go together"),
        ({"hearing": {"microphone": "pro2", "placement": "1m"}}, "microphone='pro2'"),
        ({"hearing": {"volume": 3}}, "hearing option 'volume' is unknown"),
        ({"hearing": {"mode": "speech"}}, "'speech' needs a microphone"),
        (
            {
                "teacher": "advise",
                "hearing": {"microphone": "ub1", "placement": "1m", "noise_draws": 0},
            },
            "hearing.noise_draws = 0 is invalid",
        ),
        ({"robot": "ur5"}, "robot='ur5' is unknown"),
        ({"observe_advice": "yes"}, "observe_advice='yes'"),
    ],
)
def test_bad_options_are_refused_by_name(options, message):
    with pytest.raises(gym_env.CleanTableError, match=message):
        gymnasium.make(gym_env.ENV_ID, **options)


def test_reset_options_are_refused_by_name():
    env = gymnasium.make(gym_env.ENV_ID, teacher="advise")
    with pytest.raises(gym_env.CleanTableError, match="reset option 'L' is unknown"):
        env.reset(options={"L": 0.5})
    env.reset(options={})  # nothing asked, nothing refused


def test_vector_envs_carry_the_teacher_options_and_key_each_sub_env_by_its_seed():
    envs = gymnasium.make_vec(
        gym_env.ENV_ID, num_envs=3, vectorization_mode="sync", teacher={"L": 1.0, "C": 1.0}
    )
    _, infos = envs.reset(seed=5)
    heard = []
    for _ in range(40):
        actions = np.array([np.flatnonzero(mask)[0] for mask in infos["action_mask"]])
        _, _, _, _, infos = envs.step(actions)
        heard.append(infos["heard"])
    heard = np.array(heard)
    assert heard.shape == (40, 3) and (heard >= -1).all()
    assert (heard >= 0).mean() > 0.9  # L = 1: advice at every state but FINAL
    envs.close()


def test_follow_advice_narrows_the_mask_to_an_afforded_heard_instruction():
    env = FollowAdvice(gymnasium.make(gym_env.ENV_ID, teacher={"L": 0.5}, hearing=0.5))
    action_masks = env.get_wrapper_attr("action_masks")
    observation, info = env.reset(seed=0)
    narrowed = kept = 0
    rng = np.random.default_rng(0)
    for _ in range(500):
        mask = action_masks()
        np.testing.assert_array_equal(mask, info["action_mask"].astype(bool))
        own = env.unwrapped.action_masks()
        if info["heard"] >= 0 and own[info["heard"]]:
            assert mask.sum() == 1 and mask[info["heard"]]
            narrowed += 1
        else:
            np.testing.assert_array_equal(mask, own)
            kept += info["heard"] >= 0  # heard, but not afforded: the env's mask
        observation, _, terminated, truncated, info = env.step(
            int(rng.choice(np.flatnonzero(mask)))
        )
        if terminated or truncated:
            observation, info = env.reset()
    assert narrowed > 50 and kept > 0


def test_a_uniform_random_walk_takes_221_actions_on_average_exactly():
    """The figure of the env's docstring: the expected absorption time from START, solved in
    exact fractions over the afforded transitions."""
    states = [s for s in range(task_model.NUM_STATES) if s != task_model.FINAL]
    index = {s: i for i, s in enumerate(states)}
    n = len(states)
    rows = [[Fraction(int(i == j)) for j in range(n)] + [Fraction(1)] for i in range(n)]
    for s in states:
        actions = np.flatnonzero(task_model.AFFORDED[s])
        for a in actions:
            nxt = int(task_model.TRANSITIONS[s, a])
            if nxt != task_model.FINAL:
                rows[index[s]][index[nxt]] -= Fraction(1, len(actions))
    for c in range(n):
        pivot = next(r for r in range(c, n) if rows[r][c] != 0)
        rows[c], rows[pivot] = rows[pivot], rows[c]
        rows[c] = [x / rows[c][c] for x in rows[c]]
        for r in range(n):
            if r != c and rows[r][c] != 0:
                factor = rows[r][c]
                rows[r] = [x - factor * y for x, y in zip(rows[r], rows[c])]
    assert rows[index[task_model.START]][n] == 221
    assert "221" in gym_env.__doc__ and "223" not in gym_env.__doc__


def test_the_readme_teacher_example_learns_with_heard_advice():
    text = README.read_text()
    section = text[text.index("\n### The teacher in the env\n") + 1 :]
    section = section[: re.search(r"\n##+ ", section[1:]).start() + 1]
    (block,) = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    namespace: dict = {"__name__": "readme_example"}
    exec(compile(block, str(README), "exec"), namespace)
    lengths, heard = namespace["lengths"], namespace["heard"]
    assert len(lengths) == 30 and min(lengths) >= 13
    assert np.mean(lengths[-5:]) < np.mean(lengths[:5])
    assert heard > 0
    assert namespace["env"].unwrapped.options.config.hearing.mode == "speech"


def test_a_uniform_random_walk_outlasts_the_registered_limit_with_probability_0_18_percent():
    states = [s for s in range(task_model.NUM_STATES) if s != task_model.FINAL]
    index = {s: i for i, s in enumerate(states)}
    moves = np.zeros((len(states), len(states)))
    for s in states:
        actions = np.flatnonzero(task_model.AFFORDED[s])
        for a in actions:
            nxt = int(task_model.TRANSITIONS[s, a])
            if nxt != task_model.FINAL:
                moves[index[s], index[nxt]] += 1 / len(actions)
    alive = np.zeros(len(states))
    alive[index[task_model.START]] = 1.0
    for _ in range(gym_env.DEFAULT_MAX_EPISODE_STEPS):
        alive = alive @ moves
    assert f"{100 * alive.sum():.2f} %" == "0.18 %"
    assert "0.18 %" in gym_env.__doc__


def test_a_channel_named_by_its_microphone_hears_with_table_ii_accuracy():
    from apprentice.diagrams.cleaning_diagram import channel_accuracy
    from apprentice.models.paper_numbers import sentence_accuracy

    hearing = {"mode": "channel", "microphone": "headset", "placement": "1m"}
    options = gymnasium.make(gym_env.ENV_ID, teacher="advise", hearing=hearing).unwrapped.options
    assert options.config.hearing.mode == "channel"
    accuracy = channel_accuracy(options.config, options.setup)
    assert accuracy == sentence_accuracy("headset", "1m") < 1.0
