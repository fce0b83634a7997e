"""The scripted policies: what the runner plugs into the env for each agent."""

from __future__ import annotations

from collections.abc import Mapping
from typing import cast

from gazesim.agents.interaction.demonstrator import DemonstratorPolicy
from gazesim.agents.interaction.imitator import ImitatorPolicy
from gazesim.agents.interaction.spec import InteractionSpec
from gazesim.scenarios.schema import Role, Scenario
from gazesim.spaces import AgentSpaces
from gazesim.tasks import Policy

__all__ = ["interaction_policies"]


def interaction_policies(scenario: Scenario, spaces: Mapping[str, AgentSpaces]) -> dict[str, Policy]:
    """The scripted demonstrator and imitators of a demonstrator–imitator scenario."""
    table_half = scenario.world.table.half_extents
    policies: dict[str, Policy] = {}
    demonstrator = scenario.demonstrator
    assert demonstrator is not None
    for name, spec in scenario.agents.items():
        if spec.role is Role.DEMONSTRATOR:
            policies[name] = DemonstratorPolicy(
                name,
                cast(InteractionSpec, scenario.task).steps,
                spaces[name],
                table_half=table_half,
                lead_s=spec.gaze_lead_s,
                lead=spec.gaze_lead,
            )
        else:
            policies[name] = ImitatorPolicy(
                name,
                demonstrator,
                spaces[name],
                stage=spec.stage,
                vigilance=spec.vigilance,
                control_period=scenario.control_period,
                table_half=table_half,
                reproduce=name == scenario.imitators[0],
                baseline=spec.baseline,
                min_link_s=spec.min_link_s,
                link_share=spec.link_share,
            )
    return policies
