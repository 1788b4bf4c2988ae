"""Teaching, measured: scripted persons of several reaction times teach the symbolic robot
through the teaching session itself (``apprentice.teaching.TeachingSession``, its pacing rule
and its default pace), in simulated time.

For each person and run it prints the episodes to the 13-action greedy policy (the first
episode after which the Q-table's greedy policy over the afforded actions, read from
``qtables/episode_NNNN.npy``, cleans the table in 13 actions), the advice given, followed,
late and replaced (``advice.csv``'s fate), and the advice misapplied: applied to a decision
other than the one the person saw when it chose it; of those, the ones applied in another
state, and of these the ones the robot followed there (it was taught an action meant for
another state; the others were not afforded there and changed nothing).

    python benchmarks/teaching_persons.py                  # 4 persons x 3 runs x 20 episodes
    python benchmarks/teaching_persons.py --runs 5 --episodes 30 --pace 3
    python benchmarks/teaching_persons.py --persons slow --pace until_advised

The persons: fast (0.5-1 s after a state is shown), human (1.5-4.5 s), slow (4-8 s), and a
human who slips (one advice in ten is a wrong action, corrected 0.3-1 s later with the right
one). The session runs on a ``SimulatedClock``: every wait and reaction time is as a live
session would have it, at full speed (5-40 s a run of 20 episodes on a loaded 2-core machine).
"""

from __future__ import annotations

import argparse
import csv
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from calibration import print_calibration

from apprentice.diagrams.config import SetupConfig, load_config
from apprentice.systems.learning.advice_channels import DelayedPerson
from apprentice.systems.learning.human_teacher import (
    DEFAULT_PACE,
    UNTIL_ADVISED,
    HumanAdvice,
    SimulatedClock,
)
from apprentice.systems.task.task_model import (
    ACTIONS,
    AFFORDED,
    FINAL,
    OPTIMAL_ACTIONS,
    START,
    TRANSITIONS,
)
from apprentice.teaching import TeachingSession

OPTIMUM = 13


def uniform(low: float, high: float):
    """Reaction times drawn uniformly between ``low`` and ``high`` seconds."""
    return lambda rng: float(rng.uniform(low, high))


class SlippingPerson:
    """A person who knows the task, advises ``delays(rng)`` s after each decision is shown,
    and with probability ``slip`` first advises a wrong action, then the right one
    ``correction(rng)`` s later (a correction of the same decision). A channel of the session
    (``name``, ``poll``, ``close``), as ``DelayedPerson`` is; ``given`` lists (decision seen,
    time given, action) of each piece of advice."""

    name = "scripted"

    def __init__(self, delays, correction, slip: float, seed: int):
        self._delays, self._correction, self._slip = delays, correction, slip
        self._rng = np.random.default_rng(seed)
        self._seen = 0
        self._due: list[tuple[float, int]] = []
        self.given: list[tuple[int, float, int]] = []

    def poll(self, view) -> list[HumanAdvice]:
        if view is None:
            return []
        if view.waiting and view.decision != self._seen:
            self._seen = view.decision
            best = np.flatnonzero(OPTIMAL_ACTIONS[view.state])
            if best.size:
                at = view.shown_at + self._delays(self._rng)
                if self._rng.random() < self._slip:
                    wrong = int(self._rng.choice(np.setdiff1d(np.arange(len(ACTIONS)), best)))
                    self._give(view.decision, at, wrong)
                    at += self._correction(self._rng)
                self._give(view.decision, at, int(best[0]))
        due = [item for item in self._due if item[0] <= view.now]
        self._due = [item for item in self._due if item[0] > view.now]
        return [
            HumanAdvice(channel=self.name, said=ACTIONS[a], action=a, confidence=1.0, time=t)
            for t, a in due
        ]

    def _give(self, decision: int, at: float, action: int) -> None:
        self._due.append((at, action))
        self.given.append((decision, at, action))

    def close(self) -> None:
        pass


PERSONS = {
    "fast": ("0.5-1 s", lambda seed: DelayedPerson(uniform(0.5, 1.0), seed=seed)),
    "human": ("1.5-4.5 s", lambda seed: DelayedPerson(uniform(1.5, 4.5), seed=seed)),
    "slow": ("4-8 s", lambda seed: DelayedPerson(uniform(4.0, 8.0), seed=seed)),
    "slips": (
        "1.5-4.5 s, 10 % wrong, corrected",
        lambda seed: SlippingPerson(uniform(1.5, 4.5), uniform(0.3, 1.0), 0.1, seed),
    ),
}
"""Name: (reaction times, the person for a seed)."""


def given_times(person, shown_at: dict[int, float]) -> list[tuple[int, float, int]]:
    """(decision seen, time given, action) of each piece of advice the person gave."""
    if isinstance(person, SlippingPerson):
        return person.given
    return [(d, shown_at[d] + delay, action) for d, delay, action in person.given]


def greedy_length(q: np.ndarray, limit: int = 60) -> int | None:
    """Actions the greedy policy of ``q`` (over the afforded actions) takes from the start to
    FINAL; None if it does not get there within ``limit``."""
    state = START
    for count in range(1, limit + 1):
        values = np.where(AFFORDED[state], q[state], -np.inf)
        state = int(TRANSITIONS[state, int(np.argmax(values))])
        if state == FINAL:
            return count
    return None


