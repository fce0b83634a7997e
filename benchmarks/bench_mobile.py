"""Speed and learning of Banjanovic-Mehmedovic et al.'s (2012) ball approach: the data set of 102 approaches, then Table
3.

Collects one simulated approach per ball position of :func:`ball_positions` (the paper's
N = 102; a fresh world each, the camera rendered 90 x 70 at every behaviour step, physics
at 240 Hz, control at 40 Hz; the motor errors of ``DATASET_MOTOR_ERRORS`` from ``--seed``
unless ``--exact``), then trains the networks of Table 3 on the 63/31/6 % split.
Prints JSON lines ``{"name", "value", "unit"}``: approaches per second, the whole
collection's time, how many gripped, the training time of the paper's best configuration
(2 hidden layers, 20 units, 500 epochs), its test RMS and its Table 4 (the prediction set),
then each Table 3 row's errors beside the paper's (``"paper"``).

Usage: ``python benchmarks/bench_mobile.py [--seed N] [--exact] [--no-table] [--write-dataset CSV]
[--figure PNG]``
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # one core, before numpy loads its BLAS

import argparse  # noqa: E402
import json  # noqa: E402
import logging  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

from gazesim.agents.ball_approach.learning import (  # noqa: E402
    PAPER_TABLE3,
    TABLE3_CONFIGS,
    chain_dataset,
    error_table,
    path_figure_data,
    position_errors,
    prediction_table,
    split_dataset,
    table3_rms,
)
from gazesim.agents.ball_approach.network import train_network  # noqa: E402
from gazesim.agents.ball_approach.scene import (  # noqa: E402
    ball_positions,
    collect_approaches,
    collect_dataset,
    results_table,
)

BEST = 5  # Table 3's row with the paper's minimum RMS, 3.63
PAPER_TABLE4 = {  # Banjanovic-Mehmedovic et al. (2012), Table 4: real (d, alpha) and the network's
    (15, 160): {"d": 0, "alpha": 150, "d_nn": 0.37, "alpha_nn": 149.95},
    (25, 140): {"d": 12, "alpha": 135, "d_nn": 10.57, "alpha_nn": 129.83},
    (35, 120): {"d": 18, "alpha": 120, "d_nn": 19.65, "alpha_nn": 119.99},
    (45, 100): {"d": 30, "alpha": 100, "d_nn": 30.99, "alpha_nn": 100.04},
    (55, 80): {"d": 36, "alpha": 80, "d_nn": 38.83, "alpha_nn": 79.46},
    (65, 60): {"d": 48, "alpha": 60, "d_nn": 47.09, "alpha_nn": 59.12},
}


DECAY = 0.01  # this timing benchmark's own weight decay, an input (the task chooses its own on validation)


def emit(name: str, value: float, unit: str, **peers: float) -> None:
    print(json.dumps({"name": name, "value": round(float(value), 4), "unit": unit, **peers}), flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0, help="seed of the split and the weights")
    parser.add_argument("--no-table", action="store_true", help="skip the ten trainings of Table 3")
    parser.add_argument("--write-dataset", metavar="CSV", help="save the collected data set")
    parser.add_argument("--exact", action="store_true", help="no motor errors (DATASET_MOTOR_ERRORS)")
    parser.add_argument("--figure", metavar="PNG", help="save the paths of figs. 7-8 for the prediction set")
    args = parser.parse_args()
    logging.basicConfig(level=logging.WARNING)

    start = time.perf_counter()
    rng = np.random.default_rng(args.seed)
    if args.exact:
        results = collect_approaches(ball_positions(), rng)
    else:
        results = collect_dataset(rng)
    wall = time.perf_counter() - start
    emit("approaches_per_second", len(results) / wall, "approaches/s")
    emit("collection_time_102", wall, "s")
    emit("approaches_gripped", sum(r["gripped"] for r in results), "of 102")
    emit("approaches_with_four_coefficients", sum(r["chain"] is not None for r in results), "of 102")
    steps = [r["behaviour_steps"] for r in results]
    emit("behaviour_steps_mean", float(np.mean(steps)), "steps")
    emit("simulated_time_mean", float(np.mean([r["t_end"] for r in results])), "s")
    reached = np.array([[r["d_cm"], r["reached"]["d_cm"]] for r in results if r["chain"] is not None])
    emit("d_chain_minus_reached_mean", float(np.mean(reached[:, 0] - reached[:, 1])), "cm")
    if args.write_dataset:
        results_table(results).to_csv(args.write_dataset, index=False)

    x, k = chain_dataset(results)
    rng = np.random.default_rng(args.seed)
    split = split_dataset(x, rng)
    train, test, _ = split
    best = TABLE3_CONFIGS[BEST]
    child = rng.spawn(len(TABLE3_CONFIGS))[BEST]  # the Generator error_table gives this row
    start = time.perf_counter()
    net = train_network(x[train], k[train], hidden=best.hidden, max_epochs=best.epochs, weight_decay=DECAY, rng=child)
    emit("training_time_best_config", time.perf_counter() - start, "s", epochs=net.nfev)
    e_d, e_a = position_errors(k[test], net.predict(x[test]))
    emit("test_rms_best_config", table3_rms(e_d, e_a), "", paper=PAPER_TABLE3[BEST][4])
    predict = split[2]
    table4 = prediction_table(net, x[predict], k[predict])
    for row in table4.itertuples():
        paper = PAPER_TABLE4.get((int(row.rho), int(row.theta)))
        for col in ("d", "alpha", "d_nn", "alpha_nn"):
            peers = {"paper": paper[col]} if paper else {}
            emit(
                f"table4_{int(row.rho)}_{int(row.theta)}_{col}",
                getattr(row, col),
                "deg" if "alpha" in col else "cm",
                **peers,
            )
    if args.figure:
        from gazesim.agents.ball_approach.figures import plot_behaviour_paths

        balls, paths = path_figure_data(net, x[predict], k[predict])
        fig, _ = plot_behaviour_paths(balls, paths, title="prediction set: paths from the chain and the network")
        fig.savefig(args.figure, dpi=120)
    if args.no_table:
        return
    start = time.perf_counter()
    table, _, _ = error_table(x, k, np.random.default_rng(args.seed), weight_decay=DECAY)
    emit("training_time_table3", time.perf_counter() - start, "s")
    for (_, row), paper in zip(table.iterrows(), PAPER_TABLE3, strict=True):
        tag = f"L{int(row.L)}_N{int(row.N_n)}_M{int(row.M_ne)}_lr{row.L_r:g}"
        for col, ref in zip(("E_d", "E_alpha", "EP_d", "EP_alpha", "RMS"), paper, strict=True):
            emit(
                f"table3_{tag}_{col}",
                row[col],
                "cm^2" if col.endswith("_d") else ("deg^2" if "alpha" in col else ""),
                paper=ref,
            )


if __name__ == "__main__":
    main()
