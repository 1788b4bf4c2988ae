"""The paper's DMLP core: Nguyen-Widrow initialisation, the analytic Jacobian, our
Levenberg-Marquardt, and the decode rule."""

import numpy as np
import pytest
import torch

from apprentice.systems.affordance import dmlp as dmlp


def test_nguyen_widrow_scales_each_unit_to_beta_and_bounds_the_biases():
    units, fan_in = 46, 2
    weights, biases = dmlp.nguyen_widrow(fan_in, units, np.random.default_rng(3))
    beta = 0.7 * units ** (1.0 / fan_in)
    # Logistic units carry the tanh rule's weights doubled (sigmoid(2z) = (1 + tanh z) / 2).
    np.testing.assert_allclose(np.linalg.norm(weights / 2.0, axis=1), beta)
    assert np.all(np.abs(biases / 2.0) <= beta)
    assert weights.shape == (units, fan_in) and biases.shape == (units,)


def test_nguyen_widrow_maps_the_input_range_exactly():
    # Same draws: the [0, 1] layer on x equals the [-1, 1] layer on 2x - 1.
    w_sym, b_sym = dmlp.nguyen_widrow(46, 8, np.random.default_rng(5))
    w_01, b_01 = dmlp.nguyen_widrow(46, 8, np.random.default_rng(5), 0.0, 1.0)
    x = np.random.default_rng(0).uniform(0.0, 1.0, size=(10, 46))
    np.testing.assert_allclose(x @ w_01.T + b_01, (2 * x - 1) @ w_sym.T + b_sym, atol=1e-12)


def test_nguyen_widrow_is_deterministic_given_the_generator():
    first = dmlp.nguyen_widrow(2, 46, np.random.default_rng(7))
    again = dmlp.nguyen_widrow(2, 46, np.random.default_rng(7))
    other = dmlp.nguyen_widrow(2, 46, np.random.default_rng(8))
    np.testing.assert_array_equal(first[0], again[0])
    assert not np.allclose(first[0], other[0])


def test_analytic_jacobian_matches_finite_differences():
    net = dmlp.DmlpNetwork()
    net.initialise(np.random.default_rng(1))
    x = dmlp.encode_inputs(np.array([0, 7, 20, 45, 33]), np.array([0, 3, 7, 5, 1]))
    y, jac = dmlp.dmlp_jacobian(net, x)
    theta = net.parameter_vector()
    assert jac.shape == (5, theta.numel()) == (5, 523)
    with torch.no_grad():
        np.testing.assert_allclose(y, net(x), atol=1e-12)
    eps = 1e-6
    numeric = torch.empty_like(jac)
    for i in range(theta.numel()):
        step = torch.zeros_like(theta)
        step[i] = eps
        net.set_parameter_vector(theta + step)
        with torch.no_grad():
            plus = net(x)
        net.set_parameter_vector(theta - step)
        with torch.no_grad():
            minus = net(x)
        numeric[:, i] = (plus - minus) / (2 * eps)
    np.testing.assert_allclose(jac, numeric, rtol=1e-6, atol=1e-8)


def test_levenberg_marquardt_solves_rosenbrock():
    def residuals(theta):
        return torch.stack([10.0 * (theta[1] - theta[0] ** 2), 1.0 - theta[0]])

    def residuals_and_jacobian(theta):
        jac = torch.tensor([[-20.0 * float(theta[0]), 10.0], [-1.0, 0.0]], dtype=torch.float64)
        return residuals(theta), jac

    result = dmlp.levenberg_marquardt(
        residuals_and_jacobian,
        residuals,
        torch.tensor([-1.2, 1.0], dtype=torch.float64),
        max_epochs=200,
        done=lambda r: float(r @ r) < 1e-20,
    )
    assert result.stop_reason == "fitted"
    np.testing.assert_allclose(result.theta, [1.0, 1.0], atol=1e-8)
    assert all(later < earlier for earlier, later in zip(result.history, result.history[1:]))


def test_levenberg_marquardt_fits_a_small_dmlp():
    net = dmlp.DmlpNetwork(hidden=(6, 3))
    net.initialise(np.random.default_rng(2))
    x = torch.linspace(-1, 1, 25, dtype=torch.float64)[:, None].repeat(1, 2)
    target = torch.sin(2.5 * x[:, 0]) * 0.8

    def residuals(theta):
        net.set_parameter_vector(theta)
        with torch.no_grad():
            return net(x) - target

    def residuals_and_jacobian(theta):
        net.set_parameter_vector(theta)
        out, jac = dmlp.dmlp_jacobian(net, x)
        return out - target, jac

    result = dmlp.levenberg_marquardt(
        residuals_and_jacobian, residuals, net.parameter_vector(), max_epochs=150
    )
    assert result.history[-1] < 1e-3 * result.history[0]
    assert all(later <= earlier for earlier, later in zip(result.history, result.history[1:]))


def test_decode_rounds_to_the_nearest_code_and_reads_below_minus_half_as_not_afforded():
    y = np.array([-7.0, -0.6, -0.5, -0.4, 12.49, 12.5, 44.6, 100.0])
    np.testing.assert_array_equal(dmlp.decode_outputs(y), [-1, -1, 0, 0, 12, 13, 45, 45])


def test_inputs_and_targets_span_minus_one_to_one():
    x = dmlp.encode_inputs(np.array([0, 45]), np.array([0, 7]))
    np.testing.assert_allclose(x, [[-1.0, -1.0], [1.0, 1.0]])
    np.testing.assert_allclose(dmlp.encode_targets(np.array([-1, 45])), [-1.0, 1.0])


def test_training_is_deterministic_given_the_seed():
    states, actions = np.arange(10), np.arange(10) % 8
    targets = np.where(states % 3 == 0, -1, states)
    first = dmlp.train_dmlp(states, actions, targets, seed=4, restarts=1, max_epochs=5)
    again = dmlp.train_dmlp(states, actions, targets, seed=4, restarts=1, max_epochs=5)
    for a, b in zip(first.state_dict().values(), again.state_dict().values()):
        assert torch.equal(a, b)


@pytest.mark.parametrize("restart_fits", [False, True])
def test_training_restarts_until_a_fit(monkeypatch, restart_fits):
    calls = []
    real_fit = dmlp.fit_dmlp

    def fake_fit(states, actions, targets, rng, max_epochs):
        network, result = real_fit(states, actions, targets, rng, max_epochs=1)
        calls.append(rng)
        result.stop_reason = "fitted" if restart_fits and len(calls) == 2 else "max_epochs"
        return network, result

    monkeypatch.setattr(dmlp, "fit_dmlp", fake_fit)
    model = dmlp.train_dmlp(np.arange(4), np.zeros(4, int), np.arange(4), seed=0, restarts=3)
    assert len(calls) == (2 if restart_fits else 3)
    assert 0 <= model.metadata["restart"] < len(calls)
