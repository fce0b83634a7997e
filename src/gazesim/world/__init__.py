"""gazesim.world: the pybullet scene (bodies, robots, control, perception).

The :class:`World` owns one pybullet client in DIRECT mode and answers named questions about
the scene; :mod:`gazesim.world.config` holds the validated scene description.
"""

from gazesim.world._quiet import import_pybullet

import_pybullet()  # before any module below imports it: no banner on stdout

from gazesim.world.config import (  # noqa: E402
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
from gazesim.world.humanoid import GRASP_TOLERANCE, Humanoid  # noqa: E402
from gazesim.world.wheeled import WheeledRobot  # noqa: E402
from gazesim.world.world import World  # noqa: E402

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
