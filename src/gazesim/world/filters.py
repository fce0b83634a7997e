"""Collision filter bits: a humanoid's eye rays pass through its own body, contacts unchanged.

pybullet lets a pair of bodies collide when ``group_a & mask_b`` **or** ``group_b & mask_a`` is
non-zero (its default filter mode; checked here: group 8 mask 1 against group 1 mask 1
collides). Its defaults: a fixed body (floor, table, pedestal, a robot's fixed torso) is in
group 2 with mask ~2, a moving one in group 1 with mask -1, so fixed bodies never meet and
everything else meets everything. A ray (``rayTestBatch``) is in group 1 and hits a body only
when ``group & ray_mask`` **and** ``1 & mask`` are non-zero.

To let an eye see past its own chest, each humanoid's torso gets a group bit of its own
(:attr:`BodyFilter.torso`) and its head and arm links another (:attr:`BodyFilter.limbs`);
its hands keep group 1. Fixed bodies then need masks without any torso bit
(:data:`STATIC_MASK`, also the torso's mask), and every pair of bodies touches exactly as with
the defaults: torso-fixed and torso-torso never, torso-anything-moving and limbs-anything
always. A ray cast with :attr:`BodyFilter.ray_mask` (every bit but its robot's two) passes
through that robot's torso, head and arms and still hits its hands and everything else.
"""

from __future__ import annotations

from dataclasses import dataclass

import pybullet as p

from gazesim.world.config import MAX_HUMANOIDS

STATIC_FILTER = 2
"""Bullet's group of fixed bodies."""
_FIRST_BIT = 3
"""A humanoid's two bits start here (bits 0 and 1 are Bullet's): MAX_HUMANOIDS of them fit."""
TORSO_BITS = sum(1 << (_FIRST_BIT + 2 * k) for k in range(MAX_HUMANOIDS))
STATIC_MASK = ~(STATIC_FILTER | TORSO_BITS)
"""Mask of every fixed body: nothing fixed, no robot torso."""


@dataclass(frozen=True)
class BodyFilter:
    """The collision filter bits of the humanoid in ``slot`` (its index in the world)."""

    slot: int

    def __post_init__(self) -> None:
        if not 0 <= self.slot < MAX_HUMANOIDS:
            raise ValueError(f"humanoid slot {self.slot} outside 0..{MAX_HUMANOIDS - 1}")

    @property
    def torso(self) -> int:
        """Group bit of the torso (the fixed base)."""
        return 1 << (_FIRST_BIT + 2 * self.slot)

    @property
    def limbs(self) -> int:
        """Group bit of the head, upper arms and forearms."""
        return 1 << (_FIRST_BIT + 2 * self.slot + 1)

    @property
    def ray_mask(self) -> int:
        """Mask of this robot's eye rays: everything but its own body (its hands stay)."""
        return ~(self.torso | self.limbs)

    def attribute(self, part: str) -> str:
        """The URDF ``<collision>`` attributes of the ``"torso"`` or of a ``"limbs"`` link."""
        group, mask = (self.torso, STATIC_MASK) if part == "torso" else (self.limbs, -1)
        return f' group="{group}" mask="{mask}"'


def mark_static(client: int, uid: int) -> int:
    """Give a just-created fixed body the :data:`STATIC_MASK`; returns ``uid``.

    Call it right after the body is created: pybullet re-inserts the body into the broadphase,
    which keeps the bodies' order only when it is the newest one.
    """
    p.setCollisionFilterGroupMask(uid, -1, STATIC_FILTER, STATIC_MASK, physicsClientId=client)
    return uid
