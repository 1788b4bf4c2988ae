"""A recognition channel with a given sentence accuracy: the stand-in for real speech.

An instruction is heard as its own class with probability S (the sentence accuracy of the
set-up's microphone, 1 - SER of the paper's Table II) and as one of the other seven classes,
uniformly, otherwise. Silence stays silence. Randomness is keyed by the advice's step, so this
is a pure function of the advice.
"""

from __future__ import annotations

import numpy as np

from apprentice.systems.task import counter_rng
from apprentice.systems.task.messages import NO_ACTION, Advice, HeardInstruction
from apprentice.systems.task.task_model import NUM_ACTIONS

STREAM_RECOGNISED = 7
STREAM_CONFUSION = 8


def hear_through_channel(
    sentence_accuracy: float, keys: np.ndarray, advice: Advice
) -> HeardInstruction:
    """What the robot hears of ``advice`` through a channel of accuracy ``sentence_accuracy``."""
    if not 0.0 <= sentence_accuracy <= 1.0:
        raise ValueError(f"sentence accuracy {sentence_accuracy!r} must be between 0 and 1")
    said = advice.action >= 0
    runs = len(said)
    if not np.count_nonzero(said):  # (a direct C call: ndarray.any() wraps it in Python)
        return HeardInstruction(
            action=advice.action.copy(),
            confidence=np.zeros(runs),
            failure=np.zeros(runs, dtype=np.int64),
            correct=np.zeros(runs, bool),
            step=advice.step.copy(),
        )
    u_recognised, u_confusion = counter_rng.uniform_streams(
        keys, advice.step, (STREAM_RECOGNISED, STREAM_CONFUSION)
    )
    recognised = u_recognised < sentence_accuracy
    offset = 1 + np.minimum((u_confusion * (NUM_ACTIONS - 1)).astype(np.int64), NUM_ACTIONS - 2)
    misheard = (advice.action + offset) % NUM_ACTIONS
    action = np.where(said, np.where(recognised, advice.action, misheard), NO_ACTION)
    return HeardInstruction(
        action=action,
        confidence=np.where(said, 1.0, 0.0),
        failure=np.zeros(runs, dtype=np.int64),
        correct=said & recognised & advice.correct,
        step=advice.step.copy(),
    )
