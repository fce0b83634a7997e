"""What each agent of a world sees: the orchestration of :mod:`gazesim.world.perception`.

:class:`Sight` keeps, per looking agent, the fixed list of stimuli it perceives
(:class:`~gazesim.world.perception.StimulusSet`), the memory of their context colours, and the
world's colour lookup; :meth:`Sight.perceive` casts the rays of one call and returns the
:class:`~gazesim.attention.Stimuli` fields. The :class:`~gazesim.world.World` owns one and
answers ``world.perceive(agent)`` through it.
"""

from __future__ import annotations

from functools import cached_property
from typing import TYPE_CHECKING, Any, cast

import numpy as np
import pybullet as p

from gazesim.world import perception
from gazesim.world.analytic_sight import AnalyticSight
from gazesim.world.sight_world import SightWorld

if TYPE_CHECKING:  # pragma: no cover
    from gazesim.world.humanoid import Humanoid

__all__ = ["Sight", "SightWorld", "colour_table"]


def colour_table(world: SightWorld) -> dict[tuple[int, int], np.ndarray]:
    """(body uid, link) -> RGB of everything a ray can meet in ``world``."""
    c, cfg = world.client_id, world.config
    table: dict[tuple[int, int], np.ndarray] = {
        (world.floor_uid, -1): np.array(cfg.floor_colour),
        (world.table_uid, -1): np.array(cfg.table.colour),
    }
    for oid in world.object_ids:
        o = world.object_body(oid)
        table[(o.uid, -1)] = np.array(o.colour)
    for h in world.humanoids:
        for link in range(-1, p.getNumJoints(h.uid, physicsClientId=c)):
            table[(h.uid, link)] = np.array(h.cfg.body_colour)
        table[(h.uid, h.head_link)] = np.array(h.cfg.head_colour)
        for link in h.hand_link.values():
            table[(h.uid, link)] = np.array(h.cfg.hand_colour)
    if world.wheeled_robot is not None:
        w = world.wheeled_robot
        for link in range(-1, p.getNumJoints(w.uid, physicsClientId=c)):
            table[(w.uid, link)] = np.array(w.cfg.colour)
    return table


