"""Scenario configs: dataclasses that mirror the scenario YAML files, with validation.

A scenario file (see ``scenarios/``) holds an ``ExperimentConfig``; the command line overrides
single fields with ``--set section.field=value``. Loading goes through Drake's
``yaml_load_typed``, so an unknown key is an error rather than silently ignored, and every value
is checked by ``validate`` before anything runs, with an error that names the field.
"""

import dataclasses
import math
import typing
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

from apprentice.diagrams.baxter_config import BaxterStationConfig, check_station_config
from apprentice.models.paper_numbers import (
    CONSISTENCY,
    FEEDBACK_PROBABILITY,
    MICROPHONES,
    PLACEMENTS,
)
from apprentice.systems.errors import ApprenticeError
from apprentice.systems.learning.advise import READINGS
from apprentice.systems.learning.learning_rules import LEARNING_RULES
from apprentice.systems.speech.speech_decoder import LANGUAGE_MODELS
from apprentice.systems.speech.voices import ENGINES as VOICE_ENGINES
from apprentice.systems.speech.voices import is_voice_name
from apprentice.systems.yaml_file import read_bytes_at_most

SPEECH_VOICES = ("piper:joe", "flite:slt", "flite:rms", "flite:awb", "flite:kal16")
"""The teacher's default voices on the speech path (flite's need Debian's flite to render; the
shipped speech cache replays them without it)."""


class ConfigError(ApprenticeError, ValueError):
    """A config value is missing, unknown or out of range; the message names the field."""


@dataclasses.dataclass
class LearnerConfig:
    """The learner: epsilon-greedy choice over afforded actions and a one-step update.

    ``algorithm`` names the learning rule (``learning_rules.LEARNING_RULES``): ``sarsa`` (the
    paper's Algorithm 1), ``q_learning``, ``expected_sarsa``, or a rule registered with
    ``register_learning_rule``. ``alpha``: learning rate; ``gamma``: discount; ``epsilon``:
    exploration rate.
    """

    alpha: float = 0.3
    gamma: float = 0.9
    epsilon: float = 0.2
    algorithm: str = "sarsa"


@dataclasses.dataclass
class HumanTeacherConfig:
    """A person in the teacher's and the hearing's place (``teacher.kind: human``; one run).

    ``pace``: seconds the robot waits for advice on each decision, 0 (no waiting) to 600
    (default 5: human reaction times, see ``human_teacher.DEFAULT_PACE``); ``until_advised``:
    wait until advice comes or the person says "go on" (``pace`` is then unused).
    ``correction``: seconds the robot still listens after a click or key press, for a
    correction that replaces it (0 to 5; default 0.5, ``human_teacher.CORRECTION_SECONDS``).
    ``channels``: where the person speaks: ``buttons`` (the teaching page), ``keyboard`` (typed in
    the terminal), ``voice`` (WAV files appearing in the folder ``listen``), ``microphone`` (a
    live device through sounddevice; ``microphone_device`` names it, empty: the default),
    ``scripted`` (a person who advises a shortest-path action at every decision).
    """

    pace: float = 5.0
    until_advised: bool = False
    correction: float = 0.5
    channels: list[str] = dataclasses.field(default_factory=lambda: ["buttons", "keyboard"])
    listen: str = ""
    microphone_device: str = ""


@dataclasses.dataclass
class TeacherConfig:
    """The advise teacher: speaks with probability L (feedback) and C (consistency).

    ``inconsistency``: ``silent`` reads Algorithm 1 literally (an inconsistent teacher says
    nothing; wrong advice comes only from recognition errors); ``wrong_advice`` is the reading
    of the authors' 2016 follow-up (with probability 1 - C the teacher advises a wrong action).
    ``kind``: ``advise`` (this artificial teacher, heard through ``hearing``) or ``human`` (a
    person, through the channels of ``human``, in the teacher's and the hearing's place).
    """

    feedback_probability: float = FEEDBACK_PROBABILITY
    consistency: float = CONSISTENCY
    inconsistency: str = "silent"
    kind: str = "advise"
    human: HumanTeacherConfig = dataclasses.field(default_factory=HumanTeacherConfig)


