"""The ``task:`` block of a demonstrator–imitator scenario."""

from __future__ import annotations

from pydantic import Field

from gazesim.scenarios.schema import TaskStep
from gazesim.tasks import TaskSpec

__all__ = ["InteractionSpec"]


class InteractionSpec(TaskSpec):
    """The demonstrator's task program: its steps in order (see
    :class:`gazesim.scenarios.schema.TaskStep`)."""

    steps: list[TaskStep] = Field(min_length=1)
    shuffle_cups: bool = Field(
        False, description="each episode puts the cups in the scene's cup places in a random order"
    )
    draw_program: bool = Field(
        False,
        description="each episode demonstrates the seriation's steps in an order drawn at random "
        "from the sub-assembly orders (a seriation whose steps are a chain 1→2, 2→3, …; "
        "see gazesim.agents.interaction.program.subassembly_orders)",
    )
    shuffle_steps: bool = Field(
        False,
        description="each episode demonstrates the steps in a random order (not for a seriation, "
        "whose steps build on each other)",
    )
