"""What an agent sees: the stimuli in its field of view and not occluded, with their features.

Per stimulus, ``OCCLUSION_SAMPLES`` rays from the eye to points of the stimulus (visible when
it is in the field of view and one of them first hits the stimulus itself, the
attention-framework paper, n.d., eq. 1) and ``CONTEXT_POINTS`` rays through a ring at
``CONTEXT_SCALE`` times its radius around it (the ring's radius scales the stimulus's bounding
sphere, so a context ray never touches the stimulus itself), perpendicular to the line of
sight, whose first hits give the context colours (the attention-framework paper, n.d., eq. 2:
table top, another object, a hand, or the background when nothing is hit). The looker's rays pass through its own torso, head and arms (``filters.BodyFilter``).

Rays are most of the cost of a call, so a call casts only those that can change its answer
(:func:`look`): occlusion rays only for stimuli in the field of view, the first one first and
the other two only where it missed (the same ``visible`` as casting all three); context rays
only for the stimuli whose reading is due (:class:`ContextMemory`, every ``CONTEXT_EVERY``-th
call or when the stimulus or the eye has moved more than ``CONTEXT_MOVE``; the context of a
resting scene changes slowly). Two ``rayTestBatch`` calls at most, instead of 9 rays per
stimulus (the rays a tick and their cost: docs/architecture.md, "Performance").
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np
import pybullet as p

OCCLUSION_SAMPLES = 3
CONTEXT_POINTS = 6
CONTEXT_SCALE = 1.3
CONTEXT_REACH = 0.35
"""How far past the ring a context ray looks before it reports the background, metres."""

CONTEXT_EVERY = 4
"""A resting stimulus's context colours are reread on every CONTEXT_EVERY-th call, 10 times a
second at the 40 Hz control rate (see :class:`ContextMemory`); 1 rereads them on every call.
Most readings are skipped and very few reported readings differ from a fresh one, for a
faster env (the figures: docs/architecture.md, "Performance")."""
CONTEXT_MOVE = 0.02
"""With CONTEXT_EVERY > 1: a stimulus's context is also reread when it or the eye has moved
more than this since its last reading, metres."""

KIND_CODES = {"object": 0, "hand": 1, "agent": 2}


@dataclass(frozen=True)
class StimulusSet:
    """The fixed list of stimuli one agent perceives, with their constant features.

    ``kinds`` holds the codes of ``KIND_CODES``; ``targets`` holds the (body uid, link index) a
    ray must hit for a stimulus to count as seen; ``radii`` and ``half_heights`` size the sample
    points. ``bases`` lists (row, uid, centre offset in the body frame) of the objects and
    ``links`` (uid, rows, link indices) per robot, so :func:`kinematics` reads each robot's
    links in one call.
    """

    ids: tuple[str, ...]
    kinds: np.ndarray
    colours: np.ndarray
    sizes: np.ndarray
    radii: np.ndarray
    half_heights: np.ndarray
    targets: np.ndarray
    bases: tuple[tuple[int, int, tuple[float, float, float]], ...] = ()
    links: tuple[tuple[int, tuple[int, ...], tuple[int, ...]], ...] = ()

    @cached_property
    def reach(self) -> np.ndarray:
        """How far past its sample point an occlusion ray runs, (n, 1)."""
        return np.maximum(self.radii[:, None], self.half_heights[:, None])

    @cached_property
    def half_height_up(self) -> np.ndarray:
        """Height of the upper sample point above the centre, (n, 1)."""
        return 0.5 * self.half_heights[:, None]

    @cached_property
    def side_offset(self) -> np.ndarray:
        """Sideways offset of the two side sample points, (n, 1)."""
        return 0.6 * self.radii[:, None]

    @cached_property
    def ring_radius(self) -> np.ndarray:
        """Radius of the context ring, (n, 1, 1)."""
        return (CONTEXT_SCALE * np.hypot(self.radii[:, None], self.half_heights[:, None]))[:, :, None]


class KinematicsFrame:
    """The base poses and link states of one instant, read once and shared by every agent that
    perceives at that instant (with N agents at a table, each would otherwise read every body
    the others read: N times the same pybullet calls).

    ``links`` maps a robot's uid to every link index any of the agents needs (all of them are
    read in one ``getLinkStates`` call). Valid only while nothing moves: build one, perceive,
    drop it (:meth:`gazesim.world.sight.Sight.perceive_many`).
    """

    def __init__(self, client: int, links: dict[int, tuple[int, ...]]) -> None:
        self.client = client
        self._wanted = links
        self._bases: dict[int, tuple] = {}
        self._links: dict[int, dict[int, tuple]] = {}

    def base(self, uid: int) -> tuple:
        """(centre of mass, quaternion, linear velocity) of a body's base."""
        got = self._bases.get(uid)
        if got is None:
            com, q = p.getBasePositionAndOrientation(uid, physicsClientId=self.client)
            got = (com, q, p.getBaseVelocity(uid, physicsClientId=self.client)[0])
            self._bases[uid] = got
        return got

    def link(self, uid: int) -> dict[int, tuple]:
        """link index -> (world position, linear velocity) of a robot's wanted links."""
        got = self._links.get(uid)
        if got is None:
            wanted = self._wanted[uid]
            states = p.getLinkStates(
                uid, wanted, computeLinkVelocity=1, computeForwardKinematics=1, physicsClientId=self.client
            )
            got = {k: (st[4], st[6]) for k, st in zip(wanted, states, strict=True)}
            self._links[uid] = got
        return got