@dataclasses.dataclass
class HearingConfig:
    """How the teacher's instruction reaches the learner (default: the real speech path).

    ``channel``: a recognition channel that hears the right class with the sentence accuracy of
    the set-up's microphone (Table II) and another class at random otherwise.
    ``sentence_accuracy`` overrides Table II when set (0..1).
    ``speech``: the real path (TeacherVoice -> Microphone -> SpeechRecognizer). ``speech`` is
    ``cached`` (replay recognitions of a pool of pre-rendered utterances from ``speech_cache``,
    empty: the cache shipped under models/; every sentence x voice x ``noise_draws``) or
    ``live`` (render and decode in the loop). ``language_model`` is the recogniser's
    (generic | grammar | domain); under ``rejection_threshold`` confidence nothing is heard.
    """

    mode: str = "speech"
    sentence_accuracy: float | None = None
    speech: str = "cached"
    voices: list[str] = dataclasses.field(default_factory=lambda: list(SPEECH_VOICES))
    noise_draws: int = 3
    language_model: str = "generic"
    rejection_threshold: float = 0.0
    speech_cache: str = ""


@dataclasses.dataclass
class AffordanceConfig:
    """Which affordance predictor the learner asks (``dmlp``: the paper's network; ``onehot``:
    our classifier), and the weights file (empty: the trained file shipped under models/)."""

    model: str = "dmlp"
    weights: str = ""


@dataclasses.dataclass
class SetupConfig:
    """One experimental set-up of Fig. 11: RL alone, or IRL through a microphone."""

    name: str = "rl"
    teacher: bool = False
    microphone: str = ""
    placement: str = ""


def _paper_setups() -> list[SetupConfig]:
    return [
        SetupConfig(name="rl"),
        SetupConfig(name="irl_pro1_1m", teacher=True, microphone="pro1", placement="1m"),
        SetupConfig(name="irl_snowflake_1m", teacher=True, microphone="snowflake", placement="1m"),
    ]


@dataclasses.dataclass
class ExperimentConfig:
    """A whole experiment: which set-ups, how many runs and episodes, and every parameter.

    ``runs_per_task`` is how many runs one task steps at once (vectorised inside the systems);
    it changes speed, never results. The default, 100, is all the runs of a default set-up in
    one Diagram: a decision period costs about the same for 50 runs as for 100 (the cost is in
    the per-event and per-array-operation overheads, not the arithmetic), so the default
    reproduction does half the periods it did with 50.
    """

    runs: int = 100
    episodes: int = 100
    seed: int = 0
    robot: str = "symbolic"
    max_actions_per_episode: int = 100_000
    runs_per_task: int = 100
    setups: list[SetupConfig] = dataclasses.field(default_factory=_paper_setups)
    learner: LearnerConfig = dataclasses.field(default_factory=LearnerConfig)
    teacher: TeacherConfig = dataclasses.field(default_factory=TeacherConfig)
    hearing: HearingConfig = dataclasses.field(default_factory=HearingConfig)
    affordance: AffordanceConfig = dataclasses.field(default_factory=AffordanceConfig)
    baxter: BaxterStationConfig = dataclasses.field(default_factory=BaxterStationConfig)

    def setup(self, name: str) -> SetupConfig:
        """The set-up called ``name``, or a ConfigError listing the known ones."""
        for setup in self.setups:
            if setup.name == name:
                return setup
        known = ", ".join(s.name for s in self.setups)
        raise ConfigError(f"unknown set-up {name!r}; this scenario has: {known}")


