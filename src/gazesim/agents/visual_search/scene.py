"""The visual-search table of Natale et al. (2007), fig. 14: one humanoid, two toys of different visibility,
distractors, and the per-session layouts.

The toy car stands out from the table (saturated red body, blue cabin, dark wheels: many
blobs, none of the table's colour); the toy airplane blends in (a blue fuselage between wings
and a tail of nearly the table's colour: few blobs that say "airplane"), as Natale et al. (2007) explain its
lower recognition rate ("more similar, by virtue of its colour and number of blobs, to the
background"). The distractor blocks share the toys' central colours (a red and a blue block)
or not (green, yellow), so the top-down colour alone cannot tell the target.
"""

from __future__ import annotations

import numpy as np

from gazesim.world.config import (
    BlockConfig,
    HumanoidConfig,
    TableConfig,
    ToyConfig,
    ToyPartConfig,
    WorldConfig,
)

__all__ = [
    "AGENT",
    "DISTRACTORS",
    "TARGETS",
    "WORKSPACE",
    "distractors",
    "object_radii",
    "random_layout",
    "toy_airplane",
    "toy_car",
    "visual_search_scene",
]

AGENT = "babybot"
TARGETS = ("toy-car", "toy-airplane")
DISTRACTORS = ("block-red", "block-blue", "block-green", "block-yellow")
WORKSPACE = ((-0.1, 0.22), (-0.12, 0.44))
"""x and y ranges on the table where the layouts put objects: within the right arm's reach."""

TABLE_COLOUR = (0.62, 0.48, 0.33)
RED, BLUE = (0.85, 0.1, 0.1), (0.15, 0.3, 0.85)


def toy_car() -> ToyConfig:
    """The high-visibility toy: red body with a blue cabin over its rear, four dark wheels."""
    wheel = (0.026, 0.012, 0.022)
    parts = [
        ToyPartConfig(size=(0.12, 0.07, 0.035), offset=(0.0, 0.0, 0.0325), colour=RED),
        ToyPartConfig(size=(0.05, 0.058, 0.03), offset=(-0.03, 0.0, 0.065), colour=(0.2, 0.75, 0.95)),
    ]
    for x in (-0.04, 0.04):
        for y in (-0.041, 0.041):
            parts.append(ToyPartConfig(size=wheel, offset=(x, y, 0.011), colour=(0.08, 0.08, 0.1)))
    return ToyConfig(id="toy-car", parts=parts, mass=0.15)


def toy_airplane() -> ToyConfig:
    """The low-visibility toy: a blue fuselage, wings and tail of a pale olive close to the table.

    The wings' colour is unsaturated and dark, like the table's, but not the robot's skin
    colour: a part of the hand's colour is not learnable by a robot that leaves its own hand out
    of what it learns about the object it holds."""
    tan = (0.62, 0.62, 0.45)
    parts = [
        ToyPartConfig(size=(0.13, 0.045, 0.04), offset=(0.0, 0.0, 0.03), colour=BLUE),
        ToyPartConfig(size=(0.05, 0.2, 0.008), offset=(0.01, 0.0, 0.014), colour=tan),
        ToyPartConfig(size=(0.025, 0.008, 0.035), offset=(-0.055, 0.0, 0.0675), colour=tan),
    ]
    return ToyConfig(id="toy-airplane", parts=parts, mass=0.08)


def distractors() -> list[BlockConfig]:
    """Blocks of the toys' central colours and of others, each of its own weight."""
    return [
        BlockConfig(id="block-red", size=(0.06, 0.06, 0.05), colour=RED, mass=0.25),
        BlockConfig(id="block-blue", size=(0.05, 0.05, 0.06), colour=BLUE, mass=0.2),
        BlockConfig(id="block-green", size=(0.06, 0.05, 0.045), colour=(0.15, 0.7, 0.2), mass=0.12),
        BlockConfig(id="block-yellow", size=(0.05, 0.07, 0.04), colour=(0.95, 0.85, 0.1), mass=0.3),
    ]


def visual_search_scene(*, seed: int = 0) -> WorldConfig:
    """The scene: the robot at the table's +x end facing -x, the toys and blocks laid out by
    :func:`random_layout` for ``seed`` (each session lays them out anew)."""
    robot = HumanoidConfig(
        name=AGENT,
        role="robot",
        position=(0.47, 0.0),
        yaw_deg=180.0,
        fingers=True,
        torso_depth=0.1,
    )
    toys, blocks = [toy_car(), toy_airplane()], distractors()
    layout = random_layout(object_radii(toys, blocks), np.random.default_rng(seed))

    def placed(cfg):
        x, y, yaw = layout[cfg.id]
        return cfg.model_copy(update={"position": (x, y), "yaw_deg": yaw})

    return WorldConfig(
        table=TableConfig(colour=TABLE_COLOUR),
        cups=[],
        ball=None,
        humanoids=[robot],
        blocks=[placed(b) for b in blocks],
        toys=[placed(t) for t in toys],
    )


def object_radii(toys: list[ToyConfig], blocks: list[BlockConfig]) -> dict[str, float]:
    """The radius of each object's footprint's bounding circle, metres."""
    out = {t.id: float(np.hypot(*t.half_extents())) for t in toys}
    out.update({b.id: float(np.hypot(b.size[0], b.size[1]) / 2) for b in blocks})
    return out


def random_layout(
    radii: dict[str, float],
    rng: np.random.Generator,
    *,
    gap: float = 0.01,
    table_half: tuple[float, float] = (0.35, 0.5),
) -> dict[str, tuple[float, float, float]]:
    """Random places (x, y, yaw degrees) in :data:`WORKSPACE` for objects of the given
    footprint radii, the squares around their bounding circles ``gap`` apart (so no yaw makes
    them touch, nor their footprints' bounding boxes overlap) and on the table (of half extents
    ``table_half``); placed in the given order, the whole layout drawn again when one does not fit."""
    (wx0, wx1), (wy0, wy1) = WORKSPACE
    for _ in range(200):
        placed: dict[str, tuple[float, float, float]] = {}
        for object_id, r in radii.items():
            x0, x1 = max(wx0, -table_half[0] + r), min(wx1, table_half[0] - r)
            y0, y1 = max(wy0, -table_half[1] + r), min(wy1, table_half[1] - r)
            for _ in range(300):
                x, y = rng.uniform(x0, x1), rng.uniform(y0, y1)
                if all(max(abs(x - px), abs(y - py)) > r + radii[q] + gap for q, (px, py, _) in placed.items()):
                    placed[object_id] = (float(x), float(y), float(rng.uniform(-180.0, 180.0)))
                    break
            else:
                break
        if len(placed) == len(radii):
            return placed
    raise ValueError("no room for the objects in the workspace")
