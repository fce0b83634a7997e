"""Chance levels of the imitators that never watch, against drawn demonstrations.

With ``task.draw_program`` the demonstrated order of a seriation chain is drawn uniformly from
:func:`~gazesim.agents.interaction.program.subassembly_orders`. An imitator that ignores the
demonstration recovers it by chance: ``size-prior`` always answers the canonical order,
``random`` an order drawn from the same set, independently. Both match the demonstration with
probability ``1 / len(orders)``; their expected recovered agreement (1 − normalised edit
distance, :func:`~gazesim.agents.interaction.results.sequence_agreement`) is the mean over the
demonstrations (and, for ``random``, over its own draws) — exact, by enumeration.
"""

from __future__ import annotations

from functools import cache

import numpy as np

from gazesim.agents.interaction.program import subassembly_orders
from gazesim.agents.interaction.results import sequence_agreement

__all__ = ["chance_levels"]


@cache
def chance_levels(n_steps: int) -> dict[str, dict[str, float]]:
    """Per baseline: ``recovered_equal`` (the probability of recovering the demonstrated
    order) and ``recovered_agreement`` (its expected agreement with it).

    Examples
    --------
    >>> levels = chance_levels(2)  # one sub-assembly order of two steps: no chance to miss
    >>> levels["random"]["recovered_equal"], levels["size-prior"]["recovered_agreement"]
    (1.0, 1.0)
    """
    orders = subassembly_orders(n_steps)
    canonical = tuple(range(n_steps))

    def steps(order: tuple[int, ...]) -> list[tuple[int]]:
        return [(k,) for k in order]

    agree = np.array([[sequence_agreement(steps(a), steps(b)) for b in orders] for a in orders])
    prior = agree[orders.index(canonical)]
    return {
        "size-prior": {"recovered_equal": 1.0 / len(orders), "recovered_agreement": float(prior.mean())},
        "random": {"recovered_equal": 1.0 / len(orders), "recovered_agreement": float(agree.mean())},
    }