ROBOTS = ("symbolic", "baxter")
HEARING_MODES = ("channel", "speech")
SPEECH_MODES = ("cached", "live")
AFFORDANCE_MODELS = ("dmlp", "onehot")
TEACHER_KINDS = ("advise", "human")
HUMAN_CHANNELS = ("buttons", "keyboard", "voice", "microphone", "scripted")


def _check(condition: bool, field: str, value, requirement: str) -> None:
    if not condition:
        raise ConfigError(f"{field} = {value!r} is invalid: it must be {requirement}")


def _check_probability(field: str, value) -> None:
    _check(
        isinstance(value, (int, float)) and 0.0 <= value <= 1.0,
        field,
        value,
        "a probability between 0 and 1",
    )


def _numbers(data, name: str = ""):
    """Every float of a config (its dataclasses and lists) as (field name, value)."""
    if dataclasses.is_dataclass(data):
        for field in dataclasses.fields(data):
            yield from _numbers(
                getattr(data, field.name), f"{name}.{field.name}" if name else field.name
            )
    elif isinstance(data, list):
        for index, item in enumerate(data):
            yield from _numbers(item, f"{name}[{index}]")
    elif isinstance(data, float):
        yield name, data


def _check_finite(config: ExperimentConfig) -> None:
    """No NaN or infinity anywhere: Drake and the learner assume finite numbers."""
    for field, value in _numbers(config):
        _check(math.isfinite(value), field, value, "a finite number")


def validate(config: ExperimentConfig) -> ExperimentConfig:
    """Check every field; raise ConfigError naming the first bad one. Returns ``config``."""
    _check_finite(config)
    _check(config.runs >= 1, "runs", config.runs, "at least 1")
    _check(config.episodes >= 1, "episodes", config.episodes, "at least 1")
    _check(config.seed >= 0, "seed", config.seed, "a non-negative integer")
    _check(config.robot in ROBOTS, "robot", config.robot, f"one of {', '.join(ROBOTS)}")
    _check(
        config.max_actions_per_episode >= 13,
        "max_actions_per_episode",
        config.max_actions_per_episode,
        "at least 13 (the shortest solution)",
    )
    _check(config.runs_per_task >= 1, "runs_per_task", config.runs_per_task, "at least 1")
    _check(
        config.robot != "baxter" or min(config.runs, config.runs_per_task) == 1,
        "runs_per_task",
        config.runs_per_task,
        "1 with robot = baxter (one physical robot runs one run at a time: add "
        "--set runs_per_task=1)",
    )
    _check(0.0 < config.learner.alpha <= 1.0, "learner.alpha", config.learner.alpha, "in (0, 1]")
    _check(0.0 <= config.learner.gamma <= 1.0, "learner.gamma", config.learner.gamma, "in [0, 1]")
    _check_probability("learner.epsilon", config.learner.epsilon)
    _check(
        config.learner.algorithm in LEARNING_RULES,
        "learner.algorithm",
        config.learner.algorithm,
        f"one of {', '.join(LEARNING_RULES)}",
    )
    _check_probability("teacher.feedback_probability", config.teacher.feedback_probability)
    _check_probability("teacher.consistency", config.teacher.consistency)
    _check(
        config.teacher.inconsistency in READINGS,
        "teacher.inconsistency",
        config.teacher.inconsistency,
        f"one of {', '.join(READINGS)}",
    )
    _check(
        config.teacher.kind in TEACHER_KINDS,
        "teacher.kind",
        config.teacher.kind,
        f"one of {', '.join(TEACHER_KINDS)}",
    )
    if config.teacher.kind == "human":
        _check_human_teacher(config)
    _check(
        config.hearing.mode in HEARING_MODES,
        "hearing.mode",
        config.hearing.mode,
        f"one of {', '.join(HEARING_MODES)}",
    )
    if config.hearing.sentence_accuracy is not None:
        _check_probability("hearing.sentence_accuracy", config.hearing.sentence_accuracy)
    _check(
        config.hearing.speech in SPEECH_MODES,
        "hearing.speech",
        config.hearing.speech,
        f"one of {', '.join(SPEECH_MODES)}",
    )
    _check(
        len(config.hearing.voices) >= 1 and all(map(is_voice_name, config.hearing.voices)),
        "hearing.voices",
        config.hearing.voices,
        f"a non-empty list of engine:name voices, engine one of {', '.join(VOICE_ENGINES)}",
    )
    _check(
        1 <= config.hearing.noise_draws <= 100,
        "hearing.noise_draws",
        config.hearing.noise_draws,
        "between 1 and 100",
    )
    _check(
        config.hearing.language_model in LANGUAGE_MODELS,
        "hearing.language_model",
        config.hearing.language_model,
        f"one of {', '.join(LANGUAGE_MODELS)}",
    )
    _check_probability("hearing.rejection_threshold", config.hearing.rejection_threshold)
    _check(
        config.affordance.model in AFFORDANCE_MODELS,
        "affordance.model",
        config.affordance.model,
        f"one of {', '.join(AFFORDANCE_MODELS)}",
    )
    if config.affordance.weights:
        _check(
            Path(config.affordance.weights).is_file(),
            "affordance.weights",
            config.affordance.weights,
            "an existing weights file (train one with `apprentice train-affordances`)",
        )
    _check(len(config.setups) >= 1, "setups", config.setups, "a non-empty list")
    names = [s.name for s in config.setups]
    _check(len(set(names)) == len(names), "setups", names, "a list of distinct names")
    for i, setup in enumerate(config.setups):
        field = f"setups[{i}] ({setup.name})"
        _check(
            bool(setup.name) and setup.name.replace("_", "").replace("-", "").isalnum(),
            f"{field}.name",
            setup.name,
            "a name of letters, digits, '_' or '-'",
        )
        if setup.teacher:
            _check(
                setup.microphone in MICROPHONES,
                f"{field}.microphone",
                setup.microphone,
                f"one of {', '.join(MICROPHONES)}",
            )
            _check(
                setup.placement in PLACEMENTS,
                f"{field}.placement",
                setup.placement,
                f"one of {', '.join(PLACEMENTS)}",
            )
    check_station_config(config.baxter, _check)
    return config


