"""The grid of a parameter sweep: ``--grid FIELD=v1,v2,...`` options parsed into axes, and
the points of their Cartesian product, each a validated config of its own.

A field is any single-valued config field by its dotted path (``learner.epsilon``,
``teacher.consistency``, ``hearing.sentence_accuracy``, ``runs_per_task``...), or a field of
the swept set-up as ``setup.<field>`` (``setup.microphone``, ``setup.placement``). Short
names: ``L`` (teacher.feedback_probability), ``C`` (teacher.consistency) and ``mic``, whose
values are ``microphone:placement`` pairs such as ``snowflake:1m``.

Every point keeps the set-up's name, so its runs draw the same random numbers at every point
(counter_rng keys a run by seed, set-up name and run index): points differ only by the swept
values, and the point equal to the scenario gives exactly the numbers of ``reproduce``.
"""

from __future__ import annotations

import copy
import dataclasses
import itertools
import math
import typing

import yaml

from apprentice.diagrams.config import (
    ConfigError,
    ExperimentConfig,
    SetupConfig,
    dump_config,
    load_config_text,
)
from apprentice.systems.errors import UsageError

ALIASES = {
    "L": ("teacher.feedback_probability",),
    "C": ("teacher.consistency",),
    "mic": ("setup.microphone", "setup.placement"),
}
"""Short axis names and the config fields they set."""

SETUP_PREFIX = "setup."


@dataclasses.dataclass(frozen=True)
class Axis:
    """One ``--grid`` option: its name as typed, the fields it sets, and its values (one tuple
    per value, aligned with ``fields``; the text as typed in ``labels``)."""

    name: str
    fields: tuple[str, ...]
    values: tuple[tuple, ...]
    labels: tuple[str, ...]


@dataclasses.dataclass(frozen=True)
class Point:
    """One point of the grid: its number, its values by field, a label, and its config."""

    index: int
    values: dict[str, object]
    label: str
    config: ExperimentConfig
    config_text: str


@dataclasses.dataclass(frozen=True)
class Grid:
    """The swept set-up and the axes; ``points`` enumerates their product (last axis
    fastest)."""

    setup: str
    axes: tuple[Axis, ...]

    @property
    def fields(self) -> list[str]:
        """Every swept field, in axis order: the columns the result tables add."""
        return [field for axis in self.axes for field in axis.fields]

    @property
    def size(self) -> int:
        """How many points the grid has."""
        return math.prod(len(axis.values) for axis in self.axes)

    def axis_of(self, field: str) -> Axis | None:
        """The axis that sweeps ``field``, if any."""
        return next((axis for axis in self.axes if field in axis.fields), None)

    def describe(self) -> str:
        """The grid as YAML text, recorded in a sweep's run folder (``grid.yaml``)."""
        return yaml.safe_dump(
            {
                "setup": self.setup,
                "axes": [
                    {
                        "name": axis.name,
                        "fields": list(axis.fields),
                        "values": [
                            list(value) if len(value) > 1 else value[0] for value in axis.values
                        ],
                    }
                    for axis in self.axes
                ],
            },
            sort_keys=False,
        )

    def points(self, base: ExperimentConfig) -> list[Point]:
        """Every point's config: ``base`` with the point's values, validated (and, on the
        speech path, with its speech pool checked), so a bad point fails before any work."""
        base_data = yaml.safe_load(dump_config(base))
        points = []
        combos = itertools.product(*(range(len(axis.values)) for axis in self.axes))
        for index, combo in enumerate(combos):
            data = copy.deepcopy(base_data)
            for axis, choice in zip(self.axes, combo):
                for field, value in zip(axis.fields, axis.values[choice]):
                    _assign(data, field, value)
            label = " ".join(
                f"{axis.name}={axis.labels[choice]}" for axis, choice in zip(self.axes, combo)
            )
            try:
                config = load_config_text(yaml.safe_dump(data))
                if config.hearing.mode == "speech":
                    from apprentice.diagrams.speech_settings import check_speech_hearing

                    check_speech_hearing(config)
            except ConfigError as error:
                message = str(error).removeprefix("config text: ")
                raise UsageError(f"--grid point {label}: {message}") from None
            values = {field: read_field(config, field) for field in self.fields}
            points.append(
                Point(
                    index=index,
                    values=values,
                    label=label,
                    config=config,
                    config_text=dump_config(config),
                )
            )
        return points


def parse_grid(options: typing.Sequence[str], setup: str) -> Grid:
    """Axes from ``--grid`` options; UsageError naming the option and value when one is bad."""
    if not options:
        raise UsageError("give at least one --grid FIELD=v1,v2,... (e.g. --grid L=0,0.2,1)")
    axes = [parse_axis(option) for option in options]
    seen: dict[str, str] = {}
    for axis in axes:
        for field in axis.fields:
            if field in seen:
                raise UsageError(
                    f"--grid {axis.name} and --grid {seen[field]} both sweep "
                    f"{field}; give each field once"
                )
            seen[field] = axis.name
    return Grid(setup=setup, axes=tuple(axes))


