"""Analytic sight: every agent's percept of one instant in one compiled pass (``sight: analytic``).

The same percept as the reference sight (:meth:`gazesim.world.sight.Sight.perceive` with
``sight: rays``, pybullet's ``rayTestBatch``): per stimulus in the field of view
``OCCLUSION_SAMPLES`` occlusion rays (visible when one first meets the stimulus itself, the
attention-framework paper, n.d., eq. 1) and, where the context memory says a reading is due,
``CONTEXT_POINTS`` context rays through a ring around it whose first hits give its context
colours (eq. 2). The rays meet the world's own collision shapes (:mod:`gazesim.world.shapes`)
instead of pybullet's, each agent seeing through its own body but not its hands.

A tick reads every pose once (one ``getLinkStates`` per robot, two calls per free object),
then one :mod:`gazesim.world.raycast` call places the shapes, computes the stimuli's
kinematics, casts every agent's rays and writes each agent's percept arrays; more agents add
rays and stimuli, not calls.
"""

from __future__ import annotations

from itertools import chain
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
import pybullet as p

from gazesim.world import perception, raycast
from gazesim.world.shapes import SceneShapes, scene_shapes

if TYPE_CHECKING:  # pragma: no cover
    from gazesim.world.sight_world import SightWorld

__all__ = ["AnalyticSight"]


def _link_frame_offset(client: int, uid: int, link: int) -> tuple[float, float, float]:
    """Where a link's own frame lies in its centre-of-mass frame (a pose row holds the latter)."""
    info = p.getDynamicsInfo(uid, link, physicsClientId=client)
    (x, y, z), orn = info[3], info[4]
    if max(abs(orn[0]), abs(orn[1]), abs(orn[2])) > 1e-9:
        raise ValueError(f"body {uid} link {link}: an inertial frame rotated from the link frame is not supported")
    return (-x, -y, -z)


_GEOMETRY = np.array([0.5, 0.6, perception.CONTEXT_SCALE, perception.CONTEXT_REACH])
"""Share of the half height of the upper occlusion sample, share of the radius of the side
samples (as :class:`perception.StimulusSet` places them), ring scale, reach past the ring."""
_COS_RING = np.cos(np.arange(perception.CONTEXT_POINTS) * (2.0 * np.pi / perception.CONTEXT_POINTS))
_SIN_RING = np.sin(np.arange(perception.CONTEXT_POINTS) * (2.0 * np.pi / perception.CONTEXT_POINTS))


class _Plan(NamedTuple):
    """The fixed arrays of one list of (agent, own hands) requests, and the scratch buffers
    its kernel call writes (the union's kinematics and the occluders the rays meet)."""

    banks: np.ndarray
    rows: np.ndarray
    counts: np.ndarray
    eye_rows: np.ndarray
    eye_offset: np.ndarray
    cos_half: np.ndarray
    slots: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    occluders: np.ndarray


