"""Memory of an experiment's results: the bytes per run and per run-episode that the driver
of `apprentice reproduce` holds while it gathers the part files and writes episodes.csv,
qtables.npz and summary.json, and that a worker holds for the learner's state. The size check
(``apprentice/size_plan.py``) estimates a run's memory from these two figures before it
claims a folder.

    python benchmarks/result_memory.py

It builds synthetic part files of the real shapes (no learning), runs the real assembly path
under tracemalloc at two sizes, and prints the peak bytes and the slopes.
"""

from __future__ import annotations

import argparse
import copy
import tempfile
import tracemalloc

import numpy as np
from calibration import print_calibration

from apprentice import size_plan
from apprentice.diagrams.config import load_config
from apprentice.experiment import episodes_csv, gather_setup
from apprentice.results import RunFolder, npz_bytes
from apprentice.runner import plan_tasks
from apprentice.summary import summarise_setup
from apprentice.systems.learning.sarsa import SarsaState
from apprentice.worker import task_arrays


def assembly_peak(runs: int, episodes: int) -> int:
    """Peak traced bytes of gathering and writing the results of ``runs`` x ``episodes``."""
    config = load_config(
        overrides=[
            f"runs={runs}",
            f"episodes={episodes}",
            "runs_per_task=50",
            "hearing.mode=channel",
        ]
    )
    names = [setup.name for setup in config.setups]
    tasks = plan_tasks(config, names)
    rng = np.random.default_rng(0)
    with tempfile.TemporaryDirectory() as out:
        folder = RunFolder(out, "reproduce")
        for task in tasks:
            learner = SarsaState.initial(np.arange(len(task.runs), dtype=np.uint64), episodes)
            learner.episode_actions[:] = rng.integers(13, 300, learner.episode_actions.shape)
            learner.episode_rewards[:] = 1.0
            learner.q[:] = rng.random(learner.q.shape)
            folder.save_part(task, task_arrays(task, learner))
        tracemalloc.start()
        results = {name: gather_setup(folder, tasks, name) for name in names}
        summaries = [
            summarise_setup(config, config.setup(name), arrays, 0.5)
            for name, arrays in results.items()
        ]
        text = episodes_csv(results).encode()
        q = npz_bytes({name: arrays["q"] for name, arrays in results.items()})
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        del summaries, text, q
    return peak


def learner_peak(runs: int, episodes: int) -> int:
    """Peak traced bytes of a learner's state and the copies Drake makes of it per update."""
    tracemalloc.start()
    learner = SarsaState.initial(np.arange(runs, dtype=np.uint64), episodes)
    copies = [copy.deepcopy(learner) for _ in range(2)]
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    del copies
    return peak


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=100)
    parser.add_argument("--episodes", type=int, nargs=2, default=[200, 800])
    args = parser.parse_args()
    print_calibration()
    setups = len(load_config().setups)  # assembly_peak's config: the default set-ups
    small, large = (assembly_peak(args.runs, e) for e in args.episodes)
    cells = [setups * args.runs * e for e in args.episodes]
    per_cell = (large - small) / (cells[1] - cells[0])
    per_run = (small - per_cell * cells[0]) / (setups * args.runs)
    print(
        f"driver: {small / 2**20:.1f} MiB at {args.runs} runs x {args.episodes[0]} episodes "
        f"x {setups} set-ups, {large / 2**20:.1f} MiB at {args.episodes[1]} episodes: "
        f"{per_cell:.0f} B per run-episode, {per_run:.0f} B per run "
        f"(size_plan uses {size_plan.DRIVER_BYTES_PER_EPISODE} and "
        f"{size_plan.DRIVER_BYTES_PER_RUN})"
    )
    small, large = (learner_peak(50, e) for e in args.episodes)
    per_cell = (large - small) / (50 * (args.episodes[1] - args.episodes[0]))
    per_run = (small - per_cell * 50 * args.episodes[0]) / 50
    print(
        f"worker learner state (+ 2 copies): {per_cell:.0f} B per run-episode, "
        f"{per_run:.0f} B per run (size_plan uses {size_plan.WORKER_BYTES_PER_EPISODE} "
        f"and {size_plan.WORKER_BYTES_PER_RUN})"
    )


if __name__ == "__main__":
    main()
