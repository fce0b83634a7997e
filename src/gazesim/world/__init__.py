"""gazesim.world: the pybullet scene (bodies, robots, control, perception).

The :class:`World` owns one pybullet client in DIRECT mode and answers named questions about
the scene; :mod:`gazesim.world.config` holds the validated scene description.
"""

from gazesim.world.config import (
    BallConfig,
    BlockConfig,
    CupConfig,
    HumanoidConfig,
    PedestalConfig,
    TableConfig,
    WheeledRobotConfig,
    WorldConfig,
    mirrored,
    standard_scene,
)
from gazesim.world.humanoid import GRASP_TOLERANCE, Humanoid
from gazesim.world.wheeled import WheeledRobot
from gazesim.world.world import World

__all__ = [
    "GRASP_TOLERANCE",
    "BallConfig",
    "BlockConfig",
    "CupConfig",
    "HumanoidConfig",
    "Humanoid",
    "PedestalConfig",
    "TableConfig",
    "WheeledRobot",
    "WheeledRobotConfig",
    "World",
    "WorldConfig",
    "mirrored",
    "standard_scene",
]
