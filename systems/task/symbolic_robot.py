"""The symbolic robot: carries out actions by looking them up in the task model.

This is the fast robot of the paper's learning experiments (no physics): an afforded action
moves the task to its next state; anything else fails and leaves the state as it was; RESET
starts a new episode from START. The reward is ``task_model.reward`` of the state reached (of
an action carried out). Vectorised over runs.
"""

from __future__ import annotations

import numpy as np

from apprentice.systems.task import task_model
from apprentice.systems.task.messages import RESET, ActionCommand, Observation
from apprentice.systems.task.task_model import FINAL, NOT_AFFORDED, START, TRANSITIONS


def execute_commands(
    observation: Observation, executed: np.ndarray, command: ActionCommand
) -> tuple[Observation, np.ndarray]:
    """Execute every command newer than ``executed`` (per-run sequence numbers).

    Returns the new observation and the new executed sequence numbers; runs without a new
    command keep their observation unchanged.
    """
    new = command.sequence > executed
    if not np.count_nonzero(new):  # (a direct C call: ndarray.any() wraps it in Python)
        return observation, executed
    action = command.action
    reset = new & (action == RESET)
    act = new & (action >= 0)
    nxt = np.where(act, TRANSITIONS[observation.state, np.maximum(action, 0)], NOT_AFFORDED)
    moved = nxt != NOT_AFFORDED  # only where an action was carried out
    succeeded = np.where(act, moved, observation.succeeded) | reset
    state = np.where(reset, START, np.where(moved, nxt, observation.state))
    at_final = state == FINAL
    return Observation(
        state=state,
        reward=np.where(new, task_model.reward(state, moved), observation.reward),
        terminated=np.where(new, at_final, observation.terminated),
        succeeded=succeeded,
        step=observation.step + new,
    ), np.where(new, command.sequence, executed)
