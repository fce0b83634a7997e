"""Validated configuration of a gazesim world: table, objects, robots, physics.

Every model forbids unknown keys and bounds its sizes, so a scenario file with a typo or an
impossible size fails when it is loaded, not halfway through a run. ``WorldConfig()`` is the
standard cup-seriation scene (see :func:`standard_scene`).

Frames: z is up, the table top is centred on the origin, the demonstrator stands at -x facing
+x and the imitator at +x facing -x. Object positions are (x, y) on the table top.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from gazesim.world.footprint import Footprint, check_layout, rectangles_overlap

Unit = Annotated[float, Field(ge=0.0, le=1.0)]
Positive = Annotated[float, Field(gt=0.0)]
RGB = tuple[Unit, Unit, Unit]
XY = tuple[float, float]
Size3 = tuple[Positive, Positive, Positive]
ObjectId = Annotated[str, Field(min_length=1, max_length=40, pattern=r"^[A-Za-z0-9_\-]+$")]


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class TableConfig(_Model):
    """The table: a top of ``size`` (x between the robots, y, thickness) at ``height``."""

    size: Size3 = (0.7, 1.0, 0.04)
    height: Positive = 0.74
    colour: RGB = (0.62, 0.48, 0.33)
    friction: Positive = 0.6

    @property
    def half_extents(self) -> tuple[float, float]:
        """Half of the top's x and y size, metres."""
        return self.size[0] / 2.0, self.size[1] / 2.0


class CupConfig(_Model):
    """A hollow cup: a base disc and a wall of ``wall_pieces`` boxes (outer radius, metres)."""

    id: ObjectId
    radius: Positive
    height: Positive
    colour: RGB
    position: XY
    wall_thickness: Positive = 0.003
    base_thickness: Positive = 0.006
    # pybullet holds at most 16 shapes in one compound body (MAX_COMPOUND_COLLISION_SHAPES) and
    # crashes the process past it: the base and 15 wall pieces
    wall_pieces: int = Field(12, ge=6, le=15)
    mass: Positive = 0.05

    @model_validator(mode="after")
    def _walls_fit(self) -> CupConfig:
        if self.wall_thickness >= self.radius / 2:
            raise ValueError(f"{self.id}: wall_thickness must be below half the radius")
        if self.base_thickness >= self.height / 2:
            raise ValueError(f"{self.id}: base_thickness must be below half the height")
        return self


class BlockConfig(_Model):
    """A box-shaped block standing on the table (or the floor)."""

    id: ObjectId
    size: Size3 = (0.05, 0.05, 0.05)
    colour: RGB = (0.9, 0.1, 0.1)
    position: XY = (0.0, 0.0)
    yaw_deg: float = 0.0
    mass: Positive = 0.1
    surface: Literal["table", "floor"] = "table"
    rests_on: ObjectId | None = Field(
        None, description="id of the block or pedestal this block stands on (None: its surface)"
    )


class BallConfig(_Model):
    """A ball resting on the table (or the floor, for the wheeled robot)."""

    id: ObjectId = "ball"
    radius: Positive = 0.03
    colour: RGB = (1.0, 0.5, 0.0)
    position: XY = (-0.2, -0.42)
    mass: Positive = 0.05
    surface: Literal["table", "floor"] = "table"