def kinematics(client: int, s: StimulusSet, frame: KinematicsFrame | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Positions (centres) and linear velocities of a stimulus set, (n, 3) each, read through
    ``frame`` (one of this instant's own when not given)."""
    if frame is None:
        frame = KinematicsFrame(client, {uid: tuple(links) for uid, _rows, links in s.links})
    pos: list = [None] * len(s.ids)
    vel: list = [None] * len(s.ids)
    for row, uid, off in s.bases:
        com, q, lin = frame.base(uid)
        pos[row] = _offset(com, q, off) if any(off) else com
        vel[row] = lin
    for uid, rows, links in s.links:
        states = frame.link(uid)
        for row, k in zip(rows, links, strict=True):
            pos[row], vel[row] = states[k]
    return np.array(pos, dtype=float), np.array(vel, dtype=float)


def _offset(com: tuple, q: tuple, off: tuple[float, float, float]) -> tuple[float, float, float]:
    """``com + quat_to_matrix(q) @ off`` in plain floats (the same products and sums)."""
    x, y, z, w = q
    ox, oy, oz = off
    return (
        com[0] + ((1 - 2 * (y * y + z * z)) * ox + 2 * (x * y - z * w) * oy + 2 * (x * z + y * w) * oz),
        com[1] + (2 * (x * y + z * w) * ox + (1 - 2 * (x * x + z * z)) * oy + 2 * (y * z - x * w) * oz),
        com[2] + (2 * (x * z - y * w) * ox + 2 * (y * z + x * w) * oy + (1 - 2 * (x * x + y * y)) * oz),
    )


def _frame(directions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit side and up vectors perpendicular to each line of sight (n, 3)."""
    dx, dy, dz = directions[:, 0], directions[:, 1], directions[:, 2]
    norm = np.hypot(dx, dy)
    ok = norm > 1e-6
    # side = d x z (horizontal); up = side x d
    if ok.all():
        sx, sy = dy / norm, -dx / norm
    else:
        safe = np.where(ok, norm, 1.0)
        sx, sy = np.where(ok, dy / safe, 0.0), np.where(ok, -dx / safe, 1.0)
    side, up = np.empty_like(directions), np.empty_like(directions)
    side[:, 0], side[:, 1], side[:, 2] = sx, sy, 0.0
    up[:, 0], up[:, 1], up[:, 2] = sy * dz, -sx * dz, sx * dy - sy * dx
    return side, up


_ANGLES = np.arange(CONTEXT_POINTS) * (2.0 * np.pi / CONTEXT_POINTS)
_COS, _SIN = np.cos(_ANGLES)[None, :, None], np.sin(_ANGLES)[None, :, None]


def sight_lines(eye: np.ndarray, positions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Vectors from the eye to the stimuli (n, 3) and their lengths (n,)."""
    delta = positions - eye
    return delta, np.sqrt(np.add.reduce(delta * delta, axis=1))


def ray_plan(
    eye: np.ndarray,
    positions: np.ndarray,
    stimuli: StimulusSet,
    context_rows: np.ndarray | None = None,
    lines: tuple[np.ndarray, np.ndarray] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """End points of the rays from ``eye``: the ``OCCLUSION_SAMPLES`` occlusion rays of every
    stimulus, (n, 3, 3), and the ``CONTEXT_POINTS`` context rays of the stimuli in
    ``context_rows`` (default: all), (m * 6, 3), stimulus by stimulus. ``lines`` are the
    :func:`sight_lines`, if already known."""
    delta, norm = lines if lines is not None else sight_lines(eye, positions)
    d = delta / np.maximum(norm, 1e-6)[:, None]
    side, up = _frame(d)
    occ = np.empty((len(positions), 3, 3))
    occ[:, 0] = positions + stimuli.half_height_up * up
    r_side = stimuli.side_offset * side
    occ[:, 1] = positions + r_side
    occ[:, 2] = positions - r_side
    occ += (d * stimuli.reach)[:, None, :]
    rows = slice(None) if context_rows is None else context_rows
    ring = (_COS * side[rows, None, :] + _SIN * up[rows, None, :]) * stimuli.ring_radius[rows]
    through = positions[rows, None, :] + ring - eye
    length = np.sqrt(np.add.reduce(through * through, axis=2, keepdims=True))
    ends_ctx = (eye + through * (1.0 + CONTEXT_REACH / length)).reshape(-1, 3)
    return occ, ends_ctx


def _ray_hits(client: int, eye: np.ndarray, ends: np.ndarray, mask: int) -> list[tuple]:
    """pybullet's raw hit tuples of one batched ray test from ``eye`` (none for no rays)."""
    if not len(ends):
        return []
    return p.rayTestBatch(
        [eye.tolist()] * len(ends),
        ends.tolist(),
        numThreads=1,
        collisionFilterMask=mask,
        physicsClientId=client,
    )


def _hit_arrays(hits: list[tuple], positions: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    if not hits:
        return np.empty(0, np.int64), np.empty(0, np.int64), np.empty((0, 3)) if positions else None
    uids = np.array([h[0] for h in hits], dtype=np.int64)
    links = np.array([h[1] for h in hits], dtype=np.int64)
    where = np.array([h[3] for h in hits], dtype=float) if positions else None
    return uids, links, where


def cast(
    client: int, eye: np.ndarray, ends: np.ndarray, mask: int = -1, *, positions: bool = True
) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """One batched ray test from ``eye`` to each of ``ends``: hit body uids, hit link indices
    and (if ``positions``) hit positions.

    Rays pass through bodies whose collision filter group shares no bit with ``mask``.
    """
    return _hit_arrays(_ray_hits(client, eye, ends, mask), positions)


def look(
    client: int,
    eye: np.ndarray,
    ends_occ: np.ndarray,
    ends_ctx: np.ndarray,
    in_view: np.ndarray,
    targets: np.ndarray,
    mask: int,
    *,
    positions: bool,
) -> tuple[np.ndarray, np.ndarray, tuple[np.ndarray, np.ndarray, np.ndarray | None]]:
    """Cast one call's rays; returns the occlusion hits' uids (n, 3), which of them hit their
    stimulus (n, 3), and the context rays' (uids, links, positions).

    Only the stimuli ``in_view`` are tested for occlusion (the others are not visible
    anyway), and in two batches: their first occlusion ray together with the context rays,
    then the other occlusion rays of those the first one missed, since one ray meeting a
    stimulus is enough to see it. Rays not cast report uid -1 and no hit. (The occlusion
    bookkeeping is plain Python over the few stimuli: cheaper than numpy's per-call cost.)
    """
    n, k = ends_occ.shape[:2]
    first_rows = np.flatnonzero(in_view)
    first = first_rows.tolist()
    batch = np.concatenate([ends_occ[first_rows, 0], ends_ctx])
    hits = _ray_hits(client, eye, batch, mask)
    want = targets.tolist()
    hit_u = [[-1] * k for _ in range(n)]
    seen = [[False] * k for _ in range(n)]
    again = []
    for h, i in zip(hits, first):
        u = hit_u[i][0] = h[0]
        if u == want[i][0] and h[1] == want[i][1]:
            seen[i][0] = True
        else:
            again.append(i)
    if again and k > 1:
        more = iter(_ray_hits(client, eye, ends_occ[again, 1:].reshape(-1, 3), mask))
        for i in again:
            tu, tl = want[i]
            for m in range(1, k):
                h = next(more)
                u = hit_u[i][m] = h[0]
                seen[i][m] = u == tu and h[1] == tl
    return (
        np.array(hit_u, dtype=np.int64).reshape(n, k),
        np.array(seen, dtype=bool).reshape(n, k),
        _hit_arrays(hits[len(first) :], positions),
    )


def colour_lookup(colours: dict[tuple[int, int], np.ndarray], background: np.ndarray) -> np.ndarray:
    """A dense (uid + 1, link + 1) -> RGB table of ``colours``, ``background`` elsewhere (row 0
    is "no hit", uid -1)."""
    shape = (max(u for u, _ in colours) + 2, max(k for _, k in colours) + 2, 3)
    table = np.empty(shape)
    table[:] = background
    for (u, k), rgb in colours.items():
        table[u + 1, k + 1] = rgb
    return table


def hit_colours(table: np.ndarray, uids: np.ndarray, links: np.ndarray) -> np.ndarray:
    """Colours of the first hits (background for misses and unknown bodies)."""
    u, k = uids + 1, links + 1
    known = (u < table.shape[0]) & (k < table.shape[1])
    if not known.all():
        u, k = np.where(known, u, 0), np.where(known, k, 0)
    return table[u, k]


def in_field_of_view(
    eye: np.ndarray,
    forward: np.ndarray,
    positions: np.ndarray,
    fov_deg: float,
    lines: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    """True where the direction to a stimulus is within half the field of view of ``forward``
    (``lines``: the :func:`sight_lines`, if already known)."""
    delta, norm = lines if lines is not None else sight_lines(eye, positions)
    cos = delta @ forward / np.maximum(norm, 1e-9)
    return cos >= _half_angle_cos(fov_deg)


@lru_cache(maxsize=16)
def _half_angle_cos(fov_deg: float) -> float:
    return float(np.cos(np.radians(fov_deg) / 2.0))


class ContextMemory:
    """The context colours one agent last read for each of its stimuli, and when to reread them.

    With ``every`` = 1 every call reads every context. With ``every`` = k > 1 a stimulus's
    context is reread on every k-th call (stimulus j on the calls c with (c + j) % k = 0, so
    the rereading is spread evenly over the calls), on any call where it or the eye has moved
    more than ``move`` metres since its last reading, and on the first call; in between the
    last reading is reported. Deterministic: the same calls give the same readings.
    """

    def __init__(self, n: int, every: int = 1, move: float = 0.0) -> None:
        self.every, self.move = int(every), float(move)
        self.colours = np.zeros((n, CONTEXT_POINTS, 3))
        self._eye = np.full((n, 3), np.inf)
        self._at = np.full((n, 3), np.inf)
        self._calls = 0
        self._turns = [(c + np.arange(n)) % max(self.every, 1) == 0 for c in range(max(self.every, 1))]

    def due(self, eye: np.ndarray, positions: np.ndarray) -> np.ndarray | None:
        """Rows whose context is read on this call (None: all of them)."""
        if self.every <= 1:
            return None
        limit = self.move * self.move
        moved, eye_moved = positions - self._at, eye - self._eye
        moved = np.add.reduce(moved * moved, axis=1) > limit
        eye_moved = np.add.reduce(eye_moved * eye_moved, axis=1) > limit
        return np.flatnonzero(self._turns[self._calls % self.every] | moved | eye_moved)

    def store(self, rows: np.ndarray | None, colours: np.ndarray, eye: np.ndarray, positions: np.ndarray) -> np.ndarray:
        """Keep the readings of ``rows`` and return every stimulus's context colours (a copy)."""
        self._calls += 1
        if rows is None:
            return colours
        self.colours[rows] = colours
        self._eye[rows] = eye
        self._at[rows] = positions[rows]
        return self.colours.copy()
