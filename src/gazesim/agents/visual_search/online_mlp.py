"""A small multi-layer perceptron learned online, as Natale et al. (2007) learn its internal models.

Natale et al. (2007) ("The hand internal model"): "a multi-layer perceptron network with sigmoidal units trained
with backpropagation; learning was performed online by storing all new samples and performing
batch learning every few new samples. The learning process was validated by testing the
ability of the network to predict new samples: when a new sample was obtained the network was
used to predict the output given the input; the resulting output was compared to the current
one and the error computed." :class:`OnlineRegressor` does exactly that: :meth:`add` first
predicts the new sample (its error goes into :attr:`errors`, the learning curve), stores it, and
every ``train_every`` samples retrains on all of them.

One hidden layer of sigmoid units, a linear output, inputs and outputs scaled by fixed offsets
and spans (the robot knows its joints' ranges), full-batch Adam on the mean squared error.
Weights are drawn from the numpy Generator given (Glorot-uniform), never from torch's global
generator; CPU float64 on one thread throughout (:func:`one_thread`), so a run is the same for
the same seed on any machine (a multi-threaded BLAS splits these small products differently
with the thread count, and on a loaded machine spends most of its time waiting).
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np
import torch
from numpy.typing import ArrayLike

__all__ = ["OnlineRegressor", "one_thread"]


@contextmanager
def one_thread() -> Iterator[None]:
    """Run torch on one intra-op thread inside the block, restoring the count after it."""
    before = torch.get_num_threads()
    if before != 1:
        torch.set_num_threads(1)
    try:
        yield
    finally:
        if before != 1:
            torch.set_num_threads(before)


class OnlineRegressor:
    """y = W2 sigmoid(W1 x + b1) + b2 on scaled inputs and outputs, learned from a growing set.

    Parameters
    ----------
    in_offset, in_span, out_offset, out_span : (n_in,) and (n_out,) arrays
        x_scaled = (x - offset) / span, likewise for y.
    hidden : int, hidden units (Natale et al. 2007: 20 for the hand model, 12 for the reaching map)
    rng : numpy.random.Generator, draws the initial weights
    train_every : int, retrain after this many new samples
    epochs : int, Adam steps per retraining
    lr : float, Adam's step size
    """

    def __init__(
        self,
        in_offset: ArrayLike,
        in_span: ArrayLike,
        out_offset: ArrayLike,
        out_span: ArrayLike,
        *,
        hidden: int,
        rng: np.random.Generator,
        train_every: int = 10,
        epochs: int = 300,
        lr: float = 0.02,
    ) -> None:
        self._xo, self._xs = (np.asarray(v, dtype=np.float64) for v in (in_offset, in_span))
        self._yo, self._ys = (np.asarray(v, dtype=np.float64) for v in (out_offset, out_span))
        if self._xo.shape != self._xs.shape or self._yo.shape != self._ys.shape:
            raise ValueError("in_offset/in_span and out_offset/out_span must match in shape")
        if np.any(self._xs <= 0) or np.any(self._ys <= 0):
            raise ValueError("in_span and out_span must be > 0")
        if hidden < 1 or train_every < 1 or epochs < 1:
            raise ValueError("hidden, train_every and epochs must be >= 1")
        n_in, n_out = self._xo.size, self._yo.size
        self.train_every, self.epochs, self.lr = int(train_every), int(epochs), float(lr)

        def glorot(fan_in: int, fan_out: int) -> torch.Tensor:
            limit = np.sqrt(6.0 / (fan_in + fan_out))
            return torch.tensor(rng.uniform(-limit, limit, (fan_out, fan_in)), dtype=torch.float64)

        self._params = [
            glorot(n_in, hidden).requires_grad_(),
            torch.zeros(hidden, dtype=torch.float64, requires_grad=True),
            glorot(hidden, n_out).requires_grad_(),
            torch.zeros(n_out, dtype=torch.float64, requires_grad=True),
        ]
        self._x: list[np.ndarray] = []
        self._y: list[np.ndarray] = []
        self.errors: list[np.ndarray] = []
        """Per sample, the prediction error (output units) made before learning from it."""

    def __len__(self) -> int:
        return len(self._x)

    def _forward(self, x: torch.Tensor) -> torch.Tensor:
        w1, b1, w2, b2 = self._params
        return torch.sigmoid(x @ w1.T + b1) @ w2.T + b2

    def predict(self, x: ArrayLike) -> np.ndarray:
        """The network's output for input(s) x, (n_in,) or (m, n_in), in output units."""
        xa = np.asarray(x, dtype=np.float64)
        with torch.no_grad(), one_thread():
            y = self._forward(torch.from_numpy((xa - self._xo) / self._xs)).numpy()
        return y * self._ys + self._yo

    def add(self, x: ArrayLike, y: ArrayLike) -> np.ndarray:
        """Predict a new sample, record the error, store it, retrain when due; returns the error."""
        xa, ya = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
        if xa.shape != self._xo.shape or ya.shape != self._yo.shape:
            raise ValueError(f"x, y: expected shapes {self._xo.shape} and {self._yo.shape}, got {xa.shape}, {ya.shape}")
        error = self.predict(xa) - ya
        self.errors.append(error)
        self._x.append(xa)
        self._y.append(ya)
        if len(self._x) % self.train_every == 0:
            self.train()
        return error

    def train(self, epochs: int | None = None) -> float:
        """Full-batch training on every stored sample; returns the final scaled MSE."""
        if not self._x:
            return float("nan")
        x = torch.from_numpy((np.array(self._x) - self._xo) / self._xs)
        y = torch.from_numpy((np.array(self._y) - self._yo) / self._ys)
        opt = torch.optim.Adam(self._params, lr=self.lr)
        loss = torch.tensor(float("nan"))
        with one_thread():
            for _ in range(self.epochs if epochs is None else int(epochs)):
                opt.zero_grad()
                loss = torch.mean((self._forward(x) - y) ** 2)
                loss.backward()
                opt.step()
        return float(loss.detach())
