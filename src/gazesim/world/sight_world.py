"""What sight reads of its world: a protocol, so that the world can own its sight without
the two importing each other (:class:`gazesim.world.World` is one)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from gazesim.world.humanoid import Humanoid

__all__ = ["SightWorld"]


class SightWorld(Protocol):
    """What sight reads of its world (:class:`gazesim.world.World` is one); a protocol, so
    that the world can own its sight without the two importing each other."""

    config: Any
    floor_uid: int
    table_uid: int
    welds: Any

    @property
    def client_id(self) -> int: ...

    @property
    def table_top(self) -> float: ...

    @property
    def object_ids(self) -> tuple[str, ...]: ...

    @property
    def humanoids(self) -> tuple[Humanoid, ...]: ...

    @property
    def wheeled_robot(self) -> Any: ...

    def object_body(self, object_id: str) -> Any: ...

    def humanoid(self, name: str) -> Humanoid: ...

    def resolve(self, stimulus_id: str) -> tuple[Any, Any, int]: ...

    def colour(self, stimulus_id: str) -> np.ndarray: ...

    def size(self, stimulus_id: str) -> float: ...
