"""apprentice: a robot apprentice learns to clean a table by reinforcement learning, sped up by
a teacher's spoken advice (Cruz et al., IJCNN 2015), modelled as Drake system diagrams.

The package has three parts: ``apprentice.systems`` (one Drake LeafSystem per module, each beside
the plain-Python core it wraps), ``apprentice.diagrams`` (builders that wire the systems into
Diagrams, and their configs) and ``apprentice`` itself (the application layer: CLI, experiment
runner, results and plots).

**The public API.** ``from apprentice import ...`` gives the names a user of the library needs,
listed in ``__all__`` (each one lives in the module ``PUBLIC_NAMES`` names): the Diagram
builders and their config (``MakeCleaningDiagram``, ``SimulateUntilDone``, ``load_config``,
...), the systems (``Learner``, ``Teacher``, ``SymbolicTable``, ``RecognitionChannel``, ...),
the plain cores (``advise``, the learning rules), the messages on the ports (``Observation``,
``Advice``, ``HeardInstruction``, ...), the task model's constants and the Gymnasium env. They
load on first use (PEP 562's module ``__getattr__``): ``import apprentice`` itself imports
neither pydrake nor Gymnasium nor torch, so the command line starts as fast as before and a
user pays only for what they touch. Static type checkers see the same names through the
``TYPE_CHECKING`` imports below (the package ships ``py.typed``).
"""

# ruff: noqa: F401  (the TYPE_CHECKING imports at the end exist for type checkers only; a test
# holds them equal to PUBLIC_NAMES)

from __future__ import annotations

import importlib
import typing

__version__ = "0.1.0"

_MODULES = {
    "apprentice.diagrams.cleaning_diagram": (
        "EXPORTED_OUTPUTS",
        "AddRobot",
        "CleaningDiagram",
        "MakeCleaningDiagram",
        "SimulateUntilDone",
    ),
    "apprentice.diagrams.config": (
        "ConfigError",
        "ExperimentConfig",
        "HearingConfig",
        "LearnerConfig",
        "SetupConfig",
        "TeacherConfig",
        "load_config",
    ),
    "apprentice.diagrams.policy_diagram": ("MakePolicyDiagram", "SimulatePolicy"),
    "apprentice.diagrams.speech_hearing": ("AddSpeechHearing",),
    "apprentice.diagrams.baxter_station": ("MakeBaxterStation",),
    "apprentice.diagrams.baxter_driver": ("BaxterDriver",),
    "apprentice.diagrams.wiring": ("CheckWiring",),
    "apprentice.systems.errors": ("ApprenticeError", "ParameterError", "WiringError"),
    "apprentice.systems.task.messages": (
        "NO_ACTION",
        "RESET",
        "ActionCommand",
        "Advice",
        "AffordanceMask",
        "HeardInstruction",
        "Observation",
    ),
    "apprentice.systems.task.task_model": (
        "ACTIONS",
        "AFFORDED",
        "FINAL",
        "NUM_ACTIONS",
        "NUM_STATES",
        "OPTIMAL_ACTIONS",
        "START",
        "STATES",
        "TRANSITIONS",
        "action_code",
        "reward",
    ),
    "apprentice.systems.task.counter_rng": ("run_keys",),
    "apprentice.systems.task.symbolic_table": ("SymbolicTable",),
    "apprentice.systems.task.message_vectors": (
        "OBSERVATION_FIELDS",
        "ObservationToVector",
        "observation_vector",
    ),
    "apprentice.systems.learning.advise": ("AdviseParameters", "advise"),
    "apprentice.systems.learning.teacher": ("Teacher",),
    "apprentice.systems.learning.learner": ("EPISODE_RESULTS", "Learner"),
    "apprentice.systems.learning.sarsa": ("SarsaParameters", "SarsaState"),
    "apprentice.systems.learning.learning_rules": (
        "LEARNING_RULES",
        "ExpectedSarsa",
        "LearningRule",
        "MakeLearningRule",
        "QLearning",
        "Sarsa",
        "register_learning_rule",
    ),
    "apprentice.systems.learning.policy_driver": ("PolicyDriver",),
    "apprentice.systems.learning.human_teacher": ("HumanTeacher",),
    "apprentice.systems.affordance.predictor": ("AffordancePredictor",),
    "apprentice.systems.affordance.models": ("load_affordance_answers",),
    "apprentice.systems.speech.recognition_channel": ("RecognitionChannel",),
    "apprentice.systems.speech.noisy_channel": ("hear_through_channel",),
    "apprentice.systems.speech.teacher_voice": ("TeacherVoice",),
    "apprentice.systems.speech.microphone": ("Microphone",),
    "apprentice.systems.speech.speech_recognizer": ("SpeechRecognizer",),
    "apprentice.gym_env": ("ENV_ID", "TEACHER_ENV_ID", "CleanTableEnv", "CleanTableError"),
    "apprentice.gym_teacher": ("FollowAdvice",),
}
PUBLIC_NAMES = {name: module for module, names in _MODULES.items() for name in names}
"""Each public name -> the module that defines it."""
__all__ = sorted(PUBLIC_NAMES)


