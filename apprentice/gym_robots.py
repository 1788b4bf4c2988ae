"""The robots of the Gymnasium env: the symbolic robot, or the simulated Baxter station.

Both carry out one action (or ``RESET``) at a time and report the ``Observation`` the
Diagram's robots put on their "observation" port (a batch of one run): ``step`` counts the
commands carried out in the run (resets included), ``succeeded`` is False where the action
could not be done, ``reward`` and ``terminated`` mark FINAL.

- ``SymbolicRobot`` steps ``symbolic_robot.execute_commands``, the core of the Diagram's
  ``SymbolicTable``: no Drake.
- ``BaxterRobot`` runs the Baxter station under a ``BaxterDriver`` (its own Simulator): OMPL
  plans, differential IK, suction and wiping, and the state the ``TaskStateEstimator`` reads
  back. A run starts a fresh station whose OMPL plans are seeded from the run's key, as the
  learning Diagram's station is; a RESET within the run teleports the scene back.
"""

from __future__ import annotations

import numpy as np

from apprentice.systems.task.messages import ActionCommand, Observation
from apprentice.systems.task.symbolic_robot import execute_commands
from apprentice.systems.task.task_model import START


class SymbolicRobot:
    """The task model as a robot (``execute_commands`` for one run)."""

    def __init__(self):
        self.observation = Observation.initial(1, START)
        self._sequence = 0

    def start(self, key: int) -> Observation:
        """A fresh run at START, step 0 (the key is not needed: the task is deterministic)."""
        self.observation = Observation.initial(1, START)
        self._sequence = 0
        return self.observation

    def execute(self, action: int) -> Observation:
        """Carry out ``action`` (an action code or RESET)."""
        executed = np.array([self._sequence])
        self._sequence += 1
        command = ActionCommand(action=np.array([action]), sequence=np.array([self._sequence]))
        self.observation, _ = execute_commands(self.observation, executed, command)
        return self.observation


class BaxterRobot:
    """The Baxter station of ``config.baxter`` (an ExperimentConfig), one action at a time."""

    def __init__(self, config):
        self._config = config
        self._driver = None

    @property
    def observation(self) -> Observation:
        return self._driver.observation

    def start(self, key: int) -> Observation:
        """A fresh station at START whose OMPL plans are seeded from ``key``."""
        from apprentice.diagrams.baxter_driver import BaxterDriver
        from apprentice.diagrams.baxter_station import MakeBaxterStation

        self._driver = BaxterDriver(MakeBaxterStation(self._config.baxter, None, int(key)))
        return self._driver.observation

    def execute(self, action: int) -> Observation:
        """Carry out ``action`` (an action code or RESET) on the station, to its end."""
        self._driver.execute(int(action))
        return self._driver.observation


def make_robot(name: str, config) -> SymbolicRobot | BaxterRobot:
    """The robot called ``name`` ("symbolic" or "baxter"; ``config``: the ExperimentConfig)."""
    return BaxterRobot(config) if name == "baxter" else SymbolicRobot()
