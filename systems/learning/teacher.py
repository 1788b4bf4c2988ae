"""``Teacher``: the advise teacher as a Drake LeafSystem (wraps ``advise.advise``).

Stateless: the advice is a pure function of the robot's observation (randomness keyed by the
observation step), so Drake computes it on demand and caches it. Its first computation checks
that the observation is an ``Observation`` of its runs. A teacher that takes no part
(``enabled=False``, the RL set-ups) says nothing whatever it observes: its output depends on
nothing, so Drake computes it once, and the hearing systems behind it never recompute either.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from apprentice.systems.learning.advise import AdviseParameters, advise
from apprentice.systems.task import counter_rng
from apprentice.systems.task.messages import Advice, Observation, check_message
from apprentice.systems.task.task_model import START


class Teacher(LeafSystem):
    """Input "observation" (Observation), output "advice" (Advice)."""

    def __init__(self, params: AdviseParameters, keys: np.ndarray):
        super().__init__()
        self._params = params
        self._keys = counter_rng.check_keys(keys, "Teacher")
        runs = len(self._keys)
        self._observation_checked = False
        self._observation = self.DeclareAbstractInputPort(
            "observation", AbstractValue.Make(Observation.initial(runs, START))
        )
        if params.enabled:
            calc, prerequisite = self._calc_advice, self._observation.ticket()
        else:
            calc, prerequisite = self._calc_silence, self.nothing_ticket()
        self.DeclareAbstractOutputPort(
            "advice",
            lambda: AbstractValue.Make(Advice.silent(runs)),
            calc,
            prerequisites_of_calc={prerequisite},
        )

    def _calc_advice(self, context, output) -> None:
        observation = self._observation.Eval(context)
        if not self._observation_checked:  # (once: a built Diagram's connections do not change)
            where = f"{self.get_name()!r} (Teacher) input 'observation'"
            check_message(observation, Observation, len(self._keys), where)
            self._observation_checked = True
        output.set_value(advise(self._params, self._keys, observation))

    def _calc_silence(self, context, output) -> None:
        output.set_value(Advice.silent(len(self._keys)))
