"""The feed-forward network of Banjanovic-Mehmedovic et al. (2012), section 6, trained with Levenberg-Marquardt.

From the ball's position ``(rho, theta)`` to the four chain coefficients ``(k1, k2, k3, k4)``:
one or two hidden layers of tansig (tanh) units and a purelin (linear) output layer, inputs
and targets scaled to [-1, 1] on the training set (MATLAB's ``mapminmax``, which Banjanovic-Mehmedovic et al.'s (2012)
``tansig``/``purelin``/``trainlm`` vocabulary implies), hidden weights drawn by the
Nguyen-Widrow rule (MATLAB's ``initnw``) from a numpy Generator.

Training minimises the squared error with :func:`scipy.optimize.least_squares` (``method='lm'``,
MINPACK's Levenberg-Marquardt) on an analytic Jacobian; one "epoch" is one evaluation of the
residuals, so ``max_epochs`` is ``max_nfev``. A weight decay (residuals
``sqrt(weight_decay) * w``, against the squared error of the [-1, 1]-scaled targets) is part
of the objective: MINPACK needs at least as many residuals as parameters, which two hidden
layers of 15 units on 64 training samples would not have, and it keeps the interpolation
between the training positions smooth. Its value is chosen on a validation split of the
training samples (:func:`gazesim.agents.ball_approach.learning.tuned_table`).

Banjanovic-Mehmedovic et al.'s (2012) "learning rate" (0.001-0.1, trainlm's initial ``mu``) has no counterpart
here: MINPACK adapts its damping through a trust region from the first step.
Early stopping on a validation set, trainlm's default, is available (``validation=``) but
not used by :mod:`gazesim.agents.ball_approach.learning`, whose validation split chooses the
decay and the network instead.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TypedDict

import numpy as np
from scipy.optimize import least_squares

__all__ = ["ChainNetwork", "forward", "n_params", "train_network"]


@dataclass(frozen=True)
class ChainNetwork:
    """A trained network: layer sizes, weights and the [-1, 1] scalings of inputs and outputs."""

    sizes: tuple[int, ...]
    """Units per layer, inputs first, outputs last, e.g. (2, 20, 4)."""
    params: np.ndarray
    """All weights and biases, flattened layer by layer (W then b)."""
    x_range: tuple[np.ndarray, np.ndarray]
    """Training inputs' minimum and maximum per column."""
    y_range: tuple[np.ndarray, np.ndarray]
    """Training targets' minimum and maximum per column."""
    nfev: int = 0
    """Residual evaluations used in training (the "epochs")."""
    cost: float = float("nan")
    """Final value of the training objective (half the sum of squared residuals)."""

    def predict(self, x: np.ndarray) -> np.ndarray:
        """Outputs (n, n_out) in target units for inputs (n, n_in) in input units."""
        xs = _as_matrix("x", x, self.sizes[0])
        out = forward(self.params, self.sizes, _scale(xs, *self.x_range))
        return _unscale(out, *self.y_range)


def _as_matrix(name: str, value: np.ndarray, cols: int | None = None) -> np.ndarray:
    arr = np.asarray(value, dtype=np.float64)
    if arr.ndim != 2 or (cols is not None and arr.shape[1] != cols):
        raise ValueError(f"{name}: expected shape (n, {cols or 'm'}), got {arr.shape}")
    if not np.isfinite(arr).all():
        raise ValueError(f"{name}: expected finite values, found NaN or infinity")
    return arr


