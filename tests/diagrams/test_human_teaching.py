"""A person in the teacher's place: the learning Diagram with ``teacher.kind: human``."""

import numpy as np
import pytest

from apprentice.diagrams.cleaning_diagram import MakeCleaningDiagram, SimulateUntilDone
from apprentice.diagrams.config import ConfigError, SetupConfig, load_config
from apprentice.systems.learning.advice_channels import ScriptedPerson
from apprentice.systems.learning.human_teacher import HumanAdvice
from apprentice.systems.task.messages import HeardInstruction
from apprentice.systems.task.task_model import (
    AFFORDED,
    DISTANCE_TO_FINAL,
    DROP_CUP,
    FINAL,
    START,
    TRANSITIONS,
)


def human_config(episodes, seed=0, **human):
    overrides = [
        "teacher.kind=human",
        "runs=1",
        "runs_per_task=1",
        f"episodes={episodes}",
        f"seed={seed}",
        "teacher.human.pace=0",
        "teacher.human.channels=[scripted]",
    ]
    config = load_config(None, overrides + [f"teacher.human.{k}={v}" for k, v in human.items()])
    config.setups = [SetupConfig(name="teach")]
    return config


def teach(config, channels):
    cleaning = MakeCleaningDiagram(config, "teach", [0], human={"channels": channels})
    teacher = cleaning.diagram.GetSubsystemByName("human_teacher")
    return SimulateUntilDone(cleaning), teacher


def greedy_actions(q, limit=100):
    """Actions the greedy policy of ``q`` takes from START (ties: the first action)."""
    state, actions = START, 0
    while state != FINAL and actions < limit:
        state = TRANSITIONS[state, int(np.argmax(np.where(AFFORDED[state], q[state], -np.inf)))]
        actions += 1
    return actions


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_person_advising_the_optimal_action_teaches_the_13_action_policy(seed):
    state, teacher = teach(human_config(12, seed), [ScriptedPerson()])
    assert greedy_actions(state.q[0]) == 13
    # The learner followed every piece of advice, and the records say so.
    records = teacher.desk.records
    assert len(records) == state.advice_heard[0] == state.advice_followed[0] > 0
    assert all(record.followed for record in records)
    assert state.advice_correct[0] == state.advice_followed[0]
    # Only the first action of an episode is the learner's own; the rest is a shortest path.
    worst_start = max(
        1 + DISTANCE_TO_FINAL[TRANSITIONS[START, a]] for a in np.flatnonzero(AFFORDED[START])
    )
    assert (state.episode_actions[0] <= worst_start).all()


def test_advice_that_is_not_afforded_is_logged_and_not_followed():
    class DropCup:
        name = "test"

        def poll(self, robot_state):
            if robot_state is None:
                return []
            return [
                HumanAdvice(channel=self.name, said="drop the cup", action=DROP_CUP, confidence=0.9)
            ]

        def close(self):
            pass

    # Dropping the cup wherever it is held makes episodes long: cut them at 300 actions.
    config = human_config(2)
    config.max_actions_per_episode = 300
    state, teacher = teach(config, [DropCup()])
    records = teacher.desk.records
    followed = [r for r in records if r.followed]
    assert len(followed) == state.advice_followed[0]
    cut = [r for r in records if r.note == "the episode was cut at its action limit"]
    assert len(cut) == 2
    records = [r for r in records if r not in cut]
    assert state.advice_heard[0] == len(records)
    for record in records:
        held_cup = "held=cup" in record.state and "hand=home" not in record.state
        assert record.followed == held_cup
        assert record.note == (
            "" if held_cup else "not afforded here: the learner chose its own action"
        )


def test_the_teacher_speaks_the_hearing_message():
    config = human_config(1)
    cleaning = MakeCleaningDiagram(config, "teach", [0], human={"channels": [ScriptedPerson()]})
    teacher = cleaning.diagram.GetSubsystemByName("human_teacher")
    context = teacher.CreateDefaultContext()
    assert isinstance(teacher.GetOutputPort("heard").Allocate().get_value(), HeardInstruction)
    assert (
        cleaning.learner.GetInputPort("heard").Allocate().get_value().__class__ is HeardInstruction
    )
    assert context is not None


def test_a_human_teacher_config_is_checked():
    with pytest.raises(ConfigError, match="teacher.human.pace"):
        human_config(1, pace=-1)
    with pytest.raises(ConfigError, match="teacher.human.channels"):
        human_config(1, channels="[telepathy]")
    with pytest.raises(ConfigError, match="teacher.human.listen"):
        human_config(1, channels="[voice]", listen="/no/such/folder")
    with pytest.raises(ConfigError, match="runs"):
        load_config(None, ["teacher.kind=human", "runs=3"])
    with pytest.raises(ConfigError, match="teacher.kind"):
        load_config(None, ["teacher.kind=oracle"])


@pytest.mark.slow
@pytest.mark.baxter
def test_a_person_advising_the_optimal_action_teaches_the_baxter_too():
    config = human_config(13)
    config.robot = "baxter"
    state, teacher = teach(config, [ScriptedPerson()])
    assert state.episode_rewards[0].tolist() == [1.0] * 13
    assert greedy_actions(state.q[0]) == 13
    assert all(record.followed for record in teacher.desk.records)
