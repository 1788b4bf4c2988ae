"""Outside agents learning with the teacher's advice, through the Gymnasium env only.

    python benchmarks/outside_agent.py                          # SARSA against the Diagram, PPO
    python benchmarks/outside_agent.py --runs 400 --skip-ppo    # the SARSA comparison alone
    python benchmarks/outside_agent.py --skip-sarsa --ppo-seeds 5

An outside agent is code that knows nothing of the project but ``gymnasium.make``: it sees the
state, the action mask and the heard instruction (``info["heard"]``), and nothing else.

**SARSA through the env** (``run_sarsa``): Algorithm 1 written here, with its own Q-table and
its own numpy generator: epsilon-greedy among the masked actions (ties at random), a heard
instruction that is afforded replaces the choice (not for an episode's first action), the
SARSA update with alpha 0.3, gamma 0.9, epsilon 0.2. For each of the paper's set-ups (RL alone;
IRL through the Pro1 and the Snowflake at 1 m, the cached speech path) it learns ``--runs``
runs of ``--episodes`` episodes and prints the mean actions per episode with its standard
error beside what ``apprentice reproduce`` gives for the same set-ups and run count (the
Diagram; run here in a temporary folder). The random numbers differ (the env's teacher and
hearing are keyed by ``reset(seed=run)``, the agent draws from its own generator), so the two
agree within noise, not exactly: the ``z`` column is the difference over its standard error.
It also counts the env steps until the agent's greedy policy first takes the 13-action
optimum ("steps to 13"), with and without the teacher.

**MaskablePPO** (``ppo_steps_to_optimum``): sb3-contrib's MaskablePPO on the env, learning in
chunks of ``--ppo-chunk`` steps; after each chunk its deterministic policy runs one episode
on an env without a teacher, and the figure is the first step count at which that episode
takes 13 actions. Three agents per seed (``PPO_AGENTS``): two that follow the heard advice
(``FollowAdvice``: the mask narrows to a heard, afforded instruction), of the paper's
irl_pro1_1m teacher and hearing and of a perfect teacher who speaks at half the steps, and one
that learns alone (the env without a teacher).
"""

from __future__ import annotations

import argparse
import csv
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import gymnasium
import numpy as np
from calibration import calibration_line

import apprentice.gym_env as gym_env
from apprentice.gym_teacher import FollowAdvice
from apprentice.systems.task import task_model

SETUPS = {
    "rl": {},
    "irl_pro1_1m": {"teacher": "advise", "hearing": {"microphone": "pro1", "placement": "1m"}},
    "irl_snowflake_1m": {
        "teacher": "advise",
        "hearing": {"microphone": "snowflake", "placement": "1m"},
    },
}
"""The paper's three set-ups as env options (those of ``apprentice reproduce``'s defaults)."""
OPTIMUM = 13
ALPHA, GAMMA, EPSILON = 0.3, 0.9, 0.2


def make_env(options: dict) -> gymnasium.Env:
    """The env of a set-up, without an episode limit (as the Diagram's 100,000 never bites)."""
    return gymnasium.make(gym_env.ENV_ID, max_episode_steps=-1, disable_env_checker=True, **options)


def greedy_length(q: np.ndarray, limit: int = 50) -> int:
    """Actions the greedy policy of ``q`` (lowest action among equal values) takes from START
    to FINAL in the task model; ``limit`` if it does not get there."""
    state = task_model.START
    for taken in range(1, limit + 1):
        values = np.where(task_model.AFFORDED[state], q[state], -np.inf)
        state = int(task_model.TRANSITIONS[state, int(np.argmax(values))])
        if state == task_model.FINAL:
            return taken
    return limit


def _choose(q_row: np.ndarray, mask: np.ndarray, rng: np.random.Generator) -> int:
    allowed = np.flatnonzero(mask)
    if rng.random() < EPSILON:
        return int(rng.choice(allowed))
    values = q_row[allowed]
    return int(rng.choice(allowed[values == values.max()]))


