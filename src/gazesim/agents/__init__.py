"""Agents: task programs, motor schemas, the scripted demonstrator and imitator policies."""

from typing import Any

__all__ = ["make_policies"]


def __getattr__(name: str) -> Any:
    # lazy, so that `gazesim.agents.motor` imports without the scenario layer
    if name == "make_policies":
        from gazesim.agents.policies import make_policies

        return make_policies
    raise AttributeError(name)
