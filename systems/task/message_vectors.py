"""``ObservationToVector``: the robot's observation as a vector port, for Drake's own tools.

Every port of the project carries a batched message in an abstract port, which Drake's
``LogVectorOutput``, ``VectorLogSink`` or plotting cannot take. This system turns an
``Observation`` into one vector, so ``LogVectorOutput(converter.get_output_port(), builder)``
logs a run. The ``Learner``'s "episode_results" output is the vector of its episodes.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem

from apprentice.systems.task.messages import Observation, check_message
from apprentice.systems.task.task_model import START

OBSERVATION_FIELDS = ("state", "reward", "terminated", "succeeded", "step")
"""The blocks of the "observation_vector", each one entry per run, in this order (the state's
code, the reward, terminated and succeeded as 0/1, the observation step)."""


def observation_vector(observation: Observation) -> np.ndarray:
    """The blocks of ``OBSERVATION_FIELDS``, one after the other, as floats."""
    return np.concatenate(
        [np.asarray(getattr(observation, name), dtype=float) for name in OBSERVATION_FIELDS]
    )


class ObservationToVector(LeafSystem):
    """Input "observation" (Observation of ``runs`` runs), output "observation_vector"
    (``len(OBSERVATION_FIELDS) * runs`` numbers: see ``OBSERVATION_FIELDS``)."""

    def __init__(self, runs: int):
        super().__init__()
        self._runs = int(runs)
        self._observation = self.DeclareAbstractInputPort(
            "observation", AbstractValue.Make(Observation.initial(self._runs, START))
        )
        self.DeclareVectorOutputPort(
            "observation_vector",
            BasicVector(len(OBSERVATION_FIELDS) * self._runs),
            self._calc_vector,
            prerequisites_of_calc={self._observation.ticket()},
        )

    def _calc_vector(self, context, output) -> None:
        observation = self._observation.Eval(context)
        check_message(
            observation, Observation, self._runs, f"{self.get_name()!r} input 'observation'"
        )
        output.SetFromVector(observation_vector(observation))
