"""One description of every shape a ray can meet, read from the world's own collision shapes.

:func:`scene_shapes` reads, once per world, the collision shapes pybullet holds for every
body and link (``getCollisionShapeData``): boxes, spheres, cylinders (a cup is its base
disc and its wall boxes, so a cup seen from above shows what is inside it), the floor plane,
and the convex meshes pybullet makes of a URDF's cylinders (a humanoid's arms), which are
read back as the cylinders they tessellate (``getMeshData``). Each shape is a primitive in
the frame of its body's base or link; :mod:`gazesim.world.analytic_sight` places them in the
world from the poses of each instant and casts every agent's rays against them at once.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as p

from gazesim.world import raycast
from gazesim.world.kinematics import quat_to_matrix

__all__ = [
    "BOX_MARGIN",
    "EDGE_ROUNDING",
    "HULL_MARGIN",
    "THIN",
    "THIN_GROWTH",
    "URDF_MARGIN",
    "SceneShapes",
    "scene_shapes",
]

URDF_MARGIN = 0.001
"""The collision margin pybullet's URDF loader gives every shape, metres: its rays see a
sphere from a URDF that much larger than its radius and a box's edges rounded by it
(spheres made by ``createCollisionShape`` are seen at their radius)."""
BOX_MARGIN = 0.04
"""Bullet's default collision margin, metres; a box made by ``createCollisionShape`` keeps
the smaller of it and a tenth of its smallest half extent."""
THIN_GROWTH = 0.0003
"""How much larger pybullet's rays see a box thinner than ``THIN`` (a cup's wall piece) in
every direction, metres: its ray cast reports a hit where a ray skims such a box's edges
or rim within a fraction of a millimetre. An input, fitted with ``EDGE_ROUNDING``."""
THIN = 0.002
"""A box with a half extent below this is thin, metres."""
EDGE_ROUNDING = 0.25
"""The share of a box's collision margin by which pybullet's rays see its edges and corners
rounded: an input, fitted on one episode (cup-seriation, gaze, seed 0: the table's near edge
is where the eye rays graze) and held against every other in ``benchmarks/bench_sight.py``."""
HULL_MARGIN = 0.0019
"""How much farther out than its vertices pybullet's rays see a convex hull (a URDF
cylinder), radially and at the caps, metres: its margin and its ray cast's tolerance, as
measured against ``rayTestBatch`` (tests/world/test_raycast.py)."""


@dataclass(frozen=True)
class SceneShapes:
    """The primitives of a scene, grouped by the base or link ("frame") that carries them.

    Per primitive: ``prim_frame`` (its frame's row), ``prim_kind`` (a
    :mod:`gazesim.world.raycast` kind), ``prim_size`` (box: half extents and the margin
    rounding its edges; sphere: radius; cylinder: radius and half length along its local z;
    then the radius of its bounding sphere), ``prim_pos`` and ``prim_rot``
    (its pose in its frame). Per frame: ``frame_uid`` and ``frame_link`` (-1 for a base),
    ``frame_owner`` (the slot of the humanoid whose own eyes see through it, -1 for none:
    a robot sees past its torso, head and arms but not its hands), ``frame_centre`` and
    ``frame_radius`` (a bounding sphere in the frame; infinite for a plane), and
    ``frame_fixed`` (a base of mass 0: it never moves).
    """

    prim_frame: np.ndarray
    prim_kind: np.ndarray
    prim_size: np.ndarray
    prim_pos: np.ndarray
    prim_rot: np.ndarray
    frame_uid: np.ndarray
    frame_link: np.ndarray
    frame_owner: np.ndarray
    frame_centre: np.ndarray
    frame_radius: np.ndarray
    frame_fixed: np.ndarray


def _mesh_cylinder(client: int, uid: int, link: int) -> tuple[np.ndarray, np.ndarray]:
    """The z-axis cylinder a convex mesh tessellates (pybullet's form of a URDF cylinder):
    (radius, half length, 0) and its centre, both in the frame's centre-of-mass frame (the
    mesh's vertices already carry its collision frame's offset)."""
    _, vertices = p.getMeshData(uid, link, physicsClientId=client)
    v = np.asarray(vertices, dtype=float)
    if not len(v):
        raise ValueError(f"body {uid} link {link}: a collision mesh without vertices")
    lo, hi = v[:, 2].min(), v[:, 2].max()
    centre = np.array([0.0, 0.0, 0.5 * (lo + hi)])
    radius = float(np.hypot(v[:, 0], v[:, 1]).max())
    return np.array([radius, 0.5 * (hi - lo), 0.0]), centre


def _primitive(
    client: int, uid: int, link: int, data: tuple, urdf: bool
) -> tuple[int, np.ndarray, np.ndarray, np.ndarray]:
    """(kind, size, position, rotation) of one collision shape, in its frame, as pybullet's
    rays see it (``urdf``: the body was loaded from a URDF, whose spheres carry a margin)."""
    geom, dims, pos, orn = data[2], data[3], data[5], data[6]
    rot = quat_to_matrix(tuple(float(v) for v in orn))
    pos = np.asarray(pos, dtype=float)
    if geom == p.GEOM_BOX:
        half = 0.5 * np.asarray(dims, dtype=float)
        margin = URDF_MARGIN if urdf else min(BOX_MARGIN, 0.1 * float(half.min()))
        grown = half + (THIN_GROWTH if half.min() < THIN else 0.0)
        return raycast.BOX, np.append(grown, EDGE_ROUNDING * margin), pos, rot
    if geom == p.GEOM_SPHERE:
        return raycast.SPHERE, np.array([dims[0] + (URDF_MARGIN if urdf else 0.0), 0.0, 0.0, 0.0]), pos, rot
    if geom == p.GEOM_CYLINDER:
        return raycast.CYLINDER, np.array([dims[1], 0.5 * dims[0], 0.0, 0.0]), pos, rot
    if geom == p.GEOM_PLANE:
        return raycast.PLANE, np.zeros(4), pos, rot
    if geom == p.GEOM_MESH:
        size, centre = _mesh_cylinder(client, uid, link)
        return raycast.CYLINDER, np.append(size + np.array([HULL_MARGIN, HULL_MARGIN, 0.0]), 0.0), centre, np.eye(3)
    raise ValueError(f"body {uid} link {link}: collision shape type {geom} has no analytic form")


def _reach(kind: int, size: np.ndarray) -> float:
    """Radius of a primitive's bounding sphere about its centre (infinite for a plane)."""
    if kind == raycast.PLANE:
        return np.inf
    if kind == raycast.SPHERE:
        return float(size[0])
    if kind == raycast.CYLINDER:
        return float(np.hypot(size[0], size[1]))
    return float(np.linalg.norm(size[:3]))


