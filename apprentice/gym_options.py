"""The options of the Gymnasium env (``teacher``, ``hearing``, ``robot``), checked and resolved.

``gymnasium.make("apprentice/CleanTable-v0", teacher=..., hearing=..., robot=...)`` hands these
to ``CleanTableEnv``; ``resolve_options`` turns them into an ``EnvOptions``: the advise
teacher's parameters (or none), the hearing as the project's own config sections, and the robot.
Every value is checked here, before the env exists, and a bad one raises ``CleanTableError``
naming the option, the key and what to do. The forms:

- ``teacher``: ``None`` (RL alone, the default), ``"advise"`` (the paper's L = 0.2, C = 0.9,
  the ``silent`` reading), a dict of any of ``L`` (or ``feedback_probability``), ``C`` (or
  ``consistency``) and ``inconsistency`` (``silent`` | ``wrong_advice``), or an
  ``AdviseParameters`` (one with ``enabled=False`` is no teacher);
- ``hearing``: ``"perfect"`` (the default: the instruction said is the one heard), a number
  (a recognition channel of that sentence accuracy), or a dict: ``sentence_accuracy`` (a
  channel), ``microphone`` and ``placement`` (the cached speech path of that microphone at that
  placement; with ``mode: channel``, a channel of its Table II accuracy), and any field of the
  scenario's ``hearing`` section (``speech``, ``voices``, ``noise_draws``, ``language_model``,
  ``rejection_threshold``, ``speech_cache``);
- ``robot``: ``"symbolic"`` (the task model, the default) or ``"baxter"`` (the simulated Baxter
  station, one action at a time).
"""

from __future__ import annotations

import dataclasses
import numbers
import typing

from apprentice.models.paper_numbers import (
    CONSISTENCY,
    FEEDBACK_PROBABILITY,
    MICROPHONES,
    PLACEMENTS,
)
from apprentice.systems.errors import ApprenticeError
from apprentice.systems.learning.advise import READINGS, AdviseParameters

ROBOTS = ("symbolic", "baxter")
TEACHER_KEYS = {
    "L": "feedback_probability",
    "feedback_probability": "feedback_probability",
    "C": "consistency",
    "consistency": "consistency",
    "inconsistency": "inconsistency",
}
"""The keys a ``teacher`` dict may hold, and the ``AdviseParameters`` field each one sets."""
HEARING_MODES = ("channel", "speech")
SPEECH_KEYS = (
    "speech",
    "voices",
    "noise_draws",
    "language_model",
    "rejection_threshold",
    "speech_cache",
)
"""The keys of a ``hearing`` dict passed on to the scenario's ``hearing`` section as they are."""
HEARING_KEYS = ("mode", "sentence_accuracy", "microphone", "placement", *SPEECH_KEYS)


class CleanTableError(ApprenticeError, ValueError):
    """A bad option, argument or call of the Gymnasium env; the message names it."""


@dataclasses.dataclass(frozen=True)
class EnvOptions:
    """The env's resolved options: what ``CleanTableEnv`` builds its teacher, hearing and robot
    from."""

    teacher: AdviseParameters | None
    """The advise teacher; None: no teacher (RL alone)."""
    config: typing.Any
    """The ``ExperimentConfig`` holding the hearing and Baxter sections (validated as a scenario
    file is); None where neither a teacher nor the Baxter needs one."""
    setup: typing.Any
    """Its one ``SetupConfig``: the microphone and placement of the speech path, if any."""
    robot: str


def resolve_options(teacher, hearing, robot) -> EnvOptions:
    """Check the env's options and resolve them (see the module docstring)."""
    if robot not in ROBOTS:
        raise CleanTableError(f"robot={robot!r} is unknown; use one of {', '.join(ROBOTS)}")
    advise = teacher_parameters(teacher)
    hearing_fields = hearing_section(hearing)
    if advise is None and robot == "symbolic":
        return EnvOptions(teacher=None, config=None, setup=None, robot=robot)
    return _with_config(advise, hearing_fields, robot)


