"""Jeong et al.'s (2010) workbench (fig. 5, Table I): the actions, the object positions and the scenes.

A table with a fixed pedestal, a green sheet on the pedestal, a red block (6 x 8 x 6 cm) and a
blue block (6 x 10 x 6 cm). The four levels of Jeong et al. (2010), section III.A: 1 the basement (the table
top), 2 on an object on the basement, 3 the green sheet on the pedestal, 4 on an object on the
pedestal. Objects on the basement and the green sheet on the pedestal are placed left, centre
or right over an 8 cm range (y = +4, 0, -4 cm; the robot faces +x, so its left is +y).

Layout choices (the paper gives only fig. 5's photograph): the table top is 44 cm below the
shoulders (so the forearms clear its edge when the hands work at basement level), the
basement positions are 37 cm in front of the robot's torso centre and the pedestal
(12 x 26 x 6 cm) 18 cm beyond them, so both are within reach of the 4-joint arms and inside
the head camera's view from its home posture.
Blocks are 6 cm deep (x), 8 or 10 cm wide (y) and 6 cm high, so the two hands, squeezing them
from the left and right, hold the red and the blue block with different postures (section
III.A: "the exact robot arm posture for holding these two objects are different").
"""

from __future__ import annotations

import enum
import itertools
from dataclasses import dataclass

import numpy as np

from gazesim.world import BlockConfig, HumanoidConfig, PedestalConfig, TableConfig, WorldConfig

POSITIONS = ("L", "C", "R")
"""Left, centre, right, as Jeong et al. (2010) name them."""
POSITION_Y = {"L": 0.04, "C": 0.0, "R": -0.04}
"""y of each position, metres: an 8 cm range from left to right."""

TABLE_HEIGHT = 0.64
BASEMENT_X = -0.10
PEDESTAL_X = 0.08
PEDESTAL_SIZE = (0.12, 0.26, 0.06)
SHEET_SIZE = (0.08, 0.08)
RED = "block-red"
BLUE = "block-blue"
SHEET = "sheet-green"
ROBOT = "robot"
BLOCK_SIZES = {RED: (0.06, 0.08, 0.06), BLUE: (0.06, 0.10, 0.06)}
COLOURS = {RED: (0.85, 0.1, 0.1), BLUE: (0.1, 0.2, 0.9), SHEET: (0.1, 0.7, 0.2)}
CATEGORIES = ("red", "green", "blue", "default")
"""The four attention-command categories of Jeong et al. (2010), section II.B, in signal order."""
CATEGORY_OF = {RED: "red", SHEET: "green", BLUE: "blue"}
HOME_GAZE = (-0.01, 0.0, 0.70)
"""The point the head looks at under the default command (and at the start of a trial)."""


class Action(enum.Enum):
    """The actions of Jeong et al. (2010), Table I."""

    I = "I"  # noqa: E741 - the paper's name
    II = "II"
    III = "III"
    IV = "IV"
    V = "V"


@dataclass(frozen=True)
class Step:
    """One pick-and-place of an action: ``obj`` from where it stands onto ``onto``."""

    obj: str
    onto: str
    look_first: bool = True


STEPS: dict[Action, tuple[Step, ...]] = {
    Action.I: (Step(BLUE, SHEET),),  # blue on red (level 2) to the green sheet (3)
    Action.II: (Step(BLUE, RED),),  # blue on the sheet (3) onto red on the basement (2)
    Action.III: (Step(RED, BLUE),),  # red on the basement (1) onto blue on the pedestal (4)
    Action.IV: (Step(RED, BLUE),),  # red on the sheet (3) onto blue on the basement (2)
    Action.V: (Step(BLUE, RED), Step(BLUE, SHEET, look_first=False)),  # II then I
}
"""What each action moves. In V the robot does not look at the blue block again before the
second pick (Jeong et al. 2010, section III.B.3: the attention sequence "skips" it)."""


