"""Ports that check themselves: wrong messages, unconnected inputs, batches of other sizes and
colliding offsets fail when the Diagram is built (``CheckWiring``) or at the learner's first
decision, naming the systems and the ports; bad parameters and configs are refused by name;
an RL-only learner needs no silent source."""

import dataclasses

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from apprentice.diagrams.cleaning_diagram import (
    MakeCleaningDiagram,
    SimulateUntilDone,
    advise_parameters,
)
from apprentice.diagrams.config import ConfigError, ExperimentConfig, load_config
from apprentice.diagrams.wiring import CheckWiring
from apprentice.systems.affordance.models import load_affordance_answers
from apprentice.systems.affordance.predictor import AffordancePredictor
from apprentice.systems.errors import ParameterError, WiringError
from apprentice.systems.learning.advise import AdviseParameters
from apprentice.systems.learning.learner import Learner
from apprentice.systems.learning.sarsa import SarsaParameters
from apprentice.systems.learning.teacher import Teacher
from apprentice.systems.speech.recognition_channel import RecognitionChannel
from apprentice.systems.task.counter_rng import run_keys
from apprentice.systems.task.messages import Observation
from apprentice.systems.task.symbolic_table import SymbolicTable

PARAMS = SarsaParameters(episodes=2)


def keys(runs):
    return run_keys(0, "rl", range(runs))


def wire(table_runs=3, learner_runs=3, heard="channel", affordances=True, offset=0.5):
    """A hand-built learning Diagram; ``heard``: "channel", "advice" (the teacher's advice
    straight into the learner), None (unconnected) or "deaf" (a learner with no heard input)."""
    builder = DiagramBuilder()
    table = builder.AddNamedSystem("symbolic_table", SymbolicTable(table_runs))
    predictor = builder.AddNamedSystem(
        "affordance_predictor", AffordancePredictor(load_affordance_answers("dmlp", ""))
    )
    learner = builder.AddNamedSystem(
        "learner",
        Learner(PARAMS, keys(learner_runs), offset=offset, listens=heard != "deaf"),
    )
    teacher = builder.AddNamedSystem("teacher", Teacher(AdviseParameters(), keys(learner_runs)))
    builder.Connect(table.GetOutputPort("observation"), teacher.GetInputPort("observation"))
    builder.Connect(table.GetOutputPort("observation"), predictor.GetInputPort("observation"))
    builder.Connect(table.GetOutputPort("observation"), learner.GetInputPort("observation"))
    if affordances:
        builder.Connect(predictor.GetOutputPort("affordances"), learner.GetInputPort("affordances"))
    if heard == "channel":
        channel = builder.AddNamedSystem("channel", RecognitionChannel(0.7, keys(learner_runs)))
        builder.Connect(teacher.GetOutputPort("advice"), channel.GetInputPort("advice"))
        builder.Connect(channel.GetOutputPort("heard"), learner.GetInputPort("heard"))
    elif heard == "advice":
        builder.Connect(teacher.GetOutputPort("advice"), learner.GetInputPort("heard"))
    builder.Connect(learner.GetOutputPort("command"), table.GetInputPort("command"))
    return builder.Build(), learner


def first_decision(diagram):
    Simulator(diagram).AdvanceTo(1.0)


def test_a_correct_hand_built_diagram_passes_the_check_and_runs():
    diagram, learner = wire()
    CheckWiring(diagram)
    first_decision(diagram)


def test_advice_into_heard_names_both_systems_and_ports():
    diagram, _ = wire(heard="advice")
    with pytest.raises(WiringError) as built:
        CheckWiring(diagram)
    message = str(built.value)
    assert "'teacher' (Teacher) port 'advice'" in message
    assert "'learner' (Learner) port 'heard'" in message and "HeardInstruction" in message
    with pytest.raises(WiringError, match="'learner' .*'heard' receives an Advice"):
        first_decision(diagram)


@pytest.mark.parametrize("missing, port", [("heard", "heard"), ("affordances", "affordances")])
def test_an_unconnected_required_input_is_named(missing, port):
    diagram, _ = wire(heard=None) if missing == "heard" else wire(affordances=False)
    pattern = f"'learner' \\(Learner\\) (port|input) '{port}' is not connected"
    with pytest.raises(WiringError, match=pattern):
        CheckWiring(diagram)
    with pytest.raises(WiringError, match=pattern):
        first_decision(diagram)


