"""Behaviour learning of Banjanovic-Mehmedovic et al. (2012) on the gazesim data set: split, Table 3 and Table 4.

The data set is ``data/ball_approach_102.csv``: the approaches of
``collect_dataset(np.random.default_rng(0))`` (``benchmarks/bench_mobile.py --write-dataset``;
``test_ball_dataset.py`` checks, slowly, that the simulator still produces it).
"""

from __future__ import annotations

import math
from functools import cache, lru_cache
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from gazesim.agents.ball_approach import behaviour_transform
from gazesim.agents.ball_approach.learning import (
    PAPER_TABLE3,
    TABLE3_CONFIGS,
    TABLE4_POSITIONS,
    VALIDATION_FRACTION,
    WEIGHT_DECAYS,
    NetworkConfig,
    TunedTable,
    chain_dataset,
    error_table,
    path_figure_data,
    position_errors,
    prediction_table,
    split_dataset,
    table3_rms,
    tuned_table,
    validation_split,
)
from gazesim.agents.ball_approach.scene import results_from_table

DATASET = Path(__file__).parent / "data" / "ball_approach_102.csv"
BEST = TABLE3_CONFIGS[5]  # Banjanovic-Mehmedovic et al.'s (2012) best: 2 hidden layers, 20 units, 500 epochs
DECAY = 0.01  # these tests' own input: the task chooses its decay on a validation split (tuned_table)


@lru_cache(maxsize=1)
def dataset() -> tuple[np.ndarray, np.ndarray]:
    return chain_dataset(results_from_table(pd.read_csv(DATASET)))


def test_the_data_set_covers_the_grid():
    x, k = dataset()
    assert len(x) >= 100  # a chain of more than four runs is left out
    assert set(x[:, 0]) == {15, 25, 35, 45, 55, 65}
    assert (np.abs(k[:, 0] - np.round((x[:, 1] - 90) / 10)) <= 1).all()  # k1: turns to the ball
    assert (k[x[:, 0] == 15, 1] == 0).all()  # 15 cm away: the ball is in reach, no drive


def test_hidden_units_are_shared_by_the_layers():
    assert NetworkConfig(2, 30, 500, 0.1).hidden == (15, 15)
    assert NetworkConfig(1, 20, 500, 0.01).hidden == (20,)
    assert [c.hidden for c in TABLE3_CONFIGS[:4]] == [(10,), (10,), (20,), (30,)]


@pytest.mark.parametrize(("n", "sizes"), [(102, (64, 32, 6)), (101, (64, 31, 6))])
def test_split_is_63_31_6_percent(n, sizes):
    x = np.column_stack([np.repeat(np.arange(15, 75, 10), 17), np.tile(np.arange(10, 180, 10), 6)])[:n]
    train, test, predict = split_dataset(x, np.random.default_rng(0))
    assert (len(train), len(test), len(predict)) == sizes
    assert np.union1d(np.union1d(train, test), predict).tolist() == list(range(n))
    assert not set(train) & set(test) and not set(train) & set(predict) and not set(test) & set(predict)
    assert sorted(map(tuple, x[predict].tolist())) == sorted(map(tuple, map(list, TABLE4_POSITIONS)))


def test_split_is_drawn_from_the_generator():
    x, _ = dataset()
    a = split_dataset(x, np.random.default_rng(1))
    b = split_dataset(x, np.random.default_rng(1))
    c = split_dataset(x, np.random.default_rng(2))
    assert all(np.array_equal(u, v) for u, v in zip(a, b, strict=True))
    assert not np.array_equal(a[1], c[1])
    random_predict = split_dataset(x, np.random.default_rng(1), predict_at=None)[2]
    assert len(random_predict) == 6


def test_rms_formula_reproduces_the_papers_rms_column():
    # Table 3's RMS = sqrt(32/31 (E_d + E_alpha)) to 0.01 in every row but the ninth, whose
    # E_alpha is printed "736" (7.36 would give 4.09, not 3.80)
    for row, (e_d, e_alpha, _, _, rms) in enumerate(PAPER_TABLE3):
        errors_d = np.full(32, math.sqrt(e_d))
        errors_alpha = np.full(32, math.sqrt(e_alpha if row != 8 else 7.36))
        ours = table3_rms(errors_d, errors_alpha)
        if row == 8:
            assert abs(ours - rms) > 0.25
        else:
            assert ours == pytest.approx(rms, abs=0.01)


def test_position_errors_by_hand():
    e_d, e_a = position_errors(np.array([[0, 9, 0, 0]]), np.array([[0.5, 8.0, 0, 0]]))
    assert e_d[0] == pytest.approx(-6.0) and e_a[0] == pytest.approx(5.0)


@cache
def best_network(seed: int):
    x, k = dataset()
    table, (net,), (train, test, predict) = error_table(
        x, k, np.random.default_rng(seed), configs=(BEST,), weight_decay=DECAY
    )
    return net, train, test, predict, table.iloc[0]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_best_configuration_errs_within_the_papers_table3(seed):
    # Banjanovic-Mehmedovic et al.'s (2012) Table 3: RMS 3.63 (its best) to 7.30; on the gazesim data set the paper's
    # best configuration gives 2.23, 2.43, 2.62 for seeds 0-2 (2.2-6.6 over seeds 0-9)
    x, k = dataset()
    net, train, test, _, row = best_network(seed)
    e_d, e_a = position_errors(k[test], net.predict(x[test]))
    assert row.RMS == pytest.approx(table3_rms(e_d, e_a))
    assert row.RMS <= max(r[4] for r in PAPER_TABLE3)
    assert row.E_d <= max(r[0] for r in PAPER_TABLE3)  # 38.13 cm²
    fit_error = np.mean((net.predict(x[train]) - k[train]) ** 2)
    assert fit_error < np.mean((net.predict(x[test]) - k[test]) ** 2)  # the test set was held out


