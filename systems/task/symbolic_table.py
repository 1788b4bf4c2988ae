"""``SymbolicTable``: the robot module without physics, as a Drake LeafSystem.

Wraps ``symbolic_robot.execute_commands``. Once per decision period (at offset 0, before the
learner's update at mid-period) it executes each run's newest command and publishes the
resulting observation (its first execution checks that the command is an ``ActionCommand`` of
its runs). Its state is the observation plus the sequence number of the last
command executed per run.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from apprentice.systems.task.messages import ActionCommand, Observation, check_message
from apprentice.systems.task.symbolic_robot import execute_commands
from apprentice.systems.task.task_model import START


@dataclasses.dataclass
class _TableState:
    observation: Observation
    executed: np.ndarray

    def __deepcopy__(self, memo):
        # Observations are immutable: only the executed counters need a copy.
        return _TableState(self.observation, self.executed.copy())


class SymbolicTable(LeafSystem):
    """Robot for fast learning: input "command" (ActionCommand), output "observation"."""

    def __init__(self, runs: int, period: float = 1.0, offset: float = 0.0):
        super().__init__()
        self._update_times = (float(period), float(offset))
        self._runs, self._command_checked = runs, False
        self._state_index = self.DeclareAbstractState(
            AbstractValue.Make(
                _TableState(Observation.initial(runs, START), np.zeros(runs, dtype=np.int64))
            )
        )
        self._command = self.DeclareAbstractInputPort(
            "command", AbstractValue.Make(ActionCommand.initial(runs))
        )
        self.DeclareAbstractOutputPort(
            "observation",
            lambda: AbstractValue.Make(Observation.initial(runs, START)),
            self._calc_observation,
            prerequisites_of_calc={self.abstract_state_ticket(self._state_index)},
        )
        self.DeclarePeriodicUnrestrictedUpdateEvent(period, offset, self._execute)

    def _execute(self, context, state) -> None:
        command = self._command.Eval(context)
        if not self._command_checked:  # (once: a built Diagram's connections do not change)
            where = f"{self.get_name()!r} (SymbolicTable) input 'command'"
            check_message(command, ActionCommand, self._runs, where)
            self._command_checked = True
        table = state.get_mutable_abstract_state(self._state_index).get_mutable_value()
        table.observation, table.executed = execute_commands(
            table.observation, table.executed, command
        )

    def _calc_observation(self, context, output) -> None:
        output.set_value(context.get_abstract_state(self._state_index).get_value().observation)

    @property
    def update_times(self) -> tuple[float, float]:
        """(period, offset) of its executions (``CheckWiring`` compares them with a learner's)."""
        return self._update_times