def _scale(v: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    span = np.where(hi > lo, hi - lo, 1.0)  # a constant column maps to -1 (mapminmax: to ymin)
    return 2.0 * (v - lo) / span - 1.0


def _unscale(v: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    span = np.where(hi > lo, hi - lo, 1.0)
    return (v + 1.0) * span / 2.0 + lo


def _layers(params: np.ndarray, sizes: tuple[int, ...]) -> list[tuple[np.ndarray, np.ndarray]]:
    out, at = [], 0
    for n_in, n_out in zip(sizes[:-1], sizes[1:], strict=True):
        w = params[at : at + n_in * n_out].reshape(n_out, n_in)
        at += n_in * n_out
        out.append((w, params[at : at + n_out]))
        at += n_out
    return out


def n_params(sizes: tuple[int, ...]) -> int:
    """Number of weights and biases of a network with these layer sizes."""
    return sum((a + 1) * b for a, b in zip(sizes[:-1], sizes[1:], strict=True))


def forward(params: np.ndarray, sizes: tuple[int, ...], x: np.ndarray) -> np.ndarray:
    """Network outputs (n, sizes[-1]) for scaled inputs (n, sizes[0]): tansig hidden layers,
    a purelin output layer (Banjanovic-Mehmedovic et al. 2012, section 6)."""
    a = x
    layers = _layers(params, sizes)
    for k, (w, b) in enumerate(layers):
        z = a @ w.T + b
        a = z if k == len(layers) - 1 else np.tanh(z)
    return a


def _jacobian(params: np.ndarray, sizes: tuple[int, ...], x: np.ndarray) -> np.ndarray:
    """d outputs / d params, shape (n * n_out, n_params), rows ordered as ``outputs.ravel()``."""
    layers = _layers(params, sizes)
    acts = [x]
    for w, b in layers[:-1]:
        acts.append(np.tanh(acts[-1] @ w.T + b))
    n, n_out = x.shape[0], sizes[-1]
    delta = np.broadcast_to(np.eye(n_out), (n, n_out, n_out))  # d out_o / d z_L
    blocks = []
    for k in range(len(layers) - 1, -1, -1):
        a_in = acts[k]
        blocks.append(
            np.concatenate(
                [
                    np.einsum("noj,ni->noji", delta, a_in).reshape(n, n_out, -1),
                    delta,
                ],
                axis=2,
            )
        )
        if k:
            w = layers[k][0]
            delta = np.einsum("noj,ji->noi", delta, w) * (1.0 - acts[k] ** 2)[:, None, :]
    return np.concatenate(blocks[::-1], axis=2).reshape(n * n_out, -1)


def _nguyen_widrow(sizes: tuple[int, ...], rng: np.random.Generator) -> np.ndarray:
    """Initial weights: Nguyen-Widrow for the tansig layers (inputs scaled to [-1, 1]),
    uniform in +-1/sqrt(fan-in) for the linear output layer."""
    parts = []
    for k, (n_in, n_out) in enumerate(zip(sizes[:-1], sizes[1:], strict=True)):
        if k == len(sizes) - 2:
            bound = 1.0 / np.sqrt(n_in)
            parts += [rng.uniform(-bound, bound, n_out * n_in), rng.uniform(-bound, bound, n_out)]
            continue
        beta = 0.7 * n_out ** (1.0 / n_in)
        w = rng.uniform(-1.0, 1.0, (n_out, n_in))
        w *= beta / np.linalg.norm(w, axis=1, keepdims=True)
        parts += [w.ravel(), rng.uniform(-beta, beta, n_out)]
    return np.concatenate(parts)


class _Watch(TypedDict):
    x: np.ndarray
    y: np.ndarray
    best: float
    p: np.ndarray | None
    fails: int


class _EarlyStop(Exception):
    """The validation error has not improved for ``max_fail`` epochs."""


def train_network(
    x: np.ndarray,
    y: np.ndarray,
    *,
    hidden: tuple[int, ...] = (20,),
    max_epochs: int = 500,
    weight_decay: float,
    rng: np.random.Generator,
    validation: tuple[np.ndarray, np.ndarray] | None = None,
    max_fail: int = 6,
) -> ChainNetwork:
    """Fit a tansig/purelin network to ``(x, y)`` with Levenberg-Marquardt (Banjanovic-Mehmedovic et al. 2012, section
    6).

    Parameters
    ----------
    x, y
        Training inputs (n, n_in) and targets (n, n_out), e.g. ``(rho, theta)`` and
        ``(k1, k2, k3, k4)``; not modified.
    hidden
        Units of the hidden layers: ``(20,)`` is one layer of 20, ``(10, 10)`` two layers
        with 20 in all (Banjanovic-Mehmedovic et al.'s (2012) N_n counts the units of all hidden layers).
    max_epochs
        Residual evaluations allowed (Banjanovic-Mehmedovic et al.'s (2012) M_ne).
    weight_decay
        Weight of the squared-weights penalty, relative to the squared error on the
        [-1, 1]-scaled targets (see the module docstring); >= 0. No default: the paper has
        none, and :func:`~gazesim.agents.ball_approach.learning.tuned_table` chooses it on a
        validation split.
    rng
        Source of the initial weights.
    validation
        Inputs and targets for early stopping, as MATLAB's trainlm does by default: training
        ends when the validation error has not improved for ``max_fail`` epochs in a row, and
        the weights with the least validation error are returned. None: no early stopping.
    max_fail
        Epochs without improvement before stopping (trainlm's default, 6).

    Returns
    -------
    ChainNetwork

    Raises
    ------
    ValueError
        On mismatched or non-finite data, empty or non-positive ``hidden``, ``max_epochs``
        < 1, a negative ``weight_decay``, or fewer residuals than weights with no decay.
    """
    xs, ys = _as_matrix("x", x), _as_matrix("y", y)
    if xs.shape[0] != ys.shape[0] or xs.shape[0] == 0:
        raise ValueError(f"x, y: expected the same number (> 0) of rows, got {xs.shape[0]} and {ys.shape[0]}")
    if not hidden or any(int(h) < 1 for h in hidden):
        raise ValueError(f"hidden={hidden!r}: expected one or more positive layer sizes")
    if max_epochs < 1:
        raise ValueError(f"max_epochs={max_epochs!r}: expected >= 1")
    if not weight_decay >= 0:
        raise ValueError(f"weight_decay={weight_decay!r}: expected >= 0")
    sizes = (xs.shape[1], *(int(h) for h in hidden), ys.shape[1])
    if weight_decay == 0 and ys.size < n_params(sizes):
        raise ValueError(
            f"hidden={hidden!r}: {n_params(sizes)} weights but only {ys.size} residuals; "
            "Levenberg-Marquardt needs weight_decay > 0 here"
        )
    x_range = (xs.min(axis=0), xs.max(axis=0))
    y_range = (ys.min(axis=0), ys.max(axis=0))
    xn, yn = _scale(xs, *x_range), _scale(ys, *y_range)
    root = np.sqrt(weight_decay)

    def residuals(p: np.ndarray) -> np.ndarray:
        r = (forward(p, sizes, xn) - yn).ravel()
        return np.concatenate([r, root * p]) if weight_decay else r

    watch: _Watch | None = None
    if validation is not None:
        xv, yv = (
            _as_matrix("validation x", validation[0], xs.shape[1]),
            _as_matrix("validation y", validation[1], ys.shape[1]),
        )
        watch = {"x": _scale(xv, *x_range), "y": _scale(yv, *y_range), "best": np.inf, "p": None, "fails": 0}

    def jac(p: np.ndarray) -> np.ndarray:
        # MINPACK asks for the Jacobian once per accepted step: once per epoch
        if watch is not None:
            err = float(np.mean((forward(p, sizes, watch["x"]) - watch["y"]) ** 2))
            if err < watch["best"]:
                watch.update({"best": err, "p": p.copy(), "fails": 0})
            else:
                watch["fails"] += 1
                if watch["fails"] >= max_fail:
                    raise _EarlyStop
        j = _jacobian(p, sizes, xn)
        return np.vstack([j, root * np.eye(p.size)]) if weight_decay else j

    calls = {"n": 0}

    def counted(p: np.ndarray) -> np.ndarray:
        calls["n"] += 1
        return residuals(p)

    try:
        fit = least_squares(
            counted,
            _nguyen_widrow(sizes, rng),
            jac=jac,
            method="lm",
            max_nfev=int(max_epochs),
        )
        params = fit.x
        if watch is not None and watch["p"] is not None:  # LM ended first: the better of the two
            end = float(np.mean((forward(params, sizes, watch["x"]) - watch["y"]) ** 2))
            params = params if end <= watch["best"] else watch["p"]
    except _EarlyStop:
        assert watch is not None and watch["p"] is not None
        params = watch["p"]
    cost = 0.5 * float(np.sum(residuals(params) ** 2))
    return ChainNetwork(
        sizes=sizes,
        params=np.array(params, copy=True),
        x_range=x_range,
        y_range=y_range,
        nfev=calls["n"],
        cost=cost,
    )
