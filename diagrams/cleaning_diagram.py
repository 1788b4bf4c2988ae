"""``MakeCleaningDiagram``: the paper's three modules wired into one Drake Diagram.

    robot (SymbolicTable | Baxter station) --observation--> affordance predictor, teacher, learner
    teacher --advice--> hearing (recognition channel | speech path) --heard--> learner
    affordance predictor --affordances--> learner --command--> robot

One Diagram steps a batch of independent runs of one set-up at once (vectorised inside the
systems); the symbolic robot executes at the start of each decision period and the learner
decides at mid-period, so each reads the other's newest output and no system sees a stale one.
"""

from __future__ import annotations

import dataclasses
import typing

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Context, Diagram, DiagramBuilder

from apprentice.diagrams.config import ROBOTS, ConfigError, ExperimentConfig, SetupConfig, validate
from apprentice.diagrams.run_until import AdvanceUntilDone, episode_time_bound
from apprentice.diagrams.wiring import CheckWiring
from apprentice.models.paper_numbers import sentence_accuracy
from apprentice.systems.affordance.models import load_affordance_answers
from apprentice.systems.affordance.predictor import AffordancePredictor
from apprentice.systems.learning.advise import AdviseParameters
from apprentice.systems.learning.learner import Learner
from apprentice.systems.learning.learning_rules import LearningRule, MakeLearningRule
from apprentice.systems.learning.sarsa import SarsaParameters, SarsaState
from apprentice.systems.learning.teacher import Teacher
from apprentice.systems.speech.recognition_channel import RecognitionChannel
from apprentice.systems.task import counter_rng
from apprentice.systems.task.message_vectors import ObservationToVector
from apprentice.systems.task.symbolic_table import SymbolicTable

SYMBOLIC_PERIOD = 1.0
"""One decision per simulated second with the symbolic robot (time has no physical meaning)."""


@dataclasses.dataclass
class CleaningDiagram:
    """A built Diagram and the handles needed to run it and read its results."""

    diagram: Diagram
    learner: Learner
    setup: SetupConfig
    run_indices: np.ndarray
    decision_period: float
    time_bound: float
    """A simulated time by which every run has surely finished (a bug if not)."""
    on_termination: typing.Callable | None = None
    """The robot's handler of an early return of ``AdvanceTo`` (``RobotPorts``)."""


def sarsa_parameters(config: ExperimentConfig) -> SarsaParameters:
    """The learner's parameters from a config."""
    return SarsaParameters(
        alpha=config.learner.alpha,
        gamma=config.learner.gamma,
        epsilon=config.learner.epsilon,
        episodes=config.episodes,
        max_actions=config.max_actions_per_episode,
    )


def learning_rule(config: ExperimentConfig) -> LearningRule:
    """The learner's rule named by ``learner.algorithm``."""
    return MakeLearningRule(config.learner.algorithm)


def advise_parameters(config: ExperimentConfig, setup: SetupConfig) -> AdviseParameters:
    """The teacher's parameters for a set-up (disabled for RL alone)."""
    return AdviseParameters(
        feedback_probability=config.teacher.feedback_probability,
        consistency=config.teacher.consistency,
        inconsistency=config.teacher.inconsistency,
        enabled=setup.teacher,
    )


def channel_accuracy(config: ExperimentConfig, setup: SetupConfig) -> float:
    """The sentence accuracy of a set-up's recognition channel (Table II unless overridden)."""
    if config.hearing.sentence_accuracy is not None:
        return float(config.hearing.sentence_accuracy)
    if not setup.teacher:
        return 1.0
    return sentence_accuracy(setup.microphone, setup.placement)


def setup_run_keys(
    config: ExperimentConfig, setup: SetupConfig, run_indices: typing.Sequence[int]
) -> np.ndarray:
    """The counter_rng keys of the given runs of a set-up (from the config's one seed)."""
    return counter_rng.run_keys(config.seed, setup.name, run_indices)


def _add_hearing(
    builder: DiagramBuilder, config: ExperimentConfig, setup: SetupConfig, keys: np.ndarray
):
    """Add the hearing systems; return their "advice" input and "heard" output ports."""
    if config.hearing.mode == "speech" and setup.teacher:
        from apprentice.diagrams.speech_hearing import AddSpeechHearing

        return AddSpeechHearing(builder, config, setup, keys)
    channel = builder.AddNamedSystem(
        "recognition_channel", RecognitionChannel(channel_accuracy(config, setup), keys)
    )
    return channel.GetInputPort("advice"), channel.GetOutputPort("heard")


