"""The advise teacher (Algorithm 1 lines 19-24): an artificial agent that knows the task.

At each fresh observation the teacher speaks with probability L (feedback probability) and C
(consistency). What a consistent teacher says is an optimal action (a first step of a shortest
path to FINAL, ties broken at random). The two readings of inconsistency:

- ``silent`` (Algorithm 1 read literally): with probability 1 - C the teacher says nothing, so
  wrong instructions come only from recognition errors;
- ``wrong_advice`` (the authors' 2016 follow-up): with probability 1 - C it advises a wrong
  action, drawn uniformly from the actions that are not optimal in that state.

The teacher never advises in FINAL. Randomness is keyed by the observation step, so this is a
pure function of the observation.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from apprentice.systems.errors import ParameterError
from apprentice.systems.task import counter_rng
from apprentice.systems.task.messages import NO_ACTION, Advice, Observation
from apprentice.systems.task.task_model import FINAL, OPTIMAL_ACTIONS

STREAM_FEEDBACK = 3
STREAM_CONSISTENCY = 4
STREAM_OPTIMAL_TIE = 5
STREAM_WRONG_ACTION = 6

READINGS = ("silent", "wrong_advice")


@dataclasses.dataclass(frozen=True)
class AdviseParameters:
    """L, C, the reading of inconsistency, and whether the teacher takes part at all."""

    feedback_probability: float = 0.2
    consistency: float = 0.9
    inconsistency: str = "silent"
    enabled: bool = True

    def __post_init__(self):
        for name in ("feedback_probability", "consistency"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and 0.0 <= value <= 1.0):
                raise ParameterError(
                    f"AdviseParameters.{name} = {value!r} is invalid: it must be a probability "
                    f"in [0, 1] (teacher.{name} in a config)"
                )
        if self.inconsistency not in READINGS:
            raise ParameterError(
                f"AdviseParameters.inconsistency = {self.inconsistency!r} is invalid: it must "
                f"be one of {', '.join(READINGS)}"
            )


def advise(params: AdviseParameters, keys: np.ndarray, observation: Observation) -> Advice:
    """The teacher's advice for every run's current observation."""
    state, step = observation.state, observation.step
    runs = len(state)
    if not params.enabled:
        return Advice(
            action=np.full(runs, NO_ACTION, dtype=np.int64),
            correct=np.zeros(runs, bool),
            step=step.copy(),
        )
    wrong_advice = params.inconsistency == "wrong_advice"
    u = counter_rng.uniform_streams(
        keys,
        step,
        (STREAM_FEEDBACK, STREAM_CONSISTENCY, STREAM_OPTIMAL_TIE)
        + ((STREAM_WRONG_ACTION,) if wrong_advice else ()),
    )
    speaks = (u[0] < params.feedback_probability) & (state != FINAL)
    consistent = u[1] < params.consistency
    optimal = OPTIMAL_ACTIONS[state]
    best = counter_rng.choose_among(optimal, u[2])
    if wrong_advice:
        wrong = counter_rng.choose_among(~optimal, u[3])
        action, correct = np.where(consistent, best, wrong), speaks & consistent
    else:
        speaks &= consistent
        action, correct = best, speaks  # all that is said is optimal
    return Advice(action=np.where(speaks, action, NO_ACTION), correct=correct, step=step.copy())
