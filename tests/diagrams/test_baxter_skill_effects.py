"""On the station: an action whose effect did not happen reports failure, and the learner's
observation carries the state the plant is really in. At an 8 ms plant step (the coarsest the
station is run at): the optimal episode either reaches FINAL or names the action that failed,
and a ``clean`` that loses the sponge in its strokes fails though the state changed."""

import dataclasses

import numpy as np
import pytest

from apprentice.diagrams.baxter_driver import BaxterDriver
from apprentice.diagrams.baxter_station import MakeBaxterStation
from apprentice.diagrams.config import ExperimentConfig
from apprentice.systems.task.messages import ActionCommand
from apprentice.systems.task.task_model import (
    CLEAN,
    FINAL,
    GET_SPONGE,
    GO_RIGHT,
    START,
    STATE_CODE,
    TRANSITIONS,
    optimal_plan,
)

CONFIG = dataclasses.replace(ExperimentConfig().baxter, time_step=0.008)


@pytest.fixture(scope="module")
def driver():
    return BaxterDriver(MakeBaxterStation(CONFIG))


def _observed(driver) -> int:
    return int(driver.observation.state[0])


def test_the_optimal_episode_reaches_final_or_names_the_failed_action(driver):
    driver.reset()
    state = START
    for action in optimal_plan():
        succeeded = driver.execute(action)
        # Whatever the outcome, the learner sees what the estimator reads in the plant.
        assert _observed(driver) == STATE_CODE[driver.task_state()]
        if not succeeded:
            assert driver.last_failure  # the failed action says why
            return
        assert _observed(driver) == TRANSITIONS[state, action]
        state = _observed(driver)
    assert state == FINAL


def _start_clean_and_drop_the_sponge_in_the_strokes(driver) -> None:
    """Send ``clean`` and advance into its strokes, then switch the suction off by hand."""
    station = driver.station
    step = int(driver.observation.step[0])
    station.GetInputPort("command").FixValue(
        driver.context, ActionCommand(action=np.array([CLEAN]), sequence=np.array([99]))
    )
    executor = station.executor
    context = executor.GetMyMutableContextFromRoot(driver.context)
    while executor.state(context).steps == () or all(
        s.kind != "stroke" for s in executor.state(context).steps[: executor.state(context).index]
    ):
        driver.advance_to(driver.time + 0.05)
    driver.advance_to(driver.time + 0.3)  # into the second stroke, dirt partly wiped
    executor.set_state(context, dataclasses.replace(executor.state(context), suction_on=False))
    while int(driver.observation.step[0]) == step:
        driver.advance_to(driver.time + 0.05)
        driver.observation = station.GetOutputPort("observation").Eval(driver.context)


def test_a_clean_that_loses_the_sponge_fails_and_reports_the_real_state(driver):
    driver.reset()
    assert driver.execute(GET_SPONGE), driver.last_failure
    assert driver.execute(GO_RIGHT), driver.last_failure
    before = driver.task_state()
    _start_clean_and_drop_the_sponge_in_the_strokes(driver)
    assert not driver.observation.succeeded[0]
    assert "sponge left the suction cup" in driver.last_failure
    after = driver.task_state()
    assert after != before and after.held == "free"  # the state changed: the old rule passed
    assert _observed(driver) == STATE_CODE[after]
    assert driver.station.held(driver.context) is None
    # The face's status: the clean is over and failed.
    activity = driver.station.executor.GetOutputPort("activity").Eval(
        driver.station.executor.GetMyContextFromRoot(driver.context)
    )
    assert activity.tolist() == [CLEAN, 0.0, 1.0]
