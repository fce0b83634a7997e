"""The scripted demonstration over many seeds: does it nest all five cups in order every time?

Runs only the demonstration part of ``cup-seriation`` (or ``--scenario``, e.g.
``cup-seriation-drawn``, whose seeds shuffle the cups and draw the program) for each seed and prints
JSON lines: ``demonstration_nested_share`` (with ``n``), the mean demonstration duration, and
``demonstration_failures`` listing any seed that failed.

Usage: ``python benchmarks/bench_demonstrations.py [--scenario NAME] [--seeds 100] [--workers 2]``
"""

from __future__ import annotations

import argparse
import json
from concurrent.futures import ProcessPoolExecutor


def one(job: tuple[str, int]) -> tuple[int, bool, float]:
    from gazesim.env import parallel_env
    from gazesim.runner import simulate

    scenario, seed = job
    env = parallel_env(scenario, condition="gaze", seed=seed, timing={"imitation_s": 0})
    record, _ = simulate(env, seed)
    env.close()
    demo = record.task["outcome"]["demonstration"]
    return seed, bool(demo["nested_in_order"]), float(demo["duration_s"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="cup-seriation")
    parser.add_argument("--seeds", type=int, default=100)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    with ProcessPoolExecutor(args.workers) as pool:
        results = list(pool.map(one, [(args.scenario, s) for s in range(args.seeds)]))
    nested = [ok for _, ok, _ in results]
    print(
        json.dumps(
            {
                "name": "demonstration_nested_share",
                "value": sum(nested) / len(nested),
                "n": len(nested),
                "unit": "share of seeds",
            }
        )
    )
    print(
        json.dumps(
            {
                "name": "demonstration_duration_mean",
                "value": round(sum(d for *_, d in results) / len(results), 3),
                "unit": "simulated s",
            }
        )
    )
    print(
        json.dumps({"name": "demonstration_failures", "value": [s for s, ok, _ in results if not ok], "unit": "seeds"})
    )


if __name__ == "__main__":
    main()