def run_sarsa(env: gymnasium.Env, run: int, episodes: int) -> tuple[list[int], int | None]:
    """One run of Algorithm 1 through ``env``: the actions of each episode, and the env steps
    until the greedy policy first takes the optimum (None: not within the episodes)."""
    rng = np.random.default_rng([run, 2015])
    q = np.zeros((task_model.NUM_STATES, task_model.NUM_ACTIONS))
    lengths: list[int] = []
    steps, to_optimum = 0, None
    state, info = env.reset(seed=run)
    for episode in range(episodes):
        if episode:
            state, info = env.reset()
        action = _choose(q[state], info["action_mask"], rng)  # no advice for the first action
        taken = 0
        while True:
            nxt, reward, terminated, truncated, info = env.step(action)
            taken += 1
            if terminated:
                q[state, action] += ALPHA * (reward - q[state, action])
                break
            mask = info["action_mask"]
            choice = _choose(q[nxt], mask, rng)
            heard = info["heard"]
            if heard >= 0 and mask[heard]:
                choice = heard
            q[state, action] += ALPHA * (reward + GAMMA * q[nxt, choice] - q[state, action])
            state, action = nxt, choice
        lengths.append(taken)
        steps += taken
        if to_optimum is None and greedy_length(q) == OPTIMUM:
            to_optimum = steps
    return lengths, to_optimum


def sarsa_curves(setups, runs: int, episodes: int) -> dict:
    """Per set-up: (runs, episodes) actions and the steps to the optimum of every run."""
    curves = {}
    for name in setups:
        env = make_env(SETUPS[name])
        results = [run_sarsa(env, run, episodes) for run in range(runs)]
        curves[name] = (
            np.array([lengths for lengths, _ in results]),
            [to_optimum for _, to_optimum in results],
        )
    return curves


def diagram_curves(setups, runs: int, episodes: int) -> dict:
    """Per set-up: (runs, episodes) actions from ``apprentice reproduce`` (a temporary run
    folder, one worker)."""
    with tempfile.TemporaryDirectory() as folder:
        subprocess.run(
            [
                sys.executable,
                "-m",
                "apprentice.cli",
                "reproduce",
                "--runs",
                str(runs),
                "--episodes",
                str(episodes),
                "--setups",
                ",".join(setups),
                "--workers",
                "1",
                "--quiet",
                "--out",
                folder,
            ],
            check=True,
            capture_output=True,
        )
        table = {name: np.zeros((runs, episodes), dtype=np.int64) for name in setups}
        with open(Path(folder) / "episodes.csv") as stream:
            for row in csv.DictReader(stream):
                table[row["setup"]][int(row["run"]), int(row["episode"]) - 1] = int(row["actions"])
    return table


def mean_and_error(values: np.ndarray) -> tuple[float, float]:
    return float(values.mean()), float(values.std(ddof=1) / np.sqrt(len(values)))