class AnalyticSight:
    """The analytic perception state of one world: its shapes, the union of every agent's
    stimuli, the pose rows a tick reads and the context memory of every (agent, own hands).

    ``sets`` gives each agent's :class:`perception.StimulusSet` (the same lists the
    reference sight perceives); ``colours`` and ``background`` the colour of whatever a
    ray meets.
    """

    def __init__(
        self,
        world: SightWorld,
        sets: dict[tuple[str, bool], perception.StimulusSet],
        colours: dict[tuple[int, int], np.ndarray],
        background: np.ndarray,
    ) -> None:
        self.world = world
        c = world.client_id
        humanoids = world.humanoids
        owners = {h.uid: (h.body_filter.slot, frozenset(h.hand_link.values())) for h in humanoids}
        self.shapes: SceneShapes = scene_shapes(c, owners)
        sh = self.shapes
        fixed_uids = {world.floor_uid, world.table_uid} | {h.uid for h in humanoids}
        # the union of stimuli: every object, every hand, every head
        ids = list(world.object_ids)
        for h in humanoids:
            ids += list(h.hand_ids)
        ids += [h.name for h in humanoids]
        self.ids = tuple(ids)
        self._row = {sid: k for k, sid in enumerate(ids)}
        # pose rows: fixed bases (read once), free bases, then robot links
        links: dict[int, set[int]] = {}
        free: list[int] = []
        kinds = []
        for sid in ids:
            kind, thing, link = world.resolve(sid)
            kinds.append(kind)
            if kind == "object":
                if not thing.fixed and thing.uid not in free:
                    free.append(thing.uid)
            else:
                links.setdefault(thing.uid, set()).add(link)
        for h in humanoids:
            links.setdefault(h.uid, set()).add(h.eye_link)
        for uid, link, fixed in zip(sh.frame_uid.tolist(), sh.frame_link.tolist(), sh.frame_fixed.tolist()):
            if link >= 0:
                links.setdefault(uid, set()).add(link)
            elif not fixed and uid not in fixed_uids and uid not in free:
                free.append(uid)
        fixed = sorted({u for u, k in zip(sh.frame_uid.tolist(), sh.frame_link.tolist()) if k < 0 and u not in free})
        self._free = tuple(free)
        self._links = tuple((uid, tuple(sorted(ks))) for uid, ks in links.items())
        row: dict[tuple[int, int], int] = {(uid, -1): k for k, uid in enumerate(fixed)}
        row.update({(uid, -1): len(fixed) + k for k, uid in enumerate(free)})
        at = len(fixed) + len(free)
        for uid, ks in self._links:
            for k in ks:
                row[(uid, k)] = at
                at += 1
        self._n_rows = at
        # the state array of :meth:`_read`, its fixed rows filled: position, orientation, no velocity
        self._n_fixed = len(fixed)
        self._fixed_rows = np.zeros((at, 10))
        for k, uid in enumerate(fixed):
            pos, orn = p.getBasePositionAndOrientation(uid, physicsClientId=c)
            self._fixed_rows[k, :7] = (*pos, *orn)
        self._frame_rows = np.array([row[(u, k)] for u, k in zip(sh.frame_uid.tolist(), sh.frame_link.tolist())])
        # the union's kinematics sources and geometry
        source, offset, radius, half, targets = [], [], [], [], []
        for sid, kind in zip(ids, kinds):
            _, thing, link = world.resolve(sid)
            targets.append((thing.uid, link))
            if kind == "object":
                source.append(row[(thing.uid, -1)])
                offset.append(tuple(float(v) for v in thing.com_to_centre))
                radius.append(thing.radius)
                half.append(max(thing.height / 2, 0.005))
            else:
                source.append(row[(thing.uid, link)])
                offset.append(_link_frame_offset(c, thing.uid, link))
                r = thing.cfg.hand_size / 2 if kind == "hand" else thing.cfg.head_radius
                radius.append(r)
                half.append(r)
        self._source = np.array(source, dtype=np.int64)
        self._offset = np.array(offset, dtype=float)
        self._radius = np.array(radius, dtype=float)
        self._half = np.array(half, dtype=float)
        self._target_uid = np.array([t[0] for t in targets], dtype=np.int64)
        self._target_link = np.array([t[1] for t in targets], dtype=np.int64)
        self._eye_row = {h.name: row[(h.uid, h.eye_link)] for h in humanoids}
        self._eye_offset = {h.name: _link_frame_offset(c, h.uid, h.eye_link) for h in humanoids}
        self._slot = {h.name: h.body_filter.slot for h in humanoids}
        self._cos_half = {h.name: float(np.cos(np.radians(h.cfg.fov_deg) / 2.0)) for h in humanoids}
        # what a ray meeting a primitive reports
        self._prim_uid = np.ascontiguousarray(sh.frame_uid[sh.prim_frame])
        self._prim_link = np.ascontiguousarray(sh.frame_link[sh.prim_frame])
        self._prim_colour = np.array(
            [colours.get((u, k), background) for u, k in zip(self._prim_uid.tolist(), self._prim_link.tolist())],
            dtype=float,
        ).reshape(-1, 3)
        self._frame_first = np.searchsorted(sh.prim_frame, np.arange(len(sh.frame_uid) + 1)).astype(np.int64)
        # each robot's frames (its hands included) tested as one before their own spheres
        robots = [h.uid for h in humanoids]
        self._frame_group = np.array([robots.index(u) if u in robots else -1 for u in sh.frame_uid.tolist()])
        self._background = np.asarray(background, dtype=float)
        cfg = world.config
        if cfg.pedestal is not None:
            ped = world.object_body(cfg.pedestal.id)
            self._side = (ped.uid, world.table_top + cfg.pedestal.size[2] + cfg.pedestal.sheet_thickness - 0.003)
            self._side_colour = np.array(cfg.pedestal.colour, dtype=float)
        else:
            self._side, self._side_colour = (-2, 0.0), np.zeros(3)
        # per (agent, own hands): its rows in the union and its context memory
        self._sets = sets
        n_banks = 2 * max(len(humanoids), 1)
        n = len(ids)
        self._memory = np.zeros((n_banks, n, perception.CONTEXT_POINTS, 3))
        self._memory_eye = np.full((n_banks, n, 3), np.inf)
        self._memory_at = np.full((n_banks, n, 3), np.inf)
        self._memory_calls = np.zeros(n_banks, dtype=np.int64)
        self._banks: dict[tuple[str, bool], int] = {}
        self._agent_rows: dict[tuple[str, bool], np.ndarray] = {}
        self._plans: dict[tuple[tuple[str, bool], ...], _Plan] = {}

    def _bank(self, key: tuple[str, bool]) -> int:
        bank = self._banks.get(key)
        if bank is None:
            bank = self._banks[key] = len(self._banks)
            self._agent_rows[key] = np.array([self._row[sid] for sid in self._sets[key].ids], dtype=np.int64)
        return bank

    def _read(self) -> np.ndarray:
        """This instant's pose rows: centre of mass (3), quaternion (4) and linear velocity (3)
        (the fixed bodies' rows as read when the sight was built, then the others')."""
        c = self.world.client_id
        parts: list[tuple[float, ...]] = []
        extend, add = parts.extend, parts.append
        base, velocity, states = p.getBasePositionAndOrientation, p.getBaseVelocity, p.getLinkStates
        # positional arguments (bodyUniqueId, ..., physicsClientId, in pybullet's own order)
        # are parsed faster than keywords; computeLinkVelocity=1, computeForwardKinematics=1
        for uid in self._free:
            extend(base(uid, c))
            add(velocity(uid, c)[0])
        # the links' poses computed from the joints now, as pybullet's rays see them (the cached
        # ones lag them while a robot moves)
        for uid, links in self._links:
            for st in states(uid, links, 1, 1, c):
                add(st[0])
                add(st[1])
                add(st[6])
        state = self._fixed_rows.copy()
        moving = self._n_rows - self._n_fixed
        state[self._n_fixed :] = np.fromiter(chain.from_iterable(parts), float, 10 * moving).reshape(moving, 10)
        return state

    def _plan(self, requests: tuple[tuple[str, bool], ...]) -> _Plan:
        """The fixed arrays of one list of requests (built on first use)."""
        plan = self._plans.get(requests)
        if plan is None:
            banks = [self._bank(key) for key in requests]
            n_agents, n = len(requests), len(self.ids)
            agent_rows = np.zeros((n_agents, n), dtype=np.int64)
            for a, key in enumerate(requests):
                agent_rows[a, : len(self._agent_rows[key])] = self._agent_rows[key]
            plan = self._plans[requests] = _Plan(
                banks=np.array(banks, dtype=np.int64),
                rows=agent_rows,
                counts=np.array([len(self._agent_rows[key]) for key in requests], dtype=np.int64),
                eye_rows=np.array([self._eye_row[name] for name, _ in requests], dtype=np.int64),
                eye_offset=np.array([self._eye_offset[name] for name, _ in requests], dtype=float).reshape(-1, 3),
                cos_half=np.array([self._cos_half[name] for name, _ in requests], dtype=float),
                slots=np.array([self._slot[name] for name, _ in requests], dtype=np.int64),
                positions=np.zeros((n, 3)),
                velocities=np.zeros((n, 3)),
                occluders=np.full((n_agents, n, perception.OCCLUSION_SAMPLES), -1, dtype=np.int64),
            )
        return plan

    def cast(self, starts: np.ndarray, ends: np.ndarray, looker: int = -1) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The (uid, link) each ray from ``starts`` to ``ends`` first meets at this instant
        (-1, -1 for none), and where along it (a fraction), as ``rayTestBatch`` reports them;
        ``looker``: the slot of the humanoid whose own body the rays pass through (-1: none)."""
        state = self._read()
        sh, rows = self.shapes, self._frame_rows
        placed = raycast.place(
            state[rows, :3],
            state[rows, 3:7],
            sh.prim_frame,
            sh.prim_pos,
            sh.prim_rot,
            sh.frame_centre,
            sh.frame_radius,
            sh.box_centre,
            sh.box_half,
        )
        starts = np.ascontiguousarray(np.broadcast_to(starts, np.shape(ends)), dtype=float)
        hit, fraction = raycast.first_hits(
            starts,
            np.ascontiguousarray(ends, dtype=float),
            np.full(len(starts), looker),
            sh.prim_kind,
            sh.prim_size,
            placed,
            self._frame_first,
            sh.frame_owner,
            sh.frame_compound,
            sh.prim_box,
        )
        met = hit >= 0
        return np.where(met, self._prim_uid[hit], -1), np.where(met, self._prim_link[hit], -1), fraction

    def perceive_many(self, requests: list[tuple[str, bool]]) -> list[dict[str, Any]]:
        """The percept of each (agent name, own hands) at this instant, in order.

        The kernel writes every agent's rows into fresh arrays of this call, so the
        percepts' arrays are views of them, shared with no later call."""
        plan = self._plan(tuple(requests))
        n_agents, n = len(requests), len(self.ids)
        visible = np.empty((n_agents, n), dtype=bool)
        positions, velocities = np.empty((n_agents, n, 3)), np.empty((n_agents, n, 3))
        context = np.empty((n_agents, n, perception.CONTEXT_POINTS, 3))
        self._cast_percepts(plan, visible, positions, velocities, context)
        welds = self.world.welds
        out = []
        for a, key in enumerate(requests):
            s = self._sets[key]
            k = len(s.ids)
            seen = visible[a, :k]
            if welds.welds:
                self._see_contents(s.ids, seen, plan.occluders[a])
            out.append(
                {
                    "ids": s.ids,
                    "kinds": s.kinds.copy(),
                    "positions": positions[a, :k],
                    "velocities": velocities[a, :k],
                    "colours": s.colours.copy(),
                    "context_colours": context[a, :k],
                    "sizes": s.sizes.copy(),
                    "visible": seen,
                }
            )
        return out

    def _see_contents(self, ids: tuple[str, ...], seen: np.ndarray, occluders: np.ndarray) -> None:
        """A cup holding welded cups is seen when a ray meets its contents (updates ``seen``)."""
        for j, inside in self.world.welds.contents(ids):
            if not seen[j]:
                held = set(inside.tolist())
                seen[j] = any(u in held for u in occluders[j].tolist())

    def _cast_percepts(
        self, plan: _Plan, visible: np.ndarray, positions: np.ndarray, velocities: np.ndarray, context: np.ndarray
    ) -> None:
        """One :func:`raycast.perceive` call for the requests of ``plan``: every agent's
        visibility, positions, velocities and context colours into the arrays given."""
        sh = self.shapes
        raycast.perceive(
            self._read(),
            self._frame_rows,
            sh.prim_frame,
            sh.prim_pos,
            sh.prim_rot,
            sh.frame_centre,
            sh.frame_radius,
            sh.box_centre,
            sh.box_half,
            sh.frame_compound,
            sh.prim_box,
            self._source,
            self._offset,
            plan.positions,
            plan.velocities,
            plan.eye_rows,
            plan.eye_offset,
            plan.cos_half,
            plan.slots,
            plan.rows,
            plan.counts,
            self._radius,
            self._half,
            self._target_uid,
            self._target_link,
            sh.prim_kind,
            sh.prim_size,
            self._prim_uid,
            self._prim_link,
            self._prim_colour,
            self._frame_first,
            sh.frame_owner,
            self._frame_group,
            len(self.world.humanoids),
            self._background,
            self._side[0],
            self._side[1],
            self._side_colour,
            self._memory,
            self._memory_eye,
            self._memory_at,
            self._memory_calls,
            plan.banks,
            perception.CONTEXT_EVERY,
            perception.CONTEXT_MOVE,
            _GEOMETRY,
            _COS_RING,
            _SIN_RING,
            visible,
            plan.occluders,
            positions,
            velocities,
            context,
        )
