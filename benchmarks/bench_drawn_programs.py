"""The drawn demonstrations of ``cup-seriation-drawn`` and the two baselines' chance levels.

For each seed: the sub-assembly order the episode demonstrates (``task.draw_program``) and the
programs the ``size-prior`` and ``random`` imitators would reproduce (their own
:meth:`~gazesim.agents.interaction.imitator.ImitatorPolicy.baseline_goals` on the first
observation, with their own policy streams). No physics beyond the reset, so hundreds of seeds
take a minute. Prints JSON lines: ``drawn_orders_distinct`` (of 23) and the least and most
frequent order's count; per baseline the share of seeds on which its program equals the
demonstrated one and its mean recovered agreement, each beside the exact chance level
(:func:`gazesim.agents.interaction.chance.chance_levels`).

Usage: ``python benchmarks/bench_drawn_programs.py [--seeds 300]``
"""

from __future__ import annotations

import argparse
import json
from collections import Counter

import numpy as np

from gazesim.agents.interaction.chance import chance_levels
from gazesim.agents.interaction.program import subassembly_orders
from gazesim.agents.interaction.results import sequence_agreement
from gazesim.env import parallel_env

SCENARIO = "cup-seriation-drawn"
BASELINES = ("size-prior", "random")


def emit(name: str, value: float, unit: str, **extra) -> None:
    print(json.dumps({"name": name, "value": round(float(value), 4), "unit": unit, **extra}), flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=300)
    args = parser.parse_args()
    drawn: list[tuple[tuple[str, str | None], ...]] = []
    guesses: dict[str, list[tuple[tuple[str, str], ...]]] = {b: [] for b in BASELINES}
    for baseline in BASELINES:
        env = parallel_env(SCENARIO, condition=baseline, seed=0)
        for seed in range(args.seeds):
            observations, _ = env.reset(seed=seed)
            program = tuple((s.object, s.target) for s in env.episode.task.program.steps)
            if baseline == BASELINES[0]:
                drawn.append(program)
            elif program != drawn[seed]:
                raise SystemExit(f"seed {seed}: the drawn program differs between conditions")
            policy = env.scripted_policies()["imitator"]
            policy.reset(env.policy_rng("imitator"))
            goals = policy.baseline_goals(observations["imitator"])
            guesses[baseline].append(tuple((a, t) for a, t, _ in goals))
        env.close()
    counts = Counter(drawn)
    n_orders = len(subassembly_orders(4))
    emit("drawn_orders_distinct", len(counts), f"orders of {n_orders}", n=args.seeds)
    emit("drawn_order_count_min", min(counts.values()) if len(counts) == n_orders else 0, "seeds")
    emit("drawn_order_count_max", max(counts.values()), "seeds")
    chance = chance_levels(4)
    for baseline, programs in guesses.items():
        equal = np.mean([g == d for g, d in zip(programs, drawn)])
        agreement = np.mean([sequence_agreement(list(g), list(d)) for g, d in zip(programs, drawn)])
        emit(
            f"{baseline}.recovered_equal", equal, "share of seeds", chance=round(chance[baseline]["recovered_equal"], 4)
        )
        emit(
            f"{baseline}.recovered_agreement",
            agreement,
            "1 - normalised edit distance",
            chance=round(chance[baseline]["recovered_agreement"], 4),
        )


if __name__ == "__main__":
    main()