def parse_axis(option: str) -> Axis:
    """One ``--grid NAME=v1,v2,...`` option as an Axis."""
    if "=" not in option:
        raise UsageError(
            f"--grid {option!r} must look like FIELD=v1,v2,... "
            f"(e.g. L=0,0.2,1 or learner.epsilon=0.1,0.2)"
        )
    name, raw = (part.strip() for part in option.split("=", 1))
    fields = ALIASES.get(name, (name,))
    for field in fields:
        check_field(field, name)
    labels = tuple(text.strip() for text in raw.split(","))
    if not raw.strip() or any(not text for text in labels):
        raise UsageError(
            f"--grid {name}={raw}: give a comma-separated list of values without empty ones"
        )
    values = tuple(_parse_value(name, fields, text) for text in labels)
    if len(set(values)) != len(values):
        raise UsageError(f"--grid {name}={raw}: a value is repeated; give each once")
    return Axis(name=name, fields=fields, values=values, labels=labels)


def _parse_value(name: str, fields: tuple[str, ...], text: str) -> tuple:
    if len(fields) == 1:
        try:
            value = yaml.safe_load(text)
        except yaml.YAMLError:
            raise UsageError(f"--grid {name}: value {text!r} is not a number or word") from None
        if isinstance(value, (list, dict)) or value is None:
            raise UsageError(f"--grid {name}: value {text!r} is not a single number or word")
        return (value,)
    parts = tuple(part.strip() for part in text.split(":"))
    if len(parts) != len(fields) or not all(parts):
        example = ":".join(field.rsplit(".", 1)[-1] for field in fields)
        raise UsageError(f"--grid {name}: value {text!r} must be {example} (e.g. snowflake:1m)")
    return parts


def check_field(field: str, option_name: str) -> None:
    """Raise UsageError unless ``field`` names a single-valued config field."""
    if field.startswith(SETUP_PREFIX):
        schema, keys, where = SetupConfig, field[len(SETUP_PREFIX) :].split("."), "the set-up"
        if keys == ["name"]:
            raise UsageError(
                f"--grid {option_name}: the set-up's name cannot be swept (it "
                f"keys the runs' random numbers); use --setup to choose it"
            )
    else:
        schema, keys, where = ExperimentConfig, field.split("."), "the config"
    for depth, key in enumerate(keys):
        known = {f.name: f for f in dataclasses.fields(schema)}
        if key not in known:
            raise UsageError(
                f"--grid {option_name}: {where} has no field {key!r} (known: {', '.join(known)})"
            )
        kind = known[key].type
        if depth < len(keys) - 1:
            if not dataclasses.is_dataclass(kind):
                raise UsageError(f"--grid {option_name}: {key!r} has no fields under it")
            schema, where = kind, key
        elif dataclasses.is_dataclass(kind):
            raise UsageError(
                f"--grid {option_name}: {field} is a section; sweep one of its "
                f"fields ({', '.join(f.name for f in dataclasses.fields(kind))})"
            )
        elif typing.get_origin(kind) in (list, tuple):
            raise UsageError(
                f"--grid {option_name}: {field} is a list, not a single value; "
                f"a grid sweeps one number or word per point"
            )


def _assign(data: dict, field: str, value) -> None:
    """Set ``field`` in config YAML data (``setup.*`` sets the one set-up of the sweep)."""
    if field.startswith(SETUP_PREFIX):
        (setup,) = data["setups"]
        setup[field[len(SETUP_PREFIX) :]] = value
        return
    *sections, key = field.split(".")
    for section in sections:
        data = data.setdefault(section, {})
    data[key] = value


def read_field(config: ExperimentConfig, field: str):
    """The value of ``field`` in ``config`` (``setup.*`` from its one set-up)."""
    if field.startswith(SETUP_PREFIX):
        (setup,) = config.setups
        target, path = setup, field[len(SETUP_PREFIX) :]
    else:
        target, path = config, field
    for key in path.split("."):
        target = getattr(target, key)
    return target


def swept_setup(config: ExperimentConfig, name: str | None) -> str:
    """The set-up a sweep varies: ``name``, or the scenario's first with a teacher."""
    if name is not None:
        try:
            return config.setup(name).name
        except ConfigError as error:
            raise UsageError(f"--setup: {error}") from None
    for setup in config.setups:
        if setup.teacher:
            return setup.name
    return config.setups[0].name


def format_value(value) -> str:
    """A swept value as a table cell: ``true``/``false``, floats in full (``0.1``), text."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value) if isinstance(value, float) else str(value)
