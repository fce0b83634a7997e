"""The Babybot's senses and motor commands on a gazesim humanoid: what its programs may use.

Senses: proprioception (joint angles and speeds), the eye's camera (RGB and, standing in for
vergence, the depth of what the eye fixates), touch (what the hand touches) and the weight of
what it holds (Natale et al.'s (2007) haptic check: "the weight of the object and its consistence in the
hand"). Motor: joint-space arm targets, the neck, the wrist, grasp and release. The
segmentation mask that pybullet renders with each image is *not* a sense: it only names what
the eye fixates for the gaze timeline and the scores (:meth:`Babybot.fixated`).

:class:`PostureSampler` is the experimenter's scaffolding for random exploration (Natale et al. 2007: "a
random uniform distribution within the part of the arm workspace in front of the robot"):
joint-space draws kept when the arm's forward kinematics puts the hand over the workspace and
above the table (a motor safety limit; the learned maps never see this kinematics).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from gazesim.agents.visual_search.eye import CameraPose, to_normalised
from gazesim.agents.visual_search.internal_models import arm_posture
from gazesim.agents.visual_search.scene import AGENT, WORKSPACE

__all__ = ["Babybot", "PostureSampler", "View", "PARKED", "solve_arm"]

PARKED = (np.array([-0.1, -0.2, -1.5, -2.2]), np.array([-0.1, -0.2, -1.5, -0.15]))
"""The right arm's way to its parking place beside the body, out of sight: turn the bent
forearm out to the side, then let it hang (the left arm mirrors it)."""


@dataclass(frozen=True, eq=False)
class View:
    """One look through the eye: RGB, pybullet's body mask, depth (m), the camera pose and the
    neck's posture when it was taken."""

    rgb: np.ndarray
    mask: np.ndarray
    depth: np.ndarray
    pose: CameraPose
    head: np.ndarray

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) in pixels."""
        return self.rgb.shape[1], self.rgb.shape[0]

    def fovea_distance(self, radius: float = 0.05) -> float:
        """Distance to the nearest surface within ``radius`` (normalised) of the image centre:
        what the eyes' vergence would settle on."""
        w, h = self.size
        near = _fovea_mask(w, h, float(radius))
        return float(self.depth[near].min())  # along the optical axis: near the centre, the distance

    def point_at(self, xy: np.ndarray) -> np.ndarray:
        """The world point seen at normalised image position ``xy`` (from the depth there)."""
        w, h = self.size
        u = int(np.clip(round((xy[0] + 1) * w / 2 - 0.5), 0, w - 1))
        v = int(np.clip(round((1 - xy[1]) * h / 2 - 0.5), 0, h - 1))
        ray = self.pose.ray(xy)
        return self.pose.position + ray * (self.depth[v, u] / float(ray @ self.pose.forward))


@lru_cache(maxsize=8)
def _fovea_mask(w: int, h: int, radius: float) -> np.ndarray:
    """(h, w) bool: the pixels within ``radius`` (normalised, at least 1.5 pixels) of the centre."""
    yy, xx = np.mgrid[0:h, 0:w]
    xy = to_normalised(np.stack([xx, yy], axis=-1), w, h)
    near = np.hypot(xy[..., 0], xy[..., 1]) <= max(radius, 1.5 / min(w, h))
    near.flags.writeable = False
    return near


