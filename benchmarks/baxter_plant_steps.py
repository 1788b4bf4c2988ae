"""The 13-action optimal episode at several plant steps: each reaches FINAL or names the
action that failed and why (an action succeeds only when its effect is there in the plant).

For each plant step (``baxter.time_step``, as ``--set baxter.time_step=...`` would set it) a
fresh station runs the task model's shortest plan from START; the first action that reports
failure ends the episode. Prints one line per step: FINAL with the actions and the wall time,
or the failed action, its reason and the state the plant is in; with ``--actions`` also every
action's outcome.

    python benchmarks/baxter_plant_steps.py [--steps 0.002 0.004 0.006 0.008] [--actions]
"""

import argparse
import dataclasses
import sys
import time

from calibration import print_calibration

from apprentice.diagrams.baxter_driver import BaxterDriver
from apprentice.diagrams.baxter_station import MakeBaxterStation
from apprentice.diagrams.config import ExperimentConfig
from apprentice.systems.task.task_model import (
    ACTIONS,
    FINAL,
    START,
    STATE_CODE,
    STATES,
    TRANSITIONS,
    optimal_plan,
)

DEFAULT_STEPS = (0.002, 0.004, 0.006, 0.008)


def run_episode(time_step: float, show_actions: bool = False) -> str:
    """The optimal episode at ``time_step``: one line saying how it ended."""
    config = dataclasses.replace(ExperimentConfig().baxter, time_step=time_step)
    began = time.perf_counter()
    driver = BaxterDriver(MakeBaxterStation(config))
    state = START
    for index, action in enumerate(optimal_plan(), start=1):
        succeeded = driver.execute(action)
        reached = STATE_CODE[driver.task_state()]
        observed = int(driver.observation.state[0])
        if observed != reached:
            return f"observation {STATES[observed].describe()} is not the plant's state"
        if show_actions:
            outcome = "ok" if succeeded else f"FAILED: {driver.last_failure}"
            print(f"    {index:2d} {ACTIONS[action]:12s} -> {STATES[reached].describe()} {outcome}")
        if not succeeded:
            return (
                f"action {index} ({ACTIONS[action]}) failed: {driver.last_failure}; the plant "
                f"is in {STATES[reached].describe()}"
            )
        if reached != TRANSITIONS[state, action]:
            return (
                f"action {index} ({ACTIONS[action]}) reported success but reached "
                f"{STATES[reached].describe()}, not {STATES[TRANSITIONS[state, action]].describe()}"
            )
        state = reached
    wall = time.perf_counter() - began
    simulated = driver.time
    ending = "FINAL" if state == FINAL else f"ended in {STATES[state].describe()}"
    return f"{ending} in {index} actions, {simulated:.1f} s simulated, {wall:.1f} s wall"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=float, nargs="+", default=list(DEFAULT_STEPS))
    parser.add_argument("--actions", action="store_true", help="print every action's outcome")
    args = parser.parse_args()
    if any(step <= 0 for step in args.steps):
        parser.error("--steps: every plant step must be above 0 s")
    print_calibration()
    for step in args.steps:
        print(f"plant step {1000 * step:g} ms: {run_episode(step, args.actions)}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
