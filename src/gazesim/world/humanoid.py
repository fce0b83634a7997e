"""The upper-body humanoid: gaze (neck pan/tilt and an eye), two 4-joint arms, ball hands.

Control is by joint position targets (pybullet's position motors): :meth:`Humanoid.look_at`
points the eye, :meth:`Humanoid.reach` solves inverse kinematics for a hand and sets the arm's
targets. Grasping is simplified: :meth:`Humanoid.grasp` makes a fixed constraint between the
hand and an object only when the closed hand touches the object (within ``GRASP_TOLERANCE``);
while held, the object keeps the orientation it had when grasped (a compliant wrist) and does
not collide with the holding arm.
"""

from __future__ import annotations

import logging
import math
import os
import tempfile
from typing import Literal, Protocol, cast

import numpy as np
import pybullet as p

from gazesim.world.arm_ik import ArmKinematics
from gazesim.world.bodies import ObjectBody
from gazesim.world.config import HumanoidConfig
from gazesim.world.filters import BodyFilter
from gazesim.world.humanoid_urdf import (
    ARM_JOINTS,
    SIDES,
    WRIST_LIMIT,
    humanoid_urdf,
    rest_angles,
    yaw_quaternion,
)
from gazesim.world.kinematics import quat_conjugate, quat_multiply, quat_to_matrix

log = logging.getLogger(__name__)

Hand = Literal["left", "right"]
GRASP_TOLERANCE = 0.01
"""A closed hand grasps an object whose surface is within this distance, metres."""

_SEED_POSES = (
    (-0.1, 0.2, 0.0, -2.2),
    (-0.9, 0.3, 0.5, -1.0),
    (-0.6, 0.1, -0.5, -0.5),
    (-1.3, 0.5, 0.0, -0.3),
)


def _clip(x: float, lo: float, hi: float) -> float:
    """``np.clip`` of one float, exactly (NaN stays NaN; a tie, such as -0.0 against 0.0, keeps ``x``)."""
    if x != x:
        return x
    x = x if x >= lo else lo
    return x if x <= hi else hi


class Scene(Protocol):
    """What a robot asks of the world it lives in."""

    def object_body(self, object_id: str) -> ObjectBody: ...

    def on_grasp(self, object_id: str) -> None: ...