class Babybot:
    """One humanoid of a world seen as the Babybot of Natale et al. (2007): right arm, eye, touch.

    Parameters
    ----------
    world : gazesim.world.World
    name : the humanoid's name
    hand : the arm it uses ("right")
    """

    def __init__(self, world, name: str = AGENT, hand: str = "right") -> None:
        self.world, self.name, self.hand = world, name, hand
        self.body = world.humanoid(name)
        self._labels = world.segmentation_labels()

    # -- proprioception -------------------------------------------------------------------------
    def q_arm(self) -> np.ndarray:
        return self.body.arm_angles(self.hand)

    def q_head(self) -> np.ndarray:
        return self.body.neck_angles()

    def still(self, *, arm: float = 0.05, head: float = 0.05) -> bool:
        """Arm and neck both slower than the given speeds (rad/s)."""
        return self.body.arm_speed(self.hand) < arm and self.body.neck_speed() < head

    # -- motor ----------------------------------------------------------------------------------
    def command_arm(self, q: np.ndarray) -> None:
        self.body.set_arm_angles(self.hand, q)

    def command_other_arm(self, q: np.ndarray) -> None:
        other = "left" if self.hand == "right" else "right"
        mirrored = np.asarray(q, dtype=float) * np.array([1.0, -1.0, -1.0, 1.0])
        self.body.set_arm_angles(other, mirrored)

    def look_at(self, point: np.ndarray) -> None:
        self.body.look_at(np.asarray(point, dtype=float))

    def look_towards(self, xy: np.ndarray, *, distance: float = 0.5) -> None:
        """Saccade so that what is now at normalised image position ``xy`` comes to the centre."""
        pose = CameraPose.of(self.world, self.name)
        self.body.look_at(pose.position + distance * pose.ray(xy))

    def wrist(self, angle: float) -> None:
        self.body.set_wrist(self.hand, angle)

    def wrist_angle(self) -> float:
        return self.body.wrist_state(self.hand)[0]

    # -- vision ---------------------------------------------------------------------------------
    def look(self, size: int) -> View:
        rgb, mask, depth = self.world.camera_rgbd(self.name, size, size)
        return View(rgb, mask, depth, CameraPose.of(self.world, self.name), self.q_head())

    def fixated(self, view: View, *, radius: int = 1) -> tuple[str, str]:
        """What the eye fixates, by pybullet's mask at the image centre: (stimulus id, kind).

        The table, the floor and the background are ``("none", "none")``; the robot's own
        body is its hand (the only part of it the eye is ever turned to).
        """
        h, w = view.mask.shape
        patch = view.mask[h // 2 - radius : h // 2 + radius + 1, w // 2 - radius : w // 2 + radius + 1].ravel()
        uid = int(np.bincount(patch[patch >= 0]).argmax()) if (patch >= 0).any() else -1
        label = self._labels.get(uid)
        if label is None or label in ("table", "floor"):
            return "none", "none"
        if label == self.name:
            return f"{self.name}.hand.{self.hand}", "hand"
        return label, "object"

    # -- touch and weight -----------------------------------------------------------------------
    def touching(self) -> tuple[str, ...]:
        return self.world.touching(self.name, self.hand)

    def grasp(self) -> bool:
        """Close the hand on what it touches (the first object touched); True if something is held."""
        for object_id in self.touching():
            if self.body.grasp(self.hand, object_id):
                return True
        return False

    def release(self) -> None:
        self.body.release(self.hand)

    def held_weight(self) -> float:
        """The weight in the hand, kg (0 when empty): the wrist's force sensor."""
        held = self.body.holding(self.hand)
        return 0.0 if held is None else self.world.mass(held)


class PostureSampler:
    """Random arm postures with the hand over the workspace (the exploration distribution).

    Parameters
    ----------
    world, name, hand : the robot
    rng : numpy.random.Generator
    heights : (low, high) of the hand above the table top, metres
    margin : how far beyond :data:`WORKSPACE` the hand may go, metres
    """

    LOW = np.array([-1.6, -0.7, -2.0])
    HIGH = np.array([0.2, 0.4, 0.0])

    def __init__(
        self,
        world,
        rng: np.random.Generator,
        *,
        name: str = AGENT,
        hand: str = "right",
        heights: tuple[float, float] = (0.05, 0.3),
        margin: float = 0.05,
    ) -> None:
        self._body, self._hand, self._rng = world.humanoid(name), hand, rng
        self._top = world.table_top
        self.heights, self.margin = heights, margin

    def safe(self, q: np.ndarray) -> bool:
        x, y, z = self._body.forward_kinematics(self._hand, q)
        (x0, x1), (y0, y1) = WORKSPACE
        m = self.margin
        return (
            x0 - m <= x <= x1 + m
            and y0 - m <= y <= y1 + m
            and self._top + self.heights[0] <= z <= self._top + self.heights[1]
        )

    def uniform(self) -> np.ndarray:
        """A uniform draw in the joint box, kept when safe."""
        for _ in range(10000):
            q = arm_posture(self._rng.uniform(self.LOW, self.HIGH))
            if self.safe(q):
                return q
        raise RuntimeError(
            f"no arm posture in 10,000 draws puts {self._body.name}'s {self._hand} hand {self.heights[0]:g}-"
            f"{self.heights[1]:g} m above the table top over the workspace {WORKSPACE}: "
            "is the table in front of it and within its reach?"
        )

    def near(self, q: np.ndarray, sigma_deg: float = 5.0) -> np.ndarray:
        """A Gaussian step from ``q`` (Natale et al. 2007: zero mean, 5 degrees), kept when safe; else uniform."""
        for _ in range(50):
            step = self._rng.normal(0.0, math.radians(sigma_deg), 3)
            cand = q + np.array([step[0], step[1], 0.0, step[2]])
            if self.safe(cand):
                return cand
        return self.uniform()


def solve_arm(
    body,
    hand: str,
    target: np.ndarray,
    seed: np.ndarray,
    *,
    iterations: int = 80,
) -> tuple[np.ndarray, float]:
    """Inverse kinematics with the arm's yaw held at 0 (the robot's preprogrammed moves).

    Damped least squares on the pitch, roll and elbow columns of the arm's Jacobian: the
    stereotyped motions of Natale et al. (2007) ("the robot moves the arm to bring the object close to the
    cameras"; putting it down), not the learned reaching. Returns the posture and the
    distance left, metres.
    """
    arm = body.arm_model[hand]
    q = np.asarray(seed, dtype=float).copy()
    q[2] = 0.0
    cols = [0, 1, 3]
    err = np.inf
    for _ in range(iterations):
        pos, rows = arm.forward(q)
        e = np.asarray(target, dtype=float) - pos
        err = float(np.linalg.norm(e))
        if err < 5e-4:
            break
        jac = rows[cols].T  # 3 x 3
        step = jac.T @ np.linalg.solve(jac @ jac.T + 4e-4 * np.eye(3), e)
        step *= min(1.0, 0.4 / max(float(np.abs(step).max()), 1e-9))
        q[cols] = np.clip(q[cols] + step, arm.lower[cols], arm.upper[cols])
    return q, err