class RobotPorts(typing.NamedTuple):
    """What a builder needs of the robot it added."""

    command: typing.Any
    """The robot's "command" input port."""
    observation: typing.Any
    """Its "observation" output port."""
    period: float
    """The decision period at which a learner or policy looks for fresh observations."""
    action_time: float
    """The longest an action can take (simulated s), for the runs' time bound."""
    on_termination: typing.Callable | None = None
    """Called with the root context when the robot ended ``AdvanceTo`` early (the Baxter's
    RESET); returns whether it handled it. None for a robot that never does."""


def AddRobot(
    builder: DiagramBuilder,
    config: ExperimentConfig,
    runs: int,
    meshcat,
    keys: np.ndarray | None = None,
) -> RobotPorts:
    """Add the robot chosen by ``config.robot`` (the symbolic table, drawn in ``meshcat`` when
    one is given, or the Baxter station for one run, whose OMPL plans are seeded from
    ``keys[0]``, the run's key)."""
    if config.robot not in ROBOTS:
        raise ConfigError(f"robot = {config.robot!r} is invalid: it must be one of {ROBOTS}")
    if config.robot == "baxter":
        if runs != 1:
            raise ConfigError(
                f"the Baxter station is one physical robot: it runs one run at a "
                f"time, not {runs} (set runs_per_task: 1)"
            )
        from apprentice.diagrams.baxter_station import AddBaxterRobot

        key = (
            int(keys[0])
            if keys is not None
            else int(counter_rng.run_keys(config.seed, "baxter", [0])[0])
        )
        return RobotPorts(*AddBaxterRobot(builder, config, key, meshcat=meshcat))
    robot = builder.AddNamedSystem(
        "symbolic_table", SymbolicTable(runs, period=SYMBOLIC_PERIOD, offset=0.0)
    )
    if meshcat is not None:
        from apprentice.systems.task.table_drawing import TableDrawing

        drawing = builder.AddNamedSystem(
            "table_drawing", TableDrawing(meshcat, SYMBOLIC_PERIOD, SYMBOLIC_PERIOD / 8)
        )
        builder.Connect(robot.GetOutputPort("observation"), drawing.GetInputPort("observation"))
    return RobotPorts(
        robot.GetInputPort("command"),
        robot.GetOutputPort("observation"),
        SYMBOLIC_PERIOD,
        SYMBOLIC_PERIOD,
    )


EXPORTED_OUTPUTS = (
    "observation",
    "observation_vector",
    "affordances",
    "heard",
    "command",
    "episode_results",
)
"""The output ports of a cleaning Diagram (with a teacher inside, also "advice"): the robot's
observation (an ``Observation``, and as a vector, ``message_vectors.OBSERVATION_FIELDS``), the
affordances and the instruction the learner hears, its command, and its episodes as a vector
(``learner.EPISODE_RESULTS``). Drake's ``LogVectorOutput`` logs the two vectors."""


