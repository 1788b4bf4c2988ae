"""``Learner``: a tabular learner over afforded actions (the paper's Algorithm 1) as a Drake
LeafSystem, with any learning rule.

The one place of the learner's protocol in a Diagram: it wraps ``sarsa.decide_fresh`` with a
``learning_rules.LearningRule`` (SARSA by default). A periodic unrestricted update (at
mid-period, after the robot has executed at offset 0) acts on every run whose observation is
newer than the last one it acted upon. Its abstract state is the ``SarsaState``; the output
"command" is the newest command per run, and "episode_results" the episodes so far. With
``ends_simulation`` (the default), the update that ends the last episode of the last run also
ends the simulation. At its first decision it checks what its inputs carry and says which port
is wrong (``diagrams.wiring.CheckWiring`` checks the same when the Diagram is built).

Why the update sits at mid-period, what ending the simulation skips and when to turn it off:
docs/learning_rules.md (*The ``Learner`` system*).
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, EventStatus, LeafSystem

from apprentice.systems.errors import ParameterError, WiringError
from apprentice.systems.learning.learning_rules import LearningRule, Sarsa
from apprentice.systems.learning.sarsa import SarsaParameters, SarsaState, decide_fresh, fresh_runs
from apprentice.systems.task import counter_rng
from apprentice.systems.task.messages import (
    ActionCommand,
    AffordanceMask,
    HeardInstruction,
    Observation,
    check_message,
    unconnected_message,
)
from apprentice.systems.task.task_model import NUM_ACTIONS, START

EPISODE_RESULTS = ("episodes", "last_actions", "last_reward", "actions_in_episode")
"""The blocks of the "episode_results" vector, each one entry per run, in this order:
episodes finished, the actions and the reward of the last finished episode (0 before the
first), and the actions commanded so far in the current episode."""


class Learner(LeafSystem):
    """Inputs "observation", "affordances", "heard" (unless ``listens=False``); outputs
    "command" (ActionCommand) and "episode_results" (a vector, see ``EPISODE_RESULTS``).

    ``keys``: the runs' keys from ``counter_rng.run_keys`` (one uint64 per run). ``period``,
    ``offset``: when it decides (the robot must execute at another offset of the same period).
    ``rule``: the learning rule (default SARSA). ``listens=False``: a learner without a
    teacher, with no "heard" input (it hears nothing).
    """

    def __init__(
        self,
        params: SarsaParameters,
        keys: np.ndarray,
        period: float = 1.0,
        offset: float = 0.5,
        ends_simulation: bool = True,
        rule: LearningRule | None = None,
        listens: bool = True,
    ):
        super().__init__()
        if not isinstance(params, SarsaParameters):
            raise ParameterError(f"Learner: params must be a SarsaParameters, not {params!r}")
        if not (period > 0 and 0 <= offset < period):
            raise ParameterError(
                f"Learner: period = {period!r} and offset = {offset!r} are invalid: the period "
                "must be positive and the offset in [0, period)"
            )
        rule = Sarsa() if rule is None else rule
        if not isinstance(rule, LearningRule):
            raise ParameterError(f"Learner: rule must be a LearningRule instance, not {rule!r}")
        self._params, self._rule = params, rule
        self._period, self._offset = float(period), float(offset)
        self._ends_simulation = ends_simulation
        keys = counter_rng.check_keys(keys, "Learner")
        self._runs = runs = len(keys)
        self._inputs_checked = False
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
        self._silence = HeardInstruction.silent(runs)
        self._heard = (
            self.DeclareAbstractInputPort("heard", AbstractValue.Make(self._silence))
            if listens
            else None
        )
        state_ticket = {self.abstract_state_ticket(self._state_index)}
        self.DeclareAbstractOutputPort(
            "command",
            lambda: AbstractValue.Make(ActionCommand.initial(runs)),
            self._calc_command,
            prerequisites_of_calc=state_ticket,
        )
        self.DeclareVectorOutputPort(
            "episode_results",
            BasicVector(len(EPISODE_RESULTS) * runs),
            self._calc_episode_results,
            prerequisites_of_calc=state_ticket,
        )
        self.DeclarePeriodicUnrestrictedUpdateEvent(period, offset, self._decide)

    def _decide(self, context, state) -> EventStatus:
        if not self._inputs_checked:
            self._check_inputs(context)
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
            self._silence if self._heard is None else self._heard.Eval(context),
            self._rule,
        )
        if self._ends_simulation and learner.all_done():
            return EventStatus.ReachedTermination(self, "every run has finished its episodes")
        return EventStatus.Succeeded()

    def _check_inputs(self, context) -> None:
        """Every input connected, carrying its message for this learner's runs (once: a built
        Diagram's connections do not change)."""
        inputs = [(self._observation, Observation), (self._affordances, AffordanceMask)]
        if self._heard is not None:
            inputs.append((self._heard, HeardInstruction))
        for port, message in inputs:
            where = f"{self.get_name()!r} (Learner) input {port.get_name()!r}"
            if not port.HasValue(context):
                text = unconnected_message(where, message)
                if message is HeardInstruction:
                    text += " (or build the Learner with listens=False, to hear nothing)"
                raise WiringError(text)
            check_message(port.Eval(context), message, self._runs, where)
        self._inputs_checked = True

    def _calc_command(self, context, output) -> None:
        learner = context.get_abstract_state(self._state_index).get_value()
        output.set_value(
            ActionCommand(
                action=learner.command_action.copy(), sequence=learner.command_sequence.copy()
            )
        )

    def _calc_episode_results(self, context, output) -> None:
        learner = context.get_abstract_state(self._state_index).get_value()
        runs = np.arange(self._runs)
        last = np.maximum(learner.episode - 1, 0)
        finished = learner.episode > 0
        output.SetFromVector(
            np.concatenate(
                [
                    learner.episode,
                    np.where(finished, learner.episode_actions[runs, last], 0),
                    np.where(finished, learner.episode_rewards[runs, last], 0.0),
                    learner.actions_in_episode,
                ]
            ).astype(float)
        )

    @property
    def ends_simulation(self) -> bool:
        """Whether the decision that ends the last episode ends the simulation."""
        return self._ends_simulation

    @property
    def rule(self) -> LearningRule:
        """The learning rule this learner calls."""
        return self._rule

    @property
    def runs(self) -> int:
        """How many runs this learner steps (the batch of each of its ports)."""
        return self._runs

    @property
    def update_times(self) -> tuple[float, float]:
        """(period, offset) of its decisions."""
        return self._period, self._offset

    def learner_state(self, context) -> SarsaState:
        """The SarsaState held in this system's (sub)context."""
        return context.get_abstract_state(self._state_index).get_value()
