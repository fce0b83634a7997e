"""One description of every shape a ray can meet, read from the world's own collision shapes.

:func:`scene_shapes` reads, once per world, the collision shapes pybullet holds for every
body and link (``getCollisionShapeData``): boxes, spheres, cylinders (a cup is its base
disc and its wall boxes, so a cup seen from above shows what is inside it), the floor plane,
and the convex meshes pybullet makes of a URDF's cylinders (a humanoid's arms), which are
read back as the regular prisms they are (``getMeshData``). Each shape is a primitive in
the frame of its body's base or link; :mod:`gazesim.world.analytic_sight` places them in the
world from the poses of each instant and casts every agent's rays against them at once.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as p

from gazesim.world import raycast
from gazesim.world.kinematics import quat_to_matrix

__all__ = ["BULLET_MARGIN", "SceneShapes", "scene_shapes"]

BULLET_MARGIN = 0.001
"""The collision margin pybullet gives every shape it makes, metres: ``createCollisionShape``
(its ``m_defaultCollisionMargin``) and the URDF loader (``gUrdfDefaultCollisionMargin``) alike.
Bullet's distance queries, and so its ray casts, see a shape as its core (the shape shrunk by
the margin) grown by a sphere of the margin: a box's edges and corners and a cylinder's rims
are rounded by it, and a convex hull stands out from its vertices by it; a sphere's margin is
its radius."""


@dataclass(frozen=True)
class SceneShapes:
    """The primitives of a scene, grouped by the base or link ("frame") that carries them.

    Per primitive: ``prim_frame`` (its frame's row), ``prim_kind`` (a
    :mod:`gazesim.world.raycast` kind), ``prim_size`` (box: half extents; sphere: radius;
    cylinder: radius and half length along its local z; prism: vertex radius, half length and
    sides; then its margin, and the radius of its bounding sphere), ``prim_pos`` and ``prim_rot``
    (its pose in its frame). Per frame: ``frame_uid`` and ``frame_link`` (-1 for a base),
    ``frame_owner`` (the slot of the humanoid whose own eyes see through it, -1 for none:
    a robot sees past its torso, head and arms but not its hands), ``frame_centre`` and
    ``frame_radius`` (a bounding sphere in the frame; infinite for a plane), ``frame_fixed``
    (a base of mass 0: it never moves), ``box_centre`` and ``box_half`` (the frame's box in the
    broadphase, in the frame: a fixed base's; infinite for a plane and for a body that moves)
    and ``frame_compound`` (a compound body:
    a ray meets a primitive only through its own box, ``prim_box``: centre and half extents
    in the frame).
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
    box_centre: np.ndarray
    box_half: np.ndarray
    frame_compound: np.ndarray
    prim_box: np.ndarray


def _mesh_prism(client: int, uid: int, link: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The regular prism along z a convex mesh is (pybullet's form of a URDF cylinder): (vertex
    radius, half length, sides), its centre, and the turn about z that puts a vertex at angle
    0, all in the frame's centre-of-mass frame (the mesh's vertices already carry its collision
    frame's offset)."""
    _, vertices = p.getMeshData(uid, link, physicsClientId=client)
    v = np.asarray(vertices, dtype=float)
    if not len(v):
        raise ValueError(f"body {uid} link {link}: a collision mesh without vertices")
    lo, hi = v[:, 2].min(), v[:, 2].max()
    radii = np.hypot(v[:, 0], v[:, 1])
    angles = np.unique(np.round(np.mod(np.arctan2(v[:, 1], v[:, 0]), 2 * np.pi), 4) % np.round(2 * np.pi, 4))
    sides = len(angles)
    if not np.allclose(radii, radii.max(), atol=1e-4) or not np.allclose(np.diff(angles), 2 * np.pi / sides, atol=1e-3):
        raise ValueError(f"body {uid} link {link}: a collision mesh that is not a regular prism")
    a = float(angles[0])
    turn = np.array([[np.cos(a), -np.sin(a), 0.0], [np.sin(a), np.cos(a), 0.0], [0.0, 0.0, 1.0]])
    return np.array([radii.max(), 0.5 * (hi - lo), float(sides)]), np.array([0.0, 0.0, 0.5 * (lo + hi)]), turn


def _primitive(client: int, uid: int, link: int, data: tuple) -> tuple[int, np.ndarray, np.ndarray, np.ndarray]:
    """(kind, size, position, rotation) of one collision shape, in its frame, as Bullet's ray
    cast sees it: the size is the shape's extents (box: half extents; sphere: radius; cylinder:
    radius and half length; a convex mesh, read back as the regular prism it is, grown by the
    margin: vertex radius, half length and sides) and then its margin (a sphere's is its
    radius)."""
    geom, dims, pos, orn = data[2], data[3], data[5], data[6]
    rot = quat_to_matrix(tuple(float(v) for v in orn))
    pos = np.asarray(pos, dtype=float)
    m = BULLET_MARGIN
    if geom == p.GEOM_BOX:
        return raycast.BOX, np.append(0.5 * np.asarray(dims, dtype=float), m), pos, rot
    if geom == p.GEOM_SPHERE:
        return raycast.SPHERE, np.array([dims[0], 0.0, 0.0, dims[0]]), pos, rot
    if geom == p.GEOM_CYLINDER:
        return raycast.CYLINDER, np.array([dims[1], 0.5 * dims[0], 0.0, m]), pos, rot
    if geom == p.GEOM_PLANE:
        return raycast.PLANE, np.zeros(4), pos, rot
    if geom == p.GEOM_MESH:
        size, centre, turn = _mesh_prism(client, uid, link)
        return raycast.PRISM, np.array([size[0] + m, size[1] + m, size[2], m]), centre, turn
    raise ValueError(f"body {uid} link {link}: collision shape type {geom} has no analytic form")


def _extent(kind: int, size: np.ndarray) -> np.ndarray:
    """A primitive's half extents along its own axes (its box in its own frame; a plane's is
    unbounded), as the ray pass reads them (:func:`raycast._half_extents`)."""
    if kind == raycast.PLANE:
        return np.full(3, np.inf)
    return np.array(raycast._half_extents(kind, np.asarray(size, dtype=float)), dtype=float)


def _frame_box(
    got: list[tuple[int, np.ndarray, np.ndarray, np.ndarray]],
) -> tuple[np.ndarray, np.ndarray, bool, list[np.ndarray]]:
    """The frame's box in the broadphase, in the frame (centre, half extents), whether its body
    is a compound (several shapes, or one placed off the frame), and each primitive's own box
    (centre, half extents): the primitives' boxes turned with them and boxed along the frame's
    axes, and their union (pybullet's broadphase boxes of these bodies carry no margin)."""
    boxes = [np.concatenate([pos, np.abs(rot) @ _extent(kind, size)]) for kind, size, pos, rot in got]
    if any(kind == raycast.PLANE for kind, *_ in got):
        return np.zeros(3), np.full(3, np.inf), False, boxes
    lo = np.min([b[:3] - b[3:] for b in boxes], axis=0)
    hi = np.max([b[:3] + b[3:] for b in boxes], axis=0)
    _, _, pos, rot = got[0]
    compound = len(got) > 1 or bool(np.any(pos != 0.0)) or not np.array_equal(rot, np.eye(3))
    return 0.5 * (lo + hi), 0.5 * (hi - lo), compound, boxes


def _reach(kind: int, size: np.ndarray) -> float:
    """Radius of a primitive's bounding sphere about its centre (infinite for a plane)."""
    if kind == raycast.PLANE:
        return np.inf
    if kind == raycast.SPHERE:
        return float(size[0])
    if kind in (raycast.CYLINDER, raycast.PRISM):
        return float(np.hypot(size[0], size[1]))
    return float(np.linalg.norm(size[:3]))


def _bounding_sphere(
    kinds: list[int], sizes: list[np.ndarray], positions: list[np.ndarray]
) -> tuple[np.ndarray, float]:
    """A sphere holding every primitive of a frame (infinite when one is a plane)."""
    if raycast.PLANE in kinds:
        return np.zeros(3), np.inf
    reach = [_reach(kind, size) for kind, size in zip(kinds, sizes, strict=True)]
    centre = np.mean(positions, axis=0)
    radius = max(float(np.linalg.norm(q - centre)) + r for q, r in zip(positions, reach))
    return centre, radius


def scene_shapes(client: int, owners: dict[int, tuple[int, frozenset[int]]]) -> SceneShapes:
    """The :class:`SceneShapes` of every body in ``client``.

    ``owners`` maps a humanoid's uid to (its slot, the link indices of its hands): its
    other links and base are transparent to its own eyes.
    """
    prims: list[tuple[int, int, np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []
    frames: list[tuple[int, int, int, np.ndarray, float, bool, np.ndarray, np.ndarray, bool]] = []
    for index in range(p.getNumBodies(physicsClientId=client)):
        uid = p.getBodyUniqueId(index, physicsClientId=client)
        slot, hands = owners.get(uid, (-1, frozenset()))
        fixed_base = p.getDynamicsInfo(uid, -1, physicsClientId=client)[0] == 0.0
        for link in range(-1, p.getNumJoints(uid, physicsClientId=client)):
            shapes = p.getCollisionShapeData(uid, link, physicsClientId=client)
            if not shapes:
                continue
            row = len(frames)
            got = [_primitive(client, uid, link, d) for d in shapes]
            centre, radius = _bounding_sphere([g[0] for g in got], [g[1] for g in got], [g[2] for g in got])
            owner = -1 if slot < 0 or link in hands else slot
            box_centre, box_half, compound, boxes = _frame_box(got)
            if not (link < 0 and fixed_base):
                # a body that moves keeps a fattened box in the broadphase (Bullet's dbvt widens a
                # moved box by 5 cm), so no ray near it is dropped there
                box_half = np.full(3, np.inf)
            frames.append((uid, link, owner, centre, radius, link < 0 and fixed_base, box_centre, box_half, compound))
            prims += [(row, kind, size, pos, rot, box) for (kind, size, pos, rot), box in zip(got, boxes, strict=True)]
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
        box_centre=np.array([f[6] for f in frames], dtype=float).reshape(-1, 3),
        box_half=np.array([f[7] for f in frames], dtype=float).reshape(-1, 3),
        frame_compound=np.array([f[8] for f in frames], dtype=bool),
        prim_box=np.array([q[5] for q in prims], dtype=float).reshape(-1, 6),
    )
