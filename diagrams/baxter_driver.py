"""BaxterDriver: one action at a time on a station alone (tests, benchmarks, the screenshot).

The learner's place taken by plain Python: the driver owns the Simulator of a
``BaxterStation``, fixes its ``command`` input to one action with the next sequence number,
and advances until the station's observation ``step`` says the action ended. It handles
the station's terminations (RESET, the suction's welds) as the learning Diagram's drivers do
(``handle_termination``), and takes
and restores whole-station snapshots (a Context clone: poses, suction, dirt, executor,
controller).
"""

import numpy as np
from pydrake.systems.analysis import Simulator, SimulatorStatus

from apprentice.systems.errors import ApprenticeError
from apprentice.systems.task.messages import RESET, ActionCommand

CHUNK = 0.05
"""Simulated seconds per ``AdvanceTo`` while waiting for an action to end."""
ACTION_TIME_LIMIT = 60.0


class StationError(ApprenticeError):
    """An action did not end within ``ACTION_TIME_LIMIT`` simulated seconds."""


class BaxterDriver:
    """Runs actions on ``station`` (a BaxterStation) under a Simulator of its own."""

    def __init__(self, station, realtime_rate: float = 0.0):
        self.station = station
        self.simulator = Simulator(station)
        self.simulator.set_target_realtime_rate(realtime_rate)
        self.context = self.simulator.get_mutable_context()
        self._sequence = 0
        self.reset_times: list[float] = []
        """The simulated times at which a RESET put the scene back (the speed benchmark replays
        the arm's motion on the bare plant between them)."""
        station.GetInputPort("command").FixValue(self.context, ActionCommand.initial(1))
        self.station.reset(self.context)
        self.simulator.Initialize()
        self.observation = self.station.GetOutputPort("observation").Eval(self.context)

    @property
    def time(self) -> float:
        return self.context.get_time()

    def advance_to(self, time: float) -> None:
        """Advance the simulation, carrying out what the station asks for when it ends
        ``AdvanceTo`` early (a RESET, a suction weld to switch)."""
        while self.context.get_time() < time:
            status = self.simulator.AdvanceTo(time)
            if status.reason() == SimulatorStatus.ReturnReason.kReachedTerminationCondition:
                if self.station.reset_pending(self.context):
                    self.reset_times.append(self.time)
                self.station.handle_termination(self.context)

    def execute(self, action: int) -> bool:
        """Send ``action`` (an action code or RESET); True when it succeeded."""
        self._sequence += 1
        step = int(self.observation.step[0])
        self.station.GetInputPort("command").FixValue(
            self.context,
            ActionCommand(action=np.array([action]), sequence=np.array([self._sequence])),
        )
        limit = self.time + ACTION_TIME_LIMIT
        while int(self.observation.step[0]) == step:
            if self.time > limit:
                raise StationError(f"action {action} did not end within {ACTION_TIME_LIMIT} s")
            self.advance_to(self.time + CHUNK)
            self.observation = self.station.GetOutputPort("observation").Eval(self.context)
        return bool(self.observation.succeeded[0])

    def reset(self) -> None:
        self.execute(RESET)

    @property
    def last_failure(self) -> str:
        return self.station.last_failure(self.context)

    def task_state(self):
        return self.station.task_state(self.context)

    def snapshot(self):
        """A copy of the whole station's state, its time and the driver's counters."""
        return self.context.Clone(), self._sequence, self.observation

    def restore(self, snapshot) -> None:
        """Go back to a ``snapshot`` (its time included)."""
        context, self._sequence, self.observation = snapshot
        self.context.SetTimeStateAndParametersFrom(context)
        self.simulator.Initialize()