class PedestalConfig(_Model):
    """Jeong et al.'s (2010) workbench: a fixed pedestal on the table with a green sheet on its top.

    By default the sheet covers the top (less a 1 cm margin) and is a solid layer. Jeong et al. (2010)
    moves the sheet over the pedestal between trials: ``sheet_size`` (x, y) and
    ``sheet_offset`` (from the pedestal's centre) set a smaller sheet, and
    ``sheet_collision=False`` makes it a printed mark that objects stand through on the
    pedestal's own top (so a block half on the sheet stands level).
    """

    id: ObjectId = "pedestal"
    size: Size3 = (0.14, 0.2, 0.06)
    position: XY = (-0.05, 0.3)
    colour: RGB = (0.75, 0.75, 0.72)
    sheet_colour: RGB = (0.1, 0.7, 0.2)
    sheet_thickness: Positive = 0.002
    sheet_size: tuple[Positive, Positive] | None = None
    sheet_offset: XY = (0.0, 0.0)
    sheet_collision: bool = True

    @model_validator(mode="after")
    def _sheet_on_top(self) -> PedestalConfig:
        sx, sy = self.sheet_extent
        ox, oy = self.sheet_offset
        if abs(ox) + sx / 2 > self.size[0] / 2 + 1e-9 or abs(oy) + sy / 2 > self.size[1] / 2 + 1e-9:
            raise ValueError(f"{self.id}: the sheet (size, offset) overhangs the pedestal top")
        return self

    @property
    def sheet_extent(self) -> tuple[float, float]:
        """The sheet's x and y size, metres."""
        if self.sheet_size is not None:
            return self.sheet_size
        return self.size[0] - 0.02, self.size[1] - 0.02

    @property
    def support_height(self) -> float:
        """Height of what stands on the pedestal above the table top: its top, plus the sheet
        when the sheet is solid."""
        return self.size[2] + (self.sheet_thickness if self.sheet_collision else 0.0)


class HumanoidConfig(_Model):
    """An upper-body humanoid on a fixed base: torso, neck pan/tilt, eye, two 4-joint arms.

    ``position`` is the torso centre on the floor plan and ``yaw_deg`` its facing (0 = +x).
    Lengths are metres; ``shoulder_height`` is above the floor. ``fingers`` adds to each hand
    a wrist joint (pitch) carrying a flat, skin-coloured paddle of fingers that the robot can
    wave (Natale et al.'s (2007) hand segmentation); they are seen, not felt (no collision shape), and the
    arm's reach and hand centre are unchanged.
    """

    name: ObjectId
    role: Literal["demonstrator", "imitator", "robot"] | None = Field(
        None, description="not read: an agent's role is agents.<name>.role (accepted so that older files load)"
    )
    position: XY
    yaw_deg: float
    shoulder_height: Positive = 1.08
    shoulder_width: Positive = 0.36
    torso_depth: Positive = 0.2
    torso_height: Positive = 0.5
    upper_arm: Positive = 0.34
    forearm: Positive = 0.32
    hand_size: Positive = 0.04
    neck_length: Positive = 0.14
    head_radius: Positive = 0.09
    fov_deg: float = Field(150.0, gt=0.0, lt=180.0, description="visual field incl. near periphery")
    camera_fov_deg: float = Field(60.0, gt=0.0, lt=180.0)
    body_colour: RGB = (0.35, 0.4, 0.5)
    head_colour: RGB = (0.8, 0.8, 0.82)
    hand_colour: RGB = (0.96, 0.76, 0.62)
    joint_force: Positive = 80.0
    fingers: bool = False
    finger_length: Positive = 0.045

    @property
    def reach(self) -> float:
        """Distance from the shoulder to the hand centre with the arm straight, metres."""
        return self.upper_arm + self.forearm + self.hand_size / 2

    @property
    def eye_height(self) -> float:
        """Height of the eye above the floor when the head is upright, metres."""
        return self.shoulder_height + self.neck_length + 0.02


class ToyPartConfig(_Model):
    """One box of a toy: its size, its centre relative to the toy's base point (the centre of
    its footprint on the support; z up from the support), and its colour."""

    size: Size3
    offset: tuple[float, float, float]
    colour: RGB

    @model_validator(mode="after")
    def _above_support(self) -> ToyPartConfig:
        if self.offset[2] - self.size[2] / 2 < -1e-9:
            raise ValueError("a toy part must not reach below the toy's support (offset z >= size z / 2)")
        return self


