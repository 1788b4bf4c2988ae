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
    STATES,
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
    # The learner followed every piece of advice, on the decision it was given for.
    records = teacher.desk.records
    assert len(records) == state.advice_heard[0] == state.advice_followed[0] > 0
    assert all(record.followed for record in records)
    assert all(record.applied_to == record.for_decision for record in records)
    decisions = teacher.desk.log.decisions
    assert len(decisions) == state.episode_actions[0].sum()
    assert [d.advice_applied for d in decisions if d.advice_applied != ""] == [
        r.advice for r in records
    ]
    assert state.advice_correct[0] == state.advice_followed[0]
    # Only the first action of an episode is the learner's own; the rest is a shortest path.
    worst_start = max(
        1 + DISTANCE_TO_FINAL[TRANSITIONS[START, a]] for a in np.flatnonzero(AFFORDED[START])
    )
    assert (state.episode_actions[0] <= worst_start).all()


def test_advice_that_is_not_afforded_is_logged_and_not_followed():
    class DropCup:
        name = "test"

        reaction_floor = 0.0

        def __init__(self):
            self.advised = 0

        def poll(self, view):
            if not view.waiting or view.decision == self.advised:
                return []
            self.advised = view.decision
            return [
                HumanAdvice(channel="typed", said="drop the cup", action=DROP_CUP, confidence=0.9)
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
    assert state.advice_heard[0] == len(records)
    # No decision is shown past the episode limit: the learner ends the episode there.
    assert [e for e in teacher.desk.log.events if e[1] == "episode_end"][0][2] == (
        "episode 1 cut at 300 actions"
    )
    state_of = {d.decision: STATES[d.state] for d in teacher.desk.log.decisions}
    for record in records:
        shown = state_of[record.applied_to]
        held_cup = shown.held == "cup" and shown.hand != "home"
        assert record.fate == ("followed" if held_cup else "impossible")


def test_the_teacher_speaks_the_hearing_message():
    config = human_config(1)
    cleaning = MakeCleaningDiagram(config, "teach", [0], human={"channels": [ScriptedPerson()]})
    teacher = cleaning.diagram.GetSubsystemByName("human_teacher")
    context = teacher.CreateDefaultContext()
    heard = teacher.GetOutputPort("heard").Eval(context)
    assert isinstance(heard, HeardInstruction) and heard.action.tolist() == [-1]
    relayed = teacher.GetOutputPort("observation").Eval(context)
    assert relayed.state.tolist() == [START] and relayed.step.tolist() == [0]
    assert (
        cleaning.learner.GetInputPort("heard").Allocate().get_value().__class__ is HeardInstruction
    )


def test_a_human_teacher_config_is_checked():
    with pytest.raises(ConfigError, match="teacher.human.pace"):
        human_config(1, pace=-1)
    with pytest.raises(ConfigError, match="teacher.human.pace"):
        human_config(1, pace=1e308)
    with pytest.raises(ConfigError, match="teacher.human.correction"):
        human_config(1, correction=60)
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


def test_the_panel_shows_the_state_the_drawing_shows_at_every_decision():
    """The page's panel changes in the same step as the drawing: whenever the desk shows a
    decision, the table is already drawn in that decision's state."""
    from pydrake.geometry import Meshcat

    class Panel:
        name = "panel"
        scene = None

        def __init__(self):
            self.seen = []

        def poll(self, view):
            return []

        def show(self, status):
            if status["decision"] and not status["phase"].startswith("episode"):
                self.seen.append((status["state"], self.scene.drawn.describe()))

        def close(self):
            pass

    panel = Panel()
    cleaning = MakeCleaningDiagram(
        human_config(1),
        "teach",
        [0],
        meshcat=Meshcat(),
        human={"channels": [ScriptedPerson(), panel]},
    )
    panel.scene = cleaning.diagram.GetSubsystemByName("table_drawing").scene
    SimulateUntilDone(cleaning)
    assert len(panel.seen) > 13
    assert all(state == drawn for state, drawn in panel.seen)


def test_the_correction_window_is_the_configs():
    cleaning = MakeCleaningDiagram(
        human_config(1, correction=1.0), "teach", [0], human={"channels": [ScriptedPerson()]}
    )
    assert cleaning.diagram.GetSubsystemByName("human_teacher").desk.correction == 1.0
