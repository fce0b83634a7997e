"""Behaviour learning of Banjanovic-Mehmedovic et al. (2012) (sections 6-7): split, train, and the tables of errors.

The data set is one row per ball position: ``(rho, theta)`` and the chain ``(k1..k4)`` the
simulated robot took (:func:`gazesim.agents.ball_approach.scene.collect_approaches`). It is divided
into training (63 %), test (31 %) and prediction (6 %) samples (:func:`split_dataset`); a
network is trained per configuration of Table 3 (:data:`TABLE3_CONFIGS`) and scored on the
positions ``(d, alpha)`` that the transform of eq. 8-14 gives for its predicted chains,
against those of the true chains (:func:`error_table`); :func:`prediction_table` is Table 4.

Tuning never sees the test set (:func:`tuned_table`): a validation split (:data:`VALIDATION_FRACTION`
of the training samples, :func:`validation_split`) is carved from the training samples; the
weight decay is chosen from the grid :data:`WEIGHT_DECAYS` by the validation RMS of the reference
configuration :data:`DECAY_CONFIG`, the networks are fitted on the rest of the training samples,
and "the best network" is the one of least validation RMS; its test RMS is what is reported.

The RMS column. Banjanovic-Mehmedovic et al. (2012) call it the root mean square error of the test set and does not
give its formula; its values are ``sqrt(n / (n - 1) * (E_d + E_alpha))`` with n = 32 test
samples, to within 0.01, in nine of Table 3's ten rows (the ninth row's E_alpha reads 736).
So here ``RMS = sqrt(sum(e_d**2 + e_alpha**2) / (n - 1))`` over the test samples
(:func:`table3_rms`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from gazesim.agents.ball_approach.chains import behaviour_transform, chain_path
from gazesim.agents.ball_approach.network import ChainNetwork, train_network

__all__ = [
    "PAPER_TABLE3",
    "TABLE3_CONFIGS",
    "TABLE4_POSITIONS",
    "DECAY_CONFIG",
    "VALIDATION_FRACTION",
    "WEIGHT_DECAYS",
    "NetworkConfig",
    "TunedTable",
    "chain_dataset",
    "error_table",
    "path_figure_data",
    "position_errors",
    "prediction_table",
    "split_dataset",
    "table3_rms",
    "tuned_table",
    "validation_split",
]

SPLIT = (0.63, 0.31, 0.06)
"""Training, test and prediction fractions (Banjanovic-Mehmedovic et al. 2012, section 6)."""

TABLE4_POSITIONS = ((15, 160), (25, 140), (35, 120), (45, 100), (55, 80), (65, 60))
"""The prediction set of Banjanovic-Mehmedovic et al.'s (2012) Table 4, (rho cm, theta deg)."""


@dataclass(frozen=True)
class NetworkConfig:
    """One row of Banjanovic-Mehmedovic et al.'s (2012) Table 3: hidden layers L, hidden units N_n in all, epochs M_ne,
    learning rate L_r (recorded, not used; see :mod:`gazesim.agents.ball_approach.network`)."""

    layers: int
    units: int
    epochs: int
    learning_rate: float

    @property
    def hidden(self) -> tuple[int, ...]:
        """The hidden layer sizes: the units shared evenly by the layers (20 in 2: 10 + 10)."""
        base, extra = divmod(self.units, self.layers)
        return tuple(base + (k < extra) for k in range(self.layers))


TABLE3_CONFIGS = (
    NetworkConfig(1, 10, 500, 0.001),
    NetworkConfig(1, 10, 1000, 0.001),
    NetworkConfig(1, 20, 500, 0.01),
    NetworkConfig(1, 30, 500, 0.001),
    NetworkConfig(2, 30, 500, 0.001),
    NetworkConfig(2, 20, 500, 0.01),
    NetworkConfig(2, 20, 1000, 0.01),
    NetworkConfig(2, 30, 500, 0.1),
    NetworkConfig(2, 20, 1500, 0.1),
    NetworkConfig(2, 30, 1500, 0.01),
)
"""The network configurations of Banjanovic-Mehmedovic et al.'s (2012) Table 3, in its order."""

PAPER_TABLE3 = (
    # E_d, E_alpha (test MSE), EP_d, EP_alpha (prediction MSE), RMS; row 9's E_alpha is
    # printed "736" (see the module docstring)
    (7.74, 7.77, 3.29, 4.55, 4.00),
    (5.18, 8.48, 2.45, 4.44, 3.76),
    (5.57, 10.5, 7.13, 3.11, 4.07),
    (38.13, 13.6, 29.7, 8.88, 7.30),
    (5.99, 8.65, 4.20, 14.43, 3.89),
    (5.01, 7.77, 2.43, 4.63, 3.63),
    (7.57, 8.07, 3.57, 4.43, 4.02),
    (8.52, 8.93, 4.79, 4.30, 4.25),
    (8.86, 736.0, 3.04, 4.43, 3.80),
    (17.62, 10.6, 3.06, 4.30, 5.40),
)
"""Banjanovic-Mehmedovic et al.'s (2012) Table 3 values, row by row as :data:`TABLE3_CONFIGS`."""