class Sight:
    """The perception state of one world (rebuilt with it on every reset)."""

    def __init__(self, world: SightWorld) -> None:
        self.world = world
        self.colours = colour_table(world)
        self._background = np.array(world.config.background_colour, dtype=float)
        self._lut = perception.colour_lookup(self.colours, self._background)
        self._sets: dict[tuple[str, bool], perception.StimulusSet] = {}
        self._contexts: dict[tuple[str, bool], perception.ContextMemory] = {}

    def stimulus_set(self, agent_name: str, own_hands: bool) -> perception.StimulusSet:
        """The fixed list of stimuli ``agent_name`` perceives (objects, other agents' hands,
        other agents), built on first use."""
        key = (agent_name, own_hands)
        if key not in self._sets:
            self._sets[key] = self._make_set(agent_name, own_hands)
        return self._sets[key]

    def _make_set(self, agent_name: str, own_hands: bool) -> perception.StimulusSet:
        world = self.world
        world.humanoid(agent_name)
        ids = list(world.object_ids)
        for h in world.humanoids:
            if h.name != agent_name or own_hands:
                ids += list(h.hand_ids)
        ids += [h.name for h in world.humanoids if h.name != agent_name]
        kinds, radii, heights, targets, bases = [], [], [], [], []
        links: dict[int, list[tuple[int, int]]] = {}
        for row, sid in enumerate(ids):
            kind, thing, link = world.resolve(sid)
            kinds.append(perception.KIND_CODES[kind])
            if kind == "object":
                radii.append(thing.radius)
                heights.append(max(thing.height / 2, 0.005))
                off = cast(tuple[float, float, float], tuple(float(v) for v in thing.com_to_centre))
                bases.append((row, thing.uid, off))
            else:
                r = thing.cfg.hand_size / 2 if kind == "hand" else thing.cfg.head_radius
                radii.append(r)
                heights.append(r)
                links.setdefault(thing.uid, []).append((row, link))
            targets.append((thing.uid, link))
        return perception.StimulusSet(
            ids=tuple(ids),
            kinds=np.array(kinds, dtype=np.int8),
            colours=np.array([world.colour(i) for i in ids]),
            sizes=np.array([world.size(i) for i in ids]),
            radii=np.array(radii),
            half_heights=np.array(heights),
            targets=np.array(targets),
            bases=tuple(bases),
            links=tuple((u, tuple(r for r, _ in rl), tuple(k for _, k in rl)) for u, rl in links.items()),
        )

    def _context_memory(self, agent_name: str, own_hands: bool, n: int) -> perception.ContextMemory:
        key = (agent_name, own_hands)
        if key not in self._contexts:
            self._contexts[key] = perception.ContextMemory(n, perception.CONTEXT_EVERY, perception.CONTEXT_MOVE)
        return self._contexts[key]

    @cached_property
    def analytic(self) -> AnalyticSight:
        """The analytic sight of this world (``sight: analytic``), built on first use."""
        return AnalyticSight(self.world, self._sets, self.colours, self._background)

    def perceive_many(self, requests: list[tuple[str, bool]], method: str | None = None) -> list[dict[str, Any]]:
        """:meth:`perceive` for several (agent name, own hands) at one instant, in order, with
        every body's pose read once for all of them and, with analytic sight, every agent's
        rays cast in one pass. ``method`` (``analytic`` or ``rays``; default: the world's
        ``sight``) picks the sight; each keeps its own context memory, so both can watch
        one episode side by side."""
        sets = [self.stimulus_set(name, own) for name, own in requests]
        method = self.world.config.sight if method is None else method
        if method not in ("analytic", "rays"):
            raise ValueError(f"sight method {method!r}: expected 'analytic' or 'rays'")
        if method == "analytic":
            return self.analytic.perceive_many(requests)
        wanted: dict[int, set[int]] = {}
        for s in sets:
            for uid, _rows, links in s.links:
                wanted.setdefault(uid, set()).update(links)
        frame = perception.KinematicsFrame(self.world.client_id, {uid: tuple(sorted(ks)) for uid, ks in wanted.items()})
        return [self._perceive_rays(name, own, frame) for name, own in requests]

    def first_hit(self, looker: str, start: np.ndarray, end: np.ndarray) -> np.ndarray | None:
        """Where the ray from ``start`` to ``end`` first meets the scene (None: nothing), seen
        past ``looker``'s own torso, head and arms, through the world's ``sight``."""
        start, end = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
        if self.world.config.sight == "analytic":
            slot = self.world.humanoid(looker).body_filter.slot
            uid, _link, fraction = self.analytic.cast(start[None], end[None], looker=slot)
            return None if uid[0] < 0 else start + float(fraction[0]) * (end - start)
        mask = self._see_past_own_body(self.world.humanoid(looker))
        uids, _links, where = perception.cast(self.world.client_id, start, end[None], mask)
        return None if uids[0] < 0 or where is None else where[0].copy()

    def perceive(
        self, agent_name: str, own_hands: bool, frame: perception.KinematicsFrame | None = None
    ) -> dict[str, Any]:
        """See :meth:`gazesim.world.World.perceive`."""
        if frame is None or self.world.config.sight == "analytic":
            return self.perceive_many([(agent_name, own_hands)])[0]
        return self._perceive_rays(agent_name, own_hands, frame)

    @staticmethod
    def _percept(
        s: perception.StimulusSet,
        positions: np.ndarray,
        velocities: np.ndarray,
        context: np.ndarray,
        visible: np.ndarray,
    ) -> dict[str, Any]:
        return {
            "ids": s.ids,
            "kinds": s.kinds.copy(),
            "positions": positions,
            "velocities": velocities,
            "colours": s.colours.copy(),
            "context_colours": context,
            "sizes": s.sizes.copy(),
            "visible": visible,
        }

    def _perceive_rays(
        self, agent_name: str, own_hands: bool, frame: perception.KinematicsFrame | None = None
    ) -> dict[str, Any]:
        """One agent's percept through pybullet's ``rayTestBatch`` (``sight: rays``)."""
        world = self.world
        h = world.humanoid(agent_name)
        s = self.stimulus_set(agent_name, own_hands)
        memory = self._context_memory(agent_name, own_hands, len(s.ids))
        positions, velocities = perception.kinematics(world.client_id, s, frame)
        eye, forward = h.eye_pose()
        lines = perception.sight_lines(eye, positions)
        fov = perception.in_field_of_view(eye, forward, positions, h.cfg.fov_deg, lines)
        rows = memory.due(eye, positions)
        ends_occ, ends_ctx = perception.ray_plan(eye, positions, s, rows, lines)
        pedestal = world.config.pedestal is not None
        hits, seen, (uids, links, where) = perception.look(
            world.client_id,
            eye,
            ends_occ,
            ends_ctx,
            fov,
            s.targets,
            self._see_past_own_body(h),
            positions=pedestal,
        )
        self._see_nested_structures(s, hits, seen)
        context = self._hit_colours(uids, links, where)
        context = memory.store(rows, context.reshape(-1, perception.CONTEXT_POINTS, 3), eye, positions)
        return self._percept(s, positions, velocities, context, fov & seen.any(axis=1))

    def _see_nested_structures(self, s: perception.StimulusSet, hits: np.ndarray, seen: np.ndarray) -> None:
        """A cup with cups welded inside it is seen when a ray meets its contents: from above,
        the inner cups fill the view of the outer one's mouth (updates ``seen`` in place)."""
        welds = self.world.welds
        if welds.welds:
            for k, inside in welds.contents(s.ids):
                if not seen[k].any():
                    seen[k] |= (hits[k][:, None] == inside[None, :]).any(axis=1)

    @staticmethod
    def _see_past_own_body(h: Humanoid) -> int:
        """The collision filter mask of ``h``'s eye rays: they pass through its own torso,
        head and arms.

        The eye sits on a head above a deep torso; looking down at a near cup its rays graze
        the chest edge, which a person would see past by leaning. The body is transparent to
        its own eyes; its hands still occlude. Done with collision filter bits (the robot's
        body links have their own group, see ``gazesim.world.filters``) in the one ray
        batch, with no change to which bodies touch which.
        """
        return h.body_filter.ray_mask

    def _hit_colours(self, uids: np.ndarray, links: np.ndarray, where: np.ndarray | None) -> np.ndarray:
        out = perception.hit_colours(self._lut, uids, links)
        cfg = self.world.config
        if cfg.pedestal is not None and where is not None:
            ped = self.world.object_body(cfg.pedestal.id)
            top = self.world.table_top + cfg.pedestal.size[2] + cfg.pedestal.sheet_thickness
            side = (uids == ped.uid) & (where[..., 2] < top - 0.003)
            out[side] = cfg.pedestal.colour
        return out