def _steps_summary(steps: list) -> str:
    """The median over every run (one that never got there counts as beyond all the others)
    and how many got there."""
    reached = [s for s in steps if s is not None]
    ordered = sorted(reached) + [float("inf")] * (len(steps) - len(reached))
    median = ordered[(len(ordered) - 1) // 2]
    shown = f"{median:,.0f}" if median != float("inf") else "not reached"
    return f"median {shown} ({len(reached)}/{len(steps)} runs got there)"


def compare_sarsa(setups, runs: int, episodes: int, marks=(1, 2, 5, 10)) -> None:
    started = time.perf_counter()
    outside = sarsa_curves(setups, runs, episodes)
    outside_seconds = time.perf_counter() - started
    diagram = diagram_curves(setups, runs, episodes)
    marks = [mark for mark in marks if mark <= episodes]
    print(
        f"\nSARSA through the env against `apprentice reproduce`: {runs} runs x {episodes} "
        f"episodes per set-up; mean actions +- standard error (z: difference / its s.e.)"
    )
    print(f"{'set-up':18} {'episode':>7} {'env SARSA':>16} {'Diagram':>16} {'z':>6}")
    for name in setups:
        for mark in [*marks, "last 5"]:
            if mark == "last 5":
                ours = outside[name][0][:, -5:].mean(axis=1)
                theirs = diagram[name][:, -5:].mean(axis=1)
            else:
                ours, theirs = outside[name][0][:, mark - 1], diagram[name][:, mark - 1]
            (m1, e1), (m2, e2) = mean_and_error(ours), mean_and_error(theirs)
            z = (m1 - m2) / np.hypot(e1, e2)
            print(f"{name:18} {mark!s:>7} {m1:9.1f} +- {e1:4.1f} {m2:9.1f} +- {e2:4.1f} {z:6.2f}")
    print("\nenv steps until the SARSA agent's greedy policy first takes the 13-action optimum:")
    for name in setups:
        print(f"  {name:18} {_steps_summary(outside[name][1])}")
    total = sum(int(outside[name][0].sum()) for name in setups)
    print(
        f"(env SARSA: {total:,} env steps in {outside_seconds:.0f} s, "
        f"{total / outside_seconds:,.0f} steps/s)"
    )


PPO_AGENTS = {
    "follows heard advice (irl_pro1_1m)": SETUPS["irl_pro1_1m"],
    "follows a perfect teacher, L=0.5": {"teacher": {"L": 0.5, "C": 1.0}, "hearing": "perfect"},
    "no teacher": None,
}
"""The MaskablePPO agents: the env options of the teacher each follows (None: no teacher)."""


def ppo_steps_to_optimum(options: dict | None, seed: int, chunk: int, budget: int) -> int | None:
    """Env steps a MaskablePPO agent needs before its deterministic policy takes the 13-action
    optimum (checked after every ``chunk`` steps; None: not within ``budget``). With a teacher
    (``options``), the agent follows what it hears (``FollowAdvice``)."""
    import torch
    from sb3_contrib import MaskablePPO

    torch.set_num_threads(1)  # a small MLP: more threads only contend on a shared machine
    if options is None:
        env = gymnasium.make(gym_env.ENV_ID)
    else:
        env = FollowAdvice(gymnasium.make(gym_env.ENV_ID, **options))
    model = MaskablePPO("MlpPolicy", env, n_steps=128, batch_size=64, seed=seed, verbose=0)
    evaluation = gymnasium.make(gym_env.ENV_ID, max_episode_steps=4 * OPTIMUM)
    while model.num_timesteps < budget:
        model.learn(total_timesteps=chunk, reset_num_timesteps=False)
        if policy_length(model, evaluation, seed) == OPTIMUM:
            return model.num_timesteps
    return None


def policy_length(model, env: gymnasium.Env, seed: int) -> int | None:
    """Actions ``model``'s deterministic policy takes to FINAL on ``env`` (None: cut off by the
    env's limit first)."""
    obs, info = env.reset(seed=seed)
    taken = 0
    while True:
        action, _ = model.predict(obs, action_masks=info["action_mask"], deterministic=True)
        obs, _, terminated, truncated, info = env.step(action)
        taken += 1
        if terminated or truncated:
            return taken if terminated else None


def compare_ppo(seeds: int, chunk: int, budget: int) -> None:
    print(
        f"\nMaskablePPO (n_steps 128, batch 64), env steps until its deterministic policy takes "
        f"the 13-action optimum, checked every {chunk} steps, budget {budget:,}:"
    )
    for label, options in PPO_AGENTS.items():
        started = time.perf_counter()
        steps = [ppo_steps_to_optimum(options, seed, chunk, budget) for seed in range(seeds)]
        shown = ", ".join("-" if s is None else f"{s:,}" for s in steps)
        print(
            f"  {label:36} seeds 0..{seeds - 1}: {shown}; {_steps_summary(steps)}; "
            f"{time.perf_counter() - started:.0f} s"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=300)
    parser.add_argument("--episodes", type=int, default=50)
    parser.add_argument("--setups", default=",".join(SETUPS))
    parser.add_argument("--ppo-seeds", type=int, default=5)
    parser.add_argument("--ppo-chunk", type=int, default=256)
    parser.add_argument("--ppo-budget", type=int, default=30_720)
    parser.add_argument("--skip-sarsa", action="store_true")
    parser.add_argument("--skip-ppo", action="store_true")
    args = parser.parse_args()
    setups = [name for name in args.setups.split(",") if name]
    unknown = [name for name in setups if name not in SETUPS]
    if unknown or args.runs < 2 or args.episodes < 1 or args.ppo_seeds < 1:
        parser.error(
            f"--setups among {', '.join(SETUPS)}; --runs at least 2; --episodes and "
            "--ppo-seeds at least 1"
        )
    print(calibration_line())
    print(f"load average at start: {'/'.join(f'{v:.2f}' for v in os.getloadavg())}")
    if not args.skip_sarsa:
        compare_sarsa(setups, args.runs, args.episodes)
    if not args.skip_ppo:
        compare_ppo(args.ppo_seeds, args.ppo_chunk, args.ppo_budget)
    print(f"load average at the end: {'/'.join(f'{v:.2f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    main()
