"""Every afforded (state, action) pair executed physically on the Baxter station.

Walks the task graph breadth-first from START: each state is first reached physically (its
snapshot taken), then every afforded action is executed from that snapshot and the estimated
state compared with the task model's prediction. With ``--unafforded`` the 250 pairs that are
not afforded are forced through the executor as well; each must fail and leave the state as it
was. With ``--random-walk N`` it then takes N uniformly random afforded actions in a row
(resetting at FINAL), without snapshots, so that small placement errors could build up, and
counts the steps where the physical result differs from the task model. Prints the counts and
the wall time.

    python benchmarks/baxter_transitions.py [--unafforded] [--random-walk 300]
"""

import argparse
import sys
import time
from collections import deque

import numpy as np
from calibration import print_calibration

from apprentice.diagrams.baxter_driver import BaxterDriver
from apprentice.diagrams.baxter_station import MakeBaxterStation
from apprentice.diagrams.config import ExperimentConfig
from apprentice.systems.task.task_model import (
    ACTIONS,
    AFFORDED,
    FINAL,
    NUM_ACTIONS,
    START,
    STATE_CODE,
    STATES,
    TRANSITIONS,
)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--unafforded", action="store_true", help="also force the 250 pairs that are not afforded"
    )
    parser.add_argument(
        "--random-walk",
        type=int,
        default=0,
        metavar="N",
        help="then N random afforded actions in a row",
    )
    args = parser.parse_args()
    print_calibration()
    driver = BaxterDriver(MakeBaxterStation(ExperimentConfig().baxter))
    snapshots = {START: driver.snapshot()}
    queue = deque([START])
    checked = mismatched = refused = 0
    began = time.perf_counter()
    while queue:
        state = queue.popleft()
        for action in range(NUM_ACTIONS):
            if not AFFORDED[state, action] and not args.unafforded:
                continue
            driver.restore(snapshots[state])
            succeeded = driver.execute(action)
            reached = STATE_CODE[driver.task_state()]
            if AFFORDED[state, action]:
                expected = int(TRANSITIONS[state, action])
                checked += 1
                if not succeeded or reached != expected:
                    mismatched += 1
                    print(
                        f"MISMATCH {STATES[state].describe()} + {ACTIONS[action]}: got "
                        f"{STATES[reached].describe()} ({driver.last_failure})"
                    )
                elif expected not in snapshots:
                    snapshots[expected] = driver.snapshot()
                    queue.append(expected)
            else:
                if succeeded or reached != state:
                    mismatched += 1
                    print(f"NOT REFUSED {STATES[state].describe()} + {ACTIONS[action]}")
                else:
                    refused += 1
    wall = time.perf_counter() - began
    print(f"afforded pairs executed: {checked}, states reached: {len(snapshots)}")
    if args.unafforded:
        print(f"unafforded pairs refused cleanly: {refused}")
    print(f"mismatches: {mismatched}; wall time {wall:.1f} s")
    if args.random_walk:
        mismatched += random_walk(driver, args.random_walk)
    return 1 if mismatched else 0


def random_walk(driver, steps: int, seed: int = 0) -> int:
    """``steps`` random afforded actions in a row; returns how many went otherwise than the
    task model says."""
    rng = np.random.default_rng(seed)
    driver.reset()
    state, wrong, episodes = START, 0, 0
    began = time.perf_counter()
    for _ in range(steps):
        action = int(rng.choice(np.flatnonzero(AFFORDED[state])))
        succeeded = driver.execute(action)
        reached = STATE_CODE[driver.task_state()]
        expected = int(TRANSITIONS[state, action])
        if not succeeded or reached != expected:
            wrong += 1
            print(
                f"WALK MISMATCH {STATES[state].describe()} + {ACTIONS[action]}: got "
                f"{STATES[reached].describe()} ({driver.last_failure})"
            )
        state = reached
        if state == FINAL:
            driver.reset()
            state, episodes = START, episodes + 1
    print(
        f"random walk: {steps} actions, {episodes} episodes finished, {wrong} mismatches; "
        f"wall time {time.perf_counter() - began:.1f} s"
    )
    return wrong


if __name__ == "__main__":
    sys.exit(main())
