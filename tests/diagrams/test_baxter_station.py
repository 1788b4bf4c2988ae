"""The Baxter station executes the cleaning task physically, as one Diagram: the optimal plan
ends in FINAL, afforded transitions land where the task model says, infeasible actions fail
cleanly, the suction cup acts only within its range, seal and force, and a sponge wipes only
when pressed and sliding. (All 118 transitions: benchmarks/baxter_transitions.py.)"""

import dataclasses

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from apprentice.diagrams.baxter_driver import BaxterDriver
from apprentice.diagrams.baxter_station import AddBaxterRobot, MakeBaxterStation
from apprentice.diagrams.config import ExperimentConfig, load_config
from apprentice.models.drake_models import suction_pull
from apprentice.systems.baxter.skills import STROKE_LIFT, Step, wiping_strokes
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

CONFIG = ExperimentConfig().baxter


@pytest.fixture(scope="module")
def station():
    return MakeBaxterStation(CONFIG)


@pytest.fixture()
def driver(station):
    return BaxterDriver(station)


def _code(driver) -> int:
    return STATE_CODE[driver.task_state()]


def _sponge(driver):
    return driver.station.object_pose(driver.context, "sponge")


def _set_object(driver, name: str, X_WO: RigidTransform) -> None:
    station = driver.station
    station.plant.SetFreeBodyPose(
        station.plant_context(driver.context), station.physics.bodies[name], X_WO
    )


def _switch_suction(driver, on: bool) -> None:
    """Switch the cup by hand (the executor's output), wherever the arm is."""
    executor = driver.station.executor
    context = executor.GetMyMutableContextFromRoot(driver.context)
    executor.set_state(context, dataclasses.replace(executor.state(context), suction_on=on))


def _place_arm(driver, X_WT: RigidTransform) -> None:
    """Teleport the right arm so that the tip is at ``X_WT``, and hold it there."""
    station = driver.station
    q = station.planner.solve_ik(X_WT, seed=station.start_arm)
    plant_context = station.plant_context(driver.context)
    full = station.plant.GetPositions(plant_context, station.physics.baxter)
    full[:7] = q
    station.plant.SetPositions(plant_context, station.physics.baxter, full)
    executor = station.executor
    context = executor.GetMyMutableContextFromRoot(driver.context)
    executor.set_state(context, dataclasses.replace(executor.state(context), hold_q=q))
    station.diff_ik.set_arm(station.diff_ik.GetMyMutableContextFromRoot(driver.context), q)


def _above_sponge(driver, gap: float, tilt: float = 0.0) -> RigidTransform:
    top = _sponge(driver).translation() + [0, 0, 0.04 + gap]
    R = RotationMatrix.MakeXRotation(np.pi) @ RotationMatrix.MakeYRotation(tilt)
    return RigidTransform(R, top)


def test_starts_in_the_start_state(driver):
    assert _code(driver) == START
    assert driver.station.held(driver.context) is None


@pytest.mark.slow
def test_optimal_plan_ends_in_final(driver):
    state = START
    snapshots = {}
    for action in optimal_plan():
        snapshots[state] = driver.snapshot()
        assert driver.execute(action), driver.last_failure
        assert _code(driver) == TRANSITIONS[state, action]
        state = int(TRANSITIONS[state, action])
    assert state == FINAL
    assert all(cells.mean() >= 0.9 for cells in driver.station.wiped(driver.context).values())
    # A sample of the other afforded transitions, from states met on the way.
    checked = 0
    for state, snapshot in list(snapshots.items())[::4]:
        for action in np.flatnonzero(AFFORDED[state]):
            driver.restore(snapshot)
            assert driver.execute(int(action)), driver.last_failure
            assert _code(driver) == TRANSITIONS[state, action]
            checked += 1
    assert checked >= 6


@pytest.mark.parametrize("action", [GET_CUP, DROP_SPONGE, DROP_CUP, CLEAN, GO_HOME])
def test_unafforded_actions_at_start_fail_and_change_nothing(driver, action):
    assert not AFFORDED[START, action]
    tip_before = driver.station.tip_pose(driver.context).translation()
    assert not driver.execute(action)
    assert driver.last_failure
    assert _code(driver) == START
    np.testing.assert_allclose(
        driver.station.tip_pose(driver.context).translation(), tip_before, atol=5e-3
    )


def test_grasp_from_a_wrong_pose_fails(driver):
    _set_object(driver, "sponge", RigidTransform(_sponge(driver).translation() + [0.02, 0, 0]))
    assert not driver.execute(GET_SPONGE)
    assert "did not seal on the sponge" in driver.last_failure
    assert driver.station.held(driver.context) is None
    assert driver.task_state().held == "free"


def test_far_suction_lifts_nothing(driver):
    """Switched on 12 cm above the sponge (the hover pose), the cup holds nothing, and the
    sponge stays where it lies while the arm moves away and back."""
    before = _sponge(driver).translation()
    _switch_suction(driver, True)
    driver.advance_to(driver.time + 0.5)
    assert driver.station.held(driver.context) is None
    np.testing.assert_allclose(_sponge(driver).translation(), before, atol=1e-3)
    _place_arm(driver, _above_sponge(driver, CONFIG.suction_range + 0.004))
    driver.advance_to(driver.time + 0.5)
    assert driver.station.held(driver.context) is None  # 9 mm above the face: out of range
    np.testing.assert_allclose(_sponge(driver).translation(), before, atol=1e-3)


