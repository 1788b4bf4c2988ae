"""The cleaning Diagram: same episodes as the plain loop, independent of batching, and the
learning curves of Fig. 11 in shape."""

import numpy as np
import pytest

from apprentice.diagrams.cleaning_diagram import MakeCleaningDiagram, SimulateUntilDone
from apprentice.diagrams.config import load_config
from apprentice.reference_loop import RunReferenceLoop

SETUPS = ("rl", "irl_pro1_1m", "irl_snowflake_1m")


@pytest.mark.parametrize("hearing", ["channel", "speech"])
@pytest.mark.parametrize("setup", SETUPS)
def test_diagram_and_reference_loop_give_identical_episodes(setup, hearing):
    config = load_config(overrides=["episodes=15", "seed=4", f"hearing.mode={hearing}"])
    runs = range(6)
    diagram = SimulateUntilDone(MakeCleaningDiagram(config, setup, runs))
    reference = RunReferenceLoop(config, setup, runs)
    assert np.array_equal(diagram.episode_actions, reference.episode_actions)
    assert np.array_equal(diagram.q, reference.q)
    assert np.array_equal(diagram.advice_followed, reference.advice_followed)


def test_a_run_does_not_depend_on_its_batch():
    config = load_config(overrides=["episodes=8"])
    together = SimulateUntilDone(MakeCleaningDiagram(config, "irl_pro1_1m", [0, 1, 2, 3]))
    alone = SimulateUntilDone(MakeCleaningDiagram(config, "irl_pro1_1m", [2]))
    assert np.array_equal(together.episode_actions[2], alone.episode_actions[0])


def test_one_diagram_simulated_twice_gives_the_same_runs():
    # The learner's state shares arrays between Drake's copies until one is written: a second
    # Simulator on the same Diagram must start from untouched initial values.
    config = load_config(overrides=["episodes=6", "hearing.mode=channel"])
    cleaning = MakeCleaningDiagram(config, "irl_pro1_1m", range(3))
    first = SimulateUntilDone(cleaning)
    second = SimulateUntilDone(cleaning)
    assert np.array_equal(first.episode_actions, second.episode_actions)
    assert np.array_equal(first.q, second.q) and first.q is not second.q


def test_the_wrong_advice_teacher_runs_through_the_diagram():
    config = load_config(
        overrides=["episodes=10", "teacher.inconsistency=wrong_advice", "teacher.consistency=0.5"]
    )
    learner = SimulateUntilDone(MakeCleaningDiagram(config, "irl_snowflake_1m", range(4)))
    assert learner.done.all() and (learner.episode_rewards == 1.0).all()
    assert learner.advice_followed.sum() > learner.advice_correct.sum() > 0


@pytest.mark.parametrize("hearing, final_at_most", [("channel", 18.0), ("speech", 19.5)])
def test_learning_curves_have_the_shape_of_fig_11(hearing, final_at_most):
    """IRL below RL in the first ten episodes; every set-up near 13-17 actions at the end.

    Through our offline speech path about half the Pro1's instructions are misheard (Table II
    through the channel: 30 %), and an afforded wrong instruction is followed, so its final
    episodes stay a little longer than the channel's.
    """
    config = load_config(overrides=["runs=40", "episodes=100", f"hearing.mode={hearing}"])
    curves = {
        setup: SimulateUntilDone(
            MakeCleaningDiagram(config, setup, range(40))
        ).episode_actions.mean(axis=0)
        for setup in SETUPS
    }
    for irl in SETUPS[1:]:
        assert curves[irl][:10].mean() < 0.75 * curves["rl"][:10].mean()
    for curve in curves.values():
        assert 13.0 <= curve[-10:].mean() <= final_at_most
    assert curves["rl"][0] > 150  # a random afforded walk: 221 on average


def test_the_learner_ends_the_simulation_at_the_decision_that_ends_the_last_episode():
    from pydrake.systems.analysis import Simulator, SimulatorStatus

    config = load_config(overrides=["episodes=3", "hearing.mode=channel"])
    cleaning = MakeCleaningDiagram(config, "rl", range(2))
    simulator = Simulator(cleaning.diagram)
    status = simulator.AdvanceTo(cleaning.time_bound)
    assert status.reason() == SimulatorStatus.ReturnReason.kReachedTerminationCondition
    assert "every run has finished its episodes" in status.FormatMessage()
    learner = cleaning.learner.learner_state(
        cleaning.learner.GetMyContextFromRoot(simulator.get_context())
    )
    assert learner.all_done()
    # It stops at the mid-period decision on the last observation (step k is observed at k s).
    assert simulator.get_context().get_time() == learner.last_step.max() + 0.5