VALIDATION_FRACTION = 0.2
"""Share of the training samples held out for validation (64 training samples: 51 fitted, 13 validation)."""

WEIGHT_DECAYS = (1e-3, 1e-2, 1e-1)
"""The grid of weight decays :func:`tuned_table` chooses from (fixed before any test figure was looked at)."""

DECAY_CONFIG = TABLE3_CONFIGS[5]
"""The configuration on which the weight decay is chosen: the paper's best row (2 layers, 20 units, 500 epochs)."""


def chain_dataset(results: Sequence[dict[str, Any]]) -> tuple[np.ndarray, np.ndarray]:
    """Inputs ``(rho, theta)`` (n, 2) and chains (n, 4) of the approaches with a chain.

    Approaches whose action sequence needs more than four coefficients (``chain`` None, see
    :func:`gazesim.agents.ball_approach.behaviour_chain`) or that did not grip the ball are left out.
    """
    keep = [r for r in results if r.get("chain") is not None and r.get("gripped")]
    if not keep:
        raise ValueError("results: no approach with a chain and a gripped ball")
    x = np.array([[r["rho_cm"], r["theta_deg"]] for r in keep], dtype=float)
    k = np.array([r["chain"] for r in keep], dtype=float)
    return x, k


def split_dataset(
    x: np.ndarray,
    rng: np.random.Generator,
    *,
    fractions: tuple[float, float, float] = SPLIT,
    predict_at: Sequence[tuple[float, float]] | None = TABLE4_POSITIONS,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Indices of the training, test and prediction samples (Banjanovic-Mehmedovic et al. 2012, section 6: 63/31/6 %).

    The prediction set is the rows at ``predict_at`` (by default Table 4's six positions,
    those present in ``x``), topped up or cut to its share at random; the rest is shuffled
    and cut into training and test. Sizes are the fractions of ``len(x)`` rounded (102 rows:
    64, 32, 6).

    Returns
    -------
    train, test, predict
        Disjoint integer index arrays covering ``range(len(x))``.
    """
    pts = np.asarray(x, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 3:
        raise ValueError(f"x: expected (n >= 3, 2) positions, got shape {pts.shape}")
    f = np.asarray(fractions, dtype=float)
    if f.shape != (3,) or (f <= 0).any() or not np.isclose(f.sum(), 1.0):
        raise ValueError(f"fractions={fractions!r}: expected three positive shares summing to 1")
    n = len(pts)
    n_predict = max(1, round(f[2] * n))
    n_test = max(1, round(f[1] * n))
    chosen = []
    for rho, theta in predict_at or ():
        hit = np.nonzero(np.isclose(pts[:, 0], rho) & np.isclose(pts[:, 1], theta))[0]
        chosen += [int(i) for i in hit[:1] if int(i) not in chosen]
    rest = np.setdiff1d(np.arange(n), chosen)
    rest = rng.permutation(rest)
    predict = np.array(chosen[:n_predict] + list(rest[: max(0, n_predict - len(chosen))]), dtype=int)
    rest = np.setdiff1d(np.arange(n), predict)
    rest = rng.permutation(rest)
    return np.sort(rest[n_test:]), np.sort(rest[:n_test]), np.sort(predict)


def validation_split(
    train: np.ndarray, rng: np.random.Generator, *, fraction: float = VALIDATION_FRACTION
) -> tuple[np.ndarray, np.ndarray]:
    """Cut the training indices into fitted and validation indices, at random from ``rng``.

    Returns
    -------
    fit, validation
        Disjoint sorted index arrays whose union is ``train``; ``validation`` holds
        ``round(fraction * len(train))`` of them, at least 2 (the RMS needs two).
    """
    idx = np.asarray(train, dtype=int)
    if not 0 < fraction < 1:
        raise ValueError(f"fraction={fraction!r}: expected a share in (0, 1)")
    n_val = max(2, round(fraction * idx.size))
    if idx.size - n_val < 1:
        raise ValueError(f"train: {idx.size} samples are too few to hold {n_val} out for validation")
    perm = rng.permutation(idx)
    return np.sort(perm[n_val:]), np.sort(perm[:n_val])


def position_errors(chains: np.ndarray, predicted: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Errors of ``(d, alpha)`` (cm, degrees) between predicted and true chains, by eq. 8-14."""
    d, a = behaviour_transform(np.atleast_2d(chains))
    dp, ap = behaviour_transform(np.atleast_2d(predicted))
    return np.asarray(dp - d), np.asarray(ap - a)


def table3_rms(e_d: np.ndarray, e_alpha: np.ndarray) -> float:
    """Banjanovic-Mehmedovic et al.'s (2012) Table 3 RMS of the test set: ``sqrt(sum(e_d² + e_alpha²) / (n - 1))``
    (inferred from the table; see the module docstring)."""
    e_d, e_alpha = np.asarray(e_d, dtype=float), np.asarray(e_alpha, dtype=float)
    if e_d.shape != e_alpha.shape or e_d.ndim != 1 or e_d.size < 2:
        raise ValueError("e_d, e_alpha: expected two 1-d arrays of the same length >= 2")
    return float(np.sqrt(np.sum(e_d**2 + e_alpha**2) / (e_d.size - 1)))


def _scores(net: ChainNetwork, x: np.ndarray, k: np.ndarray, test: np.ndarray, predict: np.ndarray) -> dict[str, float]:
    e_d, e_a = position_errors(k[test], net.predict(x[test]))
    p_d, p_a = position_errors(k[predict], net.predict(x[predict]))
    return {
        "E_d": float(np.mean(e_d**2)),
        "E_alpha": float(np.mean(e_a**2)),
        "EP_d": float(np.mean(p_d**2)),
        "EP_alpha": float(np.mean(p_a**2)),
        "RMS": table3_rms(e_d, e_a),
    }


def error_table(
    x: np.ndarray,
    k: np.ndarray,
    rng: np.random.Generator,
    *,
    configs: Sequence[NetworkConfig] = TABLE3_CONFIGS,
    weight_decay: float,
    split: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
) -> tuple[pd.DataFrame, list[ChainNetwork], tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Banjanovic-Mehmedovic et al.'s (2012) Table 3 on a data set: one network per configuration, its errors.

    The split is drawn once from ``rng`` (unless given) and shared by all rows; each row's
    initial weights come from its own child Generator, so rows that differ only in the
    learning rate are separate trainings, as the paper's are. ``weight_decay`` is the caller's
    (every row's); :func:`tuned_table` chooses it on a validation split instead.

    Returns
    -------
    table
        One row per configuration: ``L, N_n, M_ne, L_r``, the test MSEs ``E_d, E_alpha``,
        the prediction MSEs ``EP_d, EP_alpha``, ``RMS`` (test set), and ``epochs_used``.
    networks
        The trained networks, in the table's order.
    split
        ``(train, test, predict)`` indices.
    """
    xs, ks = np.asarray(x, dtype=float), np.asarray(k, dtype=float)
    if ks.ndim != 2 or ks.shape[1] != 4 or len(ks) != len(xs):
        raise ValueError(f"k: expected ({len(xs)}, 4) chains, got shape {ks.shape}")
    train, test, predict = split if split is not None else split_dataset(xs, rng)
    rows, nets = [], []
    for config, child in zip(configs, rng.spawn(len(configs)), strict=True):
        net = train_network(
            xs[train],
            ks[train],
            hidden=config.hidden,
            max_epochs=config.epochs,
            weight_decay=weight_decay,
            rng=child,
        )
        nets.append(net)
        rows.append(
            {
                "L": config.layers,
                "N_n": config.units,
                "M_ne": config.epochs,
                "L_r": config.learning_rate,
                **_scores(net, xs, ks, test, predict),
                "epochs_used": net.nfev,
            }
        )
    return pd.DataFrame(rows), nets, (train, test, predict)


def _rms(net: ChainNetwork, x: np.ndarray, k: np.ndarray, rows: np.ndarray) -> float:
    return table3_rms(*position_errors(k[rows], net.predict(x[rows])))


@dataclass(frozen=True)
class TunedTable:
    """Table 3 with its hyper-parameters chosen on validation (:func:`tuned_table`)."""

    table: pd.DataFrame
    """One row per configuration, as :func:`error_table`'s, with ``val_RMS`` (validation set) and ``chosen``."""
    networks: list[ChainNetwork]
    """The trained networks, in the table's order."""
    split: tuple[np.ndarray, np.ndarray, np.ndarray]
    """``(train, test, predict)`` indices: the 63/31/6 % split."""
    fit: np.ndarray
    """The training indices the networks were fitted on."""
    validation: np.ndarray
    """The training indices held out for choosing the decay and the network."""
    weight_decay: float
    """The decay chosen from the grid."""
    decay_rms: dict[float, float]
    """Validation RMS of :data:`DECAY_CONFIG` for each decay of the grid."""
    chosen: int
    """Row of the network of least validation RMS."""


def tuned_table(
    x: np.ndarray,
    k: np.ndarray,
    rng: np.random.Generator,
    *,
    configs: Sequence[NetworkConfig] = TABLE3_CONFIGS,
    decays: Sequence[float] = WEIGHT_DECAYS,
    decay_config: NetworkConfig = DECAY_CONFIG,
    validation_fraction: float = VALIDATION_FRACTION,
    max_epochs: int | None = None,
    split: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
) -> TunedTable:
    """Table 3 with the weight decay and the best network chosen on a validation split, never on the test set.

    Draws from ``rng``, in order: the 63/31/6 % split (unless given), the validation part of the
    training samples, one Generator per decay for ``decay_config``'s training, one per row.
    Every network is fitted on the training samples outside the validation part.

    Parameters
    ----------
    max_epochs
        A cap on every row's epochs (and ``decay_config``'s); None: each configuration's own.
    """
    xs, ks = np.asarray(x, dtype=float), np.asarray(k, dtype=float)
    if ks.ndim != 2 or ks.shape[1] != 4 or len(ks) != len(xs):
        raise ValueError(f"k: expected ({len(xs)}, 4) chains, got shape {ks.shape}")
    if not decays:
        raise ValueError("decays: expected at least one weight decay")
    train, test, predict = split if split is not None else split_dataset(xs, rng)
    fit, validation = validation_split(train, rng, fraction=validation_fraction)

    def epochs(config: NetworkConfig) -> int:
        return config.epochs if max_epochs is None else min(config.epochs, int(max_epochs))

    decay_rms = {}
    for decay, child in zip(decays, rng.spawn(len(decays)), strict=True):
        net = train_network(
            xs[fit], ks[fit], hidden=decay_config.hidden, max_epochs=epochs(decay_config), weight_decay=decay, rng=child
        )
        decay_rms[float(decay)] = _rms(net, xs, ks, validation)
    weight_decay = min(decay_rms, key=lambda d: decay_rms[d])  # the first of equals
    rows, nets = [], []
    for config, child in zip(configs, rng.spawn(len(configs)), strict=True):
        net = train_network(
            xs[fit], ks[fit], hidden=config.hidden, max_epochs=epochs(config), weight_decay=weight_decay, rng=child
        )
        nets.append(net)
        rows.append(
            {
                "L": config.layers,
                "N_n": config.units,
                "M_ne": config.epochs,
                "L_r": config.learning_rate,
                **_scores(net, xs, ks, test, predict),
                "val_RMS": _rms(net, xs, ks, validation),
                "epochs_used": net.nfev,
            }
        )
    table = pd.DataFrame(rows)
    chosen = int(np.argmin(table["val_RMS"].to_numpy()))
    table["chosen"] = np.arange(len(table)) == chosen
    return TunedTable(table, nets, (train, test, predict), fit, validation, weight_decay, decay_rms, chosen)


def prediction_table(net: ChainNetwork, x: np.ndarray, k: np.ndarray) -> pd.DataFrame:
    """Banjanovic-Mehmedovic et al.'s (2012) Table 4: per position, the real chain and ``(d, alpha)`` and the network's.

    Columns ``rho, theta, k1..k4, d, alpha, k1_nn..k4_nn, d_nn, alpha_nn`` (one row per
    position; the paper prints the transpose).
    """
    xs, ks = np.atleast_2d(np.asarray(x, dtype=float)), np.atleast_2d(np.asarray(k, dtype=float))
    pred = net.predict(xs)
    d, a = behaviour_transform(ks)
    dn, an = behaviour_transform(pred)
    table: dict[str, np.ndarray | float] = {"rho": xs[:, 0], "theta": xs[:, 1]}
    table.update({f"k{i + 1}": ks[:, i] for i in range(4)})
    table.update(d=d, alpha=a)
    table.update({f"k{i + 1}_nn": pred[:, i] for i in range(4)})
    table.update(d_nn=dn, alpha_nn=an)
    return pd.DataFrame(table)


def path_figure_data(
    net: ChainNetwork,
    x: np.ndarray,
    k: np.ndarray,
) -> tuple[np.ndarray, dict[str, list[np.ndarray]]]:
    """Balls and paths for :func:`gazesim.agents.ball_approach.figures.plot_behaviour_paths`:
    the path of each real chain and of the network's chain (Banjanovic-Mehmedovic et al. 2012, figs. 7-8), cm."""
    xs, ks = np.atleast_2d(np.asarray(x, dtype=float)), np.atleast_2d(np.asarray(k, dtype=float))
    theta = np.radians(xs[:, 1])
    balls = xs[:, :1] * np.column_stack([np.cos(theta), np.sin(theta)])
    pred = net.predict(xs)
    return balls, {
        "chain": [chain_path(c) for c in ks],
        "network": [chain_path(c) for c in pred],
    }
