"""Task programs: the demonstrator's steps, their progress in the world and the phase labels.

A :class:`TaskProgram` does not act; it watches the world and says which step the
demonstration is at and when a step is complete (dm_control's task hooks: ``reset``,
``update``, ``phase``). The demonstrator's policy reads the current step from its observation
and acts it out with motor schemas.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from gazesim.scenarios.schema import TaskStep

__all__ = [
    "TaskProgram",
    "arrangement",
    "container_of",
    "cup_number",
    "is_seriation_chain",
    "nested_in_order",
    "step_label",
    "structure_of",
    "subassembly_orders",
]

SAY_S = 2.0  # s a 'say' step lasts from its utterance
_CUP = re.compile(r"^cup(\d+)$")


def cup_number(stimulus_id: str) -> int | None:
    """The size rank of a cup id (``cup3`` → 3), or None for anything else."""
    match = _CUP.match(stimulus_id)
    return int(match.group(1)) if match else None


def structure_of(world, outer: str) -> list[str]:
    """The cups nested inside ``outer`` (recursively), ``outer`` included, smallest first."""
    cups = [o for o in world.object_ids if cup_number(o) is not None]
    inside = [c for c in cups if c != outer and world.contains(outer, c)]
    return sorted([outer, *inside], key=lambda c: cup_number(c) or 0)


def is_seriation_chain(steps: Sequence[TaskStep]) -> bool:
    """Whether ``steps`` nest a row of cups by size: each a ``place-into`` of a cup into the
    next larger one, the target of each the object of the next (``1→2, 2→3, …``)."""
    if not steps or any(s.action != "place-into" or s.target is None for s in steps):
        return False
    numbers = [(cup_number(s.object), cup_number(s.target or "")) for s in steps]
    if any(a is None or b is None or a >= b for a, b in numbers):
        return False
    return all(s.target == nxt.object for s, nxt in zip(steps, steps[1:]))


def subassembly_orders(n_steps: int) -> list[tuple[int, ...]]:
    """Every order of a seriation chain's ``n_steps`` steps that nests by sub-assembly.

    Step ``k`` of the chain puts cup ``k`` into cup ``k+1``. Done in any order, the steps end
    with every cup in the next larger one: step ``k`` grasps cup ``k`` (the outer cup of what
    is nested in it so far) and places it into cup ``k+1`` (the inner cup of its structure).
    The order is a sub-assembly (Greenfield et al. 1972; the attention-framework paper (n.d.),
    section 2.3: "a previously constructed structure consisting of two or more cups is moved
    as a unit in another cup or cup structure") when at least one step moves a structure,
    i.e. some step ``k`` comes after step ``k-1``: every order but the one that builds from the
    largest cup down, a single cup at a time. For five cups that is 23 of the 24 orders; a
    chain of one step has its one order.

    Examples
    --------
    >>> subassembly_orders(2)
    [(0, 1)]
    >>> len(subassembly_orders(4))
    23
    """
    if n_steps < 1:
        raise ValueError(f"n_steps={n_steps}: expected at least one step")
    orders = []
    for order in itertools.permutations(range(n_steps)):
        where = {step: i for i, step in enumerate(order)}
        if n_steps == 1 or any(where[k - 1] < where[k] for k in range(1, n_steps)):
            orders.append(order)
    return orders


def _short(stimulus_id: str) -> str:
    number = cup_number(stimulus_id)
    return str(number) if number is not None else stimulus_id


def step_label(step: TaskStep, structure: list[str] | None = None) -> str:
    """A readable label: ``1→2``, ``(1,2)→3``, ``move block-red``, ``push ball``, ``say cup3``."""
    if step.action == "place-into":
        parts = structure or [step.object]
        acting = ",".join(_short(p) for p in parts)
        acting = f"({acting})" if len(parts) > 1 else acting
        return f"{acting}→{_short(step.target or '')}"
    return f"{step.action} {step.object}"


@dataclass
class TaskProgram:
    """Progress of the demonstrator's task in the world.

    Parameters
    ----------
    spec
        The task from the scenario (its ``steps``).
    demonstrator
        The demonstrator's name (its hands hold and release the objects).
    """

    spec: Any
    demonstrator: str
    index: int = 0
    labels: list[str] = field(default_factory=list)
    _moved_from: np.ndarray | None = None

    def reset(self, world) -> None:
        self.index = 0
        self.labels = [step_label(s) for s in self.spec.steps]
        self._begin(world)

    @property
    def steps(self) -> list[TaskStep]:
        return self.spec.steps

    @property
    def done(self) -> bool:
        return self.index >= len(self.spec.steps)

    @property
    def current(self) -> TaskStep | None:
        return None if self.done else self.spec.steps[self.index]

    def _begin(self, world) -> None:
        step = self.current
        if step is None:
            return
        self._moved_from = world.position(step.object).copy()
        if step.action == "place-into":
            self.labels[self.index] = step_label(step, structure_of(world, step.object))

    def update(self, world, *, holding: set[str], said: dict[str, float], t: float) -> bool:
        """Advance past the current step if the world shows it complete; True if it did."""
        step = self.current
        if step is None or not self._complete(world, step, holding, said, t):
            return False
        self.index += 1
        self._begin(world)
        return True

    def _complete(self, world, step: TaskStep, holding: set[str], said: dict[str, float], t: float) -> bool:
        if step.action == "say":  # the demonstrator dwells on what it names
            return step.object in said and t - said[step.object] >= SAY_S
        if step.object in holding:
            return False
        if step.action == "place-into":
            return world.contains(step.target, step.object)
        if step.action == "move":
            error = np.hypot(*(world.position(step.object)[:2] - np.asarray(step.to)))
            return bool(error < 0.03)
        # push / hit: the object has been displaced along the direction and has come to rest
        assert self._moved_from is not None and step.direction is not None
        shift = world.position(step.object)[:2] - self._moved_from[:2]
        direction = np.asarray(step.direction) / np.hypot(*step.direction)
        resting = np.linalg.norm(world.velocity(step.object)) < 0.01
        return bool(float(shift @ direction) > 0.03 and resting)

    @property
    def cups(self) -> list[str]:
        """The cups the task's steps name (the ones a seriation must nest)."""
        named = {ref for step in self.spec.steps for ref in (step.object, step.target) if ref}
        return sorted((c for c in named if cup_number(c) is not None), key=lambda c: cup_number(c) or 0)

    def phase(self, schema_name: str) -> str:
        """The phase label written into the timeline: ``"(1,2)→3: transport"``."""
        if self.done:
            return "done"
        return f"{self.labels[self.index]}: {schema_name}"


def container_of(world, obj: str) -> str | None:
    """The smallest cup holding ``obj`` (its immediate container), or None."""
    holders = [c for c in world.object_ids if cup_number(c) is not None and c != obj and world.contains(c, obj)]
    return min(holders, key=lambda c: cup_number(c) or 0) if holders else None


def arrangement(world) -> dict[str, str | None]:
    """Each cup's immediate container, or None."""
    return {cup: container_of(world, cup) for cup in world.object_ids if cup_number(cup) is not None}


def nested_in_order(world, cups: list[str] | None = None) -> bool | None:
    """Whether every cup sits inside the next larger one (centre inside its rim, below its
    rim height), over ``cups`` (default: every cup of the world); None for fewer than two."""
    cups = cups if cups is not None else [o for o in world.object_ids if cup_number(o) is not None]
    cups = sorted(cups, key=lambda c: cup_number(c) or 0)
    if len(cups) < 2:
        return None
    return all(world.contains(outer, inner) for inner, outer in zip(cups, cups[1:]))
