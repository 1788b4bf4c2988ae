"""Our second affordance predictor: one-hot inputs, one hidden layer, a factored classifier head.

Input: the state's variables one-hot (hand, held object, cup, table, a FINAL flag) and the
action one-hot, 21 in all; ``HIDDEN_UNITS`` tanh units; a head of 14 logits ("afforded", and a
softmax per next-state variable). The prediction is the most probable of the 47 outcomes (not
afforded, or one of the 46 states), so what it learns about one state carries over to others.
Trained by full-batch Adam in float64 until every training pair's true outcome is more probable
than ``FIT_PROBABILITY``. The inputs, the decision rule and the loss: docs/affordances.md
("The one-hot network").
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import torch
from torch import nn

from apprentice.systems.affordance.common import AffordanceModel
from apprentice.systems.task import task_model

HIDDEN_UNITS = 64
FIT_PROBABILITY = 0.9
"""Training stops once every training pair's true outcome has at least this probability."""

HEAD_SIZES = (
    len(task_model.HAND_POSITIONS),
    len(task_model.HELD_OBJECTS),
    len(task_model.CUP_POSITIONS),
    len(task_model.TABLE_CONDITIONS) + 1,
)
"""Softmax sizes for the next hand, held object, cup and table (the last: both clean = FINAL)."""
BOTH_CLEAN = len(task_model.TABLE_CONDITIONS)


def _state_features() -> np.ndarray:
    """The (46, 13) one-hot description of every state (all zeros but the flag for FINAL)."""
    features = np.zeros((task_model.NUM_STATES, 13))
    for code, state in enumerate(task_model.STATES):
        if state.is_final:
            features[code, 12] = 1.0
            continue
        features[code, task_model.HAND_POSITIONS.index(state.hand)] = 1.0
        features[code, 3 + task_model.HELD_OBJECTS.index(state.held)] = 1.0
        features[code, 6 + task_model.CUP_POSITIONS.index(state.cup)] = 1.0
        features[code, 9 + task_model.TABLE_CONDITIONS.index(state.table)] = 1.0
    return features


STATE_FEATURES = _state_features()
STATE_FEATURES.setflags(write=False)
NUM_INPUTS = STATE_FEATURES.shape[1] + task_model.NUM_ACTIONS


def encode_inputs(states: np.ndarray, actions: np.ndarray) -> torch.Tensor:
    """The (N, 21) float64 input: the state's one-hot variables, then the one-hot action."""
    states = np.asarray(states, dtype=np.int64)
    actions = np.asarray(actions, dtype=np.int64)
    x = np.concatenate([STATE_FEATURES[states], np.eye(task_model.NUM_ACTIONS)[actions]], axis=1)
    return torch.from_numpy(x)


def _state_variables() -> np.ndarray:
    """(46, 4) indices of each state's hand, held object, cup and table; FINAL has table
    ``BOTH_CLEAN`` and -1 for the rest."""
    variables = np.full((task_model.NUM_STATES, 4), -1, dtype=np.int64)
    for code, state in enumerate(task_model.STATES):
        if state.is_final:
            variables[code, 3] = BOTH_CLEAN
        else:
            variables[code] = (
                task_model.HAND_POSITIONS.index(state.hand),
                task_model.HELD_OBJECTS.index(state.held),
                task_model.CUP_POSITIONS.index(state.cup),
                task_model.TABLE_CONDITIONS.index(state.table),
            )
    return variables


STATE_VARIABLES = _state_variables()
STATE_VARIABLES.setflags(write=False)
_STATE_VARIABLES = torch.tensor(STATE_VARIABLES)


class OneHotNetwork(nn.Module):
    """21 -> tanh hidden layer -> 14 logits (afforded, then the four variable heads), float64."""

    def __init__(self, hidden: int = HIDDEN_UNITS):
        super().__init__()
        self.hidden = nn.Linear(NUM_INPUTS, hidden, dtype=torch.float64)
        self.output = nn.Linear(hidden, 1 + sum(HEAD_SIZES), dtype=torch.float64)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.output(torch.tanh(self.hidden(x)))

    def initialise(self, rng: np.random.Generator) -> None:
        """Weights and biases uniform in +-1/sqrt(fan_in), drawn from ``rng``."""
        with torch.no_grad():
            for layer in (self.hidden, self.output):
                bound = 1.0 / np.sqrt(layer.in_features)
                layer.weight.copy_(torch.from_numpy(rng.uniform(-bound, bound, layer.weight.shape)))
                layer.bias.copy_(torch.from_numpy(rng.uniform(-bound, bound, layer.bias.shape)))