def teacher_parameters(teacher) -> AdviseParameters | None:
    """The ``teacher`` option as the advise teacher's parameters (None: no teacher)."""
    if teacher is None:
        return None
    if isinstance(teacher, AdviseParameters):
        if not teacher.enabled:
            return None
        teacher = {
            "L": teacher.feedback_probability,
            "C": teacher.consistency,
            "inconsistency": teacher.inconsistency,
        }
    elif teacher == "advise":
        teacher = {}
    if not isinstance(teacher, dict):
        raise CleanTableError(
            f"teacher={teacher!r} is not a teacher: give None, 'advise', a dict such as "
            f"{{'L': 0.2, 'C': 0.9, 'inconsistency': 'silent'}} or an AdviseParameters"
        )
    fields = {"feedback_probability": FEEDBACK_PROBABILITY, "consistency": CONSISTENCY}
    given: dict[str, str] = {}
    for key, value in teacher.items():
        field = TEACHER_KEYS.get(key)
        if field is None:
            raise CleanTableError(
                f"teacher option {key!r} is unknown; known: {', '.join(TEACHER_KEYS)}"
            )
        if field in given:
            raise CleanTableError(f"teacher options {given[field]!r} and {key!r} set one value")
        given[field] = key
        if field == "inconsistency":
            if value not in READINGS:
                raise CleanTableError(
                    f"teacher option inconsistency={value!r} is unknown; use one of "
                    f"{', '.join(READINGS)}"
                )
        else:
            _check_probability(f"teacher option {key}", value)
            value = float(value)
        fields[field] = value
    return AdviseParameters(**fields)


def hearing_section(hearing) -> dict:
    """The ``hearing`` option as a dict of ``HEARING_KEYS`` (mode resolved)."""
    if hearing == "perfect":
        return {"mode": "channel", "sentence_accuracy": 1.0}
    if isinstance(hearing, numbers.Real) and not isinstance(hearing, bool):
        _check_probability("hearing (a sentence accuracy)", hearing)
        return {"mode": "channel", "sentence_accuracy": float(hearing)}
    if not isinstance(hearing, dict):
        raise CleanTableError(
            f"hearing={hearing!r} is not a hearing: give 'perfect', a sentence accuracy "
            f"(0..1), or a dict such as {{'microphone': 'pro1', 'placement': '1m'}}"
        )
    unknown = [key for key in hearing if key not in HEARING_KEYS]
    if unknown:
        raise CleanTableError(
            f"hearing option {unknown[0]!r} is unknown; known: {', '.join(HEARING_KEYS)}"
        )
    fields = dict(hearing)
    microphone = "microphone" in fields or "placement" in fields
    if microphone and not ("microphone" in fields and "placement" in fields):
        raise CleanTableError("hearing options microphone and placement go together: give both")
    for key, known in (("microphone", MICROPHONES), ("placement", PLACEMENTS)):
        if key in fields and fields[key] not in known:
            raise CleanTableError(
                f"hearing option {key}={fields[key]!r} is unknown; use one of {', '.join(known)}"
            )
    mode = fields.setdefault("mode", "speech" if microphone else "channel")
    if mode not in HEARING_MODES:
        raise CleanTableError(
            f"hearing option mode={mode!r} is unknown; use one of {', '.join(HEARING_MODES)}"
        )
    if mode == "speech":
        if not microphone:
            raise CleanTableError(
                "hearing mode 'speech' needs a microphone and a placement, e.g. "
                "{'microphone': 'pro1', 'placement': '1m'}"
            )
        if "sentence_accuracy" in fields:
            raise CleanTableError(
                "hearing option sentence_accuracy is a channel's; the speech path's accuracy is "
                "what its microphone hears (drop it, or give mode='channel')"
            )
    elif "sentence_accuracy" in fields:
        _check_probability("hearing option sentence_accuracy", fields["sentence_accuracy"])
    elif not microphone:
        raise CleanTableError(
            "hearing mode 'channel' needs a sentence_accuracy or a microphone and a placement"
        )
    return fields


def _with_config(advise: AdviseParameters | None, hearing: dict, robot: str) -> EnvOptions:
    """The options with their ExperimentConfig, validated as a scenario is (pydrake loads
    here, so the plain RL env never imports it)."""
    from apprentice.diagrams.config import (
        ConfigError,
        ExperimentConfig,
        HearingConfig,
        SetupConfig,
        validate,
    )

    hearing = dict(hearing)
    setup = SetupConfig(
        name="gym",
        teacher="microphone" in hearing,
        microphone=hearing.pop("microphone", ""),
        placement=hearing.pop("placement", ""),
    )
    config = ExperimentConfig(
        runs=1, runs_per_task=1, robot=robot, setups=[setup], hearing=HearingConfig(**hearing)
    )
    try:
        validate(config)
        if advise is not None and config.hearing.mode == "speech":
            from apprentice.diagrams.speech_settings import check_speech_hearing

            check_speech_hearing(config)
    except ConfigError as error:
        raise CleanTableError(f"gym.make option {error}") from None
    return EnvOptions(teacher=advise, config=config, setup=setup, robot=robot)


def _check_probability(name: str, value) -> None:
    if not (
        isinstance(value, numbers.Real) and not isinstance(value, bool) and 0.0 <= value <= 1.0
    ):
        raise CleanTableError(f"{name}={value!r} is invalid: it must be a probability in [0, 1]")