def MakeCleaningDiagram(
    config: ExperimentConfig,
    setup_name: str,
    run_indices: typing.Sequence[int],
    meshcat=None,
    human: dict | None = None,
    own_teacher: bool = False,
) -> CleaningDiagram:
    """Build the Diagram that steps the given runs of one set-up of ``config``.

    ``config`` is validated first (as ``load_config`` does: a bad value is a ConfigError naming
    its field), and the built Diagram's wiring is checked (``wiring.CheckWiring``). Its
    outputs are ``EXPORTED_OUTPUTS``, in the manner of the manipulation course's
    ``MakeHardwareStation``.

    The learner asks the answers of the config's affordance weights (``affordance.model``,
    ``affordance.weights``; ``models.load_affordance_answers``: no torch while the table cached
    beside the weights is fresh); its learning rule is ``learner.algorithm``.

    With ``config.teacher.kind == "human"`` a ``HumanTeacher`` takes the teacher's and the
    hearing's place (and relays the robot's observation to the learner and the affordance
    predictor, see its docstring); ``human`` passes keyword arguments to ``AddHumanTeacher``
    (its channels, an ``announce`` callback for the terminal). With ``own_teacher`` there is
    no teacher nor hearing inside: the learner's "heard" input is the Diagram's input "heard",
    for a teacher of your own around it (it reads the "observation" output).
    """
    validate(config)
    setup = config.setup(setup_name)
    run_indices = np.asarray(run_indices, dtype=np.int64)
    keys = setup_run_keys(config, setup, run_indices)
    builder = DiagramBuilder()
    robot = AddRobot(builder, config, len(keys), meshcat, keys)
    command_in, observation_out, period = robot.command, robot.observation, robot.period
    answers = load_affordance_answers(config.affordance.model, config.affordance.weights)
    affordances = builder.AddNamedSystem("affordance_predictor", AffordancePredictor(answers))
    # A person's session stops by its own monitor, after the teacher's desk has seen the last
    # step (see Learner); every other Diagram is ended by the learner's last decision.
    taught_by_a_person = config.teacher.kind == "human"
    learner = builder.AddNamedSystem(
        "learner",
        Learner(
            sarsa_parameters(config),
            keys,
            period=period,
            offset=period / 2,
            ends_simulation=not taught_by_a_person,
            rule=learning_rule(config),
        ),
    )
    seen_out = observation_out
    if own_teacher:
        builder.ExportInput(learner.GetInputPort("heard"), "heard")
        heard_out = None
    elif taught_by_a_person:
        from apprentice.diagrams.human_teaching import AddHumanTeacher

        teacher = AddHumanTeacher(builder, config, period, meshcat, **(human or {}))
        builder.Connect(learner.GetOutputPort("command"), teacher.GetInputPort("command"))
        builder.Connect(observation_out, teacher.GetInputPort("observation"))
        heard_out = teacher.GetOutputPort("heard")
        seen_out = teacher.GetOutputPort("observation")  # what the person has had a say on
    else:
        teacher = builder.AddNamedSystem("teacher", Teacher(advise_parameters(config, setup), keys))
        advice_in, heard_out = _add_hearing(builder, config, setup, keys)
        builder.Connect(teacher.GetOutputPort("advice"), advice_in)
        builder.Connect(observation_out, teacher.GetInputPort("observation"))
        builder.ExportOutput(teacher.GetOutputPort("advice"), "advice")
    vector = builder.AddNamedSystem("observation_vector", ObservationToVector(len(keys)))
    builder.Connect(observation_out, vector.GetInputPort("observation"))
    builder.Connect(seen_out, affordances.GetInputPort("observation"))
    builder.Connect(seen_out, learner.GetInputPort("observation"))
    builder.Connect(affordances.GetOutputPort("affordances"), learner.GetInputPort("affordances"))
    if heard_out is not None:
        builder.Connect(heard_out, learner.GetInputPort("heard"))
        builder.ExportOutput(heard_out, "heard")
    builder.Connect(learner.GetOutputPort("command"), command_in)
    builder.ExportOutput(observation_out, "observation")
    builder.ExportOutput(vector.GetOutputPort("observation_vector"), "observation_vector")
    builder.ExportOutput(affordances.GetOutputPort("affordances"), "affordances")
    builder.ExportOutput(learner.GetOutputPort("command"), "command")
    builder.ExportOutput(learner.GetOutputPort("episode_results"), "episode_results")
    diagram = CheckWiring(builder.Build())
    diagram.set_name(f"cleaning_{setup.name}")
    return CleaningDiagram(
        diagram=diagram,
        learner=learner,
        setup=setup,
        run_indices=run_indices,
        decision_period=period,
        time_bound=episode_time_bound(
            config.episodes, config.max_actions_per_episode, robot.action_time
        ),
        on_termination=robot.on_termination,
    )


def SimulateUntilDone(
    cleaning: CleaningDiagram, on_step: typing.Callable[[Context], None] | None = None
) -> SarsaState:
    """Run the Diagram until every run has finished its episodes; return the learner state.

    The learner ends the simulation at the decision that ends the last episode (or, in a
    person's session, a monitor after that step). ``on_step`` (if given) sees the learner's
    context after every step (``AdvanceUntilDone``), e.g. to show progress.
    """
    simulator = Simulator(cleaning.diagram)
    learner = cleaning.learner
    AdvanceUntilDone(
        simulator,
        learner,
        lambda context: learner.learner_state(context).all_done(),
        cleaning.time_bound,
        on_step=on_step,
        on_termination=cleaning.on_termination,
        ends_itself=learner.ends_simulation,
    )
    return learner.learner_state(learner.GetMyContextFromRoot(simulator.get_context()))
