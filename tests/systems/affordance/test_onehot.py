"""Our one-hot affordance classifier: its encoding, its outcome scores, its training."""

import numpy as np
import torch

from apprentice.systems.affordance import onehot as onehot
from apprentice.systems.task import task_model


def test_inputs_are_one_hot_state_variables_and_action():
    states = np.arange(task_model.NUM_STATES).repeat(task_model.NUM_ACTIONS)
    actions = np.tile(np.arange(task_model.NUM_ACTIONS), task_model.NUM_STATES)
    x = onehot.encode_inputs(states, actions).numpy()
    assert x.shape == (368, onehot.NUM_INPUTS) == (368, 21)
    state_part, action_part = x[:, :13], x[:, 13:]
    expected_ones = np.where(states == task_model.FINAL, 1, 4)
    np.testing.assert_array_equal(state_part.sum(axis=1), expected_ones)
    np.testing.assert_array_equal(action_part.argmax(axis=1), actions)
    np.testing.assert_array_equal(action_part.sum(axis=1), 1)
    # Every state has its own encoding.
    assert len({tuple(row) for row in onehot.STATE_FEATURES}) == task_model.NUM_STATES


def test_outcome_scores_pick_the_state_whose_variables_the_head_names():
    start = task_model.STATES[task_model.START]
    logits = torch.full((2, 1 + sum(onehot.HEAD_SIZES)), -20.0, dtype=torch.float64)
    logits[:, 0] = 20.0  # afforded
    offsets = np.cumsum((1,) + onehot.HEAD_SIZES[:-1])
    for head, index in enumerate(onehot.STATE_VARIABLES[task_model.START]):
        logits[0, offsets[head] + index] = 20.0
    logits[1, offsets[3] + onehot.BOTH_CLEAN] = 20.0
    scores = onehot.outcome_log_probabilities(logits)
    assert scores.shape == (2, 47)
    assert int(scores[0].argmax()) - 1 == task_model.START, start
    assert int(scores[1].argmax()) - 1 == task_model.FINAL
    logits[:, 0] = -20.0
    assert (onehot.outcome_log_probabilities(logits).argmax(dim=1) == 0).all()


def test_training_fits_a_subset_and_is_deterministic():
    states = np.array([0, 0, 5, 10, 17, 30, 45, 22])
    actions = np.array([0, 7, 6, 1, 5, 3, 2, 4])
    targets = task_model.TRANSITIONS[states, actions]
    first = onehot.train_onehot(states, actions, targets, seed=3)
    again = onehot.train_onehot(states, actions, targets, seed=3)
    np.testing.assert_array_equal(first.predict(states, actions), targets)
    assert first.metadata["train_correct"] == len(targets)
    for a, b in zip(first.state_dict().values(), again.state_dict().values()):
        assert torch.equal(a, b)
