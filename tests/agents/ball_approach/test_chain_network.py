"""The tansig/purelin network of Banjanovic-Mehmedovic et al. (2012) trained with Levenberg-Marquardt."""

from __future__ import annotations

import numpy as np
import pytest

from gazesim.agents.ball_approach.network import _jacobian, _nguyen_widrow, forward, n_params, train_network


@pytest.mark.parametrize("sizes", [(2, 5, 4), (2, 3, 4, 4), (3, 7, 1)])
@pytest.mark.parametrize("seed", [0, 1])
def test_jacobian_matches_central_differences(sizes, seed):
    rng = np.random.default_rng(seed)
    params = _nguyen_widrow(sizes, rng)
    x = rng.uniform(-1, 1, (6, sizes[0]))
    jac = _jacobian(params, sizes, x)
    assert jac.shape == (6 * sizes[-1], n_params(sizes))
    eps = 1e-6
    for k in range(params.size):
        step = np.zeros_like(params)
        step[k] = eps
        numeric = (forward(params + step, sizes, x) - forward(params - step, sizes, x)).ravel() / (2 * eps)
        np.testing.assert_allclose(jac[:, k], numeric, atol=1e-7)


def test_parameter_count_by_hand():
    assert n_params((2, 20, 4)) == 2 * 20 + 20 + 20 * 4 + 4 == 144
    assert n_params((2, 10, 10, 4)) == 30 + 110 + 44


def test_fits_a_smooth_map_and_generalises():
    rng = np.random.default_rng(3)
    x = rng.uniform([15, 0], [65, 180], (80, 2))  # the ball's (rho, theta) ranges

    def target(v):
        return np.column_stack([np.sin(np.radians(v[:, 1])) * v[:, 0] / 10, (v[:, 1] - 90) / 10])

    net = train_network(x, target(x), hidden=(10,), max_epochs=300, weight_decay=0.01, rng=np.random.default_rng(0))
    assert np.sqrt(np.mean((net.predict(x) - target(x)) ** 2)) < 0.05
    fresh = rng.uniform([20, 10], [60, 170], (40, 2))
    assert np.sqrt(np.mean((net.predict(fresh) - target(fresh)) ** 2)) < 0.15
    assert net.nfev <= 300


def test_linear_targets_in_their_own_units():
    x = np.column_stack([np.linspace(15, 65, 30), np.linspace(170, 10, 30)])
    y = np.column_stack([2 * x[:, 0] + 3, -x[:, 1] / 10])
    net = train_network(x, y, hidden=(4,), max_epochs=200, weight_decay=0.0, rng=np.random.default_rng(1))
    np.testing.assert_allclose(net.predict(x), y, atol=0.05)


def test_the_seed_decides_the_weights():
    rng = np.random.default_rng(5)
    x, y = rng.uniform(-1, 1, (30, 2)), rng.uniform(-1, 1, (30, 4))
    a = train_network(x, y, hidden=(5,), max_epochs=20, weight_decay=0.01, rng=np.random.default_rng(7))
    b = train_network(x, y, hidden=(5,), max_epochs=20, weight_decay=0.01, rng=np.random.default_rng(7))
    c = train_network(x, y, hidden=(5,), max_epochs=20, weight_decay=0.01, rng=np.random.default_rng(8))
    np.testing.assert_array_equal(a.params, b.params)
    assert not np.array_equal(a.params, c.params)


def test_inputs_are_not_modified():
    rng = np.random.default_rng(0)
    x, y = rng.uniform(-1, 1, (20, 2)), rng.uniform(-1, 1, (20, 4))
    x0, y0 = x.copy(), y.copy()
    net = train_network(x, y, hidden=(3,), max_epochs=10, weight_decay=0.01, rng=rng)
    net.predict(x)
    np.testing.assert_array_equal(x, x0)
    np.testing.assert_array_equal(y, y0)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        pytest.param({"y": np.zeros((5, 4))}, "same number", id="rows"),
        pytest.param({"hidden": ()}, "hidden", id="no-hidden"),
        pytest.param({"hidden": (0,)}, "hidden", id="zero-units"),
        pytest.param({"max_epochs": 0}, "max_epochs", id="epochs"),
        pytest.param({"weight_decay": -1.0}, "weight_decay", id="decay"),
        pytest.param({"hidden": (15, 15), "weight_decay": 0.0}, "residuals", id="too-many-weights"),
        pytest.param({"x": np.full((20, 2), np.nan)}, "finite", id="nan"),
    ],
)
def test_bad_training_arguments(kwargs, message):
    args = {"x": np.zeros((20, 2)), "y": np.zeros((20, 4)), "weight_decay": 0.01, "rng": np.random.default_rng(0)}
    args.update(kwargs)
    x, y = args.pop("x"), args.pop("y")
    with pytest.raises(ValueError, match=message):
        train_network(x, y, **args)


def test_predict_checks_its_input_width():
    rng = np.random.default_rng(0)
    net = train_network(
        rng.uniform(size=(20, 2)), rng.uniform(size=(20, 4)), hidden=(3,), max_epochs=5, weight_decay=0.01, rng=rng
    )
    with pytest.raises(ValueError, match="x"):
        net.predict(np.zeros((3, 3)))


def test_early_stopping_returns_the_weights_best_on_the_validation_set():
    rng = np.random.default_rng(11)
    x = rng.uniform(-1, 1, (40, 2))
    y = np.column_stack([x[:, 0] * x[:, 1], np.sin(3 * x[:, 0])]) + rng.normal(0, 0.3, (40, 2))
    xv = rng.uniform(-1, 1, (40, 2))
    yv = np.column_stack([xv[:, 0] * xv[:, 1], np.sin(3 * xv[:, 0])])

    def val_error(net):
        return np.mean((net.predict(xv) - yv) ** 2)

    args = {"hidden": (12,), "max_epochs": 300, "weight_decay": 1e-6}
    plain = train_network(x, y, rng=np.random.default_rng(2), **args)
    watched = train_network(x, y, rng=np.random.default_rng(2), validation=(xv, yv), max_fail=10_000, **args)
    assert val_error(watched) <= val_error(plain) + 1e-12  # the best point of the same descent
    early = train_network(x, y, rng=np.random.default_rng(2), validation=(xv, yv), max_fail=3, **args)
    assert early.nfev < plain.nfev
