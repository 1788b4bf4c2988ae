"""The small typed messages that travel on the apprentice's ports.

Every message is batched over runs: the systems step many independent learning runs at once
(one entry per run), which is what keeps a Python LeafSystem diagram fast. A single physical
robot is simply a batch of one. Messages are frozen dataclasses of numpy arrays of shape
(runs,), carried in abstract-valued ports.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from apprentice.systems.errors import WiringError

NO_ACTION = -1
"""In an ``ActionCommand``: nothing to do. In ``Advice``/``HeardInstruction``: nothing said or
nothing understood."""

RESET = -2
"""In an ``ActionCommand``: put the robot back in the start state for a new episode."""


def _empty(runs: int, dtype, fill) -> np.ndarray:
    return np.full(runs, fill, dtype=dtype)


@dataclasses.dataclass(frozen=True)
class Observation:
    """What the robot reports after each command: robot -> learner, teacher, affordances.

    ``step`` counts the commands the robot has completed in this run (resets included); a
    larger ``step`` than last seen means a fresh observation. ``succeeded`` is False where the
    robot could not carry out the command (the state is then unchanged).
    """

    state: np.ndarray
    reward: np.ndarray
    terminated: np.ndarray
    succeeded: np.ndarray
    step: np.ndarray

    @staticmethod
    def initial(runs: int, start_state: int) -> Observation:
        return Observation(
            state=_empty(runs, np.int64, start_state),
            reward=_empty(runs, np.float64, 0.0),
            terminated=_empty(runs, bool, False),
            succeeded=_empty(runs, bool, True),
            step=_empty(runs, np.int64, 0),
        )


@dataclasses.dataclass(frozen=True)
class ActionCommand:
    """learner -> robot: the action to perform (an action code, ``RESET`` or ``NO_ACTION``).

    ``sequence`` increases by one with every new command of a run, so the robot executes each
    command exactly once however often it looks at the port.
    """

    action: np.ndarray
    sequence: np.ndarray

    @staticmethod
    def initial(runs: int) -> ActionCommand:
        return ActionCommand(
            action=_empty(runs, np.int64, NO_ACTION), sequence=_empty(runs, np.int64, 0)
        )


@dataclasses.dataclass(frozen=True)
class Advice:
    """teacher -> hearing: the instruction class the teacher speaks, or ``NO_ACTION`` (silent).

    ``correct`` marks advice that is an optimal action (False for the inconsistent teacher's
    deliberate wrong advice); ``step`` is the observation step the advice is about.
    """

    action: np.ndarray
    correct: np.ndarray
    step: np.ndarray

    @staticmethod
    def silent(runs: int) -> Advice:
        """Nothing said in any run (the model value of "advice" ports)."""
        return Advice(
            action=_empty(runs, np.int64, NO_ACTION),
            correct=_empty(runs, bool, False),
            step=_empty(runs, np.int64, 0),
        )


@dataclasses.dataclass(frozen=True)
class HeardInstruction:
    """hearing -> learner: the instruction class the robot understood, or ``NO_ACTION``.

    ``confidence`` is in [0, 1] (1 for a perfect channel); ``failure`` says, per run, why
    nothing was understood although something was said (0 = understood or nothing said,
    otherwise a code of the hearing system, e.g. bad audio or rejected by threshold).
    ``correct`` is simulation ground truth, True where the heard class is the teacher's
    correct (optimal) advice; it lets experiments measure the interactive feedback rate
    I = L x C x S_acc actually received, and the learner never decides on it.
    """

    action: np.ndarray
    confidence: np.ndarray
    failure: np.ndarray
    correct: np.ndarray
    step: np.ndarray

    @staticmethod
    def silent(runs: int) -> HeardInstruction:
        """Nothing heard in any run (the model value of "heard" ports)."""
        return HeardInstruction(
            action=_empty(runs, np.int64, NO_ACTION),
            confidence=_empty(runs, np.float64, 0.0),
            failure=_empty(runs, np.int64, 0),
            correct=_empty(runs, bool, False),
            step=_empty(runs, np.int64, -1),
        )


@dataclasses.dataclass(frozen=True)
class AffordanceMask:
    """affordances -> learner: which actions are predicted afforded in each run's state.

    ``afforded`` has shape (runs, 8); ``predicted_next`` the predicted next-state codes
    (``NOT_AFFORDED`` = -1 where not afforded), shape (runs, 8).
    """

    afforded: np.ndarray
    predicted_next: np.ndarray


MESSAGES = (Observation, ActionCommand, Advice, HeardInstruction, AffordanceMask)
"""Every message type of the project's ports."""

SENDERS = {
    Observation: "a robot's 'observation' output (SymbolicTable, the Baxter station)",
    ActionCommand: "a learner's or a policy's 'command' output",
    Advice: "a teacher's 'advice' output",
    HeardInstruction: "a hearing system's 'heard' output (RecognitionChannel, the speech path)",
    AffordanceMask: "an AffordancePredictor's 'affordances' output",
}
"""Which output ports send each message (for the error that says what to connect)."""


def batch_size(message) -> int:
    """The number of runs a message carries (the length of its first array)."""
    return len(getattr(message, dataclasses.fields(message)[0].name))


def check_message(value, expected: type, runs: int | None, where: str) -> None:
    """Raise a WiringError naming ``where`` (a system's port) unless ``value`` is an
    ``expected`` message of ``runs`` runs (any number when None)."""
    if type(value) is not expected:
        raise WiringError(
            f"{where} receives {_article(type(value).__name__)}, but it needs "
            f"{_article(expected.__name__)}: connect {SENDERS.get(expected, 'its sender')} to it"
        )
    if runs is not None and batch_size(value) != runs:
        raise WiringError(
            f"{where} receives a batch of {batch_size(value)} runs, but its system steps "
            f"{runs}: build every system of the Diagram for the same runs (the same keys)"
        )


def unconnected_message(where: str, expected: type) -> str:
    """The error text for an input of ``expected`` messages left unconnected."""
    return f"{where} is not connected: connect {SENDERS.get(expected, 'a sender')} to it"


def _article(name: str) -> str:
    return f"{'an' if name[0] in 'AEIOU' else 'a'} {name}"