@dataclass(frozen=True)
class Trial:
    """One action with one combination of object positions.

    ``positions`` is (source, destination) for I-IV, as Jeong et al.'s (2010) "[LR]"; for V it is
    (blue on the pedestal, red on the basement, green sheet), the 27 variations. A position is
    one of :data:`POSITIONS` or a y in metres within their range (an intermediate position,
    section III.B.1's "arbitral points between the left and the right of trained positions").
    """

    action: Action
    positions: tuple[str | float, ...]

    def __post_init__(self) -> None:
        n = 3 if self.action is Action.V else 2
        if len(self.positions) != n or not all(_valid_position(p) for p in self.positions):
            raise ValueError(
                f"positions: expected {n} of {POSITIONS} or y values within "
                f"[{POSITION_Y['R']}, {POSITION_Y['L']}] m for action {self.action.value}"
            )

    @property
    def name(self) -> str:
        """``"II[CC]"``; an intermediate position as its y in cm, ``"II[+1.3cm,C]"``."""
        if all(isinstance(p, str) for p in self.positions):
            return f"{self.action.value}[{''.join(str(p) for p in self.positions)}]"
        parts = [p if isinstance(p, str) else f"{100 * p:+.1f}cm" for p in self.positions]
        return f"{self.action.value}[{','.join(parts)}]"

    @property
    def label(self) -> str:
        """The position string (``"CC"``) of a trial at named positions; raises for intermediate ones."""
        if not all(isinstance(p, str) for p in self.positions):
            raise ValueError(f"trial {self.name}: an intermediate position has no position string")
        return "".join(str(p) for p in self.positions)

    @property
    def goal_object(self) -> str:
        """The object whose final place decides success."""
        return STEPS[self.action][-1].obj


def _valid_position(p: object) -> bool:
    if isinstance(p, str):
        return p in POSITIONS
    if isinstance(p, bool) or not isinstance(p, (int, float)):
        return False
    return POSITION_Y["R"] <= float(p) <= POSITION_Y["L"]


def position_y(p: str | float) -> float:
    """The y of a position, metres: :data:`POSITION_Y` of a named one, else the value itself."""
    return POSITION_Y[p] if isinstance(p, str) else float(p)


def intermediate_trials(action: Action, n: int, rng: np.random.Generator, *, margin: float = 0.005) -> list[Trial]:
    """``n`` trials of a basic action with the moved object between the trained positions.

    Jeong et al. (2010), section III.B.1: "several trials were conducted for each action by
    placing the target object in arbitral points between the left and the right of trained
    positions". The source's y is drawn uniformly from the range of the named positions, at
    least ``margin`` metres from each of them (so it is none of them); the destination is a
    named position drawn uniformly (the paper moves only the target object).

    Raises
    ------
    ValueError
        For an action other than I-III, or ``n`` < 0.
    """
    if action not in (Action.I, Action.II, Action.III):
        raise ValueError(f"action: intermediate positions are tested on the basic actions I-III, got {action.value}")
    if n < 0:
        raise ValueError(f"n: expected >= 0, got {n}")
    named = sorted(POSITION_Y.values())
    trials: list[Trial] = []
    while len(trials) < n:
        y = float(rng.uniform(named[0], named[-1]))
        if min(abs(y - v) for v in named) < margin:
            continue
        destination = POSITIONS[int(rng.integers(len(POSITIONS)))]
        trials.append(Trial(action, (round(y, 4), destination)))
    return trials


def all_trials(action: Action) -> list[Trial]:
    """Every position combination of ``action`` (9, or 27 for V), in a fixed order."""
    n = 3 if action is Action.V else 2
    return [Trial(action, combo) for combo in itertools.product(POSITIONS, repeat=n)]


def trained_trials(action: Action) -> list[Trial]:
    """The position combinations ``action`` is trained on (Jeong et al. 2010, section III.A).

    I-III: all 9. IV: 6 of 9, the paper does not say which; here the source at left and right
    (the 3 with the source at centre are the untrained test, an interpolation). V: 8 of 27,
    here the 8 corners of the 3 x 3 x 3 position cube (each of blue, red and sheet at L or R);
    the other 19 are tested.
    """
    trials = all_trials(action)
    if action is Action.IV:
        return [t for t in trials if t.positions[0] != "C"]
    if action is Action.V:
        return [t for t in trials if "C" not in t.positions]
    return trials


