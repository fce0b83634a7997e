"""Which cup is inside which, and the optional welding of cups that rest nested.

Welding (``WorldConfig.weld_nested``) is a simplification of the resting contact only: a cup
that has settled inside another (slow, upright, inside its rim for ``SETTLE_TICKS`` checks) is
fixed to its direct container by a fixed constraint, and the pair stops colliding. The placing
and the settling stay physical. A weld is undone when its inner cup is grasped or teleported,
so a cup can always be lifted out; grasping the outer cup carries the welded structure as a
unit. Resting contact between nested hollow cups is what makes stacks expensive to simulate,
several times dearer than welded ones (the figures: docs/architecture.md, "Performance").
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np
import pybullet as p

from gazesim.world.bodies import ObjectBody
from gazesim.world.kinematics import quat_conjugate, quat_multiply

log = logging.getLogger(__name__)

SETTLE_TICKS = 4
SETTLE_SPEED = 0.02
SETTLE_SPIN = 0.5
MAX_TILT_COS = float(np.cos(np.radians(8.0)))


class Pose:
    """Base pose and velocity of a body: stimulus centre, rotation, linear and angular velocity.

    Made from pybullet's tuples; each array is built the first time it is read (the weld
    check reads most poses only for their speed and centre).
    """

    __slots__ = ("_com", "_quat", "_lin", "_ang", "_offset", "_rows", "_centre", "_rot", "_arrays")

    def __init__(self, com: tuple, quat: tuple, lin: tuple, ang: tuple, offset: tuple[float, float, float]) -> None:
        self._com, self._quat, self._lin, self._ang, self._offset = com, quat, lin, ang, offset
        self._rows: tuple | None = None
        self._centre: tuple | None = None
        self._rot: np.ndarray | None = None
        self._arrays: dict[str, np.ndarray] = {}

    def _rotation_rows(self) -> tuple:
        if self._rows is None:
            x, y, z, w = self._quat  # quat_to_matrix's products
            self._rows = (
                (1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)),
                (2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)),
                (2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)),
            )
        return self._rows

    def centre_xyz(self) -> tuple[float, float, float]:
        """The centre as floats: the centre of mass plus the rotated offset."""
        if self._centre is None:
            ox, oy, oz = self._offset
            cx, cy, cz = self._com
            if ox == 0.0 and oy == 0.0:
                # rot @ (0, 0, oz): one product per row, whatever order a matrix product sums
                # in (the zero terms only decide the sign of a zero)
                (a, b, c), (d, e, f), (g, h, i) = self._rotation_rows()
                self._centre = (
                    cx + ((a * 0.0 + b * 0.0) + c * oz),
                    cy + ((d * 0.0 + e * 0.0) + f * oz),
                    cz + ((g * 0.0 + h * 0.0) + i * oz),
                )
            else:
                self._centre = tuple((np.array(self._com) + self.rot @ np.array(self._offset)).tolist())
        return self._centre

    @property
    def centre(self) -> np.ndarray:
        if "centre" not in self._arrays:
            self._arrays["centre"] = np.array(self.centre_xyz())
        return self._arrays["centre"]

    @property
    def rot(self) -> np.ndarray:
        if self._rot is None:
            self._rot = np.array(self._rotation_rows())
        return self._rot

    @property
    def quat(self) -> tuple[float, float, float, float]:
        return tuple(self._quat)

    @property
    def com(self) -> np.ndarray:
        if "com" not in self._arrays:
            self._arrays["com"] = np.array(self._com)
        return self._arrays["com"]

    @property
    def linear(self) -> np.ndarray:
        if "linear" not in self._arrays:
            self._arrays["linear"] = np.array(self._lin)
        return self._arrays["linear"]

    @property
    def angular(self) -> np.ndarray:
        if "angular" not in self._arrays:
            self._arrays["angular"] = np.array(self._ang)
        return self._arrays["angular"]

    def slow(self) -> bool:
        """Slower than the settling speed and spin."""
        lx, ly, lz = self._lin
        ax, ay, az = self._ang
        return lx * lx + ly * ly + lz * lz < SETTLE_SPEED**2 and ax * ax + ay * ay + az * az < SETTLE_SPIN**2


def read_pose(client: int, body: ObjectBody) -> Pose:
    """Current pose of an object."""
    com, quat = p.getBasePositionAndOrientation(body.uid, physicsClientId=client)
    lin, ang = p.getBaseVelocity(body.uid, physicsClientId=client)
    return Pose(com, quat, lin, ang, body.com_to_centre)


def contains(outer: ObjectBody, po: Pose, inner: ObjectBody, pi: Pose) -> bool:
    """True when ``inner`` fits through ``outer``'s rim, its centre is inside that rim (in
    ``outer``'s frame) and its bottom is below ``outer``'s rim and above its base."""
    if outer.shape != "cup" or outer.uid == inner.uid or inner.radius >= outer.inner_radius:
        return False  # only what fits through the rim can be inside
    local = po.rot.T @ (pi.centre - po.centre)
    if float(np.hypot(local[0], local[1])) >= outer.inner_radius:
        return False
    bottom = local[2] - inner.height / 2
    return -outer.height / 2 - 0.005 < bottom < outer.height / 2


def _near_axis(po: Pose, outer: ObjectBody, pi: Pose) -> bool:
    """Cheap test before :func:`contains`: horizontally within the outer cup's radius."""
    ix, iy, _ = pi.centre_xyz()
    ox, oy, _ = po.centre_xyz()
    dx, dy = ix - ox, iy - oy
    return outer.uid != -1 and dx * dx + dy * dy < outer.radius * outer.radius


def _slow(pose: Pose) -> bool:
    return pose.slow()


