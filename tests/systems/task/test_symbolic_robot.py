"""The symbolic robot executes each command once, fails cleanly, and resets."""

import numpy as np

from apprentice.systems.task import task_model as task
from apprentice.systems.task.messages import RESET, ActionCommand, Observation
from apprentice.systems.task.symbolic_robot import execute_commands


def test_execute_once_fail_cleanly_and_reset():
    obs = Observation.initial(3, task.START)
    executed = np.zeros(3, np.int64)
    command = ActionCommand(
        action=np.array([task.GET_SPONGE, task.CLEAN, task.GO_LEFT]), sequence=np.array([1, 1, 0])
    )
    obs, executed = execute_commands(obs, executed, command)
    assert obs.state[0] == task.TRANSITIONS[task.START, task.GET_SPONGE]
    assert obs.state[1] == task.START and not obs.succeeded[1]  # not afforded
    assert obs.state[2] == task.START and obs.step[2] == 0  # no new command
    assert list(obs.step) == [1, 1, 0]
    again, executed = execute_commands(obs, executed, command)
    assert again is obs  # nothing new to do
    reset = ActionCommand(action=np.array([RESET, RESET, RESET]), sequence=np.array([2, 2, 1]))
    obs, executed = execute_commands(obs, executed, reset)
    assert (obs.state == task.START).all() and list(obs.step) == [2, 2, 1]


def test_reaching_final_terminates_with_reward():
    obs = Observation.initial(1, task.START)
    executed = np.zeros(1, np.int64)
    for sequence, action in enumerate(task.optimal_plan(), start=1):
        obs, executed = execute_commands(
            obs, executed, ActionCommand(np.array([action]), np.array([sequence]))
        )
    assert obs.state[0] == task.FINAL and obs.terminated[0] and obs.reward[0] == 1.0
