"""Every sub-assembly order of the seriation, demonstrated on one seed without the shuffle.

Runs ``cup-seriation`` with its four steps in each of the 23 sub-assembly orders
(:func:`gazesim.agents.interaction.program.subassembly_orders`), the cups in their fixed places,
in one condition and seed, and prints per order a JSON line (``order.<steps>``: 1 when the
imitator recovered the demonstrated program, with the demonstration's and the imitation's
nesting, the recovered agreement and the per-segment link strengths), then the totals. It
separates the program's effect from the shuffled cups' (``cup-seriation-drawn`` has both).

Usage: ``python benchmarks/bench_subassembly_orders.py [--condition gaze] [--seed 0] [--workers 2]``
"""

from __future__ import annotations

import argparse
import json
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from gazesim.agents.interaction.program import subassembly_orders
from gazesim.runner import run_one
from gazesim.scenarios import apply_overrides, load_scenario, resolve


def one(job: tuple[tuple[int, ...], str, int]) -> dict:
    order, condition, seed = job
    base = load_scenario("cup-seriation")
    chain = base.task.model_dump()["steps"]
    scenario = apply_overrides(base, {"task": {"steps": [chain[k] for k in order]}})
    with tempfile.TemporaryDirectory() as out:
        result = run_one(resolve(scenario, condition, seed), Path(out), record=False)
        summary = json.loads((result.path / "summary.json").read_text())
    found = summary["outcome"]
    imitation = found["imitation"]
    return {
        "name": "order." + "".join(str(k + 1) for k in order),
        "value": int(imitation["recovered_agreement"] == 1.0),
        "unit": "recovered = demonstrated",
        "demo_nested": found["demonstration"]["nested_in_order"],
        "imitation_nested": imitation["nested_in_order"],
        "recovered_agreement": imitation["recovered_agreement"],
        "links": [[s["acting"], s["target"], s["link_strength"]] for s in imitation["segments"]],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--condition", default="gaze")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    jobs = [(order, args.condition, args.seed) for order in subassembly_orders(4)]
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(one, jobs))
    for row in rows:
        print(json.dumps(row), flush=True)
    n = len(rows)
    for name, key in (("demo_nested", "demo_nested"), ("imitation_nested", "imitation_nested")):
        print(
            json.dumps({"name": f"orders_{name}", "value": sum(bool(r[key]) for r in rows), "n": n, "unit": "orders"})
        )
    print(json.dumps({"name": "orders_recovered", "value": sum(r["value"] for r in rows), "n": n, "unit": "orders"}))


if __name__ == "__main__":
    main()