def _check_human_teacher(config: ExperimentConfig) -> None:
    human = config.teacher.human
    _check(
        config.runs == 1 and config.runs_per_task == 1,
        "runs",
        config.runs,
        "1 with teacher.kind = human (one person teaches one robot; set runs: 1 and "
        "runs_per_task: 1)",
    )
    _check(
        isinstance(human.pace, (int, float)) and 0 <= human.pace <= 600,
        "teacher.human.pace",
        human.pace,
        "from 0 to 600 seconds",
    )
    _check(
        isinstance(human.correction, (int, float)) and 0 <= human.correction <= 5,
        "teacher.human.correction",
        human.correction,
        "from 0 to 5 seconds",
    )
    _check(
        len(human.channels) >= 1
        and set(human.channels) <= set(HUMAN_CHANNELS)
        and len(set(human.channels)) == len(human.channels),
        "teacher.human.channels",
        human.channels,
        f"a non-empty list of distinct channels among {', '.join(HUMAN_CHANNELS)}",
    )
    if "voice" in human.channels:
        _check(
            bool(human.listen) and Path(human.listen).is_dir(),
            "teacher.human.listen",
            human.listen,
            "an existing folder the voice channel watches for WAV files",
        )


def parse_override(text: str) -> dict:
    """Turn ``section.field=value`` into nested YAML data ``{section: {field: value}}``."""
    if "=" not in text:
        raise ConfigError(f"override {text!r} must look like section.field=value")
    path, raw = text.split("=", 1)
    keys = [k for k in path.strip().split(".") if k]
    if not keys:
        raise ConfigError(f"override {text!r} names no field")
    try:
        value = yaml.safe_load(raw) if raw.strip() else ""
    except yaml.YAMLError as error:
        raise ConfigError(f"override {text!r}: the value is not valid YAML ({error})") from None
    data = value
    for key in reversed(keys):
        data = {key: data}
    return data