class Humanoid:
    """One humanoid robot in a world; built by :class:`gazesim.world.World`.

    Parameters
    ----------
    client
        The pybullet client id of the world.
    cfg
        Its sizes and placement.
    scene
        The world, to resolve object ids when grasping.
    slot
        Its index among the world's humanoids: picks its collision filter bits
        (:class:`~gazesim.world.filters.BodyFilter`).
    """

    def __init__(self, client: int, cfg: HumanoidConfig, scene: Scene, slot: int = 0) -> None:
        self.cfg = cfg
        self.name = cfg.name
        self._client = client
        self._scene = scene
        self.body_filter = BodyFilter(slot)
        self.setup()

    def setup(self) -> None:
        """Load the robot into the (freshly reset) simulation and clear grasps and gaze."""
        self.uid = self._load()
        self._index_links()
        self.arm_model = self._arm_models()
        self._held: dict[str, str | None] = {"left": None, "right": None}
        self._constraints: dict[str, int] = {}
        self._held_orientation: dict[str, tuple[float, ...]] = {}
        self._pending_collision: list[tuple[int, int]] = []
        self._partner: dict[str, str] = {}
        self._grip_offset: dict[str, np.ndarray] = {}
        self._ik_solution = {side: self._rest[side].copy() for side in SIDES}
        self.gaze_point: np.ndarray | None = None
        self.reset_pose()

    # -- construction ---------------------------------------------------------------------
    def _load(self) -> int:
        fd, path = tempfile.mkstemp(suffix=".urdf", prefix=f"gazesim-{self.name}-")
        try:
            with os.fdopen(fd, "w") as fh:
                fh.write(humanoid_urdf(self.cfg, self.body_filter))
            base = (self.cfg.position[0], self.cfg.position[1], self.cfg.shoulder_height)
            return p.loadURDF(
                path,
                base,
                yaw_quaternion(self.cfg.yaw_deg),
                useFixedBase=True,
                flags=p.URDF_USE_INERTIA_FROM_FILE,
                physicsClientId=self._client,
            )
        finally:
            os.unlink(path)

    def _index_links(self) -> None:
        c = self._client
        joints, links = {}, {}
        for j in range(p.getNumJoints(self.uid, physicsClientId=c)):
            info = p.getJointInfo(self.uid, j, physicsClientId=c)
            joints[info[1].decode()] = j
            links[info[12].decode()] = j
        self.joint_index, self.link_index = joints, links
        rest = rest_angles()
        self.revolute = [joints[n] for n in rest]
        self._rest_by_joint = {joints[n]: a for n, a in rest.items()}
        self.arm_joints = {s: [joints[f"{n}_{s}"] for n in ARM_JOINTS] for s in SIDES}
        self._rest = {s: np.array([rest[f"{n}_{s}"] for n in ARM_JOINTS]) for s in SIDES}
        self.neck_joints = [joints["neck_pan"], joints["neck_tilt"]]
        a = math.radians(self.cfg.yaw_deg)
        self._torso_frame = (  # base position and world-to-torso rotation, for look_at
            (float(self.cfg.position[0]), float(self.cfg.position[1]), float(self.cfg.shoulder_height)),
            ((math.cos(a), math.sin(a), 0.0), (-math.sin(a), math.cos(a), 0.0), (0.0, 0.0, 1.0)),
        )
        self.hand_link = {s: links[f"hand_{s}"] for s in SIDES}
        self.wrist_joint = {s: joints.get(f"wrist_pitch_{s}") for s in SIDES}  # None without fingers
        self.fingers_link = {s: links.get(f"fingers_{s}") for s in SIDES}
        self.head_link, self.eye_link = links["head"], links["eye"]
        self._dof_order = sorted(self.revolute)
        lims = [p.getJointInfo(self.uid, j, physicsClientId=c)[8:10] for j in self._dof_order]
        self._lower = np.array([lo for lo, _ in lims])
        self._upper = np.array([hi for _, hi in lims])
        self._neck_limits = self._limits(self.neck_joints)
        self._neck_bounds = (tuple(self._neck_limits[0].tolist()), tuple(self._neck_limits[1].tolist()))
        self.arm_links = {
            s: [j for j in range(p.getNumJoints(self.uid, physicsClientId=c)) if j in self._arm_chain(s)] for s in SIDES
        }

    def _arm_chain(self, side: str) -> set[int]:
        names = ("shoulder", "shoulder_roll_link", "upper_arm", "forearm", "hand")
        return {self.link_index[f"{n}_{side}"] for n in names}

    def reset_pose(self) -> None:
        """Put every joint at its rest angle with zero velocity and hold it there."""
        c = self._client
        for j, angle in self._rest_by_joint.items():
            p.resetJointState(self.uid, j, angle, 0.0, physicsClientId=c)
        self._set_targets(list(self._rest_by_joint), list(self._rest_by_joint.values()))
        self._ik_solution = {side: self._rest[side].copy() for side in SIDES}
        for side in SIDES:
            if self.wrist_joint[side] is not None:
                p.resetJointState(self.uid, self.wrist_joint[side], 0.0, 0.0, physicsClientId=c)
                self.set_wrist(side, 0.0)  # type: ignore[arg-type]

    def _set_targets(self, joints: list[int], angles: list[float], gain: float = 0.2) -> None:
        n = len(joints)
        p.setJointMotorControlArray(
            self.uid,
            joints,
            p.POSITION_CONTROL,
            targetPositions=angles,
            forces=[self.cfg.joint_force] * n,
            positionGains=[gain] * n,
            velocityGains=[1.0] * n,
            physicsClientId=self._client,
        )

    # -- ids and state --------------------------------------------------------------------
    @property
    def hand_ids(self) -> tuple[str, str]:
        """Stimulus ids of the two hands, left first."""
        return (f"{self.name}.hand.left", f"{self.name}.hand.right")

    def link_pose(self, link: int) -> tuple[np.ndarray, np.ndarray]:
        """World position and rotation matrix of a link frame."""
        s = p.getLinkState(self.uid, link, computeForwardKinematics=True, physicsClientId=self._client)
        return np.array(s[4]), quat_to_matrix(s[5])

    def link_position(self, link: int) -> np.ndarray:
        """World position of a link frame (:meth:`link_pose` without the rotation)."""
        s = p.getLinkState(self.uid, link, computeForwardKinematics=True, physicsClientId=self._client)
        return np.array(s[4])

    def eye_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Eye position and forward unit vector (the gaze direction), world frame."""
        s = p.getLinkState(self.uid, self.eye_link, computeForwardKinematics=True, physicsClientId=self._client)
        x, y, z, w = s[5]  # the first column of quat_to_matrix, the same products
        return np.array(s[4]), np.array([1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w)])

    def head_position(self) -> np.ndarray:
        """Centre of the head, world frame: the agent's position as a stimulus."""
        return self.link_position(self.head_link)

    def hand_position(self, hand: Hand) -> np.ndarray:
        """Centre of a hand, world frame."""
        return self.link_position(self.hand_link[hand])

    def hand_positions(self, dtype: type[np.floating] = np.float64) -> np.ndarray:
        """Centres of the left and right hand, world frame, (2, 3): :meth:`hand_position` of
        both, read in one ``getLinkStates`` call, as ``dtype`` (a float32 array holds the
        float64 values rounded, as ``astype`` rounds them)."""
        states = p.getLinkStates(
            self.uid,
            (self.hand_link["left"], self.hand_link["right"]),
            computeForwardKinematics=True,
            physicsClientId=self._client,
        )
        return np.array([states[0][4], states[1][4]], dtype)

    def joint_state(self, dtype: type[np.floating] = np.float64) -> np.ndarray:
        """Angles then velocities of the 10 revolute joints (neck, left arm, right arm), as
        ``dtype`` (a float32 array holds the float64 values rounded, as ``astype`` rounds them)."""
        states = p.getJointStates(self.uid, self.revolute, physicsClientId=self._client)
        return np.array([s[0] for s in states] + [s[1] for s in states], dtype)

    def holding(self, hand: Hand) -> str | None:
        """Id of the object held in ``hand``, or None."""
        return self._held[hand]

    def nearest_hand(self, point: np.ndarray) -> Hand:
        """The hand whose shoulder is nearer ``point`` (ties go to the right hand)."""
        pt = np.asarray(point, dtype=float)
        d = {s: np.linalg.norm(self.shoulder_position(cast(Hand, s))[:2] - pt[:2]) for s in SIDES}
        return "left" if d["left"] < d["right"] else "right"

    def shoulder_position(self, hand: Hand) -> np.ndarray:
        """World position of a shoulder joint."""
        return self.link_position(self.link_index[f"shoulder_{hand}"])

    @property
    def forward(self) -> np.ndarray:
        """Unit vector the torso faces, world frame (horizontal)."""
        a = math.radians(self.cfg.yaw_deg)
        return np.array([math.cos(a), math.sin(a), 0.0])

    def rest_hand_position(self, hand: Hand) -> np.ndarray:
        """Where a hand rests: the hand's position at the arm's rest angles."""
        return self.forward_kinematics(hand, self._rest[hand])

    # -- gaze -----------------------------------------------------------------------------
    def look_at(self, point: np.ndarray, *, max_speed: float = 6.0) -> None:
        """Turn neck and eye so the eye's forward ray passes through ``point``.

        The tilt corrects for the eye sitting above the tilt axis, so the gaze ray, not the
        head's centre line, meets the point. ``max_speed`` (rad/s) bounds each neck joint.
        """
        pt = np.array(point, dtype=float)
        self.gaze_point = pt
        pan, tilt = self.neck_angles_for(pt)
        (pan_lo, tilt_lo), (pan_hi, tilt_hi) = self._neck_bounds
        self._neck_targets(_clip(pan, pan_lo, pan_hi), _clip(tilt, tilt_lo, tilt_hi), max_speed)

    def _neck_targets(self, pan: float, tilt: float, max_speed: float) -> None:
        """The neck motors' position targets (no clipping here)."""
        uid, force, client = self.uid, self.cfg.joint_force, self._client
        for j, q in zip(self.neck_joints, (pan, tilt), strict=True):
            # pybullet's parameters in its own order, positionally (parsed faster than keywords):
            # targetPosition, targetVelocity (0.0, its default), force, positionGain,
            # velocityGain, maxVelocity, physicsClientId
            p.setJointMotorControl2(uid, j, p.POSITION_CONTROL, q, 0.0, force, 0.4, 1.0, max_speed, client)

    def neck_angles_for(self, point: np.ndarray) -> tuple[float, float]:
        """(pan, tilt) that point the gaze ray at ``point`` (before the neck's limits)."""
        base, rot = self._torso_frame
        dx, dy, dz = (float(point[0]) - base[0], float(point[1]) - base[1], float(point[2]) - base[2])
        (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = rot
        # rot @ d in floats, summed in matmul's order
        x = r00 * dx + r01 * dy + r02 * dz
        y = r10 * dx + r11 * dy + r12 * dz
        z = r20 * dx + r21 * dy + r22 * dz
        z -= 0.05 + self.cfg.neck_length - 0.05
        pan = math.atan2(y, x)
        dist = max(math.hypot(math.hypot(x, y), z), 0.05)
        tilt = math.atan2(-z, math.hypot(x, y)) + math.asin(min(0.02 / dist, 1.0))
        return pan, tilt

    def _limits(self, joints: list[int]) -> tuple[np.ndarray, np.ndarray]:
        idx = [self._dof_order.index(j) for j in joints]
        return self._lower[idx], self._upper[idx]

    # -- arms -----------------------------------------------------------------------------
    def reach(
        self,
        hand: Hand,
        point: np.ndarray,
        *,
        orientation: np.ndarray | None = None,
        rng: np.random.Generator | None = None,
    ) -> float:
        """Solve IK for ``hand`` at ``point`` and set the arm's position targets.

        Warm-started from the previous solution (cheap when the target moves a little per
        tick); if that misses by more than 5 mm the solver is reseeded from a few fixed arm
        poses, and from random ones drawn from ``rng`` when given, keeping the best.
        ``orientation`` is accepted for interface symmetry and ignored: the 4-joint arm
        controls the hand's position only (held objects keep their own orientation).

        Returns
        -------
        float
            Distance, metres, between ``point`` and the hand at the chosen solution.
        """
        del orientation
        target = np.asarray(point, dtype=float)
        arm = self.arm_model[hand]
        best = arm.solve(target, self._ik_solution[hand])
        if best[1] > 0.005:
            flip = np.array([1.0, 1.0, 1.0, 1.0] if hand == "left" else [1.0, -1.0, -1.0, 1.0])
            seeds = [np.array(s) * flip for s in _SEED_POSES]
            if rng is not None:
                seeds += [rng.uniform(arm.lower, arm.upper) for _ in range(3)]
            for seed in seeds:
                cand = arm.solve(target, seed, iterations=80)
                if cand[1] < best[1] - 1e-4:
                    best = cand
        self._ik_solution[hand] = best[0]
        self._set_targets(self.arm_joints[hand], [float(q) for q in best[0]])
        return best[1]

    def forward_kinematics(self, hand: Hand, angles: np.ndarray) -> np.ndarray:
        """World position of a hand's centre for the arm angles (pitch, roll, yaw, elbow)."""
        return self.arm_model[hand].forward(np.asarray(angles, dtype=float))[0]

    def _arm_models(self) -> dict[str, ArmKinematics]:
        base_rot = quat_to_matrix(yaw_quaternion(self.cfg.yaw_deg))
        base = np.array([*self.cfg.position, self.cfg.shoulder_height])
        out = {}
        for side in SIDES:
            s = 1.0 if side == "left" else -1.0
            lo, hi = self._limits(self.arm_joints[side])
            out[side] = ArmKinematics(
                shoulder=base + base_rot @ np.array([0.0, s * self.cfg.shoulder_width / 2, 0.0]),
                base_rot=base_rot,
                upper_arm=self.cfg.upper_arm,
                reach=self.cfg.forearm + self.cfg.hand_size / 2,
                lower=lo,
                upper=hi,
                rest=self._rest[side],
            )
        return out

    # -- joint-space control (the single-robot tasks learn their own maps) ----------------
    def _states(self, joints: list[int]) -> tuple[np.ndarray, np.ndarray]:
        states = p.getJointStates(self.uid, joints, physicsClientId=self._client)
        return np.array([s[0] for s in states]), np.array([s[1] for s in states])

    def arm_speed(self, hand: Hand) -> float:
        """Largest joint speed of an arm, rad/s."""
        return float(np.abs(self._states(self.arm_joints[hand])[1]).max())

    def arm_limits(self, hand: Hand) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper joint limits of an arm, radians."""
        return self._limits(self.arm_joints[hand])

    def set_arm_angles(self, hand: Hand, angles: np.ndarray) -> None:
        """Set an arm's joint targets directly (clipped to the limits), without IK."""
        lo, hi = self.arm_limits(hand)
        q = np.clip(np.asarray(angles, dtype=float), lo, hi)
        self._ik_solution[hand] = q
        self._set_targets(self.arm_joints[hand], [float(v) for v in q])

    def neck_speed(self) -> float:
        """Largest neck joint speed, rad/s."""
        return float(np.abs(self._states(self.neck_joints)[1]).max())

    def set_neck_angles(self, pan: float, tilt: float, *, max_speed: float = 6.0) -> None:
        """Set the neck's targets directly (clipped to its limits); forgets the gaze point."""
        self.gaze_point = None
        angles = np.clip([pan, tilt], *self._neck_limits)
        self._neck_targets(float(angles[0]), float(angles[1]), max_speed)

    def _wrist(self, hand: Hand) -> int:
        j = self.wrist_joint[hand]
        if j is None:
            raise ValueError(f"{self.name} has no wrist joint (HumanoidConfig.fingers is off)")
        return j

    def set_wrist(self, hand: Hand, angle: float) -> None:
        """Set the wrist's target angle (with ``fingers``), clipped to +-WRIST_LIMIT radians."""
        q = float(np.clip(angle, -WRIST_LIMIT, WRIST_LIMIT))
        p.setJointMotorControl2(
            self.uid,
            self._wrist(hand),
            p.POSITION_CONTROL,
            targetPosition=q,
            force=5.0,
            positionGain=0.5,
            velocityGain=1.0,
            physicsClientId=self._client,
        )

    def wrist_state(self, hand: Hand) -> tuple[float, float]:
        """Measured wrist angle and speed (proprioception of the wrist encoder)."""
        angle, speed = self._states([self._wrist(hand)])
        return float(angle[0]), float(speed[0])

    def fingers_position(self, hand: Hand) -> np.ndarray:
        """World position of the centre of the fingers' paddle (with ``fingers``)."""
        link = self.fingers_link[hand]
        if link is None:
            raise ValueError(f"{self.name} has no fingers (HumanoidConfig.fingers is off)")
        pos, rot = self.link_pose(link)
        return pos + rot @ np.array([0.0, 0.0, -(self.cfg.hand_size / 4 + self.cfg.finger_length / 2)])

    def turn_held(self, hand: Hand, orientation: np.ndarray) -> None:
        """Turn the object held in ``hand`` to a world orientation (x, y, z, w).

        The 4-joint arm has no wrist roll; this stands for the wrist turning the grasped
        object (the constraint's frame is updated at the next control tick).
        """
        if self._held[hand] is None:
            raise ValueError(f"{self.name}'s {hand} hand holds nothing")
        self._held_orientation[hand] = tuple(float(v) for v in orientation)

    def hold_arm(self, hand: Hand) -> None:
        """Keep the arm's last targets (nothing to do with position motors; for symmetry)."""
        self._set_targets(self.arm_joints[hand], [float(q) for q in self._ik_solution[hand]])

    # -- grasping -------------------------------------------------------------------------
    def grasp(self, hand: Hand, object_id: str) -> bool:
        """Attach ``object_id`` to ``hand`` with a fixed constraint if the hand touches it.

        Simplification: no finger contact is simulated; a grasp succeeds when the hand's box
        is within ``GRASP_TOLERANCE`` of the object's surface. The object then keeps its
        orientation and stops colliding with this arm until released.
        """
        if self._held[hand] is not None:
            return False
        body = self._scene.object_body(object_id)
        if body.fixed or any(held == object_id for held in self._held.values()):
            return False
        c = self._client
        link = self.hand_link[hand]
        near = p.getClosestPoints(self.uid, body.uid, GRASP_TOLERANCE, link, -1, physicsClientId=c)
        if not near:
            log.debug("%s %s hand does not touch %s", self.name, hand, object_id)
            return False
        self._scene.on_grasp(object_id)
        # forward kinematics of the current state: a cached link pose depends on whether
        # anything read the links since the last step (perception does), physics must not
        hand_pos, hand_orn = p.getLinkState(self.uid, link, computeForwardKinematics=True, physicsClientId=c)[4:6]
        obj_pos, obj_orn = p.getBasePositionAndOrientation(body.uid, physicsClientId=c)
        pivot = quat_to_matrix(obj_orn).T @ (np.array(hand_pos) - np.array(obj_pos))
        cid = p.createConstraint(
            self.uid,
            link,
            body.uid,
            -1,
            p.JOINT_FIXED,
            [0, 0, 0],
            [0, 0, 0],
            pivot.tolist(),
            parentFrameOrientation=[0, 0, 0, 1],
            childFrameOrientation=quat_multiply(quat_conjugate(obj_orn), hand_orn),
            physicsClientId=c,
        )
        p.changeConstraint(cid, maxForce=60.0, physicsClientId=c)
        for arm_link in self.arm_links[hand]:
            p.setCollisionFilterPair(self.uid, body.uid, arm_link, -1, 0, physicsClientId=c)
        self._constraints[hand], self._held[hand] = cid, object_id
        self._held_orientation[hand] = tuple(obj_orn)
        return True

    def release(self, hand: Hand) -> str | None:
        """Remove the grasp constraint of ``hand``; returns the released object's id."""
        object_id = self._held[hand]
        if object_id is None:
            return None
        p.removeConstraint(self._constraints.pop(hand), physicsClientId=self._client)
        self._held[hand] = None
        uid = self._scene.object_body(object_id).uid
        self._pending_collision += [(uid, link) for link in self.arm_links[hand]]
        partner = self._partner.pop(hand, None)
        if partner is not None:
            self._pending_collision += [(uid, link) for link in self.arm_links[partner]]
        return object_id

    def grasp_both(self, object_id: str, *, carrier: Hand = "left") -> bool:
        """Hold ``object_id`` between both hands (Jeong et al.'s (2010) bimanual grasp).

        Simplification: the squeeze is not simulated by friction. The object is held by a
        fixed constraint to the world whose pivot :meth:`update` moves every tick to where
        the hands' midpoint will be at the end of the tick, plus the offset the object had
        from it when grasped (where a squeeze holds it); it stops colliding with both arms.
        The ``carrier`` hand must touch it (as in :meth:`grasp`) and is the hand the hold is
        filed under: :meth:`holding` names the object for it and its :meth:`release` lets go.
        Deciding when the hands squeeze it is the caller's.
        """
        if self._held[carrier] is not None:
            return False
        body = self._scene.object_body(object_id)
        if body.fixed or any(held == object_id for held in self._held.values()):
            return False
        c = self._client
        near = p.getClosestPoints(self.uid, body.uid, GRASP_TOLERANCE, self.hand_link[carrier], -1, physicsClientId=c)
        if not near:
            return False
        self._scene.on_grasp(object_id)
        partner = "right" if carrier == "left" else "left"
        com, orn = p.getBasePositionAndOrientation(body.uid, physicsClientId=c)
        cid = p.createConstraint(
            body.uid,
            -1,
            -1,
            -1,
            p.JOINT_FIXED,
            [0, 0, 0],
            [0, 0, 0],
            list(com),
            childFrameOrientation=list(orn),
            physicsClientId=c,
        )
        p.changeConstraint(cid, maxForce=60.0, physicsClientId=c)
        for arm_link in self.arm_links[carrier] + self.arm_links[partner]:
            p.setCollisionFilterPair(self.uid, body.uid, arm_link, -1, 0, physicsClientId=c)
        self._constraints[carrier], self._held[carrier] = cid, object_id
        self._held_orientation[carrier] = tuple(orn)
        self._partner[carrier] = partner
        self._grip_offset[carrier] = np.array(com) - self._hands_midpoint(carrier)
        return True

    def _hands_midpoint(self, carrier: str, dt: float = 0.0) -> np.ndarray:
        """Midpoint of the two hands, extrapolated ``dt`` seconds by their velocities."""
        out = np.zeros(3)
        for hand in (carrier, self._partner[carrier]):
            state = p.getLinkState(self.uid, self.hand_link[hand], computeLinkVelocity=1, physicsClientId=self._client)
            out += (np.array(state[4]) + dt * np.array(state[6])) / 2
        return out

    def drive_arm(self, hand: Hand, angles: np.ndarray) -> None:
        """Set the arm's position targets to ``angles`` (pitch, roll, yaw, elbow), clipped to
        the joint limits; the next :meth:`reach` warm-starts from them."""
        lo, hi = self.arm_model[hand].lower, self.arm_model[hand].upper
        q = np.clip(np.asarray(angles, dtype=float).reshape(4), lo, hi)
        self._ik_solution[hand] = q
        self._set_targets(self.arm_joints[hand], [float(v) for v in q])

    def arm_angles(self, hand: Hand) -> np.ndarray:
        """Sensed angles of an arm's four joints (pitch, roll, yaw, elbow), radians."""
        states = p.getJointStates(self.uid, self.arm_joints[hand], physicsClientId=self._client)
        return np.array([s[0] for s in states])

    def neck_angles(self) -> np.ndarray:
        """Sensed neck pan and tilt, radians."""
        states = p.getJointStates(self.uid, self.neck_joints, physicsClientId=self._client)
        return np.array([s[0] for s in states])

    def update(self, dt: float = 0.0) -> None:
        """Per control tick: keep held objects level; restore collisions once the hand is away.

        ``dt`` is the time the physics will now run (a bimanual hold aims its object at where
        the hands' midpoint will be then).
        """
        c = self._client
        for hand, cid in self._constraints.items():
            hand_orn = p.getLinkState(self.uid, self.hand_link[hand], computeForwardKinematics=True, physicsClientId=c)[
                5
            ]
            orn = quat_multiply(quat_conjugate(self._held_orientation[hand]), hand_orn)
            if hand in self._partner:  # a bimanual hold: the object stays between the hands
                target = self._hands_midpoint(hand, dt) + self._grip_offset[hand]
                p.changeConstraint(
                    cid,
                    jointChildPivot=target.tolist(),
                    jointChildFrameOrientation=list(self._held_orientation[hand]),
                    maxForce=60.0,
                    physicsClientId=c,
                )
            else:
                p.changeConstraint(cid, jointChildFrameOrientation=orn, maxForce=60.0, physicsClientId=c)
        still = []
        for uid, link in self._pending_collision:
            if p.getClosestPoints(self.uid, uid, 0.005, link, -1, physicsClientId=c):
                still.append((uid, link))
            else:
                p.setCollisionFilterPair(self.uid, uid, link, -1, 1, physicsClientId=c)
        self._pending_collision = still

    def drop_all(self) -> None:
        """Release both hands at once (used when the world is reset or an object teleported)."""
        for hand in SIDES:
            self.release(hand)  # type: ignore[arg-type]