class ToyConfig(_Model):
    """A rigid toy made of coloured boxes (Natale et al.'s (2007) toy car and toy airplane): several
    proto-objects in one body. ``main`` is the part whose colour perception reports."""

    id: ObjectId
    parts: list[ToyPartConfig] = Field(min_length=1, max_length=16)  # pybullet's most shapes in one body
    position: XY = (0.0, 0.0)
    yaw_deg: float = 0.0
    mass: Positive = 0.1
    main: int = Field(0, ge=0)

    @model_validator(mode="after")
    def _main_part(self) -> ToyConfig:
        if self.main >= len(self.parts):
            raise ValueError(f"{self.id}: main={self.main} but the toy has {len(self.parts)} parts")
        return self

    def half_extents(self) -> tuple[float, float]:
        """Half sizes (x, y) of the rectangle around its parts, in the toy's own frame."""
        hx = max(abs(pt.offset[0]) + pt.size[0] / 2 for pt in self.parts)
        hy = max(abs(pt.offset[1]) + pt.size[1] / 2 for pt in self.parts)
        return hx, hy

    @property
    def height(self) -> float:
        """Top of its highest part above the support, metres."""
        return max(pt.offset[2] + pt.size[2] / 2 for pt in self.parts)


class WheeledRobotConfig(_Model):
    """Banjanovic-Mehmedovic et al.'s (2012) small differential-drive robot with a gripper and a forward colour
    camera."""

    name: ObjectId = "rover"
    position: XY = (0.0, -1.2)
    yaw_deg: float = 90.0
    chassis: Size3 = (0.16, 0.12, 0.05)
    wheel_radius: Positive = 0.033
    wheel_width: Positive = 0.02
    gripper_length: Positive = 0.12
    camera_fov_deg: float = Field(50.0, gt=0.0, lt=180.0)
    camera_pitch_deg: float = Field(0.0, ge=0.0, lt=90.0, description="downward tilt of the camera's optical axis")
    max_wheel_speed: Positive = 12.0
    colour: RGB = (0.2, 0.2, 0.25)


MAX_HUMANOIDS = 14
"""Humanoids one world can hold: each takes two collision filter bits of its own
(:mod:`gazesim.world.filters`)."""


