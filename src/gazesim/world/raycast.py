"""Rays against analytic primitives: every agent's rays of one instant in one compiled pass.

The primitives are the scene's collision shapes (:mod:`gazesim.world.shapes`): oriented
boxes, spheres, finite cylinders and regular prisms along their local z, and planes (local
z = 0, seen from above). :func:`place` puts them in the world from their frames' poses; :func:`first_hits`
returns, for each ray from its start to its end, the first primitive it meets and where
along the ray (a fraction in [0, 1], as pybullet's ``rayTestBatch`` reports it). A ray
starting inside a primitive does not hit it, and a ray skips the frames its looker sees
through (its own body). Each ray is tested only against the frames whose bounding sphere it
passes, so the cost grows with the rays and the bodies near them, not with every primitive;
:func:`perceive` first keeps, per (agent, stimulus), the frames the cone of that stimulus's
rays can meet, so each of its rays tests only those.

A ray meets a primitive where pybullet's ``rayTestBatch`` reports it, because it is cast
the way Bullet casts it (``btGjkConvexCast``, the caster pybullet's batch rays ask for): a
conservative advancement along the ray on the exact distance to the shape grown by its
collision margin (:func:`_advance`), which reports a hit once the ray comes within
``GJK_RADIUS`` of it while approaching it, and only for a ray that passes the body's
axis-aligned bounding box (the broadphase) and, in a compound body, the child's own box.
Planes are met exactly, as Bullet meets them.

Both kernels are compiled by numba on first use and cached on disk.
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np

BOX, SPHERE, CYLINDER, PLANE, PRISM = 0, 1, 2, 3, 4
"""Primitive kinds (a prism: a regular polygon's prism along z, a convex mesh of a cylinder)."""

_EPS = 1e-12
GJK_RADIUS = 0.001
"""Metres: ``btGjkConvexCast`` reports a hit once the point on the ray is this near the shape."""
GJK_MAX_ITERATIONS = 64
"""Its advancement steps before it gives up (``MAX_ITERATIONS`` in double precision)."""


class Placed(NamedTuple):
    """Primitives in the world at one instant: centres (P, 3), rotations (P, 3, 3; columns
    are the local axes), each frame's bounding sphere, centres (F, 3) and radii (F,), and its
    pose, positions (F, 3) and rotations (F, 3, 3), and its axis-aligned box in the world,
    centres (F, 3) and half extents (F, 3; infinite: none)."""

    centres: np.ndarray
    rotations: np.ndarray
    frame_centres: np.ndarray
    frame_radii: np.ndarray
    frame_positions: np.ndarray
    frame_rotations: np.ndarray
    box_centres: np.ndarray
    box_halves: np.ndarray


@numba.njit(cache=True, nogil=True)
def _quat_matrix(q: np.ndarray, out: np.ndarray) -> None:  # pragma: no cover - compiled
    x, y, z, w = q[0], q[1], q[2], q[3]
    out[0, 0] = 1 - 2 * (y * y + z * z)
    out[0, 1] = 2 * (x * y - z * w)
    out[0, 2] = 2 * (x * z + y * w)
    out[1, 0] = 2 * (x * y + z * w)
    out[1, 1] = 1 - 2 * (x * x + z * z)
    out[1, 2] = 2 * (y * z - x * w)
    out[2, 0] = 2 * (x * z - y * w)
    out[2, 1] = 2 * (y * z + x * w)
    out[2, 2] = 1 - 2 * (x * x + y * y)


@numba.njit(cache=True, nogil=True)
def _place(
    frame_pos: np.ndarray,
    frame_quat: np.ndarray,
    prim_frame: np.ndarray,
    prim_pos: np.ndarray,
    prim_rot: np.ndarray,
    frame_centre: np.ndarray,
    box_centre: np.ndarray,
    box_half: np.ndarray,
    centres: np.ndarray,
    rotations: np.ndarray,
    frame_centres: np.ndarray,
    frame_rot: np.ndarray,
    box_centres: np.ndarray,
    box_halves: np.ndarray,
) -> None:  # pragma: no cover - compiled
    n_frames = frame_pos.shape[0]
    for f in range(n_frames):
        _quat_matrix(frame_quat[f], frame_rot[f])
        for i in range(3):
            frame_centres[f, i] = frame_pos[f, i] + (
                frame_rot[f, i, 0] * frame_centre[f, 0]
                + frame_rot[f, i, 1] * frame_centre[f, 1]
                + frame_rot[f, i, 2] * frame_centre[f, 2]
            )
            box_centres[f, i] = frame_pos[f, i] + (
                frame_rot[f, i, 0] * box_centre[f, 0]
                + frame_rot[f, i, 1] * box_centre[f, 1]
                + frame_rot[f, i, 2] * box_centre[f, 2]
            )
            if box_half[f, 0] == np.inf:
                box_halves[f, i] = np.inf
            else:  # the frame's box turned with it, boxed again along the world's axes
                box_halves[f, i] = (
                    abs(frame_rot[f, i, 0]) * box_half[f, 0]
                    + abs(frame_rot[f, i, 1]) * box_half[f, 1]
                    + abs(frame_rot[f, i, 2]) * box_half[f, 2]
                )
    for k in range(prim_frame.shape[0]):
        f = prim_frame[k]
        for i in range(3):
            centres[k, i] = frame_pos[f, i] + (
                frame_rot[f, i, 0] * prim_pos[k, 0]
                + frame_rot[f, i, 1] * prim_pos[k, 1]
                + frame_rot[f, i, 2] * prim_pos[k, 2]
            )
            for j in range(3):
                rotations[k, i, j] = (
                    frame_rot[f, i, 0] * prim_rot[k, 0, j]
                    + frame_rot[f, i, 1] * prim_rot[k, 1, j]
                    + frame_rot[f, i, 2] * prim_rot[k, 2, j]
                )


def place(
    frame_pos: np.ndarray,
    frame_quat: np.ndarray,
    prim_frame: np.ndarray,
    prim_pos: np.ndarray,
    prim_rot: np.ndarray,
    frame_centre: np.ndarray,
    frame_radius: np.ndarray,
    box_centre: np.ndarray | None = None,
    box_half: np.ndarray | None = None,
) -> Placed:
    """World poses of every primitive from its frame's pose (position, quaternion x y z w)
    and its pose in the frame; ``box_centre`` and ``box_half`` (F, 3) are each frame's
    bounding box in the frame (default: none)."""
    n = len(frame_pos)
    if box_centre is None or box_half is None:
        box_centre, box_half = np.zeros((n, 3)), np.full((n, 3), np.inf)
    centres = np.empty((len(prim_frame), 3))
    rotations = np.empty((len(prim_frame), 3, 3))
    frame_centres, frame_rot = np.empty((n, 3)), np.empty((n, 3, 3))
    box_centres, box_halves = np.empty((n, 3)), np.empty((n, 3))
    _place(
        frame_pos, frame_quat, prim_frame, prim_pos, prim_rot, frame_centre, box_centre, box_half,
        centres, rotations, frame_centres, frame_rot, box_centres, box_halves,
    )  # fmt: skip
    return Placed(
        centres, rotations, frame_centres, frame_radius, np.ascontiguousarray(frame_pos, dtype=float), frame_rot,
        box_centres, box_halves,
    )  # fmt: skip


@numba.njit(cache=True, nogil=True, inline="always")
def _half_extents(kind: int, size: np.ndarray) -> tuple[float, float, float]:  # pragma: no cover
    """A primitive's half extents along its own axes: a box's, a sphere's radius on every axis,
    a cylinder's or a prism's (vertex) radius across and half length along z."""
    if kind == BOX:
        return size[0], size[1], size[2]
    if kind == SPHERE:
        return size[0], size[0], size[0]
    return size[0], size[0], size[1]


@numba.njit(cache=True, nogil=True, inline="always")
def _into(
    r: np.ndarray, qx: float, qy: float, qz: float, vx: float, vy: float, vz: float
) -> tuple[float, float, float, float, float, float]:  # pragma: no cover
    """A ray's start offset q and direction v in the frame whose axes are the columns of ``r``:
    R^T q, R^T v."""
    return (
        r[0, 0] * qx + r[1, 0] * qy + r[2, 0] * qz,
        r[0, 1] * qx + r[1, 1] * qy + r[2, 1] * qz,
        r[0, 2] * qx + r[1, 2] * qy + r[2, 2] * qz,
        r[0, 0] * vx + r[1, 0] * vy + r[2, 0] * vz,
        r[0, 1] * vx + r[1, 1] * vy + r[2, 1] * vz,
        r[0, 2] * vx + r[1, 2] * vy + r[2, 2] * vz,
    )


@numba.njit(cache=True, nogil=True, inline="always")
def _closest(
    px: float, py: float, pz: float, kind: int, size: np.ndarray
) -> tuple[float, float, float, float, bool]:  # pragma: no cover
    """Distance from p (primitive frame) to the primitive as Bullet's distance query sees it:
    its core (the shape shrunk by its margin ``size[3]``) grown by a sphere of the margin;
    the unit normal from the shape to p; and whether p lies inside the core (no distance)."""
    m = size[3]
    if kind == BOX:
        cx = min(max(px, m - size[0]), size[0] - m)
        cy = min(max(py, m - size[1]), size[1] - m)
        cz = min(max(pz, m - size[2]), size[2] - m)
        inside = abs(px) < size[0] - m and abs(py) < size[1] - m and abs(pz) < size[2] - m
    elif kind == SPHERE:  # a point grown by its radius
        cx, cy, cz = 0.0, 0.0, 0.0
        inside = False
    elif kind == CYLINDER:  # along z: radius size[0], half length size[1]
        rr = np.sqrt(px * px + py * py)
        core = size[0] - m
        cx, cy = (px * core / rr, py * core / rr) if rr > core else (px, py)
        cz = min(max(pz, m - size[1]), size[1] - m)
        inside = rr < core and abs(pz) < size[1] - m
    else:  # a prism along z: size[2] sides, a vertex at angle 0, vertex radius and half length less m
        step = 2.0 * np.pi / size[2]
        core, half = size[0] - m, size[1] - m
        # the point in its sector's frame: the sector's edge is the line u = apothem, |v| <= half edge
        mid = (np.floor(np.arctan2(py, px) / step) + 0.5) * step
        cm, sm = np.cos(mid), np.sin(mid)
        u, v = px * cm + py * sm, py * cm - px * sm
        apothem, edge = core * np.cos(0.5 * step), core * np.sin(0.5 * step)
        flat = u <= apothem  # over the polygon
        if flat:
            cx, cy = px, py
        else:  # the nearest point of the sector's edge (a regular polygon's only candidate)
            v = min(max(v, -edge), edge)
            cx, cy = apothem * cm - v * sm, apothem * sm + v * cm
        cz = min(max(pz, -half), half)
        inside = flat and abs(pz) < half
    dx, dy, dz = px - cx, py - cy, pz - cz
    d = np.sqrt(dx * dx + dy * dy + dz * dz)
    if inside or d <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, True
    return d - m, dx / d, dy / d, dz / d, False


@numba.njit(cache=True, nogil=True)
def _advance(
    ox: float, oy: float, oz: float, dx: float, dy: float, dz: float, kind: int, size: np.ndarray
) -> float:  # pragma: no cover
    """The fraction at which ``btGjkConvexCast`` reports the ray o + t d (primitive frame)
    meeting a convex primitive, inf for none (Bullet's ``calcTimeOfImpact``, the cast shape a
    point): from t = 0 it steps by the distance over the speed toward the shape until within
    ``GJK_RADIUS``; it misses when a step would go back or past the end, after
    ``GJK_MAX_ITERATIONS`` steps, when the ray starts inside the core, or when it ends moving
    away from the shape (the ray grazes it)."""
    dist, nx, ny, nz, inside = _closest(ox, oy, oz, kind, size)
    if inside:
        return np.inf
    t, last = 0.0, 0.0
    steps = 0
    while dist > GJK_RADIUS:
        steps += 1
        if steps > GJK_MAX_ITERATIONS:
            return np.inf
        speed = dx * nx + dy * ny + dz * nz
        if speed == 0.0:
            return np.inf
        t -= dist / speed
        if t > 1.0 or t < 0.0 or t <= last:
            return np.inf
        last = t
        dist, nx, ny, nz, inside = _closest(ox + t * dx, oy + t * dy, oz + t * dz, kind, size)
        if inside:
            return np.inf
        if dist < 0.0:
            return t
    if nx * dx + ny * dy + nz * dz >= 0.0:
        return np.inf
    return t


@numba.njit(cache=True, nogil=True, inline="always")
def _meets_box(
    ox: float, oy: float, oz: float, dx: float, dy: float, dz: float, hx: float, hy: float, hz: float
) -> bool:  # pragma: no cover
    """Whether the segment from o to o + d meets the box of half extents (hx, hy, hz) at the
    origin, a start inside it included (Bullet's ray-box test of its broadphase)."""
    t0, t1 = 0.0, 1.0
    for axis in range(3):
        o = ox if axis == 0 else (oy if axis == 1 else oz)
        d = dx if axis == 0 else (dy if axis == 1 else dz)
        h = hx if axis == 0 else (hy if axis == 1 else hz)
        if abs(d) < _EPS:
            if o < -h or o > h:
                return False
        else:
            a, b = (-h - o) / d, (h - o) / d
            if a > b:
                a, b = b, a
            t0, t1 = max(t0, a), min(t1, b)
            if t0 > t1:
                return False
    return True


@numba.njit(cache=True, nogil=True)
def _cast(
    sx: float,
    sy: float,
    sz: float,
    ex: float,
    ey: float,
    ez: float,
    looker: int,
    scene: tuple,
    frames: np.ndarray,
    n_frames: int,
) -> tuple[int, float]:  # pragma: no cover - compiled
    """(first primitive met, fraction) of one ray from s to e; (-1, 1.0) for none. ``scene``:
    the placed scene of :func:`_scene`; the ray is tested against the frames
    ``frames[:n_frames]``, in that order (all of them, or those :func:`_candidates` kept): a
    frame whose bounding sphere it passes, then whose world box it meets; in a compound frame
    a primitive whose own box in the frame it meets; a primitive it passes wholly above or
    below, or beyond its bounding sphere, is skipped (each sphere and height range widened by
    ``GJK_RADIUS``, the nearest a ray passes a shape it is reported to meet)."""
    prim_kind, prim_size, centres, rotations, frame_first, frame_owner, frame_centres, frame_radii = scene[:8]
    prim_zlo, prim_zhi = scene[8], scene[9]
    frame_pos, frame_rot, box_centres, box_halves, frame_compound, prim_box = scene[10:16]
    ray_zlo, ray_zhi = min(sz, ez), max(sz, ez)
    vx, vy, vz = ex - sx, ey - sy, ez - sz
    vv = vx * vx + vy * vy + vz * vz
    length = np.sqrt(vv)
    best, best_k = np.inf, -1
    for i_frame in range(n_frames):
        f = frames[i_frame]
        if frame_owner[f] >= 0 and frame_owner[f] == looker:
            continue
        rad = frame_radii[f]
        if rad < np.inf:
            rad += GJK_RADIUS
            wx, wy, wz = frame_centres[f, 0] - sx, frame_centres[f, 1] - sy, frame_centres[f, 2] - sz
            proj = (wx * vx + wy * vy + wz * vz) / vv
            along = min(max(proj, 0.0), 1.0)
            px, py, pz = wx - along * vx, wy - along * vy, wz - along * vz
            if px * px + py * py + pz * pz > rad * rad:
                continue  # the ray passes the frame's bounding sphere
            if proj - rad / length > best:
                continue  # the sphere lies wholly beyond the nearest hit so far
        if box_halves[f, 0] < np.inf and not _meets_box(
            sx - box_centres[f, 0], sy - box_centres[f, 1], sz - box_centres[f, 2], vx, vy, vz,
            box_halves[f, 0], box_halves[f, 1], box_halves[f, 2],
        ):  # fmt: skip
            continue  # the broadphase: the ray misses the body's box
        compound = frame_compound[f]
        if compound:  # the ray in the frame, for its children's boxes
            fox, foy, foz, fdx, fdy, fdz = _into(
                frame_rot[f], sx - frame_pos[f, 0], sy - frame_pos[f, 1], sz - frame_pos[f, 2], vx, vy, vz
            )
        for k in range(frame_first[f], frame_first[f + 1]):
            if ray_zlo > prim_zhi[k] or ray_zhi < prim_zlo[k]:
                continue
            cx, cy, cz = sx - centres[k, 0], sy - centres[k, 1], sz - centres[k, 2]
            reach = prim_size[k, 4]
            if reach < np.inf:  # the ray's nearest approach to the primitive's bounding sphere
                reach += GJK_RADIUS
                proj = -(cx * vx + cy * vy + cz * vz) / vv
                if proj - reach / length > best:
                    continue  # its bounding sphere lies wholly beyond the nearest hit so far
                along = min(max(proj, 0.0), 1.0)
                qx, qy, qz = cx + along * vx, cy + along * vy, cz + along * vz
                if qx * qx + qy * qy + qz * qz > reach * reach:
                    continue
            if compound and not _meets_box(
                fox - prim_box[k, 0], foy - prim_box[k, 1], foz - prim_box[k, 2], fdx, fdy, fdz,
                prim_box[k, 3], prim_box[k, 4], prim_box[k, 5],
            ):  # fmt: skip
                continue  # the compound's own tree: the ray misses the child's box
            ox, oy, oz, dx, dy, dz = _into(rotations[k], cx, cy, cz, vx, vy, vz)  # the primitive's frame
            kind = prim_kind[k]
            if kind == PLANE:
                t = -oz / dz if (oz > 0.0 and dz < 0.0) else np.inf
            else:
                size = prim_size[k]
                ax, ay, az = _half_extents(kind, size)
                if not _meets_box(ox, oy, oz, dx, dy, dz, ax + GJK_RADIUS, ay + GJK_RADIUS, az + GJK_RADIUS):
                    continue  # it passes the shape's own box farther than a reported hit can lie
                t = _advance(ox, oy, oz, dx, dy, dz, kind, size)
            if t <= 1.0 and t < best:
                best, best_k = t, k
    return best_k, (best if best_k >= 0 else 1.0)


@numba.njit(cache=True, nogil=True)
def _scene(
    prim_kind: np.ndarray,
    prim_size: np.ndarray,
    centres: np.ndarray,
    rotations: np.ndarray,
    frame_first: np.ndarray,
    frame_owner: np.ndarray,
    frame_centres: np.ndarray,
    frame_radii: np.ndarray,
    frame_pos: np.ndarray,
    frame_rot: np.ndarray,
    box_centres: np.ndarray,
    box_halves: np.ndarray,
    frame_compound: np.ndarray,
    prim_box: np.ndarray,
) -> tuple:  # pragma: no cover - compiled
    """The placed scene as :func:`_cast` reads it: the primitives, their frames' bounding
    spheres, each primitive's world height range (:func:`z_extents`), the frames' poses and
    world boxes, which frames are compounds, and each primitive's box in its frame (centre,
    then half extents: ``prim_box``, (P, 6))."""
    prim_zlo, prim_zhi = np.empty(prim_kind.shape[0]), np.empty(prim_kind.shape[0])
    z_extents(prim_kind, prim_size, centres, rotations, prim_zlo, prim_zhi)
    return (
        prim_kind, prim_size, centres, rotations, frame_first, frame_owner, frame_centres, frame_radii,
        prim_zlo, prim_zhi, frame_pos, frame_rot, box_centres, box_halves, frame_compound, prim_box,
    )  # fmt: skip


@numba.njit(cache=True, nogil=True)
def _first_hits(
    starts: np.ndarray,
    ends: np.ndarray,
    lookers: np.ndarray,
    prim_kind: np.ndarray,
    prim_size: np.ndarray,
    centres: np.ndarray,
    rotations: np.ndarray,
    frame_first: np.ndarray,
    frame_owner: np.ndarray,
    frame_centres: np.ndarray,
    frame_radii: np.ndarray,
    frame_pos: np.ndarray,
    frame_rot: np.ndarray,
    box_centres: np.ndarray,
    box_halves: np.ndarray,
    frame_compound: np.ndarray,
    prim_box: np.ndarray,
    hit: np.ndarray,
    fraction: np.ndarray,
) -> None:  # pragma: no cover - compiled
    scene = _scene(
        prim_kind, prim_size, centres, rotations, frame_first, frame_owner, frame_centres, frame_radii,
        frame_pos, frame_rot, box_centres, box_halves, frame_compound, prim_box,
    )  # fmt: skip
    every_frame = np.arange(frame_owner.shape[0])
    for r in range(starts.shape[0]):
        hit[r], fraction[r] = _cast(
            starts[r, 0],
            starts[r, 1],
            starts[r, 2],
            ends[r, 0],
            ends[r, 1],
            ends[r, 2],
            lookers[r],
            scene,
            every_frame,
            every_frame.shape[0],
        )


def first_hits(
    starts: np.ndarray,
    ends: np.ndarray,
    lookers: np.ndarray,
    prim_kind: np.ndarray,
    prim_size: np.ndarray,
    placed: Placed,
    frame_first: np.ndarray,
    frame_owner: np.ndarray,
    frame_compound: np.ndarray | None = None,
    prim_box: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """The first primitive each ray meets (-1: none) and the fraction of the ray where.

    ``starts`` and ``ends`` are (R, 3); ``lookers`` (R,) the slot of the humanoid casting each
    ray (-1: none), which skips the frames of ``frame_owner`` equal to it. Primitives are
    grouped by frame: frame f holds primitives ``frame_first[f]`` to ``frame_first[f + 1]``.
    ``frame_compound`` (F,) marks the compound frames, whose primitives are tested only by a
    ray meeting their own box ``prim_box`` (P, 6: centre and half extents in the frame);
    default: none.
    """
    hit = np.empty(len(starts), dtype=np.int64)
    fraction = np.empty(len(starts))
    if frame_compound is None or prim_box is None:
        frame_compound = np.zeros(len(frame_owner), dtype=bool)
        prim_box = np.zeros((len(prim_kind), 6))
    if len(starts):
        _first_hits(
            starts,
            ends,
            lookers,
            prim_kind,
            prim_size,
            placed.centres,
            placed.rotations,
            frame_first,
            frame_owner,
            placed.frame_centres,
            placed.frame_radii,
            placed.frame_positions,
            placed.frame_rotations,
            placed.box_centres,
            placed.box_halves,
            frame_compound,
            prim_box,
            hit,
            fraction,
        )
    return hit, fraction


_CULL_SLACK = GJK_RADIUS + 1e-6
"""Metres added to every bounding sphere in :func:`_candidates` and to every height range of
:func:`z_extents`: the nearest a ray passes a shape it is reported to meet, and a little more,
so that rounding can only keep a frame that exact arithmetic would drop, never the reverse."""


@numba.njit(cache=True, nogil=True)
def _candidates(
    ex: float,
    ey: float,
    ez: float,
    cx: float,
    cy: float,
    cz: float,
    ball: float,
    length: float,
    looker: int,
    frame_owner: np.ndarray,
    frame_centres: np.ndarray,
    frame_radii: np.ndarray,
    frame_group: np.ndarray,
    group_centres: np.ndarray,
    group_radii: np.ndarray,
    group_state: np.ndarray,
    out: np.ndarray,
) -> int:  # pragma: no cover - compiled
    """The frames a ray from the eye e through the ball of radius ``ball`` around c, no longer
    than ``length``, can meet, in frame order, written to ``out``; returns their number.

    Every such ray lies in the cone from e whose half angle alpha has sin(alpha) = ball / |c - e|,
    cut at ``length`` from e. A frame is dropped when its bounding sphere misses that cone: it
    lies beyond ``length``, or its distance to the cone's surface, b cos(alpha) - a sin(alpha)
    for axial a and radial b, exceeds its radius (or the apex is the nearest point, a cos(alpha)
    + b sin(alpha) < 0, and it does not contain the eye). A dropped frame is one the exact ray
    test would skip for each of these rays, so casting against the kept ones gives the same
    first hits; frames of unbounded extent, and every frame when the eye is inside the ball,
    are kept. The looker's own frames are dropped (it sees through its body). Frames of one
    group (a robot's links, ``frame_group[f]`` >= 0) are first tested as one: the group's
    bounding sphere; ``group_state`` (one int per group) is scratch space.
    """
    ux, uy, uz = cx - ex, cy - ey, cz - ez
    dist = np.sqrt(ux * ux + uy * uy + uz * uz)
    n = 0
    if dist <= ball:
        for f in range(frame_owner.shape[0]):
            if not (frame_owner[f] >= 0 and frame_owner[f] == looker):
                out[n] = f
                n += 1
        return n
    ux, uy, uz = ux / dist, uy / dist, uz / dist
    sin_a = ball / dist
    cos_a = np.sqrt(1.0 - sin_a * sin_a)
    group_state[:] = 0  # 0: not tested yet, 1: its sphere meets the cone, 2: it does not
    for f in range(frame_owner.shape[0]):
        if frame_owner[f] >= 0 and frame_owner[f] == looker:
            continue
        g = frame_group[f]
        if g >= 0:
            if group_state[g] == 0:
                miss = _misses_cone(
                    group_centres[g, 0] - ex, group_centres[g, 1] - ey, group_centres[g, 2] - ez,
                    group_radii[g] + _CULL_SLACK, ux, uy, uz, sin_a, cos_a, length,
                )  # fmt: skip
                group_state[g] = 2 if miss else 1
            if group_state[g] == 2:
                continue
        rad = frame_radii[f]
        if rad < np.inf:
            wx, wy, wz = frame_centres[f, 0] - ex, frame_centres[f, 1] - ey, frame_centres[f, 2] - ez
            if _misses_cone(wx, wy, wz, rad + _CULL_SLACK, ux, uy, uz, sin_a, cos_a, length):
                continue
        out[n] = f
        n += 1
    return n


@numba.njit(cache=True, nogil=True, inline="always")
def _misses_cone(
    wx: float,
    wy: float,
    wz: float,
    rad: float,
    ux: float,
    uy: float,
    uz: float,
    sin_a: float,
    cos_a: float,
    length: float,
) -> bool:  # pragma: no cover - compiled
    """Whether the sphere of radius ``rad`` at w (from the apex) misses the cone of axis u and
    half angle alpha cut at ``length`` (see :func:`_candidates`)."""
    ww = wx * wx + wy * wy + wz * wz
    if ww <= rad * rad:  # the sphere holds the apex
        return False
    if ww > (length + rad) * (length + rad):
        return True
    a = wx * ux + wy * uy + wz * uz
    b = np.sqrt(max(ww - a * a, 0.0))
    return a * cos_a + b * sin_a < 0.0 or b * cos_a - a * sin_a > rad


@numba.njit(cache=True, nogil=True)
def z_extents(
    prim_kind: np.ndarray,
    prim_size: np.ndarray,
    centres: np.ndarray,
    rotations: np.ndarray,
    zlo: np.ndarray,
    zhi: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Each placed primitive's world height range: its centre's height -/+ the vertical half
    extent of its local bounding box (:func:`_half_extents`), widened by ``_CULL_SLACK``; a
    plane's is unbounded."""
    for k in range(prim_kind.shape[0]):
        kind = prim_kind[k]
        if kind == PLANE:
            zlo[k], zhi[k] = -np.inf, np.inf
            continue
        e0, e1, e2 = _half_extents(kind, prim_size[k])
        half = abs(rotations[k, 2, 0]) * e0 + abs(rotations[k, 2, 1]) * e1 + abs(rotations[k, 2, 2]) * e2
        zlo[k] = centres[k, 2] - half - _CULL_SLACK
        zhi[k] = centres[k, 2] + half + _CULL_SLACK


@numba.njit(cache=True, nogil=True)
def group_spheres(
    frame_group: np.ndarray, frame_centres: np.ndarray, frame_radii: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> None:  # pragma: no cover - compiled
    """A bounding sphere of each group of frames (centred at the mean of its frames' centres)."""
    count = np.zeros(centres.shape[0])
    centres[:] = 0.0
    radii[:] = 0.0
    for f in range(frame_group.shape[0]):
        g = frame_group[f]
        if g >= 0:
            for i in range(3):
                centres[g, i] += frame_centres[f, i]
            count[g] += 1.0
    for g in range(centres.shape[0]):
        if count[g] > 0:
            for i in range(3):
                centres[g, i] /= count[g]
    for f in range(frame_group.shape[0]):
        g = frame_group[f]
        if g >= 0:
            dx = frame_centres[f, 0] - centres[g, 0]
            dy = frame_centres[f, 1] - centres[g, 1]
            dz = frame_centres[f, 2] - centres[g, 2]
            radii[g] = max(radii[g], np.sqrt(dx * dx + dy * dy + dz * dz) + frame_radii[f])


@numba.njit(cache=True, nogil=True)
def kinematics(
    com: np.ndarray,
    quat: np.ndarray,
    velocity: np.ndarray,
    source: np.ndarray,
    offset: np.ndarray,
    positions: np.ndarray,
    velocities: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Points fixed in pose rows: ``positions[u] = com[q] + R(quat[q]) offset[u]`` and
    ``velocities[u] = velocity[q]``, q = ``source[u]``."""
    rot = np.empty((3, 3))
    for u in range(source.shape[0]):
        q = source[u]
        ox, oy, oz = offset[u, 0], offset[u, 1], offset[u, 2]
        if ox == 0.0 and oy == 0.0 and oz == 0.0:
            for i in range(3):
                positions[u, i] = com[q, i]
        else:
            _quat_matrix(quat[q], rot)
            for i in range(3):
                positions[u, i] = com[q, i] + rot[i, 0] * ox + rot[i, 1] * oy + rot[i, 2] * oz
        for i in range(3):
            velocities[u, i] = velocity[q, i]


@numba.njit(cache=True, nogil=True)
def perceive(
    state: np.ndarray,
    frame_rows: np.ndarray,
    prim_frame: np.ndarray,
    prim_pos: np.ndarray,
    prim_rot: np.ndarray,
    frame_centre: np.ndarray,
    frame_radii: np.ndarray,
    box_centre: np.ndarray,
    box_half: np.ndarray,
    frame_compound: np.ndarray,
    prim_box: np.ndarray,
    source: np.ndarray,
    offset: np.ndarray,
    positions: np.ndarray,
    velocities: np.ndarray,
    eye_rows: np.ndarray,
    eye_offset: np.ndarray,
    cos_half: np.ndarray,
    lookers: np.ndarray,
    rows: np.ndarray,
    counts: np.ndarray,
    radius: np.ndarray,
    half_height: np.ndarray,
    target_uid: np.ndarray,
    target_link: np.ndarray,
    prim_kind: np.ndarray,
    prim_size: np.ndarray,
    prim_uid: np.ndarray,
    prim_link: np.ndarray,
    prim_colour: np.ndarray,
    frame_first: np.ndarray,
    frame_owner: np.ndarray,
    frame_group: np.ndarray,
    n_groups: int,
    background: np.ndarray,
    side_uid: int,
    side_below: float,
    side_colour: np.ndarray,
    memory: np.ndarray,
    memory_eye: np.ndarray,
    memory_at: np.ndarray,
    memory_calls: np.ndarray,
    banks: np.ndarray,
    every: int,
    move: float,
    geometry: np.ndarray,
    cos_ring: np.ndarray,
    sin_ring: np.ndarray,
    visible: np.ndarray,
    occluders: np.ndarray,
    seen_positions: np.ndarray,
    seen_velocities: np.ndarray,
    seen_context: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Every agent's percept of one instant (see :mod:`gazesim.world.analytic_sight`).

    ``state`` holds the pose rows (centre of mass, quaternion, linear velocity); the
    primitives are placed from the rows ``frame_rows`` of their frames, the stimuli's
    ``positions`` and ``velocities`` (of the union) and the eyes from theirs. Writes
    ``positions``, ``velocities``, ``visible``, ``occluders`` (what each occlusion ray met;
    for a stimulus seen, -1 past the ray that saw it, which ends its rays) and the context
    memory, and each agent's own rows of them: ``seen_positions[a, j]``, ``seen_velocities[a,
    j]`` and ``seen_context[a, j]`` for its stimulus j (the union's row ``rows[a, j]``)."""
    com = np.ascontiguousarray(state[:, :3])
    quat = np.ascontiguousarray(state[:, 3:7])
    velocity = np.ascontiguousarray(state[:, 7:])
    n_frames = frame_rows.shape[0]
    centres = np.empty((prim_frame.shape[0], 3))
    rotations = np.empty((prim_frame.shape[0], 3, 3))
    frame_centres = np.empty((n_frames, 3))
    frame_com = np.empty((n_frames, 3))
    frame_quat = np.empty((n_frames, 4))
    frame_rot = np.empty((n_frames, 3, 3))
    box_centres, box_halves = np.empty((n_frames, 3)), np.empty((n_frames, 3))
    for f in range(n_frames):
        frame_com[f] = com[frame_rows[f]]
        frame_quat[f] = quat[frame_rows[f]]
    _place(
        frame_com, frame_quat, prim_frame, prim_pos, prim_rot, frame_centre, box_centre, box_half,
        centres, rotations, frame_centres, frame_rot, box_centres, box_halves,
    )  # fmt: skip
    kinematics(com, quat, velocity, source, offset, positions, velocities)
    eye_pos = np.empty((eye_rows.shape[0], 3))
    kinematics(com, quat, velocity, eye_rows, eye_offset, eye_pos, np.empty((eye_rows.shape[0], 3)))
    scene = _scene(
        prim_kind, prim_size, centres, rotations, frame_first, frame_owner, frame_centres, frame_radii,
        frame_com, frame_rot, box_centres, box_halves, frame_compound, prim_box,
    )  # fmt: skip
    n_ring = cos_ring.shape[0]
    limit = move * move
    up_share, side_share, ring_scale, reach_past = geometry[0], geometry[1], geometry[2], geometry[3]
    frames = np.empty(frame_owner.shape[0], dtype=np.int64)
    group_centres, group_radii = np.empty((n_groups, 3)), np.empty(n_groups)
    group_spheres(frame_group, frame_centres, frame_radii, group_centres, group_radii)
    group_state = np.zeros(n_groups, dtype=np.int64)
    for a in range(eye_pos.shape[0]):
        ex, ey, ez = eye_pos[a, 0], eye_pos[a, 1], eye_pos[a, 2]
        q = eye_rows[a]
        x, y, z, w = quat[q, 0], quat[q, 1], quat[q, 2], quat[q, 3]
        # the eye's forward axis: the first column of its rotation
        fx, fy, fz = 1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w)
        bank = banks[a]
        turn = memory_calls[bank] % max(every, 1)
        for j in range(counts[a]):
            u = rows[a, j]
            px, py, pz = positions[u, 0], positions[u, 1], positions[u, 2]
            lx, ly, lz = px - ex, py - ey, pz - ez
            norm = np.sqrt(lx * lx + ly * ly + lz * lz)
            inv = 1.0 / max(norm, 1e-6)
            dx, dy, dz = lx * inv, ly * inv, lz * inv
            flat = np.sqrt(dx * dx + dy * dy)
            if flat > 1e-6:
                s_x, s_y = dy / flat, -dx / flat
            else:
                s_x, s_y = 0.0, 1.0
            # side = d x z (horizontal), up = side x d
            u_x, u_y, u_z = s_y * dz, -s_x * dz, s_x * dy - s_y * dx
            r, hh = radius[u], half_height[u]
            in_view = (lx * fx + ly * fy + lz * fz) / max(norm, 1e-9) >= cos_half[a]
            due = True
            if every > 1:
                mx, my, mz = px - memory_at[bank, j, 0], py - memory_at[bank, j, 1], pz - memory_at[bank, j, 2]
                nx, ny, nz = ex - memory_eye[bank, j, 0], ey - memory_eye[bank, j, 1], ez - memory_eye[bank, j, 2]
                due = (turn + j) % every == 0 or mx * mx + my * my + mz * mz > limit
                due = due or nx * nx + ny * ny + nz * nz > limit
            ring = ring_scale * np.sqrt(r * r + hh * hh)
            reach = max(r, hh)
            n_frames = 0
            if in_view or due:  # every ray below ends within `ball` of the stimulus, or past the ring
                ball = max(ring, max(up_share * hh, side_share * r) + reach)
                n_frames = _candidates(
                    ex, ey, ez, px, py, pz, ball, norm + ball + reach_past, lookers[a], frame_owner,
                    frame_centres, frame_radii, frame_group, group_centres, group_radii, group_state, frames,
                )  # fmt: skip
            seen = False
            if in_view:
                for m in range(3):
                    if m == 0:
                        ox, oy, oz = px + up_share * hh * u_x, py + up_share * hh * u_y, pz + up_share * hh * u_z
                    else:
                        sign = side_share * r * (1.0 if m == 1 else -1.0)
                        ox, oy, oz = px + sign * s_x, py + sign * s_y, pz
                    k, _ = _cast(
                        ex,
                        ey,
                        ez,
                        ox + dx * reach,
                        oy + dy * reach,
                        oz + dz * reach,
                        lookers[a],
                        scene,
                        frames,
                        n_frames,
                    )
                    occluders[a, j, m] = prim_uid[k] if k >= 0 else -1
                    if k >= 0 and prim_uid[k] == target_uid[u] and prim_link[k] == target_link[u]:
                        # seen: its other rays change nothing (the occluders are read only for
                        # a stimulus none of its rays saw), so they are not cast
                        seen = True
                        for rest in range(m + 1, 3):
                            occluders[a, j, rest] = -1
                        break
            else:
                for m in range(3):
                    occluders[a, j, m] = -1
            visible[a, j] = seen
            if not due:
                continue
            for m in range(n_ring):
                tx = px + (cos_ring[m] * s_x + sin_ring[m] * u_x) * ring - ex
                ty = py + (cos_ring[m] * s_y + sin_ring[m] * u_y) * ring - ey
                tz = pz + (sin_ring[m] * u_z) * ring - ez
                stretch = 1.0 + reach_past / np.sqrt(tx * tx + ty * ty + tz * tz)
                k, t = _cast(
                    ex,
                    ey,
                    ez,
                    ex + tx * stretch,
                    ey + ty * stretch,
                    ez + tz * stretch,
                    lookers[a],
                    scene,
                    frames,
                    n_frames,
                )
                if k < 0:
                    for i in range(3):
                        memory[bank, j, m, i] = background[i]
                elif prim_uid[k] == side_uid and ez + t * tz * stretch < side_below:
                    for i in range(3):
                        memory[bank, j, m, i] = side_colour[i]
                else:
                    for i in range(3):
                        memory[bank, j, m, i] = prim_colour[k, i]
            memory_eye[bank, j, 0], memory_eye[bank, j, 1], memory_eye[bank, j, 2] = ex, ey, ez
            memory_at[bank, j, 0], memory_at[bank, j, 1], memory_at[bank, j, 2] = px, py, pz
        memory_calls[bank] += 1
    # every agent's rows, once all are cast (two requests of one bank read its final memory)
    for a in range(eye_pos.shape[0]):
        bank = banks[a]
        for j in range(counts[a]):
            u = rows[a, j]
            for i in range(3):
                seen_positions[a, j, i] = positions[u, i]
                seen_velocities[a, j, i] = velocities[u, i]
            for m in range(n_ring):
                for i in range(3):
                    seen_context[a, j, m, i] = memory[bank, j, m, i]
