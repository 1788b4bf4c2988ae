"""``Learner``: SARSA over afforded actions (Algorithm 1) as a Drake LeafSystem.

Wraps ``sarsa.sarsa_decide`` (as its two halves, ``fresh_runs`` and ``decide_fresh``, so the
affordances and the heard instruction are evaluated only when some run has a fresh
observation). A periodic unrestricted update (at mid-period, after the robot has executed at
offset 0) acts on every run whose observation is newer than the last one it
acted upon, reading the affordances and the heard instruction that belong to that observation.
Its abstract state is the ``SarsaState`` (Q-tables and episode records of all its runs); the
output "command" is the newest command per run.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from apprentice.systems.learning.sarsa import SarsaParameters, SarsaState, decide_fresh, fresh_runs
from apprentice.systems.task.messages import (
    ActionCommand,
    AffordanceMask,
    HeardInstruction,
    Observation,
)
from apprentice.systems.task.task_model import NUM_ACTIONS, START


class Learner(LeafSystem):
    """Inputs "observation", "affordances", "heard"; output "command"."""

    def __init__(
        self, params: SarsaParameters, keys: np.ndarray, period: float = 1.0, offset: float = 0.5
    ):
        super().__init__()
        self._params = params
        keys = np.asarray(keys, dtype=np.uint64)
        runs = len(keys)
        self._state_index = self.DeclareAbstractState(
            AbstractValue.Make(SarsaState.initial(keys, params.episodes))
        )
        self._observation = self.DeclareAbstractInputPort(
            "observation", AbstractValue.Make(Observation.initial(runs, START))
        )
        self._affordances = self.DeclareAbstractInputPort(
            "affordances",
            AbstractValue.Make(
                AffordanceMask(
                    afforded=np.zeros((runs, NUM_ACTIONS), bool),
                    predicted_next=np.full((runs, NUM_ACTIONS), -1),
                )
            ),
        )
        self._heard = self.DeclareAbstractInputPort(
            "heard", AbstractValue.Make(HeardInstruction.silent(runs))
        )
        self.DeclareAbstractOutputPort(
            "command",
            lambda: AbstractValue.Make(ActionCommand.initial(runs)),
            self._calc_command,
            prerequisites_of_calc={self.abstract_state_ticket(self._state_index)},
        )
        self.DeclarePeriodicUnrestrictedUpdateEvent(period, offset, self._decide)

    def _decide(self, context, state) -> None:
        learner = state.get_mutable_abstract_state(self._state_index).get_mutable_value()
        observation = self._observation.Eval(context)
        runs = fresh_runs(learner, observation)
        if runs.size:
            decide_fresh(
                learner,
                self._params,
                runs,
                observation,
                self._affordances.Eval(context),
                self._heard.Eval(context),
            )

    def _calc_command(self, context, output) -> None:
        learner = context.get_abstract_state(self._state_index).get_value()
        output.set_value(
            ActionCommand(
                action=learner.command_action.copy(), sequence=learner.command_sequence.copy()
            )
        )

    def learner_state(self, context) -> SarsaState:
        """The SarsaState held in this system's (sub)context."""
        return context.get_abstract_state(self._state_index).get_value()