def test_a_misaligned_cup_fails_and_a_slightly_tilted_one_pulls_the_face_flat(driver):
    _place_arm(driver, _above_sponge(driver, 0.002, tilt=0.4))
    _switch_suction(driver, True)
    driver.advance_to(driver.time + 0.3)
    assert driver.station.held(driver.context) is None  # 23 degrees: the lip does not seal
    _switch_suction(driver, False)
    _place_arm(driver, _above_sponge(driver, 0.002, tilt=0.12))
    _switch_suction(driver, True)
    driver.advance_to(driver.time + 0.5)
    assert driver.station.held(driver.context) == "sponge"
    # Sealed at 7 degrees, the cup's weld holds the face flat on the lip.
    X_TS = driver.station.tip_pose(driver.context).inverse() @ _sponge(driver)
    assert np.arccos(np.clip(-X_TS.rotation().matrix()[2, 2], -1, 1)) < 0.01


@pytest.mark.parametrize("name", ["sponge", "cup"])
@pytest.mark.parametrize("share", [0.9, 1.1])
def test_the_cup_holds_up_to_its_pull_and_drops_above(driver, name, share):
    """Lifted, then made to weigh ``share`` of what the lip's vacuum times its area holds
    (the mass set in the plant's Context) and held still for 1 s: held at 0.9, dropped at 1.1
    (onto the table, from the hover height)."""
    if name == "cup":
        assert driver.execute(GO_LEFT)
    assert driver.execute(GET_SPONGE if name == "sponge" else GET_CUP)
    station = driver.station
    assert station.held(driver.context) == name
    station.set_object_mass(driver.context, name, share * suction_pull(CONFIG) / 9.81)
    driver.advance_to(driver.time + 1.0)
    height = station.object_pose(driver.context, name).translation()[2] - CONFIG.table_top_z
    if share < 1:
        assert station.held(driver.context) == name
        assert height > CONFIG.hover_height - 0.15
    else:
        assert station.held(driver.context) is None
        assert height < 0.01


def test_a_still_sponge_wipes_nothing(driver, monkeypatch):
    """Lying on a zone, or held pressed onto it without moving at every press force the
    config allows (from wipe_force up to 30 N, held 0.5 s at each), the sponge wipes no dirt."""
    _set_object(driver, "sponge", RigidTransform([*CONFIG.right_zone, CONFIG.table_top_z]))
    driver.advance_to(driver.time + 1.0)
    assert not any(cells.any() for cells in driver.station.wiped(driver.context).values())
    driver.reset()
    skills = driver.station.executor.skills
    steps, _ = skills.clean(TaskState(hand="right", held="sponge"))
    press = steps[2]
    assert press.kind == "press"
    pressed_still = steps[:2]
    for force in (CONFIG.wipe_force, 10.0, 20.0, 30.0):
        pressed_still += (
            dataclasses.replace(press, force=force),
            Step("suction", on=True, settle=0.5),
        )
    # Straight up where it pressed (the first step's pose), then back to the hover pose.
    pressed_still += (dataclasses.replace(steps[0], cleanup=True), steps[-1])
    monkeypatch.setattr(skills, "clean", lambda state: (pressed_still, ""))
    assert driver.execute(GET_SPONGE) and driver.execute(GO_RIGHT)
    assert not driver.execute(CLEAN)
    assert driver.station.executor.state(
        driver.station.executor.GetMyContextFromRoot(driver.context)
    ).failure
    assert not any(cells.any() for cells in driver.station.wiped(driver.context).values())


def test_a_hovering_sponge_wipes_nothing(driver, monkeypatch):
    """Strokes 3 mm above the table (no pressure) over the whole zone wipe no dirt."""
    skills = driver.station.executor.skills
    xy = np.asarray(CONFIG.right_zone)
    height = skills.grasp_heights["sponge"] + 0.003
    strokes = wiping_strokes(xy, CONFIG.zone_size)
    hovering = tuple(
        [skills._line(strokes[0], STROKE_LIFT)]
        + [skills._line(p, height, settle=0.0) for p in strokes]
        + [skills._back_up("right")]
    )
    monkeypatch.setattr(skills, "clean", lambda state: (hovering, ""))
    assert driver.execute(GET_SPONGE) and driver.execute(GO_RIGHT)
    assert not driver.execute(CLEAN)
    assert driver.last_failure.startswith("the right zone is 0 % wiped")  # every stroke ran
    assert not any(cells.any() for cells in driver.station.wiped(driver.context).values())


def test_unreachable_goal_fails_and_leaves_the_arm(driver, monkeypatch):
    planner = driver.station.planner
    q_before = driver.station.arm_q(driver.context)
    colliding = planner.hover_q("right_zone", CONFIG.right_zone).copy()
    colliding[1] += 0.3  # the shoulder pitched down: the hand meets the table
    assert not planner.is_free(colliding)
    monkeypatch.setitem(planner._hover_cache, "right_zone", colliding)
    assert not driver.execute(GO_RIGHT)
    assert "collision" in driver.last_failure
    np.testing.assert_allclose(driver.station.arm_q(driver.context), q_before, atol=1e-3)