class WorldConfig(_Model):
    """The whole scene, the physics rate and the simplifications in force.

    ``weld_nested`` seats a cup that has come to rest inside another with a fixed constraint
    (undone when the inner cup is grasped or placed): the placing and settling stay physical,
    only the resting contact is simplified (see ``docs/architecture.md``, World).

    ``sight`` is how a humanoid's eye rays meet the scene (:meth:`gazesim.world.World.perceive`):
    ``analytic`` casts every agent's rays of a tick in one compiled pass against the world's
    collision shapes (:mod:`gazesim.world.raycast`), ``rays`` through pybullet's
    ``rayTestBatch``, the reference the analytic sight is held to.
    """

    table: TableConfig = TableConfig()
    cups: list[CupConfig] = Field(default_factory=lambda: default_cups())
    blocks: list[BlockConfig] = Field(default_factory=lambda: [default_block()])
    ball: BallConfig | None = BallConfig()
    pedestal: PedestalConfig | None = None
    toys: list[ToyConfig] = Field(default_factory=list)
    humanoids: list[HumanoidConfig] = Field(default_factory=lambda: default_humanoids(), max_length=MAX_HUMANOIDS)
    wheeled_robot: WheeledRobotConfig | None = None
    physics_hz: int = Field(240, ge=60, le=2000)
    control_hz: int = Field(40, ge=1, le=1000)
    gravity: float = Field(-9.81, le=0.0)
    weld_nested: bool = True
    sleeping: bool = True
    solver_iterations: int = Field(30, ge=5, le=500)
    floor_colour: RGB = (0.45, 0.45, 0.45)
    background_colour: RGB = (0.85, 0.88, 0.92)
    sight: Literal["analytic", "rays"] = "analytic"

    @model_validator(mode="after")
    def _check(self) -> WorldConfig:
        if self.physics_hz % self.control_hz:
            raise ValueError(f"physics_hz {self.physics_hz} is not a multiple of control_hz {self.control_hz}")
        names = [h.name for h in self.humanoids]
        names += [self.wheeled_robot.name] if self.wheeled_robot else []
        ids = [f.id for f in self.footprints()] + names
        dupes = sorted({i for i in ids if ids.count(i) > 1})
        if dupes:
            raise ValueError(f"duplicate ids: {', '.join(dupes)}")
        check_layout(self.footprints(), self.table.half_extents)
        self._check_supports()
        self._check_seats()
        return self

    def _check_seats(self) -> None:
        """No two humanoids' torsos in one place, none inside the table, and the table top within
        each one's reach."""

        def torso(h: HumanoidConfig):
            return h.position, (h.torso_depth / 2, h.shoulder_width / 2), h.yaw_deg

        hx, hy = self.table.half_extents
        table = ((0.0, 0.0), (hx, hy), 0.0)
        for k, h in enumerate(self.humanoids):
            below_top = h.shoulder_height - h.torso_height < self.table.height  # not a torso above a low table
            if below_top and rectangles_overlap(torso(h), table):
                raise ValueError(f"humanoid {h.name} at {tuple(h.position)}: its torso is inside the table top")
            gap = math.hypot(max(abs(h.position[0]) - hx, 0.0), max(abs(h.position[1]) - hy, 0.0))
            reach = h.upper_arm + h.forearm + h.shoulder_width / 2
            if math.hypot(gap, h.shoulder_height - self.table.height) >= reach:
                raise ValueError(
                    f"humanoid {h.name} cannot reach the table top: it is {gap:.3g} m from its edge and its "
                    f"shoulders {h.shoulder_height - self.table.height:.3g} m above it, its arms "
                    f"{h.upper_arm + h.forearm:.3g} m long"
                )
            for other in self.humanoids[:k]:
                if rectangles_overlap(torso(h), torso(other)):
                    raise ValueError(
                        f"humanoids {other.name} and {h.name} overlap: their torsos ({h.shoulder_width:g} m wide, "
                        f"{h.torso_depth:g} m deep) share floor at {tuple(other.position)} and {tuple(h.position)}"
                    )

    def _check_supports(self) -> None:
        blocks = {b.id: b for b in self.blocks}
        for b in self.blocks:
            seen = {b.id}
            cur = b
            while cur.rests_on is not None:
                sup = cur.rests_on
                if sup in seen:
                    raise ValueError(f"{b.id}: blocks rest on each other in a cycle")
                if sup in blocks:
                    half = _rotated_half_extents(*blocks[sup].size[:2], blocks[sup].yaw_deg)
                    centre = blocks[sup].position
                elif self.pedestal is not None and sup == self.pedestal.id:
                    half, centre = (self.pedestal.size[0] / 2, self.pedestal.size[1] / 2), self.pedestal.position
                else:
                    raise ValueError(f"{cur.id}: rests_on {sup!r} is not a block or the pedestal")
                if cur is b and (abs(b.position[0] - centre[0]) > half[0] or abs(b.position[1] - centre[1]) > half[1]):
                    raise ValueError(f"{b.id}: its centre is not over {sup}")
                seen.add(sup)
                cur = blocks.get(sup, cur.model_copy(update={"rests_on": None}))

    def support_top(self, block: BlockConfig) -> float:
        """Height of the surface ``block`` stands on: the table top, the floor (0), or the top
        of the block or pedestal named by ``rests_on``, metres."""
        if block.rests_on is None:
            return self.table.height if block.surface == "table" else 0.0
        if self.pedestal is not None and block.rests_on == self.pedestal.id:
            return self.table.height + self.pedestal.support_height
        below = next(b for b in self.blocks if b.id == block.rests_on)
        return self.support_top(below) + below.size[2]

    def footprints(self) -> list[Footprint]:
        """The floor-plan footprint of every object, for the layout checks.

        A block standing on another object is on that object's surface (``on:<id>``), so it
        is only checked against what stands on the same support.
        """
        out = [Footprint(c.id, c.position, radius=c.radius) for c in self.cups]
        for b in self.blocks:
            half = _rotated_half_extents(b.size[0], b.size[1], b.yaw_deg)
            surface = b.surface if b.rests_on is None else f"on:{b.rests_on}"
            out.append(Footprint(b.id, b.position, half=half, surface=surface))
        if self.ball is not None:
            ball = self.ball
            out.append(Footprint(ball.id, ball.position, radius=ball.radius, surface=ball.surface))
        if self.pedestal is not None:
            ped = self.pedestal
            out.append(Footprint(ped.id, ped.position, half=(ped.size[0] / 2, ped.size[1] / 2)))
        for toy in self.toys:
            hx, hy = toy.half_extents()
            out.append(Footprint(toy.id, toy.position, half=_rotated_half_extents(2 * hx, 2 * hy, toy.yaw_deg)))
        return out

    @property
    def substeps(self) -> int:
        """Physics steps per control tick."""
        return self.physics_hz // self.control_hz