def load_config(
    scenario_file: str | Path | None = None, overrides: typing.Sequence[str] = ()
) -> ExperimentConfig:
    """Load a scenario file (or the defaults), apply overrides in order, and validate."""
    config = ExperimentConfig()
    if scenario_file is not None:
        path = Path(scenario_file)
        if not path.is_file():
            raise ConfigError(f"scenario file {str(path)!r} does not exist")
        config = _load_yaml_text(_read_text(path), config, f"scenario file {path}")
    for text in overrides:
        config = _load_yaml_text(yaml.safe_dump(parse_override(text)), config, f"override {text!r}")
    return validate(config)


SCENARIO_LIMIT = 4 * 1024 * 1024
"""The largest scenario file read (bytes): the shipped ones are a few kB; a larger file is
refused by its size before it is read."""


def _read_text(path: Path) -> str:
    try:
        return read_bytes_at_most(path, SCENARIO_LIMIT, "scenario file", ConfigError).decode()
    except UnicodeDecodeError as error:
        raise ConfigError(
            f"scenario file {path}: not UTF-8 text (byte {error.start}); save it as UTF-8"
        ) from None
    except OSError as error:
        raise ConfigError(f"scenario file {path}: cannot be read ({error.strerror})") from None


def _check_sections(data, schema, origin: str, where: str = "") -> None:
    """YAML data for the dataclass ``schema`` must be a mapping, and so must each section and
    each element of a list of sections inside it (Drake's loader asserts rather than saying
    which), and a key that is no field is named with the known ones (as ``--grid`` does)."""
    if not isinstance(data, dict):
        raise ConfigError(
            f"{origin}: {where or 'the file'} must be a mapping of fields "
            f"(field: value), not {data!r}"
        )
    hints = typing.get_type_hints(schema)
    known = [field.name for field in dataclasses.fields(schema)]
    for key, value in data.items():
        if key not in known:
            raise ConfigError(
                f"{origin}: {where or 'the config'} has no field {key!r} (known: "
                f"{', '.join(known)})"
            )
        hint = hints.get(key)
        name = f"{where}.{key}" if where else str(key)
        if dataclasses.is_dataclass(hint):
            _check_sections(value, hint, origin, name)
        elif typing.get_origin(hint) is list and dataclasses.is_dataclass(typing.get_args(hint)[0]):
            if not isinstance(value, list):
                raise ConfigError(f"{origin}: {name} must be a list, not {value!r}")
            for index, element in enumerate(value):
                _check_sections(element, typing.get_args(hint)[0], origin, f"{name}[{index}]")


def _load_yaml_text(text: str, defaults: ExperimentConfig, origin: str) -> ExperimentConfig:
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as error:
        where = getattr(error, "problem_mark", None)
        at = f" at line {where.line + 1}, column {where.column + 1}" if where else ""
        problem = getattr(error, "problem", None) or type(error).__name__
        raise ConfigError(f"{origin}: not valid YAML{at} ({problem})") from None
    if data is None:
        return defaults
    _check_sections(data, ExperimentConfig, origin)
    try:
        return yaml_load_typed(schema=ExperimentConfig, data=text, defaults=defaults)
    except (RuntimeError, ValueError, TypeError) as error:
        message = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise ConfigError(f"{origin}: {message}") from None


def dump_config(config: ExperimentConfig) -> str:
    """The resolved config as YAML text (what ``reproduce`` writes to ``config.yaml``)."""
    return yaml_dump_typed(config)


def load_config_text(text: str) -> ExperimentConfig:
    """A config from YAML text (e.g. a run folder's ``config.yaml``), validated."""
    return validate(_load_yaml_text(text, ExperimentConfig(), "config text"))
