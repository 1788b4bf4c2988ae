"""The cleaning Diagram's exported ports, in the manner of ``MakeHardwareStation``: Drake's
``LogVectorOutput`` logs a run's observations and episodes, and a teacher of one's own wired
around the Diagram teaches as the one inside does."""

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from apprentice.diagrams.cleaning_diagram import (
    EXPORTED_OUTPUTS,
    MakeCleaningDiagram,
    SimulateUntilDone,
    advise_parameters,
    channel_accuracy,
    setup_run_keys,
)
from apprentice.diagrams.config import load_config
from apprentice.diagrams.wiring import CheckWiring
from apprentice.systems.learning.learner import EPISODE_RESULTS
from apprentice.systems.learning.teacher import Teacher
from apprentice.systems.speech.recognition_channel import RecognitionChannel
from apprentice.systems.task.message_vectors import OBSERVATION_FIELDS
from apprentice.systems.task.task_model import FINAL

CONFIG = load_config(overrides=["episodes=3", "hearing.mode=channel"])
RUNS = 2


def block(vector, fields, name):
    """One field's block (one row per run) of a logged vector (fields x runs, samples)."""
    index = fields.index(name)
    return vector[index * RUNS : (index + 1) * RUNS]


def test_the_diagram_exports_the_ports_a_user_connects_to():
    diagram = MakeCleaningDiagram(CONFIG, "irl_pro1_1m", range(RUNS)).diagram
    names = {diagram.get_output_port(i).get_name() for i in range(diagram.num_output_ports())}
    assert names == {*EXPORTED_OUTPUTS, "advice"}


def test_log_vector_output_logs_a_run():
    cleaning = MakeCleaningDiagram(CONFIG, "irl_pro1_1m", range(RUNS))
    builder = DiagramBuilder()
    inner = builder.AddNamedSystem("cleaning", cleaning.diagram)
    observations = LogVectorOutput(inner.GetOutputPort("observation_vector"), builder, 0.5)
    episodes = LogVectorOutput(inner.GetOutputPort("episode_results"), builder, 0.5)
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(cleaning.time_bound)
    simulator.get_system().ForcedPublish(simulator.get_context())  # the last decision's sample
    learner = cleaning.learner.learner_state(
        cleaning.learner.GetMyContextFromRoot(simulator.get_context())
    )
    assert learner.all_done()
    seen = observations.FindLog(simulator.get_context()).data()
    results = episodes.FindLog(simulator.get_context()).data()
    assert seen.shape[0] == len(OBSERVATION_FIELDS) * RUNS
    assert results.shape[0] == len(EPISODE_RESULTS) * RUNS
    # Every episode ends in FINAL with reward 1, once per episode of each run.
    state, reward = (
        block(seen, OBSERVATION_FIELDS, "state"),
        block(seen, OBSERVATION_FIELDS, "reward"),
    )
    assert set(np.unique(reward[state == FINAL])) == {1.0}
    finished = block(results, EPISODE_RESULTS, "episodes")
    assert finished[:, 0].tolist() == [0, 0] and finished[:, -1].tolist() == [3, 3]
    # Each episode's length is logged when its episode count steps up.
    last = block(results, EPISODE_RESULTS, "last_actions")
    for run in range(RUNS):
        ends = np.flatnonzero(np.diff(finished[run]) > 0) + 1
        assert last[run, ends].tolist() == learner.episode_actions[run].tolist()


def test_a_teacher_of_ones_own_around_the_diagram_teaches_as_the_one_inside():
    setup = CONFIG.setup("irl_pro1_1m")
    keys = setup_run_keys(CONFIG, setup, range(RUNS))
    cleaning = MakeCleaningDiagram(CONFIG, "irl_pro1_1m", range(RUNS), own_teacher=True)
    builder = DiagramBuilder()
    inner = builder.AddNamedSystem("cleaning", cleaning.diagram)
    teacher = builder.AddNamedSystem("my_teacher", Teacher(advise_parameters(CONFIG, setup), keys))
    channel = builder.AddNamedSystem(
        "my_channel", RecognitionChannel(channel_accuracy(CONFIG, setup), keys)
    )
    builder.Connect(inner.GetOutputPort("observation"), teacher.GetInputPort("observation"))
    builder.Connect(teacher.GetOutputPort("advice"), channel.GetInputPort("advice"))
    builder.Connect(channel.GetOutputPort("heard"), inner.GetInputPort("heard"))
    simulator = Simulator(CheckWiring(builder.Build()))
    simulator.AdvanceTo(cleaning.time_bound)
    outside = cleaning.learner.learner_state(
        cleaning.learner.GetMyContextFromRoot(simulator.get_context())
    )
    inside = SimulateUntilDone(MakeCleaningDiagram(CONFIG, "irl_pro1_1m", range(RUNS)))
    assert outside.advice_followed.sum() > 0
    assert np.array_equal(outside.episode_actions, inside.episode_actions)
    assert np.array_equal(outside.q, inside.q)