def _rotated_half_extents(sx: float, sy: float, yaw_deg: float) -> tuple[float, float]:
    c, s = abs(math.cos(math.radians(yaw_deg))), abs(math.sin(math.radians(yaw_deg)))
    return (c * sx + s * sy) / 2, (s * sx + c * sy) / 2


CUP_COLOURS: tuple[RGB, ...] = (
    (0.85, 0.1, 0.75),
    (0.1, 0.3, 0.95),
    (0.1, 0.75, 0.2),
    (0.95, 0.85, 0.05),
    (0.05, 0.8, 0.85),
)


def default_cups(*, x: float = -0.1, gap: float = 0.04) -> list[CupConfig]:
    """Five cups in a row along y at ``x``: cup1 (r 3.0 cm) at +y … cup5 (r 5.4 cm) at -y."""
    radii = [0.030 + 0.006 * k for k in range(5)]
    heights = [0.055 + 0.010 * k for k in range(5)]
    width = 2 * sum(radii) + gap * (len(radii) - 1)
    y = width / 2
    cups = []
    for k, (r, h) in enumerate(zip(radii, heights, strict=True)):
        y -= r
        cups.append(CupConfig(id=f"cup{k + 1}", radius=r, height=h, colour=CUP_COLOURS[k], position=(x, y)))
        y -= r + gap
    return cups


def default_block() -> BlockConfig:
    """The red block of the push task, beside the row of cups."""
    return BlockConfig(id="block-red", position=(-0.2, 0.42))


def default_humanoids() -> list[HumanoidConfig]:
    """Demonstrator at -x facing +x, imitator at +x facing -x, across the table's short side."""
    return [
        HumanoidConfig(name="demonstrator", role="demonstrator", position=(-0.47, 0.0), yaw_deg=0),
        HumanoidConfig(name="imitator", role="imitator", position=(0.47, 0.0), yaw_deg=180),
    ]


def standard_scene() -> WorldConfig:
    """The cup-seriation scene: two humanoids, five cups on the demonstrator's half, a block
    and a ball."""
    return WorldConfig()


def mirrored(config: WorldConfig) -> WorldConfig:
    """The same objects mirrored through x = 0 onto the other robot's half of the table.

    The robots stay where they are, so the imitator finds the demonstrator's layout on its own
    side (its left and right swapped as for a person facing the demonstrator).
    """

    def flip(xy: XY) -> XY:
        return (-xy[0], xy[1])

    cups = [c.model_copy(update={"position": flip(c.position)}) for c in config.cups]
    blocks = [b.model_copy(update={"position": flip(b.position), "yaw_deg": -b.yaw_deg}) for b in config.blocks]
    update: dict[str, object] = {"cups": cups, "blocks": blocks}
    if config.toys:  # a toy moves as a rigid body (turned, not reflected)
        update["toys"] = [
            t.model_copy(update={"position": flip(t.position), "yaw_deg": 180.0 - t.yaw_deg}) for t in config.toys
        ]
    if config.ball is not None:
        update["ball"] = config.ball.model_copy(update={"position": flip(config.ball.position)})
    if config.pedestal is not None:
        ped = config.pedestal
        update["pedestal"] = ped.model_copy(update={"position": flip(ped.position)})
    return WorldConfig.model_validate({**config.model_dump(), **_dump(update)})


def _dump(update: dict[str, object]) -> dict[str, object]:
    out: dict[str, object] = {}
    for key, value in update.items():
        if isinstance(value, list):
            out[key] = [v.model_dump() for v in value]
        elif isinstance(value, BaseModel):
            out[key] = value.model_dump()
        else:
            out[key] = value
    return out
