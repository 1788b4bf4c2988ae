"""The speed reference of ``benchmarks/learning_speed.py``: the bare numpy kernel gives exactly
the Diagram's runs (so its decisions per second are a fair yardstick)."""

import sys
from pathlib import Path

import numpy as np
import pytest

from apprentice.diagrams.cleaning_diagram import MakeCleaningDiagram, SimulateUntilDone
from apprentice.diagrams.config import load_config
from apprentice.worker import RESULT_FIELDS

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
from learning_kernel import KERNEL_RULES, RunKernel, kernel_reward  # noqa: E402

from apprentice.systems.task import task_model  # noqa: E402


@pytest.mark.parametrize(
    "overrides",
    [
        [],  # cached speech
        ["hearing.mode=channel"],
        ["hearing.mode=channel", "teacher.inconsistency=wrong_advice", "teacher.consistency=0.6"],
        ["hearing.mode=channel", "max_actions_per_episode=14"],  # truncated episodes
    ],
)
@pytest.mark.parametrize("setup", ["rl", "irl_pro1_1m"])
def test_kernel_reproduces_the_diagram(setup, overrides):
    config = load_config(overrides=["episodes=8", "seed=3", *overrides])
    runs = range(5)
    kernel = RunKernel(config, setup, runs)
    diagram = SimulateUntilDone(MakeCleaningDiagram(config, setup, runs))
    for field in RESULT_FIELDS:
        assert np.array_equal(getattr(kernel, field), getattr(diagram, field)), field


@pytest.mark.parametrize("algorithm", KERNEL_RULES)
@pytest.mark.parametrize("setup", ["rl", "irl_snowflake_1m"])
def test_kernel_reproduces_the_diagram_for_each_learning_rule(setup, algorithm):
    config = load_config(
        overrides=["episodes=8", "seed=5", "hearing.mode=channel", f"learner.algorithm={algorithm}"]
    )
    runs = range(4)
    kernel = RunKernel(config, setup, runs)
    diagram = SimulateUntilDone(MakeCleaningDiagram(config, setup, runs))
    for field in RESULT_FIELDS:
        assert np.array_equal(getattr(kernel, field), getattr(diagram, field)), field


def test_the_kernels_reward_is_the_task_models():
    states = np.arange(task_model.NUM_STATES)
    assert np.array_equal(kernel_reward(states), task_model.reward(states))