def untrained_trials(action: Action) -> list[Trial]:
    """The complement of :func:`trained_trials` (empty for I-III)."""
    trained = set(trained_trials(action))
    return [t for t in all_trials(action) if t not in trained]


def _arrangement(trial: Trial) -> tuple[dict[str, tuple[float, float, str | None]], float]:
    """Block positions (x, y, rests_on) and the sheet's y, for the start of ``trial``."""
    y = [position_y(p) for p in trial.positions]
    a = trial.action
    if a is Action.I:
        return {RED: (BASEMENT_X, y[0], None), BLUE: (BASEMENT_X, y[0], RED)}, y[1]
    if a is Action.II:
        return {BLUE: (PEDESTAL_X, y[0], SHEET), RED: (BASEMENT_X, y[1], None)}, y[0]
    if a is Action.III:
        return {RED: (BASEMENT_X, y[0], None), BLUE: (PEDESTAL_X, y[1], SHEET)}, y[1]
    if a is Action.IV:
        return {RED: (PEDESTAL_X, y[0], SHEET), BLUE: (BASEMENT_X, y[1], None)}, y[0]
    return {BLUE: (PEDESTAL_X, y[0], SHEET), RED: (BASEMENT_X, y[1], None)}, y[2]


def workbench_config(trial: Trial, *, control_hz: int = 40) -> WorldConfig:
    """The world of ``trial``: table, pedestal with its sheet, the two blocks, one humanoid.

    The sheet is a printed mark (no collision) so a block standing half on it stands level;
    a block "on the pedestal" stands on the pedestal's top.
    """
    blocks, sheet_y = _arrangement(trial)
    cfgs = []
    for bid in (RED, BLUE):  # a supporting block first, so the config reads bottom-up
        x, yy, on = blocks[bid]
        cfgs.append(
            BlockConfig(
                id=bid,
                size=BLOCK_SIZES[bid],
                colour=COLOURS[bid],
                position=(x, yy),
                rests_on=on,
                mass=0.1,
            )
        )
    pedestal = PedestalConfig(
        id=SHEET,
        size=PEDESTAL_SIZE,
        position=(PEDESTAL_X, 0.0),
        sheet_colour=COLOURS[SHEET],
        sheet_size=SHEET_SIZE,
        sheet_offset=(0.0, sheet_y),
        sheet_collision=False,
        sheet_thickness=0.001,
    )
    robot = HumanoidConfig(name=ROBOT, role="robot", position=(-0.47, 0.0), yaw_deg=0.0)
    return WorldConfig(
        table=TableConfig(height=TABLE_HEIGHT),
        cups=[],
        blocks=cfgs,
        ball=None,
        pedestal=pedestal,
        humanoids=[robot],
        control_hz=control_hz,
    )


def support_point(config: WorldConfig, support: str) -> np.ndarray:
    """Centre of the top surface of ``support`` (a block or the sheet) in the initial scene."""
    if support == SHEET:
        ped = config.pedestal
        assert ped is not None
        x, y = ped.position[0] + ped.sheet_offset[0], ped.position[1] + ped.sheet_offset[1]
        return np.array([x, y, config.table.height + ped.support_height])
    block = next(b for b in config.blocks if b.id == support)
    return np.array([*block.position, config.support_top(block) + block.size[2]])


def goal_position(trial: Trial, config: WorldConfig | None = None) -> np.ndarray:
    """Where the goal object's centre should end: resting on the last step's support.

    For V the last support is the green sheet, whose place does not change during the trial.
    """
    config = config if config is not None else workbench_config(trial)
    step = STEPS[trial.action][-1]
    top = support_point(config, step.onto)
    return top + np.array([0.0, 0.0, BLOCK_SIZES[step.obj][2] / 2])