def outcome_log_probabilities(logits: torch.Tensor) -> torch.Tensor:
    """(N, 47) log-probabilities of the outcomes under the head's independent factors: column 0
    not afforded, column k + 1 state k. They do not sum to one: combinations that are no state
    (holding the cup with the cup on the table, or FINAL's other variables) get no column."""
    afforded = logits[:, 0]
    heads = torch.split(logits[:, 1:], HEAD_SIZES, dim=1)
    log_p = [torch.log_softmax(head, dim=1) for head in heads]
    states = _STATE_VARIABLES
    ordinary = states[:, 0] >= 0
    state_scores = torch.empty(logits.shape[0], task_model.NUM_STATES, dtype=logits.dtype)
    state_scores[:, ordinary] = sum(log_p[i][:, states[ordinary, i]] for i in range(4))
    state_scores[:, ~ordinary] = log_p[3][:, states[~ordinary, 3]]
    not_afforded = nn.functional.logsigmoid(-afforded)[:, None]
    return torch.cat(
        [not_afforded, nn.functional.logsigmoid(afforded)[:, None] + state_scores], dim=1
    )


def training_loss(logits: torch.Tensor, targets: torch.Tensor) -> torch.Tensor:
    """Binary cross-entropy on "afforded" plus, for afforded pairs, the cross-entropy of each of
    the next state's variables (FINAL: the table head only)."""
    afforded = targets != task_model.NOT_AFFORDED
    loss = nn.functional.binary_cross_entropy_with_logits(logits[:, 0], afforded.to(logits.dtype))
    heads = torch.split(logits[afforded, 1:], HEAD_SIZES, dim=1)
    variables = _STATE_VARIABLES[targets[afforded]]
    for i, head in enumerate(heads):
        known = variables[:, i] >= 0
        if known.any():
            loss = loss + nn.functional.cross_entropy(
                head[known], variables[known, i], reduction="sum"
            ) / len(targets)
    return loss


class OneHotPredictor(AffordanceModel):
    """The trained network behind the common predictor interface."""

    NAME = "onehot"

    def predict(self, states: np.ndarray, actions: np.ndarray) -> np.ndarray:
        with torch.no_grad():
            scores = outcome_log_probabilities(self.network(encode_inputs(states, actions)))
        return scores.argmax(dim=1).numpy().astype(np.int64) - 1

    @classmethod
    def build_network(cls, metadata: dict) -> OneHotNetwork:
        return OneHotNetwork(int(metadata.get("hidden_units", HIDDEN_UNITS)))


def train_onehot(
    states: np.ndarray,
    actions: np.ndarray,
    targets: np.ndarray,
    seed: int,
    max_epochs: int = 3000,
    learning_rate: float = 0.01,
    progress: Callable[[str], None] | None = None,
) -> OneHotPredictor:
    """Train on the given pairs by full-batch Adam (docs/affordances.md); deterministic
    given ``seed``."""
    network = OneHotNetwork()
    network.initialise(np.random.default_rng([seed]))
    x = encode_inputs(states, actions)
    y = torch.as_tensor(np.asarray(targets, dtype=np.int64))
    optimiser = torch.optim.Adam(network.parameters(), lr=learning_rate)
    epochs = 0
    while True:
        optimiser.zero_grad()
        logits = network(x)
        loss = training_loss(logits, y)
        with torch.no_grad():
            true_log_p = outcome_log_probabilities(logits).gather(1, (y + 1)[:, None])
        if float(true_log_p.min()) > np.log(FIT_PROBABILITY) or epochs == max_epochs:
            break
        loss.backward()
        optimiser.step()
        epochs += 1
    loss = float(loss.detach())
    predictor = OneHotPredictor(network)
    correct = int((predictor.predict(states, actions) == np.asarray(targets)).sum())
    if progress is not None:
        progress(f"onehot: {correct}/{len(targets)} right, loss {loss:.3g}, {epochs} epochs")
    predictor.metadata = {
        "seed": int(seed),
        "epochs": epochs,
        "loss": loss,
        "train_pairs": int(len(targets)),
        "train_correct": correct,
        "hidden_units": HIDDEN_UNITS,
        "learning_rate": learning_rate,
    }
    return predictor
