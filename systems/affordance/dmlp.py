"""The paper's affordance network: a deep multilayer perceptron (DMLP) trained by
Levenberg-Marquardt (Fig. 8 of the paper).

2 inputs (state code, action code, scaled onto [-1, 1]) -> 46 logistic-sigmoid units -> 8
logistic-sigmoid units -> 1 linear output, the next state's code (-1 = not afforded; the target
range scaled as MATLAB's ``mapminmax`` does), decoded to the nearest code. Nguyen-Widrow
initialisation (``nguyen_widrow``), our own float64 Levenberg-Marquardt
(``levenberg_marquardt``, with the analytic Jacobian ``dmlp_jacobian``), restarted from seeded
draws until every training residual is within ``FIT_MARGIN``. Why the scaling, the decode rule
and the training step by step: docs/affordances.md ("The paper's DMLP").
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np
import torch
from torch import nn

from apprentice.systems.affordance.common import AffordanceModel
from apprentice.systems.task import task_model

HIDDEN_UNITS = (46, 8)
"""Units of the two sigmoid hidden layers (the paper's Fig. 8)."""

FIT_MARGIN = 0.25
"""A training run counts as fitted when every residual, in code units, is below this (decoding
tolerates 0.5)."""

TARGET_CENTRE = 0.5 * (task_model.NOT_AFFORDED + task_model.NUM_STATES - 1)
TARGET_HALF_RANGE = 0.5 * (task_model.NUM_STATES - 1 - task_model.NOT_AFFORDED)


def encode_inputs(states: np.ndarray, actions: np.ndarray) -> torch.Tensor:
    """The network's (N, 2) float64 input: state and action codes mapped onto [-1, 1]."""
    states = np.asarray(states, dtype=np.float64)
    actions = np.asarray(actions, dtype=np.float64)
    x = np.stack(
        [
            2.0 * states / (task_model.NUM_STATES - 1) - 1.0,
            2.0 * actions / (task_model.NUM_ACTIONS - 1) - 1.0,
        ],
        axis=1,
    )
    return torch.from_numpy(x)


def encode_targets(codes: np.ndarray) -> torch.Tensor:
    """Target codes -1..45 mapped onto [-1, 1], the scale the network is trained on."""
    codes = torch.as_tensor(np.asarray(codes), dtype=torch.float64)
    return (codes - TARGET_CENTRE) / TARGET_HALF_RANGE


def decode_outputs(y: torch.Tensor | np.ndarray) -> np.ndarray:
    """Regression outputs (in code units) to codes: the nearest integer, clipped to -1..45
    (-1 = not afforded)."""
    y = np.asarray(y.detach() if isinstance(y, torch.Tensor) else y, dtype=np.float64)
    return np.clip(np.floor(y + 0.5), task_model.NOT_AFFORDED, task_model.NUM_STATES - 1).astype(
        np.int64
    )


def nguyen_widrow(
    fan_in: int,
    units: int,
    rng: np.random.Generator,
    input_low: float = -1.0,
    input_high: float = 1.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Nguyen-Widrow weights (units, fan_in) and biases (units,) for a logistic-sigmoid layer.

    The published rule, for tanh-like units on inputs in [-1, 1]: draw weights uniformly in
    [-0.5, 0.5], rescale each unit's weight vector to length ``beta = 0.7 units**(1/fan_in)``,
    draw biases uniformly in [-beta, beta]. This spreads the units' linear regions evenly over
    the input space. Two exact changes of variable adapt it here: inputs in
    [input_low, input_high] are mapped onto [-1, 1] (a hidden layer's inputs lie in [0, 1]);
    and since ``sigmoid(2 z) = (1 + tanh z) / 2``, a logistic unit with weights and bias doubled
    has the same active region as the tanh unit of the rule.
    """
    beta = 0.7 * units ** (1.0 / fan_in)
    weights = rng.uniform(-0.5, 0.5, size=(units, fan_in))
    weights *= beta / np.linalg.norm(weights, axis=1, keepdims=True)
    biases = rng.uniform(-beta, beta, size=units)
    centre = 0.5 * (input_low + input_high)
    half_width = 0.5 * (input_high - input_low)
    weights_mapped = weights / half_width
    biases_mapped = biases - weights_mapped.sum(axis=1) * centre
    return 2.0 * weights_mapped, 2.0 * biases_mapped


class DmlpNetwork(nn.Module):
    """2 -> 46 sigmoid -> 8 sigmoid -> 1 linear, in float64."""

    def __init__(self, hidden: tuple[int, int] = HIDDEN_UNITS):
        super().__init__()
        self.hidden1 = nn.Linear(2, hidden[0], dtype=torch.float64)
        self.hidden2 = nn.Linear(hidden[0], hidden[1], dtype=torch.float64)
        self.output = nn.Linear(hidden[1], 1, dtype=torch.float64)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        h1 = torch.sigmoid(self.hidden1(x))
        h2 = torch.sigmoid(self.hidden2(h1))
        return self.output(h2).squeeze(-1)

    def initialise(self, rng: np.random.Generator) -> None:
        """Nguyen-Widrow for both hidden layers; the output layer uniform in [-0.5, 0.5]."""
        w1, b1 = nguyen_widrow(2, self.hidden1.out_features, rng)
        w2, b2 = nguyen_widrow(
            self.hidden1.out_features, self.hidden2.out_features, rng, input_low=0.0, input_high=1.0
        )
        w3 = rng.uniform(-0.5, 0.5, size=(1, self.hidden2.out_features))
        b3 = rng.uniform(-0.5, 0.5, size=1)
        with torch.no_grad():
            for layer, (w, b) in (
                (self.hidden1, (w1, b1)),
                (self.hidden2, (w2, b2)),
                (self.output, (w3, b3)),
            ):
                layer.weight.copy_(torch.from_numpy(w))
                layer.bias.copy_(torch.from_numpy(b))

    def parameter_vector(self) -> torch.Tensor:
        """All parameters as one vector, in ``self.parameters()`` order."""
        return nn.utils.parameters_to_vector(self.parameters()).detach().clone()

    def set_parameter_vector(self, theta: torch.Tensor) -> None:
        nn.utils.vector_to_parameters(theta.detach().clone(), self.parameters())


def dmlp_jacobian(net: DmlpNetwork, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """The outputs (N,) and their Jacobian (N, parameters) with respect to the parameter vector,
    by the chain rule written out (columns in ``parameter_vector`` order)."""
    with torch.no_grad():
        h1 = torch.sigmoid(net.hidden1(x))
        h2 = torch.sigmoid(net.hidden2(h1))
        y = net.output(h2).squeeze(-1)
        n = x.shape[0]
        d2 = net.output.weight[0] * h2 * (1.0 - h2)  # dy/dz2, (N, 8)
        d1 = (d2 @ net.hidden2.weight) * h1 * (1.0 - h1)  # dy/dz1, (N, 46)
        columns = [
            (d1[:, :, None] * x[:, None, :]).reshape(n, -1),  # hidden1.weight
            d1,  # hidden1.bias
            (d2[:, :, None] * h1[:, None, :]).reshape(n, -1),  # hidden2.weight
            d2,  # hidden2.bias
            h2,  # output.weight
            torch.ones(n, 1, dtype=x.dtype),  # output.bias
        ]
    return y, torch.cat(columns, dim=1)


@dataclasses.dataclass
class LmResult:
    """What a Levenberg-Marquardt run ended with."""

    theta: torch.Tensor
    sse: float
    epochs: int
    stop_reason: str
    history: list[float]


ResidualsAndJacobian = Callable[[torch.Tensor], tuple[torch.Tensor, torch.Tensor]]


def levenberg_marquardt(
    residuals_and_jacobian: ResidualsAndJacobian,
    residuals: Callable[[torch.Tensor], torch.Tensor],
    theta0: torch.Tensor,
    *,
    max_epochs: int = 1000,
    mu: float = 1e-3,
    mu_decrease: float = 0.1,
    mu_increase: float = 10.0,
    mu_max: float = 1e10,
    min_gradient: float = 1e-10,
    done: Callable[[torch.Tensor], bool] | None = None,
) -> LmResult:
    """Minimise the sum of squared residuals r(theta) by Levenberg-Marquardt.

    Each epoch solves ``(J^T J + mu I) dtheta = -J^T r``; a step that lowers the sum of squares
    is taken and mu shrinks by ``mu_decrease``, otherwise mu grows by ``mu_increase`` and the
    step is solved again. Where there are fewer residuals than parameters the same step comes
    from the smaller system ``dtheta = -J^T (J J^T + mu I)^-1 r`` (the push-through identity).
    Stops when ``done(r)`` holds, the gradient ``J^T r`` is below ``min_gradient``, mu exceeds
    ``mu_max``, or after ``max_epochs``.
    """
    theta = theta0.detach().clone()
    r, jac = residuals_and_jacobian(theta)
    sse = float(r @ r)
    history = [sse]
    for epoch in range(1, max_epochs + 1):
        gradient = jac.T @ r
        if float(gradient.norm()) < min_gradient:
            return LmResult(theta, sse, epoch - 1, "gradient below min_gradient", history)
        dual = jac.shape[0] < jac.shape[1]
        normal = jac @ jac.T if dual else jac.T @ jac
        eye = torch.eye(normal.shape[0], dtype=normal.dtype)
        while True:
            factor, info = torch.linalg.cholesky_ex(normal + mu * eye)
            if int(info) == 0:
                if dual:
                    step = -jac.T @ torch.cholesky_solve(r[:, None], factor)[:, 0]
                else:
                    step = -torch.cholesky_solve(gradient[:, None], factor)[:, 0]
                trial_r = residuals(theta + step)
                trial_sse = float(trial_r @ trial_r)
                if trial_sse < sse:
                    theta = theta + step
                    mu *= mu_decrease
                    break
            mu *= mu_increase
            if mu > mu_max:
                return LmResult(theta, sse, epoch - 1, "mu above mu_max", history)
        r, jac = residuals_and_jacobian(theta)
        sse = float(r @ r)
        history.append(sse)
        if done is not None and done(r):
            return LmResult(theta, sse, epoch, "fitted", history)
    return LmResult(theta, sse, max_epochs, "max_epochs", history)


class DmlpPredictor(AffordanceModel):
    """The trained DMLP behind the common predictor interface (decoded by ``decode_outputs``)."""

    NAME = "dmlp"

    def outputs(self, states: np.ndarray, actions: np.ndarray) -> np.ndarray:
        """The regression outputs in code units, before decoding."""
        with torch.no_grad():
            y = self.network(encode_inputs(states, actions)).numpy()
        return y * TARGET_HALF_RANGE + TARGET_CENTRE

    def predict(self, states: np.ndarray, actions: np.ndarray) -> np.ndarray:
        return decode_outputs(self.outputs(states, actions))

    @classmethod
    def build_network(cls, metadata: dict) -> DmlpNetwork:
        return DmlpNetwork(tuple(int(h) for h in metadata.get("hidden_units", HIDDEN_UNITS)))


def fit_dmlp(
    states: np.ndarray,
    actions: np.ndarray,
    targets: np.ndarray,
    rng: np.random.Generator,
    max_epochs: int = 1000,
) -> tuple[DmlpNetwork, LmResult]:
    """One Levenberg-Marquardt fit from one Nguyen-Widrow draw."""
    network = DmlpNetwork()
    network.initialise(rng)
    x = encode_inputs(states, actions)
    y = encode_targets(targets)

    def residuals_and_jacobian(theta: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        network.set_parameter_vector(theta)
        out, jac = dmlp_jacobian(network, x)
        return out - y, jac

    def residuals(theta: torch.Tensor) -> torch.Tensor:
        network.set_parameter_vector(theta)
        with torch.no_grad():
            return network(x) - y

    margin = FIT_MARGIN / TARGET_HALF_RANGE
    result = levenberg_marquardt(
        residuals_and_jacobian,
        residuals,
        network.parameter_vector(),
        max_epochs=max_epochs,
        done=lambda r: float(r.abs().max()) < margin,
    )
    network.set_parameter_vector(result.theta)
    return network, result


def train_dmlp(
    states: np.ndarray,
    actions: np.ndarray,
    targets: np.ndarray,
    seed: int,
    restarts: int = 10,
    max_epochs: int = 1000,
    progress: Callable[[str], None] | None = None,
) -> DmlpPredictor:
    """Train on the given pairs, restarting from fresh Nguyen-Widrow draws (seeded by
    ``(seed, restart)``) until a fit has every residual below ``FIT_MARGIN``; otherwise keep the
    restart with the most training pairs decoded right (then the lowest error)."""
    best = None
    for restart in range(restarts):
        network, result = fit_dmlp(
            states, actions, targets, np.random.default_rng([seed, restart]), max_epochs
        )
        decoded = DmlpPredictor(network).predict(states, actions)
        correct = int((decoded == np.asarray(targets)).sum())
        if progress is not None:
            progress(
                f"dmlp restart {restart}: {correct}/{len(targets)} right, "
                f"sse {result.sse * TARGET_HALF_RANGE**2:.3g}, "
                f"{result.epochs} epochs ({result.stop_reason})"
            )
        score = (correct, -result.sse)
        if best is None or score > best[0]:
            best = (score, network, restart, result)
        if result.stop_reason == "fitted":
            break
    (correct, _), network, restart, result = best
    metadata = {
        "seed": int(seed),
        "restart": int(restart),
        "epochs": int(result.epochs),
        "sse": float(result.sse * TARGET_HALF_RANGE**2),
        "train_pairs": int(len(targets)),
        "train_correct": int(correct),
        "hidden_units": list(HIDDEN_UNITS),
        "scaling": "inputs and target codes mapped linearly onto [-1, 1]",
        "decode": "floor(y + 0.5) clipped to -1..45",
    }
    return DmlpPredictor(network, metadata)