def test_error_table_rows_are_the_networks_scores():
    x, k = dataset()
    configs = (NetworkConfig(1, 10, 60, 0.001), NetworkConfig(2, 10, 60, 0.01))
    table, nets, (train, test, predict) = error_table(
        x, k, np.random.default_rng(4), configs=configs, weight_decay=DECAY
    )
    assert list(table.columns) == [
        "L",
        "N_n",
        "M_ne",
        "L_r",
        "E_d",
        "E_alpha",
        "EP_d",
        "EP_alpha",
        "RMS",
        "epochs_used",
    ]
    assert table[["L", "N_n", "M_ne"]].values.tolist() == [[1, 10, 60], [2, 10, 60]]
    for row, net in zip(table.itertuples(), nets, strict=True):
        e_d, e_a = position_errors(k[test], net.predict(x[test]))
        p_d, p_a = position_errors(k[predict], net.predict(x[predict]))
        assert row.E_d == pytest.approx(np.mean(e_d**2)) and row.EP_alpha == pytest.approx(np.mean(p_a**2))
        assert row.RMS == pytest.approx(table3_rms(e_d, e_a))
        assert row.epochs_used <= 60
    assert nets[0].sizes == (2, 10, 4) and nets[1].sizes == (2, 5, 5, 4)


def test_prediction_table_is_table4():
    x, k = dataset()
    net, _, _, predict, _ = best_network(0)
    table = prediction_table(net, x[predict], k[predict])
    assert len(table) == 6
    assert sorted(zip(table.rho, table.theta, strict=True)) == sorted(TABLE4_POSITIONS)
    d, alpha = behaviour_transform(table[["k1", "k2", "k3", "k4"]].to_numpy())
    np.testing.assert_allclose(table.d, d)
    d_nn, alpha_nn = behaviour_transform(table[["k1_nn", "k2_nn", "k3_nn", "k4_nn"]].to_numpy())
    np.testing.assert_allclose(table.alpha_nn, alpha_nn)
    assert (np.abs(table.k1_nn - table.k1) < 1).all()  # the turns towards the ball are learnt


def test_path_figure_data_ends_where_the_transform_says():
    x, k = dataset()
    net, _, _, predict, _ = best_network(0)
    balls, paths = path_figure_data(net, x[predict], k[predict])
    for name, chains in (("chain", k[predict]), ("network", net.predict(x[predict]))):
        d, alpha = behaviour_transform(chains)
        ends = np.array([p[-1] for p in paths[name]])
        np.testing.assert_allclose(np.hypot(ends[:, 0], ends[:, 1]), d, atol=1e-9)
    np.testing.assert_allclose(np.hypot(balls[:, 0], balls[:, 1]), x[predict, 0])


SMALL = (NetworkConfig(1, 6, 40, 0.001), NetworkConfig(2, 8, 40, 0.01), NetworkConfig(1, 10, 40, 0.01))


def small_tuning(x: np.ndarray, k: np.ndarray, seed: int) -> TunedTable:
    return tuned_table(x, k, np.random.default_rng(seed), configs=SMALL, decay_config=SMALL[0])


def test_validation_split_lies_inside_the_training_samples():
    x, _ = dataset()
    rng = np.random.default_rng(3)
    train, test, predict = split_dataset(x, rng)
    fit, validation = validation_split(train, rng)
    assert len(validation) == round(VALIDATION_FRACTION * len(train)) and len(fit) + len(validation) == len(train)
    assert np.intersect1d(fit, validation).size == 0
    assert set(fit) | set(validation) == set(train)
    assert not set(validation) & (set(test) | set(predict))
    other = validation_split(train, np.random.default_rng(4))[1]
    assert not np.array_equal(other, validation)  # drawn from the generator


@pytest.mark.parametrize("seed", [0, 1])
def test_decay_and_network_choice_do_not_see_the_test_set(seed):
    x, k = dataset()
    tuned = small_tuning(x, k, seed)
    _, test, predict = tuned.split
    assert set(tuned.validation) <= set(tuned.split[0]) and not set(tuned.validation) & set(test)
    assert tuned.weight_decay in WEIGHT_DECAYS and set(tuned.decay_rms) == set(WEIGHT_DECAYS)
    assert tuned.weight_decay == min(tuned.decay_rms, key=tuned.decay_rms.get)
    assert tuned.chosen == int(tuned.table["val_RMS"].idxmin()) and tuned.table["chosen"].sum() == 1
    corrupt = k.copy()
    corrupt[test] = np.random.default_rng(9).permutation(corrupt[test])[:, ::-1] * 3.0
    corrupt[predict] = 0.0
    again = small_tuning(x, corrupt, seed)
    assert again.weight_decay == tuned.weight_decay and again.decay_rms == tuned.decay_rms
    assert again.chosen == tuned.chosen
    np.testing.assert_array_equal(again.table["val_RMS"], tuned.table["val_RMS"])
    assert not np.allclose(again.table["RMS"], tuned.table["RMS"])  # the test figures did change
    for net in tuned.networks:  # fitted on the training samples outside the validation part
        np.testing.assert_array_equal(net.x_range[0], x[tuned.fit].min(axis=0))
