"""The plain reference loop: the same cores as the Diagram, stepped by a Python while-loop.

It exists to check the Diagram's wiring and event ordering (a test holds both to the same
episode lengths for the same seed) and as the speed baseline of the benchmarks. Each pass of
the loop is one decision period: first the robot executes the newest commands, then the
learner decides on the fresh observations, exactly as the Diagram orders its events.
"""

from __future__ import annotations

import functools
import typing

import numpy as np

from apprentice.diagrams.cleaning_diagram import (
    advise_parameters,
    channel_accuracy,
    learning_rule,
    sarsa_parameters,
    setup_run_keys,
)
from apprentice.diagrams.config import ExperimentConfig
from apprentice.systems.affordance.models import load_affordance_answers
from apprentice.systems.learning.advise import advise
from apprentice.systems.learning.sarsa import SarsaState, sarsa_decide
from apprentice.systems.speech.noisy_channel import hear_through_channel
from apprentice.systems.task.messages import ActionCommand, AffordanceMask, Observation
from apprentice.systems.task.symbolic_robot import execute_commands
from apprentice.systems.task.task_model import START


def RunReferenceLoop(
    config: ExperimentConfig, setup_name: str, run_indices: typing.Sequence[int]
) -> SarsaState:
    """Learn the given runs of a set-up with the symbolic robot and the set-up's hearing (the
    recognition channel, or the speech path's cores)."""
    setup = config.setup(setup_name)
    keys = setup_run_keys(config, setup, run_indices)
    params, rule = sarsa_parameters(config), learning_rule(config)
    teacher = advise_parameters(config, setup)
    if config.hearing.mode == "speech" and setup.teacher:
        from apprentice.diagrams.speech_hearing import PlainSpeechHearing

        hear = PlainSpeechHearing(config, setup, keys)
    else:
        hear = functools.partial(hear_through_channel, channel_accuracy(config, setup), keys)
    predicted_next = load_affordance_answers(
        config.affordance.model, config.affordance.weights
    ).predict_table()
    runs = len(keys)
    learner = SarsaState.initial(keys, params.episodes)
    observation = Observation.initial(runs, START)
    executed = np.zeros(runs, dtype=np.int64)
    while not learner.done.all():
        command = ActionCommand(action=learner.command_action, sequence=learner.command_sequence)
        observation, executed = execute_commands(observation, executed, command)
        nxt = predicted_next[observation.state]
        affordances = AffordanceMask(afforded=nxt >= 0, predicted_next=nxt)
        heard = hear(advise(teacher, keys, observation))
        sarsa_decide(learner, params, observation, affordances, heard, rule)
    return learner
