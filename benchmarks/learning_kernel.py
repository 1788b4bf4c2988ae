"""A bare vectorised kernel of the learning step: the speed reference for the Diagram.

One function, plain numpy, no Drake, no message objects: the symbolic robot's transition, the
advise teacher, the hearing (the recognition channel, or the cached speech path's replay
table) and the learning rule over afforded actions (``learner.algorithm``: SARSA, Q-learning or
expected SARSA, each written out), for many runs in lockstep. It is written from the algorithm
(the paper's Algorithm 1, docs/ARCHITECTURE.md), not by calling the project's cores, so that
``learning_speed.py`` can measure what the Diagram costs above what this machine needs for the
same arithmetic. Two liberties a kernel may take, and the Diagram does not:

- all active runs are at the same decision step, so the counter-based generator's inner mix
  is computed once per step and stream rather than once per run;
- finished runs are dropped from the arrays (compacted), so no work is spent on them.

It uses the same per-row pattern tables as ``counter_rng.choose_among``, so that the two
sides of the comparison are equally clever about the arithmetic.

The random numbers are the project's (``counter_rng``'s SplitMix64 finaliser on the same keys,
steps and stream ids), so for the same config the kernel reproduces the Diagram's episodes
exactly; ``learning_speed.py`` checks that every per-run array is equal before it prints a rate.
"""

from __future__ import annotations

import dataclasses
import typing

import numpy as np

from apprentice.diagrams.cleaning_diagram import (
    advise_parameters,
    channel_accuracy,
    sarsa_parameters,
    setup_run_keys,
)
from apprentice.diagrams.config import ExperimentConfig
from apprentice.systems.affordance.models import load_affordance_answers
from apprentice.systems.task.task_model import FINAL, OPTIMAL_ACTIONS, START, TRANSITIONS

_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_RESET = -2
# Stream ids (counter_rng's): learner 0-2, teacher 3-6, channel 7-8, speech 16-18.
_CHANNEL_STREAMS = (0, 1, 2, 3, 4, 5, 6, 7, 8)
_SPEECH_STREAMS = (0, 1, 2, 3, 4, 5, 6, 16, 17, 18)


def _mix(z: np.ndarray) -> np.ndarray:
    z ^= z >> np.uint64(30)
    z *= _M1
    z ^= z >> np.uint64(27)
    z *= _M2
    z ^= z >> np.uint64(31)
    return z


# A row of 8 bools is a uint64 of 0/1 bytes: one product gathers them into a byte pattern,
# and two tables of the 256 patterns give the count of True entries and the k-th one.
_GATHER = np.uint64(0x0102040810204080)
_BITS = (np.arange(256)[:, None] >> np.arange(8)) & 1
_COUNT = _BITS.sum(axis=1)
_KTH = np.array(
    [np.pad(np.flatnonzero(row), (0, 8 - row.sum()), constant_values=-1) for row in _BITS]
)


def _choose(mask: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Per row of a (n, 8) bool mask, a uniformly chosen True column; -1 for an empty row."""
    pattern = (np.ascontiguousarray(mask).view(np.uint64)[:, 0] * _GATHER) >> np.uint64(56)
    counts = _COUNT[pattern]
    return _KTH[pattern, np.minimum((u * counts).astype(np.int64), np.maximum(counts - 1, 0))]


KERNEL_RULES = ("sarsa", "q_learning", "expected_sarsa")
"""The learning rules (``learner.algorithm``) the kernel implements, each written out."""


def kernel_reward(state: np.ndarray) -> np.ndarray:
    """The kernel's own copy of the reward (the paper's eq. 4): 1 in FINAL, else 0 (a test
    holds it equal to ``task_model.reward``, the one the robots give)."""
    return (state == FINAL).astype(np.float64)


@dataclasses.dataclass
class KernelResult:
    """The per-run arrays the Diagram's learner keeps (same names as ``SarsaState``)."""

    episode_actions: np.ndarray
    episode_rewards: np.ndarray
    q: np.ndarray
    advice_heard: np.ndarray
    advice_followed: np.ndarray
    advice_correct: np.ndarray
    hearing_failures: np.ndarray
    decisions: np.ndarray