def __getattr__(name: str):
    module = PUBLIC_NAMES.get(name)
    if module is None:
        raise AttributeError(f"module 'apprentice' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # the next lookup is a plain attribute
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})


if typing.TYPE_CHECKING:  # the same names, for type checkers and IDEs (never run)
    from apprentice.diagrams.baxter_driver import BaxterDriver
    from apprentice.diagrams.baxter_station import MakeBaxterStation
    from apprentice.diagrams.cleaning_diagram import (
        EXPORTED_OUTPUTS,
        AddRobot,
        CleaningDiagram,
        MakeCleaningDiagram,
        SimulateUntilDone,
    )
    from apprentice.diagrams.config import (
        ConfigError,
        ExperimentConfig,
        HearingConfig,
        LearnerConfig,
        SetupConfig,
        TeacherConfig,
        load_config,
    )
    from apprentice.diagrams.policy_diagram import MakePolicyDiagram, SimulatePolicy
    from apprentice.diagrams.speech_hearing import AddSpeechHearing
    from apprentice.diagrams.wiring import CheckWiring
    from apprentice.gym_env import ENV_ID, TEACHER_ENV_ID, CleanTableEnv, CleanTableError
    from apprentice.gym_teacher import FollowAdvice
    from apprentice.systems.affordance.models import load_affordance_answers
    from apprentice.systems.affordance.predictor import AffordancePredictor
    from apprentice.systems.errors import ApprenticeError, ParameterError, WiringError
    from apprentice.systems.learning.advise import AdviseParameters, advise
    from apprentice.systems.learning.human_teacher import HumanTeacher
    from apprentice.systems.learning.learner import EPISODE_RESULTS, Learner
    from apprentice.systems.learning.learning_rules import (
        LEARNING_RULES,
        ExpectedSarsa,
        LearningRule,
        MakeLearningRule,
        QLearning,
        Sarsa,
        register_learning_rule,
    )
    from apprentice.systems.learning.policy_driver import PolicyDriver
    from apprentice.systems.learning.sarsa import SarsaParameters, SarsaState
    from apprentice.systems.learning.teacher import Teacher
    from apprentice.systems.speech.microphone import Microphone
    from apprentice.systems.speech.noisy_channel import hear_through_channel
    from apprentice.systems.speech.recognition_channel import RecognitionChannel
    from apprentice.systems.speech.speech_recognizer import SpeechRecognizer
    from apprentice.systems.speech.teacher_voice import TeacherVoice
    from apprentice.systems.task.counter_rng import run_keys
    from apprentice.systems.task.message_vectors import (
        OBSERVATION_FIELDS,
        ObservationToVector,
        observation_vector,
    )
    from apprentice.systems.task.messages import (
        NO_ACTION,
        RESET,
        ActionCommand,
        Advice,
        AffordanceMask,
        HeardInstruction,
        Observation,
    )
    from apprentice.systems.task.symbolic_table import SymbolicTable
    from apprentice.systems.task.task_model import (
        ACTIONS,
        AFFORDED,
        FINAL,
        NUM_ACTIONS,
        NUM_STATES,
        OPTIMAL_ACTIONS,
        START,
        STATES,
        TRANSITIONS,
        action_code,
        reward,
    )