def test_planning_timeout_fails_the_go(driver, monkeypatch):
    q_before = driver.station.arm_q(driver.context)
    monkeypatch.setattr(driver.station.planner.config, "planning_timeout", 1e-6)
    assert not driver.execute(GO_LEFT)
    assert "found no path within" in driver.last_failure
    np.testing.assert_allclose(driver.station.arm_q(driver.context), q_before, atol=1e-3)
    assert _code(driver) == START


def test_a_go_replays_identically_from_a_snapshot(driver):
    """OMPL is seeded from the run's key and the step, so the same action from the same
    snapshot plans the same path: the arm ends in exactly the same state at the same time."""
    snapshot = driver.snapshot()
    assert driver.execute(GO_RIGHT)
    first = (driver.time, driver.station.arm_q(driver.context).copy())
    driver.restore(snapshot)
    assert driver.execute(GO_RIGHT)
    assert driver.time == first[0]
    np.testing.assert_array_equal(driver.station.arm_q(driver.context), first[1])


def test_reset_restores_the_start(driver):
    for action in (GET_SPONGE, GO_LEFT):
        assert driver.execute(action)
    assert driver.task_state() == TaskState(hand="left", held="sponge")
    driver.reset()
    assert _code(driver) == START
    assert driver.station.held(driver.context) is None


def test_the_station_speaks_the_robot_protocol():
    """Through AddBaxterRobot in a Diagram: a command runs once per new sequence number, step
    counts, and RESET and the suction's welds end AdvanceTo for the Simulator's owner, who
    calls the station's handler (once before the first step too) and goes on."""
    config = load_config(overrides=["robot=baxter", "runs=1", "runs_per_task=1"])
    builder = DiagramBuilder()
    command_in, observation_out, period, _, on_termination = AddBaxterRobot(builder, config, 5)
    builder.ExportInput(command_in, "command")
    builder.ExportOutput(observation_out, "observation")
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    port = diagram.get_input_port(0)
    on_termination(context)

    def send(action, sequence, duration=3.0):
        port.FixValue(
            context, ActionCommand(action=np.array([action]), sequence=np.array([sequence]))
        )
        end = context.get_time() + duration
        while context.get_time() < end:
            status = simulator.AdvanceTo(end)
            if status.reason() == status.ReturnReason.kReachedTerminationCondition:
                assert on_termination(context)
        return diagram.get_output_port(0).Eval(context)

    observation = send(GET_SPONGE, 1)
    assert observation.step[0] == 1 and observation.succeeded[0]
    assert observation.state[0] == TRANSITIONS[START, GET_SPONGE]
    observation = send(GET_SPONGE, 1, duration=0.2)  # same sequence: not executed again
    assert observation.step[0] == 1
    observation = send(GET_SPONGE, 2, duration=0.2)  # already holding: fails, state unchanged
    assert observation.step[0] == 2 and not observation.succeeded[0]
    assert observation.state[0] == TRANSITIONS[START, GET_SPONGE]
    observation = send(RESET, 3, duration=0.2)
    assert observation.step[0] == 3 and observation.state[0] == START


def test_the_learner_and_the_plant_run_in_one_diagram_under_one_simulator(monkeypatch):
    """MakeCleaningDiagram with the Baxter: the plant is a subsystem of the learning Diagram,
    one Simulator runs the learner, teacher and hearing against it on the physical clock, and
    an episode cut short at 3 actions ends with a RESET done without a second Simulator."""
    from apprentice.diagrams import cleaning_diagram
    from apprentice.diagrams.cleaning_diagram import MakeCleaningDiagram, SimulateUntilDone

    # MakeCleaningDiagram validates its config as load_config does; this test goes below the
    # floor of max_actions_per_episode on purpose.
    monkeypatch.setattr(cleaning_diagram, "validate", lambda config: config)

    config = load_config(
        overrides=[
            "robot=baxter",
            "runs=1",
            "runs_per_task=1",
            "episodes=2",
            "hearing.mode=channel",
        ]
    )
    config.max_actions_per_episode = 2  # below the config's floor of 13, to keep the test short
    cleaning = MakeCleaningDiagram(config, config.setups[0].name, [0])
    station = cleaning.diagram.GetSubsystemByName("baxter_station")
    assert station.GetSubsystemByName("plant").num_positions() > 14
    names = {system.get_name() for system in cleaning.diagram.GetSystems()}
    assert {"learner", "teacher", "affordance_predictor", "baxter_station"} <= names
    drawing = cleaning.diagram.GetGraphvizString()  # what --graphviz draws
    assert "name=plant" in drawing and "name=skill_executor" in drawing
    state = SimulateUntilDone(cleaning)
    assert state.episode_actions.tolist() == [[2, 2]]
    assert station.executor.latest_time > 1.0  # seconds of physics, not decision ticks
