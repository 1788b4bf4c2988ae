"""One reward: the symbolic robot (and so every Diagram that learns on it) gives
``task_model.reward``, so a reward changed there changes what the learner learns from."""

import numpy as np

from apprentice.systems.task import task_model as task
from apprentice.systems.task.messages import ActionCommand, Observation
from apprentice.systems.task.symbolic_robot import execute_commands


def step_cost(next_state, succeeded=True):
    """Another reward: -0.25 per action, failed ones included, +1 on reaching FINAL."""
    return np.where(np.asarray(next_state) == task.FINAL, 1.0, -0.25) + 0.0 * np.asarray(succeeded)


def test_the_reward_is_one_at_final_and_nothing_for_a_failed_action():
    states = np.arange(task.NUM_STATES)
    assert np.array_equal(task.reward(states), (states == task.FINAL).astype(float))
    assert np.array_equal(task.reward([task.FINAL, task.FINAL], [True, False]), [1.0, 0.0])


def test_the_symbolic_robot_gives_the_task_models_reward(monkeypatch):
    monkeypatch.setattr(task, "reward", step_cost)
    command = ActionCommand(action=np.array([task.GET_SPONGE, task.CLEAN]), sequence=np.ones(2))
    observation, _ = execute_commands(Observation.initial(2, task.START), np.zeros(2), command)
    assert observation.succeeded.tolist() == [True, False]
    assert observation.reward.tolist() == [-0.25, -0.25]


def test_a_changed_reward_changes_what_the_diagram_learns(monkeypatch):
    from apprentice.diagrams.cleaning_diagram import MakeCleaningDiagram, SimulateUntilDone
    from apprentice.diagrams.config import load_config

    config = load_config(overrides=["episodes=2", "hearing.mode=channel"])
    paper = SimulateUntilDone(MakeCleaningDiagram(config, "rl", range(2)))
    monkeypatch.setattr(task, "reward", step_cost)
    costly = SimulateUntilDone(MakeCleaningDiagram(config, "rl", range(2)))
    assert paper.q.min() == 0.0 and costly.q.min() < 0.0
    assert np.array_equal(costly.episode_rewards, np.ones((2, 2)))
