"""The Baxter station executes the cleaning task physically: the optimal plan ends in FINAL,
afforded transitions land where the task model says, and infeasible actions fail cleanly.
(All 118 transitions: benchmarks/baxter_transitions.py.)"""

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.systems.framework import DiagramBuilder

from apprentice.diagrams.baxter_station import AddBaxterRobot, MakeBaxterStation
from apprentice.diagrams.config import ExperimentConfig, load_config
from apprentice.systems.task.messages import RESET, ActionCommand
from apprentice.systems.task.task_model import (
    AFFORDED,
    CLEAN,
    DROP_CUP,
    DROP_SPONGE,
    FINAL,
    GET_CUP,
    GET_SPONGE,
    GO_HOME,
    GO_LEFT,
    GO_RIGHT,
    START,
    STATE_CODE,
    TRANSITIONS,
    TaskState,
    optimal_plan,
)


@pytest.fixture(scope="module")
def station():
    return MakeBaxterStation(ExperimentConfig().baxter)


@pytest.fixture()
def skills(station):
    station.reset()
    return station


def _code(skills) -> int:
    return STATE_CODE[skills.world.task_state()]


def test_starts_in_the_start_state(skills):
    assert _code(skills) == START
    assert not any(skills.world.suction_on(name) for name in ("sponge", "cup"))


def test_optimal_plan_ends_in_final(skills):
    state = START
    snapshots = {}
    for action in optimal_plan():
        snapshots[state] = skills.world.snapshot()
        assert skills.execute(action), skills.last_failure
        assert _code(skills) == TRANSITIONS[state, action]
        state = int(TRANSITIONS[state, action])
    assert state == FINAL
    assert all(cells.mean() >= 0.9 for cells in skills.world.wiped().values())
    # A sample of the other afforded transitions, from states met on the way.
    checked = 0
    for state, snapshot in list(snapshots.items())[::3]:
        for action in np.flatnonzero(AFFORDED[state]):
            skills.world.restore(snapshot)
            assert skills.execute(int(action)), skills.last_failure
            assert _code(skills) == TRANSITIONS[state, action]
            checked += 1
    assert checked >= 10


@pytest.mark.parametrize("action", [GET_CUP, DROP_SPONGE, DROP_CUP, CLEAN, GO_HOME])
def test_unafforded_actions_at_start_fail_and_change_nothing(skills, action):
    assert not AFFORDED[START, action]
    tip_before = skills.world.tip_pose().translation()
    assert not skills.execute(action)
    assert skills.last_failure
    assert _code(skills) == START
    np.testing.assert_allclose(skills.world.tip_pose().translation(), tip_before, atol=5e-3)


def test_grasp_from_a_wrong_pose_fails(skills):
    world = skills.world
    plant, context = world.plant, world._context(world.plant)
    X = world.object_pose("sponge")
    plant.SetFreeBodyPose(context, world.bodies["sponge"],
                          RigidTransform(X.translation() + [0.02, 0.0, 0.0]))
    assert not skills.execute(GET_SPONGE)
    assert "no sponge under the tip" in skills.last_failure
    assert not world.suction_on("sponge")
    assert world.task_state().held == "free"


def test_unreachable_goal_fails_and_leaves_the_arm(skills, monkeypatch):
    q_before = skills.world.arm_q()
    colliding = skills.planner.hover_q("right_zone", skills.config.right_zone).copy()
    colliding[1] += 0.3  # the shoulder pitched down: the hand meets the table
    assert not skills.planner.is_free(colliding)
    monkeypatch.setitem(skills.planner._hover_cache, "right_zone", colliding)
    assert not skills.execute(GO_RIGHT)
    assert "collision" in skills.last_failure
    np.testing.assert_allclose(skills.world.arm_q(), q_before, atol=1e-3)
    assert skills.planner.is_free(skills.world.arm_q())


def test_planning_timeout_fails_the_go(skills, monkeypatch):
    q_before = skills.world.arm_q()
    monkeypatch.setattr(skills.planner.config, "planning_timeout", 1e-6)
    assert not skills.execute(GO_LEFT)
    assert "found no path within" in skills.last_failure
    np.testing.assert_allclose(skills.world.arm_q(), q_before, atol=1e-3)
    assert _code(skills) == START


def test_reset_restores_the_start(skills):
    for action in (GET_SPONGE, GO_LEFT):
        assert skills.execute(action)
    assert skills.world.task_state() == TaskState(hand="left", held="sponge")
    skills.reset()
    assert _code(skills) == START


def test_executor_speaks_the_robot_protocol():
    """Through AddBaxterRobot: a command runs once per new sequence number, step counts."""
    from pydrake.systems.analysis import Simulator

    config = load_config(overrides=["robot=baxter", "runs=1", "runs_per_task=1"])
    builder = DiagramBuilder()
    command_in, observation_out, period = AddBaxterRobot(builder, config)
    builder.ExportInput(command_in, "command")
    builder.ExportOutput(observation_out, "observation")
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    port = diagram.get_input_port(0)

    def send(action, sequence):
        port.FixValue(context, ActionCommand(action=np.array([action]),
                                             sequence=np.array([sequence])))
        simulator.AdvanceTo(context.get_time() + 2 * period)
        return diagram.get_output_port(0).Eval(context)

    observation = send(GET_SPONGE, 1)
    assert observation.step[0] == 1 and observation.succeeded[0]
    assert observation.state[0] == TRANSITIONS[START, GET_SPONGE]
    observation = send(GET_SPONGE, 1)  # same sequence: not executed again
    assert observation.step[0] == 1
    observation = send(GET_SPONGE, 2)  # already holding: fails, state unchanged
    assert observation.step[0] == 2 and not observation.succeeded[0]
    assert observation.state[0] == TRANSITIONS[START, GET_SPONGE]
    observation = send(RESET, 3)
    assert observation.step[0] == 3 and observation.state[0] == START