def test_a_table_of_two_runs_and_a_learner_of_three():
    diagram, _ = wire(table_runs=2, learner_runs=3)
    with pytest.raises(WiringError) as built:
        CheckWiring(diagram)
    message = str(built.value)
    # The first connection checked, the learner's command into the table, names both.
    assert "'learner' (Learner) port 'command'" in message
    assert "'symbolic_table' (SymbolicTable) port 'command'" in message
    assert "carries 3 runs, the input 2" in message
    with pytest.raises(WiringError, match="'symbolic_table' .* batch of 3 runs, but .* steps 2"):
        first_decision(diagram)


def test_colliding_offsets_of_robot_and_learner_are_refused():
    diagram, _ = wire(offset=0.0)
    with pytest.raises(WiringError, match="'symbolic_table'.*'learner'.*offset 0 s"):
        CheckWiring(diagram)
    with pytest.raises(ParameterError, match="offset"):
        Learner(PARAMS, keys(1), period=1.0, offset=1.0)


def test_an_rl_only_learner_needs_no_silent_source():
    diagram, learner = wire(heard="deaf")
    assert not learner.HasInputPort("heard")
    CheckWiring(diagram)
    simulator = Simulator(diagram)
    simulator.AdvanceTo(1000.0)  # the learner ends the simulation after its last episode
    alone = learner.learner_state(learner.GetMyContextFromRoot(simulator.get_context()))
    config = load_config(overrides=["episodes=2", "hearing.mode=channel"])
    with_silent_teacher = SimulateUntilDone(MakeCleaningDiagram(config, "rl", range(3)))
    assert alone.all_done()
    assert np.array_equal(alone.episode_actions, with_silent_teacher.episode_actions)


@pytest.mark.parametrize("bad", [np.array([0.5, 1.0]), np.array([-1, 2]), [], [[1, 2]]])
def test_keys_are_validated(bad):
    with pytest.raises(ParameterError, match="keys must be .* counter_rng.run_keys"):
        Learner(PARAMS, bad)
    with pytest.raises(ParameterError, match="Teacher: keys"):
        Teacher(AdviseParameters(), bad)
    with pytest.raises(ParameterError, match="RecognitionChannel: keys"):
        RecognitionChannel(0.9, bad)


def test_the_learner_refuses_what_is_not_its_parameters_or_a_rule():
    with pytest.raises(ParameterError, match="params must be a SarsaParameters"):
        Learner({"alpha": 0.3}, keys(1))
    with pytest.raises(ParameterError, match="rule must be a LearningRule"):
        Learner(PARAMS, keys(1), rule="q_learning")


@pytest.mark.parametrize(
    "field, value",
    [("alpha", -1.0), ("epsilon", 3.0), ("gamma", 1.5), ("episodes", 0), ("max_actions", 0)],
)
def test_sarsa_parameters_are_validated(field, value):
    with pytest.raises(ParameterError, match=f"SarsaParameters.{field} = "):
        SarsaParameters(**{field: value})


def test_advise_parameters_are_validated():
    with pytest.raises(ParameterError, match="feedback_probability = 1.5"):
        AdviseParameters(feedback_probability=1.5)
    with pytest.raises(ParameterError, match="inconsistency = 'sometimes'"):
        AdviseParameters(inconsistency="sometimes")


@pytest.mark.parametrize(
    "change, field",
    [
        (lambda c: setattr(c.teacher, "feedback_probability", 1.5), "teacher.feedback_probability"),
        (lambda c: setattr(c, "robot", "ur5"), "robot"),
        (lambda c: setattr(c.hearing, "mode", "telepathy"), "hearing.mode"),
        (lambda c: setattr(c, "episodes", 0), "episodes"),
        (lambda c: setattr(c.learner, "algorithm", "dqn"), "learner.algorithm"),
    ],
)
def test_make_cleaning_diagram_validates_its_config(change, field):
    config = ExperimentConfig()
    change(config)
    with pytest.raises(ConfigError, match=f"^{field} = "):
        MakeCleaningDiagram(config, "irl_pro1_1m", range(2))


def test_advise_parameters_of_a_config_are_the_teachers():
    config = dataclasses.replace(ExperimentConfig())
    assert advise_parameters(config, config.setup("rl")).enabled is False


def test_the_teacher_checks_its_observation_at_its_first_advice():
    teacher = Teacher(AdviseParameters(), keys(3))
    context = teacher.CreateDefaultContext()
    teacher.get_input_port().FixValue(context, Observation.initial(2, 0))
    with pytest.raises(WiringError, match="'.*' \\(Teacher\\) input 'observation' .* 2 runs"):
        teacher.get_output_port().Eval(context)
