"""``Learner``: SARSA over afforded actions (Algorithm 1) as a Drake LeafSystem.

Wraps ``sarsa.sarsa_decide`` (as its two halves, ``fresh_runs`` and ``decide_fresh``, so the
affordances and the heard instruction are evaluated only when some run has a fresh
observation). A periodic unrestricted update (at mid-period, after the robot has executed at
offset 0) acts on every run whose observation is newer than the last one it
acted upon, reading the affordances and the heard instruction that belong to that observation.
Its abstract state is the ``SarsaState`` (Q-tables and episode records of all its runs); the
output "command" is the newest command per run. With ``ends_simulation`` (the default), the
update that ends the last episode of the last run also ends the simulation
(``EventStatus.ReachedTermination``), so ``AdvanceTo`` returns there without a per-step check by
the caller. ``AdvanceTo`` then returns before the rest of that step (its integration and the
publish events at its end): a Diagram whose other systems must see that step (a person's
teaching session, whose desk logs the end of the episode) turns it off and stops by a monitor.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import EventStatus, LeafSystem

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
        self,
        params: SarsaParameters,
        keys: np.ndarray,
        period: float = 1.0,
        offset: float = 0.5,
        ends_simulation: bool = True,
    ):
        super().__init__()
        self._params = params
        self._ends_simulation = ends_simulation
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

    def _decide(self, context, state) -> EventStatus:
        learner = state.get_mutable_abstract_state(self._state_index).get_mutable_value()
        observation = self._observation.Eval(context)
        runs = fresh_runs(learner, observation)
        if runs.size == 0:
            return EventStatus.DidNothing()
        decide_fresh(
            learner,
            self._params,
            runs,
            observation,
            self._affordances.Eval(context),
            self._heard.Eval(context),
        )
        if self._ends_simulation and learner.all_done():
            return EventStatus.ReachedTermination(self, "every run has finished its episodes")
        return EventStatus.Succeeded()

    def _calc_command(self, context, output) -> None:
        learner = context.get_abstract_state(self._state_index).get_value()
        output.set_value(
            ActionCommand(
                action=learner.command_action.copy(), sequence=learner.command_sequence.copy()
            )
        )

    @property
    def ends_simulation(self) -> bool:
        """Whether the decision that ends the last episode ends the simulation."""
        return self._ends_simulation

    def learner_state(self, context) -> SarsaState:
        """The SarsaState held in this system's (sub)context."""
        return context.get_abstract_state(self._state_index).get_value()