def episodes_to_policy(folder: Path) -> int | None:
    """The first episode after which the greedy policy is the 13-action one."""
    for path in sorted((folder / "qtables").glob("episode_*.npy")):
        if greedy_length(np.load(path)) == OPTIMUM:
            return int(path.stem.split("_")[1])
    return None


def read_csv(path: Path) -> list[dict]:
    with path.open(newline="") as file:
        return list(csv.DictReader(file))


def measure(folder: Path, person) -> dict:
    """The figures of one session's records (see the module's docstring)."""
    decisions = {int(row["decision"]): row for row in read_csv(folder / "decisions.csv")}
    advice = read_csv(folder / "advice.csv")
    shown_at = {d: float(row["shown_at"]) for d, row in decisions.items()}
    intended = {}
    for seen, at, action in given_times(person, shown_at):
        intended[(round(at, 3), ACTIONS[action])] = seen
    misapplied = other_state = followed_there = unmatched = 0
    for row in advice:
        if not row["applied_to"]:
            continue
        key = (round(float(row["arrived_at"]), 3), row["understood"])
        seen = intended.get(key)
        if seen is None:
            unmatched += 1
            continue
        applied = int(row["applied_to"])
        if applied != seen:
            misapplied += 1
            if decisions[applied]["state"] != decisions[seen]["state"]:
                other_state += 1
                followed_there += row["fate"] == "followed"
    fates = [row["fate"] for row in advice]
    return {
        "episodes": episodes_to_policy(folder),
        "given": len(advice),
        "followed": fates.count("followed"),
        "late": fates.count("late"),
        "replaced": fates.count("replaced"),
        "misapplied": misapplied,
        "other_state": other_state,
        "followed_there": followed_there,
        "unmatched": unmatched,
        "session_s": max((float(r["decided_at"]) for r in decisions.values()), default=0.0),
    }


def session_config(episodes: int, seed: int, pace: float | str):
    """The session's config: the symbolic robot, the scripted channel, ``pace`` seconds or
    ``UNTIL_ADVISED`` (the robot waits for advice on every decision)."""
    until = pace == UNTIL_ADVISED
    config = load_config(
        None,
        [
            "robot=symbolic",
            "runs=1",
            "runs_per_task=1",
            f"episodes={episodes}",
            f"seed={seed}",
            "teacher.kind=human",
            f"teacher.human.pace={0.0 if until else pace}",
            f"teacher.human.until_advised={str(until).lower()}",
            "teacher.human.channels=[scripted]",
        ],
    )
    config.setups = [SetupConfig(name="teach")]
    return config


def run_one(name: str, seed: int, episodes: int, pace: float | str, tmp: Path) -> dict:
    person = PERSONS[name][1](seed + 1000)
    folder = tmp / f"{name}_{seed}"
    session = TeachingSession(
        session_config(episodes, seed, pace),
        folder,
        channels=[person],
        announce=lambda line: None,
        clock=SimulatedClock(),
    )
    session.run()
    return measure(folder, person)


def describe(values: list) -> str:
    reached = [v for v in values if v is not None]
    text = ", ".join("-" if v is None else str(v) for v in values)
    if reached:
        text += f" (median {float(np.median(reached)):g})"
    return text


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3, help="seeds per person (default 3)")
    parser.add_argument("--episodes", type=int, default=20, help="episodes a session (20)")
    parser.add_argument(
        "--pace",
        default=str(DEFAULT_PACE),
        help=f"seconds, or {UNTIL_ADVISED} (default {DEFAULT_PACE:g}, the session's)",
    )
    parser.add_argument("--persons", default=",".join(PERSONS), help="comma-separated names")
    args = parser.parse_args()
    if args.runs < 1 or args.episodes < 1:
        raise SystemExit("--runs and --episodes must be at least 1")
    pace = args.pace if args.pace == UNTIL_ADVISED else float(args.pace)
    names = [name.strip() for name in args.persons.split(",")]
    unknown = [name for name in names if name not in PERSONS]
    if unknown:
        raise SystemExit(f"unknown person(s) {unknown}; choose from {list(PERSONS)}")
    print_calibration()
    print(
        f"symbolic robot, pace {pace}, {args.runs} run(s) x {args.episodes} "
        "episodes per person, simulated clock"
    )
    header = (
        f"{'person':<40} {'episodes to 13-action policy':<30} {'advice':>6} {'followed':>8} "
        f"{'late':>5} {'replaced':>8} {'misapplied':>10} {'other state':>11} "
        f"{'followed there':>14} {'wall s':>6}"
    )
    print(header)
    started_all = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="teaching-persons-") as tmp:
        for name in names:
            started = time.perf_counter()
            results = [
                run_one(name, seed, args.episodes, pace, Path(tmp)) for seed in range(args.runs)
            ]
            total = {key: sum(r[key] for r in results) for key in results[0] if key != "episodes"}
            if total["unmatched"]:
                raise SystemExit(
                    f"{name}: {total['unmatched']} applied advice not matched to what the "
                    "person gave; the figures would be wrong"
                )
            label = f"{name} ({PERSONS[name][0]})"
            print(
                f"{label:<40} {describe([r['episodes'] for r in results]):<30} "
                f"{total['given']:>6} {total['followed']:>8} {total['late']:>5} "
                f"{total['replaced']:>8} {total['misapplied']:>10} {total['other_state']:>11} "
                f"{total['followed_there']:>14} "
                f"{time.perf_counter() - started:>6.1f}"
            )
    print(f"total wall time {time.perf_counter() - started_all:.1f} s")


if __name__ == "__main__":
    sys.exit(main())
