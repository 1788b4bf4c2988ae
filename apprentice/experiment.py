"""The experiment behind ``apprentice reproduce``: run every task missing from the run
folder, then assemble ``episodes.csv``, ``qtables.npz``, ``summary.json`` and ``fig11.png``."""

from __future__ import annotations

import csv
import io
import json
import sys
import typing
from pathlib import Path

import numpy as np
from tqdm import tqdm

from apprentice.diagrams.cleaning_diagram import channel_accuracy
from apprentice.diagrams.config import ExperimentConfig, dump_config
from apprentice.results import RunFolder, Task, npz_bytes
from apprentice.runner import plan_tasks, run_tasks_locally
from apprentice.size_plan import Block, check_fits
from apprentice.summary import summarise_setup
from apprentice.systems.affordance.models import load_affordance_answers
from apprentice.systems.atomic_file import write_atomically


def run_missing_tasks(
    config: ExperimentConfig,
    folder: RunFolder,
    tasks: typing.Sequence[Task],
    workers: int,
    progress: bool = True,
) -> int:
    """Run the tasks that have no part file yet, saving each as it finishes; return how many
    runs were computed now (0 when every task was already done)."""
    pending = [task for task in tasks if folder.load_part(task) is None]
    total_runs = sum(len(task.runs) for task in tasks)
    done_runs = total_runs - sum(len(task.runs) for task in pending)
    with tqdm(
        total=total_runs,
        initial=done_runs,
        unit="run",
        desc="learning",
        disable=not progress,
        dynamic_ncols=True,
    ) as bar:

        def on_done(task: Task, arrays: dict[str, np.ndarray]) -> None:
            folder.save_part(task, arrays)
            bar.set_postfix_str(f"{task.setup} runs {task.runs[0]}-{task.runs[-1]}")
            bar.update(len(task.runs))

        run_tasks_locally(
            config,
            pending,
            workers,
            on_done,
            on_retry=lambda line: tqdm.write(line, file=sys.stderr),
        )
    return total_runs - done_runs


def gather_setup(
    folder: RunFolder, tasks: typing.Sequence[Task], setup: str
) -> dict[str, np.ndarray]:
    """Concatenate the part files of one set-up in run order."""
    parts = [folder.load_part(task) for task in tasks if task.setup == setup]
    if any(part is None for part in parts):
        raise RuntimeError(f"set-up {setup}: some tasks have no results in {folder.root}")
    parts.sort(key=lambda part: int(part["runs"][0]))
    return {name: np.concatenate([part[name] for part in parts]) for name in parts[0]}


def episodes_csv(results: dict[str, dict[str, np.ndarray]]) -> str:
    """``setup,run,episode,actions,reward``: one row per episode (episodes count from 1)."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["setup", "run", "episode", "actions", "reward"])
    for setup, arrays in results.items():
        for run, actions, rewards in zip(
            arrays["runs"], arrays["episode_actions"], arrays["episode_rewards"]
        ):
            for episode, (count, reward) in enumerate(zip(actions, rewards), start=1):
                writer.writerow([setup, int(run), episode, int(count), f"{reward:g}"])
    return buffer.getvalue()


def setup_sentence_accuracy(config: ExperimentConfig, setup_name: str) -> float:
    """S_acc of a set-up's hearing: Table II for the channel, measured for real speech."""
    setup = config.setup(setup_name)
    if config.hearing.mode == "speech" and setup.teacher:
        from apprentice.diagrams.speech_settings import measured_sentence_accuracy

        return measured_sentence_accuracy(config, setup)
    return channel_accuracy(config, setup)


def prepare_reproduce(config: ExperimentConfig, out: str | Path, workers: int) -> RunFolder:
    """Every check of ``reproduce`` that needs no learning (the affordance weights, the size,
    the folder), then the claim of ``out``: a refusal is one UsageError before anything is
    written. Repeating it is harmless (the claim of a folder already ours checks only)."""
    # Load the affordance weights once here, so a bad file is one clear error before any work.
    load_affordance_answers(config.affordance.model, config.affordance.weights)
    size = Block(config.runs, config.episodes, config.runs_per_task)
    check_fits(
        [size] * len(config.setups),
        workers,
        f"{len(config.setups)} set-up(s) x {config.runs} runs x {config.episodes} episodes",
    )
    folder = RunFolder(out, "reproduce")
    folder.claim(dump_config(config))
    return folder


def replayed_speech(config: ExperimentConfig) -> dict[str, dict]:
    """Per set-up with a teacher, which speech cache entries its hearing replayed: the hash of
    them all and how many came from the user's cache in place of shipped ones."""
    from apprentice.diagrams.speech_settings import load_replay_table, speech_settings

    settings = speech_settings(config.hearing)
    replayed = {}
    for setup in config.setups:
        if setup.teacher:
            table = load_replay_table(settings, setup.microphone, setup.placement)
            replayed[setup.name] = {
                "replayed_sha256": table.replayed_sha256,
                "user_entries": table.user_entries,
            }
    return replayed


def reproduce(
    config: ExperimentConfig, out: str | Path, workers: int, progress: bool = True
) -> tuple[dict, int]:
    """Run (or finish) the experiment of ``config`` in ``out``; return the summary and how many
    runs were computed now (the others were already kept in ``out``)."""
    folder = prepare_reproduce(config, out, workers)
    names = [setup.name for setup in config.setups]
    tasks = plan_tasks(config, names)
    runs_now = run_missing_tasks(config, folder, tasks, workers, progress)
    results = {name: gather_setup(folder, tasks, name) for name in names}
    answers = load_affordance_answers(config.affordance.model, config.affordance.weights)
    summary = {
        "config": "config.yaml",
        "affordance": {
            "model": answers.model,
            "weights": str(answers.weights),
            "weights_sha256": answers.weights_sha256,
            "answers_sha256": answers.answers_sha256,
        },
        "setups": {
            name: summarise_setup(
                config, config.setup(name), arrays, setup_sentence_accuracy(config, name)
            )
            for name, arrays in results.items()
        },
    }
    if config.hearing.mode == "speech" and config.hearing.speech != "live":
        summary["speech_cache"] = replayed_speech(config)
    write_atomically(folder.root / "episodes.csv", episodes_csv(results))
    write_atomically(
        folder.root / "qtables.npz",
        npz_bytes({name: arrays["q"] for name, arrays in results.items()}),
    )
    write_atomically(folder.root / "summary.json", json.dumps(summary, indent=1) + "\n")
    from apprentice.plots import fig11_png  # matplotlib: not needed before the runs are done

    write_atomically(folder.root / "fig11.png", fig11_png(summary))
    return summary, runs_now
