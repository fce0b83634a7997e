"""The World: the one owner of a pybullet client, answering named questions about the scene.

Physics runs in DIRECT mode at ``physics_hz``; the caller steps it (``step_physics``) once per
control tick by ``substeps``. Everything is addressed by stable ids (``cup3``,
``demonstrator.hand.right``, ``imitator``), never by pybullet indices. Nothing here draws
random numbers: the same config gives the same states, step for step (``reset`` rebuilds the
simulation from scratch, so a reset world equals a new one).
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from typing import Any, Literal

import numpy as np
import pybullet as p

from gazesim.world import bodies, camera
from gazesim.world.bodies import ObjectBody
from gazesim.world.config import WorldConfig
from gazesim.world.humanoid import Humanoid
from gazesim.world.kinematics import quat_to_matrix
from gazesim.world.nesting import WeldManager, contains, cup_poses, nested_chains, read_pose
from gazesim.world.sight import Sight
from gazesim.world.wheeled import WheeledRobot

log = logging.getLogger(__name__)

Kind = Literal["object", "hand", "agent"]

CONTACT_THRESHOLD = 0.01
"""Bullet's contact breaking threshold, metres (pybullet's default: 0.02).

Bodies closer than this get (speculative) contact points, and every body's broadphase box is
grown by it. With 2 cm the boxes of a robot's resting forearm and of the cups beside it
overlap, which puts the cups in the robot's simulation island, so they never sleep, and every
ray meets more boxes: 1 cm makes a physics step about 17% cheaper. It stays well above what
anything moves in a step (the hit's 0.7 m/s peak is 3 mm); at 5 mm one seed's hit sent the
ball 26 cm instead of 16. pybullet keeps it in one variable per process, so every World sets
the same value.
"""


class World:
    """A gazesim scene in its own pybullet client.

    Parameters
    ----------
    config
        The scene; ``WorldConfig()`` is the standard cup-seriation scene.

    Examples
    --------
    >>> with World(WorldConfig()) as world:  # doctest: +SKIP
    ...     world.step_physics(world.substeps)
    ...     world.position("cup3")
    """

    def __init__(self, config: WorldConfig | None = None) -> None:
        self.config = config if config is not None else WorldConfig()
        self._client = p.connect(p.DIRECT)
        self._humanoids: dict[str, Humanoid] = {}
        self.wheeled_robot: WheeledRobot | None = None
        self._build()

    # -- life cycle -----------------------------------------------------------------------
    def _build(self) -> None:
        c, cfg = self._client, self.config
        p.resetSimulation(physicsClientId=c)
        p.setGravity(0.0, 0.0, cfg.gravity, physicsClientId=c)
        p.setPhysicsEngineParameter(
            fixedTimeStep=1.0 / cfg.physics_hz,
            numSolverIterations=cfg.solver_iterations,
            deterministicOverlappingPairs=1,
            contactBreakingThreshold=CONTACT_THRESHOLD,
            physicsClientId=c,
        )
        self._steps = 0
        on_floor = cfg.wheeled_robot is not None or any(b.surface == "floor" for b in cfg.blocks)
        on_floor = on_floor or (cfg.ball is not None and cfg.ball.surface == "floor")
        self.floor_uid = bodies.build_floor(c, cfg.floor_colour, plane=on_floor)
        self.table_uid = bodies.build_table(c, cfg.table)
        top = cfg.table.height
        objs = [bodies.build_cup(c, cup, top) for cup in cfg.cups]
        objs += [bodies.build_block(c, b, cfg.support_top(b)) for b in cfg.blocks]
        if cfg.ball is not None:
            objs.append(bodies.build_ball(c, cfg.ball, top))
        if cfg.pedestal is not None:
            objs.append(bodies.build_pedestal(c, cfg.pedestal, top))
        objs += [bodies.build_toy(c, t, top) for t in cfg.toys]
        self._objects: dict[str, ObjectBody] = {o.id: o for o in objs}
        for o in objs:
            if cfg.sleeping and not o.fixed:
                p.changeDynamics(o.uid, -1, activationState=p.ACTIVATION_STATE_ENABLE_SLEEPING, physicsClientId=c)
        if self._humanoids:  # a reset: keep the robot objects callers hold, reload them
            for h in self._humanoids.values():
                h.setup()
        else:
            self._humanoids = {h.name: Humanoid(c, h, self, k) for k, h in enumerate(cfg.humanoids)}
        if cfg.wheeled_robot is not None:
            self.wheeled_robot = WheeledRobot(c, cfg.wheeled_robot)
        cups = [o for o in objs if o.shape == "cup"]
        self.welds = WeldManager(c, cups, enabled=cfg.weld_nested)
        self._sight = Sight(self)

    def reset(self) -> None:
        """Restore the initial layout and robot poses, drop grasps and welds, time back to 0."""
        self.welds.clear()
        self._build()

    def rebuild(self, config: WorldConfig) -> None:
        """Replace the scene by ``config`` and rebuild the simulation (a reset into another
        layout: a task whose episode visits several arrangements). Robots whose config is
        unchanged keep their objects, as in :meth:`reset`; others are made anew."""
        if [h.model_dump() for h in config.humanoids] != [h.model_dump() for h in self.config.humanoids]:
            self._humanoids = {}
        self.config = config
        self.reset()

    def close(self) -> None:
        """Disconnect the pybullet client (idempotent)."""
        if self._client >= 0:
            p.disconnect(physicsClientId=self._client)
            self._client = -1

    def __enter__(self) -> World:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- time -----------------------------------------------------------------------------
    @property
    def physics_hz(self) -> int:
        """Physics steps per simulated second."""
        return self.config.physics_hz

    @property
    def substeps(self) -> int:
        """Physics steps per control tick."""
        return self.config.substeps

    @property
    def time(self) -> float:
        """Simulated time, seconds."""
        return self._steps / self.config.physics_hz

    @property
    def client_id(self) -> int:
        """The pybullet client id (for read-only use, e.g. recording)."""
        return self._client

    def step_physics(self, n: int | None = None) -> None:
        """Advance the physics ``n`` steps (default: one control tick's worth).

        Before stepping, the robots' per-tick housekeeping runs (held objects kept level,
        collisions restored after a release); after it, settled nested cups are welded when
        ``weld_nested`` is on.
        """
        n = self.substeps if n is None else int(n)
        if n < 0:
            raise ValueError(f"n must be >= 0, got {n}")
        for h in self._humanoids.values():
            h.update(n / self.config.physics_hz)
        for _ in range(n):
            p.stepSimulation(physicsClientId=self._client)
        self._steps += n
        if self.welds.enabled and n:
            held = {h.holding(s) for h in self._humanoids.values() for s in ("left", "right")}
            self.welds.update(cup_poses(self._client, self.welds.cups), {x for x in held if x})

    # -- ids ------------------------------------------------------------------------------
    @property
    def object_ids(self) -> tuple[str, ...]:
        """Ids of the objects: cups, blocks, ball, pedestal, in config order."""
        return tuple(self._objects)

    @property
    def agent_names(self) -> tuple[str, ...]:
        """Names of the humanoids, in config order."""
        return tuple(self._humanoids)

    @property
    def humanoids(self) -> tuple[Humanoid, ...]:
        """The humanoid robots, in config order."""
        return tuple(self._humanoids.values())

    def humanoid(self, name: str) -> Humanoid:
        """The humanoid called ``name``."""
        try:
            return self._humanoids[name]
        except KeyError:
            raise KeyError(f"no humanoid {name!r}; agents are {self.agent_names}") from None

    def object_body(self, object_id: str) -> ObjectBody:
        """What the world knows of object ``object_id``."""
        try:
            return self._objects[object_id]
        except KeyError:
            raise KeyError(f"no object {object_id!r}; objects are {self.object_ids}") from None

    def resolve(self, stimulus_id: str) -> tuple[Kind, Any, int]:
        """(kind, the object body or robot, link index) behind a stimulus id."""
        if stimulus_id in self._objects:
            return "object", self._objects[stimulus_id], -1
        if stimulus_id in self._humanoids:
            h = self._humanoids[stimulus_id]
            return "agent", h, h.head_link
        name, _, hand = stimulus_id.rpartition(".hand.")
        if name in self._humanoids and hand in ("left", "right"):
            h = self._humanoids[name]
            return "hand", h, h.hand_link[hand]
        raise KeyError(f"unknown stimulus id {stimulus_id!r}")

    # -- named questions ------------------------------------------------------------------
    def kind(self, stimulus_id: str) -> Kind:
        """``"object"``, ``"hand"`` or ``"agent"``."""
        return self.resolve(stimulus_id)[0]

    def position(self, stimulus_id: str) -> np.ndarray:
        """Centre of a stimulus (an agent's is its head), world frame, metres."""
        kind, thing, link = self.resolve(stimulus_id)
        if kind == "object":
            return read_pose(self._client, thing).centre
        return thing.link_position(link)

    def velocity(self, stimulus_id: str) -> np.ndarray:
        """Linear velocity of a stimulus, m/s."""
        kind, thing, link = self.resolve(stimulus_id)
        if kind == "object":
            return np.array(p.getBaseVelocity(thing.uid, physicsClientId=self._client)[0])
        s = p.getLinkState(thing.uid, link, computeLinkVelocity=1, physicsClientId=self._client)
        return np.array(s[6])

    def orientation(self, object_id: str) -> np.ndarray:
        """Quaternion (x, y, z, w) of an object."""
        return np.array(read_pose(self._client, self.object_body(object_id)).quat)

    def colour(self, stimulus_id: str) -> np.ndarray:
        """RGB colour in [0, 1]."""
        kind, thing, link = self.resolve(stimulus_id)
        if kind == "object":
            return np.array(thing.colour, dtype=float)
        return self._sight.colours[(thing.uid, link)].copy()

    def size(self, stimulus_id: str) -> float:
        """Characteristic size (largest extent), metres."""
        kind, thing, _ = self.resolve(stimulus_id)
        if kind == "object":
            return thing.size
        return thing.cfg.hand_size if kind == "hand" else 2.0 * thing.cfg.head_radius

    @property
    def table_top(self) -> float:
        """Height of the table's top surface, metres."""
        return self.config.table.height

    def rest_position(self, object_id: str, xy: tuple[float, float]) -> np.ndarray:
        """Centre of an upright object standing on the table top at ``xy``."""
        o = self.object_body(object_id)
        return np.array([xy[0], xy[1], self.table_top + o.height / 2])

    def place(self, object_id: str, position: np.ndarray, orientation: np.ndarray | None = None) -> None:
        """Teleport an object so its centre is at ``position``, at rest; drops grasps and welds."""
        o = self.object_body(object_id)
        if o.fixed:
            raise ValueError(f"{object_id} is fixed and cannot be placed")
        for h in self._humanoids.values():
            for hand in ("left", "right"):
                if h.holding(hand) == object_id:
                    h.release(hand)
        self.welds.unweld_all_of(object_id)
        quat = [0.0, 0.0, 0.0, 1.0] if orientation is None else [float(v) for v in orientation]
        com = np.asarray(position, dtype=float) - quat_to_matrix(quat) @ np.array(o.com_to_centre)
        c = self._client
        p.resetBasePositionAndOrientation(o.uid, com.tolist(), quat, physicsClientId=c)
        p.resetBaseVelocity(o.uid, [0, 0, 0], [0, 0, 0], physicsClientId=c)
        p.changeDynamics(o.uid, -1, activationState=p.ACTIVATION_STATE_WAKE_UP, physicsClientId=c)

    def on_grasp(self, object_id: str) -> None:
        """Hook for the robots: the object is being grasped, so unweld it and wake its structure."""
        self.welds.unweld(object_id)
        for cup in self.welds.structure(object_id):
            uid = self._objects[cup].uid
            p.changeDynamics(uid, -1, activationState=p.ACTIVATION_STATE_WAKE_UP, physicsClientId=self._client)

    def hand_touches(self, agent_name: str, hand: str, object_id: str, distance: float = 0.002) -> bool:
        """True when the agent's hand is within ``distance`` of the object's surface."""
        h, o = self.humanoid(agent_name), self.object_body(object_id)
        return bool(p.getClosestPoints(h.uid, o.uid, distance, h.hand_link[hand], -1, physicsClientId=self._client))

    def object_axes(self, object_id: str) -> np.ndarray:
        """Rotation matrix of an object (columns: its x, y, z axes in the world frame)."""
        return read_pose(self._client, self.object_body(object_id)).rot

    # -- nesting --------------------------------------------------------------------------
    def contains(self, outer_id: str, inner_id: str) -> bool:
        """True when ``inner``'s centre is inside ``outer``'s rim radius and its bottom below
        ``outer``'s rim (and above its base)."""
        outer, inner = self.object_body(outer_id), self.object_body(inner_id)
        return contains(outer, read_pose(self._client, outer), inner, read_pose(self._client, inner))

    def nested_order(self) -> list[list[str]]:
        """The cups grouped into nested structures, each listed innermost first (lone cups are
        structures of one; see :func:`gazesim.world.nesting.nested_chains`)."""
        return nested_chains(self._client, self.welds)

    def nested_in_size_order(self) -> bool:
        """True when all cups form one structure, each inside the next larger one."""
        chains = self.nested_order()
        by_size = sorted(self.welds.cups, key=lambda c: c.radius)
        return len(chains) == 1 and chains[0] == [c.id for c in by_size]

    # -- perception and images ------------------------------------------------------------
    def stimulus_ids(self, agent_name: str, *, include_own_hands: bool = False) -> tuple[str, ...]:
        """The fixed list of stimuli ``agent_name`` perceives (objects, other agents' hands,
        other agents)."""
        return self._sight.stimulus_set(agent_name, include_own_hands).ids

    def perceive(self, agent_name: str, *, include_own_hands: bool = False) -> dict[str, Any]:
        """The Stimuli fields (docs/architecture.md) for what ``agent_name`` sees now.

        Returns a dict with ``ids``, ``kinds`` (int8), ``positions``, ``velocities``,
        ``colours``, ``context_colours`` (n, 6, 3), ``sizes`` and ``visible``; n is constant
        for an agent. Invisible stimuli keep their true features; ``visible`` says which are
        seen (field of view and occlusion, the attention-framework paper (n.d.), eq. 1). The context colours are reread
        as :data:`perception.CONTEXT_EVERY` says (see :class:`perception.ContextMemory`).
        """
        return self._sight.perceive(agent_name, include_own_hands)

    def perceive_many(self, requests: Sequence[tuple[str, bool]], sight: str | None = None) -> list[dict[str, Any]]:
        """:meth:`perceive` for several ``(agent_name, include_own_hands)`` at this instant, in
        order: the same results as one call each, with every body's pose read once for all
        of them (what a task whose agents all look at every tick uses). ``sight``
        (``analytic`` or ``rays``) overrides the scene's ``sight`` for this call; each keeps
        its own context memory."""
        return self._sight.perceive_many(list(requests), sight)

    def first_hit(self, looker: str, start: np.ndarray, end: np.ndarray) -> np.ndarray | None:
        """Where the ray from ``start`` to ``end`` first meets the scene (None: nothing),
        passing through ``looker``'s own torso, head and arms as its eye rays do; through the
        world's ``sight`` (analytic geometry or pybullet's rays)."""
        return self._sight.first_hit(looker, start, end)

    def camera_image(self, agent_name: str, width: int = 64, height: int = 64) -> tuple[np.ndarray, np.ndarray]:
        """RGB (H, W, 3) uint8 and segmentation (H, W) int32 (body uids) from an agent's eye."""
        if self.wheeled_robot is not None and agent_name == self.wheeled_robot.name:
            return self.wheeled_robot.camera_image(width, height)
        h = self.humanoid(agent_name)
        eye, rot = h.link_pose(h.eye_link)
        return camera.render(
            self._client,
            eye + 0.01 * rot[:, 0],
            eye + rot[:, 0],
            rot[:, 2],
            fov_deg=h.cfg.camera_fov_deg,
            width=width,
            height=height,
        )

    def camera_rgbd(
        self, agent_name: str, width: int = 64, height: int = 64
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """As :meth:`camera_image` for a humanoid, plus each pixel's depth along the eye's
        optical axis, metres."""
        h = self.humanoid(agent_name)
        eye, rot = h.link_pose(h.eye_link)
        return camera.render_rgbd(
            self._client,
            eye + 0.01 * rot[:, 0],
            eye + rot[:, 0],
            rot[:, 2],
            fov_deg=h.cfg.camera_fov_deg,
            width=width,
            height=height,
        )

    def camera_pose(self, agent_name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, forward and up unit vectors of the camera behind a humanoid's
        :meth:`camera_image` (the eye's frame), world frame."""
        h = self.humanoid(agent_name)
        eye, rot = h.link_pose(h.eye_link)
        return eye + 0.01 * rot[:, 0], rot[:, 0].copy(), rot[:, 2].copy()

    def mass(self, object_id: str) -> float:
        """Mass of an object, kg."""
        return float(p.getDynamicsInfo(self.object_body(object_id).uid, -1, physicsClientId=self._client)[0])

    def touching(self, agent_name: str, hand: str, distance: float = 0.01) -> tuple[str, ...]:
        """The objects within ``distance`` of an agent's hand (its sense of touch), config order."""
        h = self.humanoid(agent_name)
        link = h.hand_link[hand]
        return tuple(
            o.id
            for o in self._objects.values()
            if p.getClosestPoints(h.uid, o.uid, distance, link, -1, physicsClientId=self._client)
        )

    def scene_image(self, width: int = 320, height: int = 240) -> np.ndarray:
        """RGB (H, W, 3) uint8 from the fixed scene camera."""
        return camera.scene_view(self._client, width, height)

    def segmentation_labels(self) -> dict[int, str]:
        """Body uid -> stimulus id (objects and agents) for reading segmentation masks."""
        labels = {o.uid: o.id for o in self._objects.values()}
        labels.update({h.uid: h.name for h in self._humanoids.values()})
        if self.wheeled_robot is not None:
            labels[self.wheeled_robot.uid] = self.wheeled_robot.name
        labels[self.table_uid] = "table"
        labels[self.floor_uid] = "floor"
        return labels

    # -- state ----------------------------------------------------------------------------
    def state_vector(self) -> np.ndarray:
        """Every body's base pose and velocity and every robot joint state, concatenated."""
        c = self._client
        parts = []
        for o in self._objects.values():
            pos, orn = p.getBasePositionAndOrientation(o.uid, physicsClientId=c)
            lin, ang = p.getBaseVelocity(o.uid, physicsClientId=c)
            parts.append(np.concatenate([pos, orn, lin, ang]))
        parts += [h.joint_state() for h in self._humanoids.values()]
        if self.wheeled_robot is not None:
            pos, yaw = self.wheeled_robot.pose()
            parts.append(np.concatenate([pos, [yaw], self.wheeled_robot.velocity()]))
        return np.concatenate(parts)
