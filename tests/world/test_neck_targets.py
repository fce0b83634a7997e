"""The neck's motor targets: ``look_at`` and ``set_neck_angles`` pass pybullet's
``setJointMotorControl2`` its parameters positionally; the motion must be exactly that of
the keyword call with the same values (targetVelocity left at its default, 0)."""

from __future__ import annotations

import numpy as np
import pybullet as p

from gazesim.world import World
from gazesim.world.humanoid import Humanoid


def _keyword_targets(h: Humanoid, pan: float, tilt: float, max_speed: float) -> None:
    for j, q in zip(h.neck_joints, (pan, tilt), strict=True):
        p.setJointMotorControl2(
            h.uid,
            j,
            p.POSITION_CONTROL,
            targetPosition=q,
            force=h.cfg.joint_force,
            positionGain=0.4,
            velocityGain=1.0,
            maxVelocity=max_speed,
            physicsClientId=h._client,
        )


def _run(world: World, keyword: bool) -> np.ndarray:
    h = world.humanoid("demonstrator")
    targets = [(0.4, -0.3, 6.0), (-0.2, 0.1, 2.0), (0.0, 0.5, 6.0)]
    for pan, tilt, speed in targets:
        if keyword:
            _keyword_targets(h, pan, tilt, speed)
        else:
            h.set_neck_angles(pan, tilt, max_speed=speed)
        for _ in range(20):
            world.step_physics()
    for point in (world.position("cup1"), world.position("cup2")):
        if keyword:
            _keyword_targets(h, *(np.clip(h.neck_angles_for(point), *h._neck_limits).tolist()), 6.0)
        else:
            h.look_at(point)
        for _ in range(20):
            world.step_physics()
    return world.state_vector()


def test_positional_neck_targets_move_exactly_as_the_keyword_call() -> None:
    with World() as a, World() as b:
        assert np.array_equal(_run(a, keyword=False), _run(b, keyword=True))