@dataclass
class WeldManager:
    """Welds settled nested cups to their direct container and undoes the welds on request."""

    client: int
    cups: list[ObjectBody]
    enabled: bool = True
    welds: dict[str, tuple[str, int]] = field(default_factory=dict)
    _settled: dict[str, int] = field(default_factory=dict)
    _contents: tuple[tuple, dict] = field(default_factory=lambda: ((), {}))

    def direct_container(self, inner: ObjectBody, poses: dict[str, Pose]) -> ObjectBody | None:
        """The smallest cup that contains ``inner``, or None."""
        pi = poses[inner.id]
        holders = [c for c in self.cups if _near_axis(poses[c.id], c, pi) and contains(c, poses[c.id], inner, pi)]
        return min(holders, key=lambda c: c.radius) if holders else None

    def update(self, poses: dict[str, Pose], held: set[str]) -> None:
        """One check: count settled ticks and weld the cups that have settled long enough."""
        if not self.enabled:
            return
        for cup in self.cups:
            if cup.id in self.welds or cup.id in held or not _slow(poses[cup.id]):
                self._settled.pop(cup.id, None)
                continue
            outer = self.direct_container(cup, poses)
            if outer is None or outer.id in held or not self._calm(poses[cup.id], poses[outer.id]):
                self._settled.pop(cup.id, None)
                continue
            self._settled[cup.id] = self._settled.get(cup.id, 0) + 1
            if self._settled[cup.id] >= SETTLE_TICKS:
                self._weld(outer, poses[outer.id], cup, poses[cup.id])

    @staticmethod
    def _calm(pi: Pose, po: Pose) -> bool:
        return _slow(pi) and _slow(po) and float(pi.rot[:, 2] @ po.rot[:, 2]) > MAX_TILT_COS

    def _weld(self, outer: ObjectBody, po: Pose, inner: ObjectBody, pi: Pose) -> None:
        c = self.client
        pivot = po.rot.T @ (pi.com - po.com)
        cid = p.createConstraint(
            outer.uid,
            -1,
            inner.uid,
            -1,
            p.JOINT_FIXED,
            [0, 0, 0],
            pivot.tolist(),
            [0, 0, 0],
            parentFrameOrientation=quat_multiply(quat_conjugate(po.quat), pi.quat),
            childFrameOrientation=[0, 0, 0, 1],
            physicsClientId=c,
        )
        p.changeConstraint(cid, maxForce=50.0, physicsClientId=c)
        p.setCollisionFilterPair(outer.uid, inner.uid, -1, -1, 0, physicsClientId=c)
        self.welds[inner.id] = (outer.id, cid)
        self._settled.pop(inner.id, None)
        log.debug("welded %s into %s", inner.id, outer.id)

    def unweld(self, inner_id: str) -> None:
        """Undo the weld of ``inner_id`` to its container, if any."""
        if inner_id not in self.welds:
            return
        outer_id, cid = self.welds.pop(inner_id)
        p.removeConstraint(cid, physicsClientId=self.client)
        uids = {c.id: c.uid for c in self.cups}
        p.setCollisionFilterPair(uids[outer_id], uids[inner_id], -1, -1, 1, physicsClientId=self.client)

    def unweld_all_of(self, cup_id: str) -> None:
        """Undo every weld that involves ``cup_id`` (before it is teleported)."""
        for inner, (outer, _) in list(self.welds.items()):
            if cup_id in (inner, outer):
                self.unweld(inner)

    def structure(self, cup_id: str) -> list[str]:
        """``cup_id`` and every cup welded inside it, directly or through others."""
        out, frontier = [cup_id], [cup_id]
        while frontier:
            outer = frontier.pop()
            inner = [i for i, (o, _) in self.welds.items() if o == outer and i not in out]
            out += inner
            frontier += inner
        return out

    def contents(self, ids: tuple[str, ...]) -> list[tuple[int, np.ndarray]]:
        """(index in ``ids``, uids of the cups welded inside it) of each cup of ``ids`` that
        holds a welded structure; remembered until the welds change."""
        pairs = tuple(sorted((inner, outer) for inner, (outer, _) in self.welds.items()))
        if pairs != self._contents[0]:
            self._contents = (pairs, {})
        known = self._contents[1].get(ids)
        if known is None:
            uid_of = {c.id: c.uid for c in self.cups}
            known = []
            for k, sid in enumerate(ids):
                inside = [uid_of[c] for c in self.structure(sid)[1:]] if sid in uid_of else []
                if inside:
                    known.append((k, np.array(inside)))
            self._contents[1][ids] = known
        return known

    def clear(self) -> None:
        """Forget all welds (the simulation they lived in has been reset)."""
        self.welds.clear()
        self._settled.clear()


def cup_poses(client: int, cups: list[ObjectBody]) -> dict[str, Pose]:
    """The current pose of every cup, by id."""
    return {cup.id: read_pose(client, cup) for cup in cups}


def nested_chains(client: int, welds: WeldManager) -> list[list[str]]:
    """The cups grouped into nested structures, each listed innermost first.

    A structure is a chain of cups each directly inside the next; lone cups are structures of
    one.
    """
    poses = cup_poses(client, welds.cups)
    parent = {}
    for c in welds.cups:
        outer = welds.direct_container(c, poses)
        if outer is not None:
            parent[c.id] = outer.id
    inner_of = {v: k for k, v in parent.items()}
    chains = []
    for c in welds.cups:
        if c.id in parent:
            continue
        chain = [c.id]
        while chain[-1] in inner_of:
            chain.append(inner_of[chain[-1]])
        chains.append(chain[::-1])
    return chains
