"""The humanoid's batched state readers agree with the one-link readers, bit for bit."""

import numpy as np

from gazesim.world import World


def test_hand_positions_are_both_hand_positions(world: World) -> None:
    robot = world.humanoids[0]
    robot.reach("left", np.array([0.1, 0.2, world.table_top + 0.1]))
    world.step_physics(12)
    both = robot.hand_positions()
    assert both.shape == (2, 3) and both.dtype == np.float64
    assert both.tobytes() == np.array([robot.hand_position("left"), robot.hand_position("right")]).tobytes()
