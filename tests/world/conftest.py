"""Shared world fixtures: building a world takes ~20 ms, stepping it is what costs."""

from collections.abc import Iterator

import pytest

from gazesim.world import World, WorldConfig


@pytest.fixture
def world() -> Iterator[World]:
    w = World(WorldConfig())
    yield w
    w.close()


@pytest.fixture(params=["analytic", "rays"])
def sighted_world(request: pytest.FixtureRequest) -> Iterator[World]:
    """The standard scene seen through each sight: the analytic one and pybullet's rays."""
    w = World(WorldConfig(sight=request.param))
    yield w
    w.close()
