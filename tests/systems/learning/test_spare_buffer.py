"""The spare buffer reuses an old version's array only when nothing observes it, and brings it
exactly up to date; a SarsaState under Drake's copies keeps every observed version intact."""

import numpy as np
from pydrake.systems.analysis import Simulator

from apprentice.diagrams.cleaning_diagram import MakeCleaningDiagram
from apprentice.diagrams.config import load_config
from apprentice.systems.learning.spare_buffer import _MAX_WRITES, SpareBuffer, own_array


def _versions():
    """An old version, the spare remembering it, and the newer version after one write."""
    old = np.arange(12.0)
    newer, spare = own_array(old, None)  # no spare yet: a copy
    index, values = np.array([1, 5]), np.array([-1.0, -5.0])
    np.put(newer, index, values)
    spare.record(index, values)
    return spare, newer


def test_an_unobserved_spare_is_taken_and_replays_the_writes():
    spare, newer = _versions()
    taken = spare.take()
    assert taken is not None and taken is not newer
    assert np.array_equal(taken, newer)
    assert spare.take() is None  # a spare is taken once


def test_a_spare_anyone_still_sees_is_not_taken():
    for hold in (None, slice(2, 4)):  # the old array itself, or a view of it
        old = np.arange(12.0)
        kept = old if hold is None else old[hold]
        spare = SpareBuffer(old)
        spare.record(np.array([3]), np.array([-3.0]))
        del old
        assert spare.take() is None
        assert np.array_equal(kept, np.arange(12.0) if hold is None else np.arange(12.0)[hold])


def test_a_spare_written_too_often_without_a_copy_gives_up():
    spare = SpareBuffer(np.zeros(4))
    for _ in range(_MAX_WRITES + 1):
        spare.record(np.array([0]), np.array([1.0]))
    assert spare.take() is None


def test_a_snapshot_of_the_context_keeps_its_learner_state_while_the_simulation_goes_on():
    config = load_config(overrides=["episodes=5", "hearing.mode=channel"])
    cleaning = MakeCleaningDiagram(config, "irl_pro1_1m", range(4))
    simulator = Simulator(cleaning.diagram)
    simulator.AdvanceTo(40.0)
    snapshot = simulator.get_context().Clone()
    learner = cleaning.learner
    held = learner.learner_state(learner.GetMyContextFromRoot(snapshot))
    frozen = {name: np.array(getattr(held, name)) for name in held.__dataclass_fields__}
    q_view = learner.learner_state(learner.GetMyContextFromRoot(simulator.get_context())).q[0]
    q_seen = q_view.copy()
    simulator.AdvanceTo(200.0)
    for name, value in frozen.items():
        assert np.array_equal(getattr(held, name), value), name
    assert np.array_equal(q_view, q_seen)  # a view of an older context's Q-table stays as seen
    # And the snapshot, simulated again, gives what the original gave.
    again = Simulator(cleaning.diagram, snapshot)
    again.AdvanceTo(200.0)
    ours = learner.learner_state(learner.GetMyContextFromRoot(simulator.get_context()))
    theirs = learner.learner_state(learner.GetMyContextFromRoot(again.get_context()))
    for name in ours.__dataclass_fields__:
        assert np.array_equal(getattr(ours, name), getattr(theirs, name)), name


def test_the_taken_buffer_and_the_newer_version_are_separate_arrays():
    spare, newer = _versions()
    seen = newer.copy()
    taken = spare.take()
    np.put(taken, [0, 11], [100.0, 111.0])
    assert np.array_equal(newer, seen)