def _bounding_sphere(
    kinds: list[int], sizes: list[np.ndarray], positions: list[np.ndarray]
) -> tuple[np.ndarray, float]:
    """A sphere holding every primitive of a frame (infinite when one is a plane)."""
    if raycast.PLANE in kinds:
        return np.zeros(3), np.inf
    reach = [float(np.linalg.norm(s[:3])) for s in sizes]
    centre = np.mean(positions, axis=0)
    radius = max(float(np.linalg.norm(q - centre)) + r for q, r in zip(positions, reach))
    return centre, radius


def scene_shapes(
    client: int, owners: dict[int, tuple[int, frozenset[int]]], urdf: frozenset[int] = frozenset()
) -> SceneShapes:
    """The :class:`SceneShapes` of every body in ``client``.

    ``owners`` maps a humanoid's uid to (its slot, the link indices of its hands): its
    other links and base are transparent to its own eyes. ``urdf`` holds the uids of the
    bodies loaded from a URDF.
    """
    prims: list[tuple[int, int, np.ndarray, np.ndarray, np.ndarray]] = []
    frames: list[tuple[int, int, int, np.ndarray, float, bool]] = []
    for index in range(p.getNumBodies(physicsClientId=client)):
        uid = p.getBodyUniqueId(index, physicsClientId=client)
        slot, hands = owners.get(uid, (-1, frozenset()))
        fixed_base = p.getDynamicsInfo(uid, -1, physicsClientId=client)[0] == 0.0
        for link in range(-1, p.getNumJoints(uid, physicsClientId=client)):
            shapes = p.getCollisionShapeData(uid, link, physicsClientId=client)
            if not shapes:
                continue
            row = len(frames)
            got = [_primitive(client, uid, link, d, uid in urdf) for d in shapes]
            centre, radius = _bounding_sphere([g[0] for g in got], [g[1] for g in got], [g[2] for g in got])
            owner = -1 if slot < 0 or link in hands else slot
            frames.append((uid, link, owner, centre, radius, link < 0 and fixed_base))
            prims += [(row, kind, size, pos, rot) for kind, size, pos, rot in got]
    return SceneShapes(
        prim_frame=np.array([q[0] for q in prims], dtype=np.int64),
        prim_kind=np.array([q[1] for q in prims], dtype=np.int64),
        prim_size=np.array([np.append(q[2], _reach(q[1], q[2])) for q in prims], dtype=float).reshape(-1, 5),
        prim_pos=np.array([q[3] for q in prims], dtype=float).reshape(-1, 3),
        prim_rot=np.array([q[4] for q in prims], dtype=float).reshape(-1, 3, 3),
        frame_uid=np.array([f[0] for f in frames], dtype=np.int64),
        frame_link=np.array([f[1] for f in frames], dtype=np.int64),
        frame_owner=np.array([f[2] for f in frames], dtype=np.int64),
        frame_centre=np.array([f[3] for f in frames], dtype=float).reshape(-1, 3),
        frame_radius=np.array([f[4] for f in frames], dtype=float),
        frame_fixed=np.array([f[5] for f in frames], dtype=bool),
    )