def RunKernel(
    config: ExperimentConfig, setup_name: str, run_indices: typing.Sequence[int]
) -> KernelResult:
    """Learn the given runs of a set-up (symbolic robot; channel or cached speech hearing)."""
    setup = config.setup(setup_name)
    keys = setup_run_keys(config, setup, run_indices)
    learner, teacher = sarsa_parameters(config), advise_parameters(config, setup)
    afforded_table = (
        load_affordance_answers(config.affordance.model, config.affordance.weights).predict_table()
        >= 0
    )
    speech = config.hearing.mode == "speech" and setup.teacher
    if speech:
        from apprentice.diagrams.speech_hearing import load_replay_table, speech_settings
        from apprentice.systems.speech.spoken_advice import sentence_table

        settings = speech_settings(config.hearing)
        replay = load_replay_table(settings, setup.microphone, setup.placement)
        sentences, sentence_counts = sentence_table(settings.instructions)
        voices, draws = len(settings.voices), settings.noise_draws
        heard_table = replay.action.astype(np.int64)
        failure_table = replay.failure.astype(np.int64)
        streams = np.asarray(_SPEECH_STREAMS, dtype=np.uint64)[:, None]
    else:
        accuracy = channel_accuracy(config, setup)
        streams = np.asarray(_CHANNEL_STREAMS, dtype=np.uint64)[:, None]
    wrong_advice = teacher.inconsistency == "wrong_advice"
    algorithm = config.learner.algorithm
    if algorithm not in KERNEL_RULES:
        raise ValueError(f"the kernel knows the rules {KERNEL_RULES}, not {algorithm!r}")
    runs, episodes = len(keys), learner.episodes

    out = KernelResult(
        episode_actions=np.zeros((runs, episodes), np.int64),
        episode_rewards=np.zeros((runs, episodes)),
        q=np.zeros((runs, *TRANSITIONS.shape)),
        **{
            name: np.zeros(runs, np.int64)
            for name in (
                "advice_heard",
                "advice_followed",
                "advice_correct",
                "hearing_failures",
                "decisions",
            )
        },
    )
    # The active runs' arrays (compacted when runs finish); ``run`` maps them back.
    run = np.arange(runs)
    key = np.asarray(keys, np.uint64)
    q = out.q.copy()
    table_state = np.full(runs, START)  # the robot's state
    state = np.zeros(runs, np.int64)  # s_t and a_t of the learner
    action = np.zeros(runs, np.int64)
    in_episode = np.zeros(runs, bool)
    actions_in_episode = np.zeros(runs, np.int64)
    episode = np.zeros(runs, np.int64)
    counts = np.zeros((5, runs), np.int64)  # heard, followed, correct, failures, decisions
    command = np.full(runs, -1, np.int64)

    step = 0
    while run.size:
        # The robot executes the newest command (none before the first decision).
        if step:
            reset = command == _RESET
            nxt = TRANSITIONS[table_state, np.maximum(command, 0)]
            table_state = np.where(reset, START, np.where(nxt >= 0, nxt, table_state))
        terminated = table_state == FINAL
        # All draws of this step: the inner mix is the same for every run at this step.
        inner = _mix((np.uint64(step) * np.uint64(256) + streams) * _GOLDEN + _GOLDEN)
        z = _mix(key[None, :] ^ inner)
        u = (z >> np.uint64(11)).astype(np.float64) * (1.0 / float(1 << 53))
        rows = np.arange(run.size)

        # SARSA's epsilon-greedy choice among the afforded actions.
        afforded = afforded_table[table_state]
        q_now = q[rows, table_state]
        masked = np.where(afforded, q_now, -np.inf)
        best = afforded & (masked == masked.max(axis=1, keepdims=True))
        choice = np.where(u[0] < learner.epsilon, _choose(afforded, u[1]), _choose(best, u[2]))

        truncated = in_episode & ~terminated & (actions_in_episode >= learner.max_actions)
        continuing = in_episode & ~terminated & ~truncated
        terminal = in_episode & terminated

        # The teacher, then what is heard of it.
        if teacher.enabled:
            speaks = (u[3] < teacher.feedback_probability) & ~terminated
            consistent = u[4] < teacher.consistency
            optimal = OPTIMAL_ACTIONS[table_state]
            advice = _choose(optimal, u[5])
            if wrong_advice:
                advice = np.where(consistent, advice, _choose(~optimal, u[6]))
                right = consistent
            else:
                speaks &= consistent
                right = True
            if speech:
                advised = np.maximum(advice, 0)
                n = sentence_counts[advised]
                sentence = sentences[advised, np.minimum((u[7] * n).astype(np.int64), n - 1)]
                voice = np.minimum((u[8] * voices).astype(np.int64), voices - 1)
                draw = np.minimum((u[9] * draws).astype(np.int64), draws - 1)
                heard = np.where(speaks, heard_table[sentence, voice, draw], -1)
                failed = speaks & (failure_table[sentence, voice, draw] != 0)
                correct = speaks & right & (heard == advice)
            else:
                offset = 1 + np.minimum((u[8] * 7).astype(np.int64), 6)
                recognised = u[7] < accuracy
                heard = np.where(speaks, np.where(recognised, advice, (advice + offset) % 8), -1)
                failed = np.zeros(run.size, bool)
                correct = speaks & recognised & right
            was_heard = continuing & (heard >= 0)
            followed = was_heard & afforded[rows, np.maximum(heard, 0)]
            choice = np.where(followed, heard, choice)
            counts[0] += was_heard
            counts[1] += followed
            counts[2] += followed & correct
            counts[3] += continuing & failed

        # Q(s, a) += alpha (r + gamma V(s') - Q(s, a)); V(s') as the learning rule says.
        reward = kernel_reward(table_state)
        q_old = q[rows, state, action]
        if algorithm == "sarsa":  # V(s') = Q(s', a'), the action taken next
            value = q[rows, table_state, np.maximum(choice, 0)]
        elif algorithm == "q_learning":  # V(s') = max over afforded a of Q(s', a)
            value = np.where(afforded, q_now, -np.inf).max(axis=1)
            value = np.where(afforded.any(axis=1), value, 0.0)
        else:  # expected SARSA: the epsilon-greedy policy's mean of Q(s', .)
            n_afforded = np.maximum(afforded.sum(axis=1), 1)[:, None]
            n_best = np.maximum(best.sum(axis=1), 1)[:, None]
            policy = learner.epsilon * afforded / n_afforded + (1 - learner.epsilon) * best / n_best
            value = (policy * np.where(afforded, q_now, 0.0)).sum(axis=1)
        bootstrap = np.where(continuing, value, 0.0)
        update = continuing | terminal
        target = reward + learner.gamma * bootstrap
        q[rows[update], state[update], action[update]] = q_old[update] + learner.alpha * (
            target[update] - q_old[update]
        )

        ending = np.flatnonzero(terminal | truncated)
        if ending.size:
            out.episode_actions[run[ending], episode[ending]] = actions_in_episode[ending]
            out.episode_rewards[run[ending], episode[ending]] = np.where(
                terminal[ending], reward[ending], 0.0
            )
            episode[ending] += 1
            actions_in_episode[ending] = 0
        acting = ~(terminal | truncated)
        state = np.where(acting, table_state, state)
        action = np.where(acting, choice, action)
        in_episode = acting
        actions_in_episode += acting
        counts[4] += continuing
        command = np.where(acting, choice, _RESET)
        step += 1

        finished = episode >= episodes
        if finished.any():
            gone, kept = run[finished], ~finished
            out.q[gone] = q[finished]
            for row, name in enumerate(
                (
                    "advice_heard",
                    "advice_followed",
                    "advice_correct",
                    "hearing_failures",
                    "decisions",
                )
            ):
                getattr(out, name)[gone] = counts[row, finished]
            run, key, q, table_state, state, action = (
                run[kept],
                key[kept],
                q[kept],
                table_state[kept],
                state[kept],
                action[kept],
            )
            in_episode, actions_in_episode, episode = (
                in_episode[kept],
                actions_in_episode[kept],
                episode[kept],
            )
            counts, command = counts[:, kept], command[kept]
    return out
