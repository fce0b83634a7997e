"""The robot's programs as generators: one ``yield`` per control tick.

A behaviour that unfolds over seconds (wave, then look; saccade, then wait for the eye to
settle) reads best as sequential code. Each program here is a generator that issues motor
commands, yields the name of its phase once per control tick (the episode loop steps the
physics in between), reads the senses again, and so on; a program that computes something
returns it (``result = yield from program(...)``). :class:`Attending` is what the robot
attends at the current tick, written by the programs and read by the controller's record.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Generator
from dataclasses import dataclass
from typing import TypeVar

import numpy as np

from gazesim.agents.visual_search.internal_models import HandModel
from gazesim.agents.visual_search.robot import PARKED, Babybot, View

__all__ = ["Attending", "Program", "move_arm", "park_arm", "track_hand", "unpark_arm", "wait"]

_R = TypeVar("_R")
Program = Generator[str, None, _R]
NAN3 = (math.nan, math.nan, math.nan)


@dataclass
class Attending:
    """What the robot attends now: a stimulus id or "none", its kind, the winner's saliency
    (0-1), the fixated point (world frame). Updated from each new view."""

    target: str = "none"
    kind: str = "none"
    saliency: float = 0.0
    point: tuple[float, float, float] = NAN3

    def update(self, bot: Babybot, view: View, *, saliency: float | None = None) -> None:
        """Read the fixated stimulus and point off a view (the mask names it; depth places it)."""
        self.target, self.kind = bot.fixated(view)
        if saliency is not None:
            self.saliency = float(saliency)
        if self.target == "none":
            self.point = NAN3
        else:
            p = view.pose.position + view.fovea_distance(0.02) * view.pose.forward
            self.point = (float(p[0]), float(p[1]), float(p[2]))

    def clear(self) -> None:
        self.target, self.kind, self.saliency, self.point = "none", "none", 0.0, NAN3


def wait(phase: str, until: Callable[[], bool | np.bool_], *, ticks: int, least: int = 0) -> Program[bool]:
    """Yield ticks until ``until()`` holds (after at least ``least`` ticks) or ``ticks`` pass;
    returns whether it held."""
    for k in range(ticks):
        yield phase
        if k + 1 >= least and until():
            return True
    return False


def move_arm(bot: Babybot, target: np.ndarray, phase: str, *, ticks: int, settle: int = 40) -> Program[None]:
    """Linear interpolation in joint space from the measured posture to ``target`` over
    ``ticks`` (Natale et al. 2007: "a simple linear interpolation between the current and final arm
    configuration"), then wait for the arm to stop (at most ``settle`` ticks)."""
    start, goal = bot.q_arm(), np.asarray(target, dtype=float)
    for k in range(1, ticks + 1):
        bot.command_arm(start + (goal - start) * (k / ticks))
        yield phase
    yield from wait(phase, lambda: bot.still(head=np.inf), ticks=settle)


def park_arm(bot: Babybot, phase: str, *, ticks: int = 12) -> Program[None]:
    """Put the arm beside the body, out of sight: forearm out to the side, then down."""
    for q in PARKED:
        yield from move_arm(bot, q, phase, ticks=ticks, settle=10)


def unpark_arm(bot: Babybot, phase: str, *, ticks: int = 12) -> Program[None]:
    """From the parking place back to the bent arm in front, forearm raised."""
    yield from move_arm(bot, PARKED[0], phase, ticks=ticks, settle=10)
    yield from move_arm(bot, np.array([-0.6, 0.0, 0.0, -2.0]), phase, ticks=ticks, settle=10)


def track_hand(
    bot: Babybot,
    model: HandModel,
    phase: str,
    *,
    tolerance: float = 0.05,
    ticks: int = 60,
    offset: np.ndarray | None = None,
) -> Program[bool]:
    """Turn the eye to the hand where the hand model expects it, until it is fixated and still.

    Natale et al. (2007): the hand model's centre of mass "was employed to close a visual loop to direct gaze
    towards the hand", addressed with the arm's proprioception. A saccade goes out whenever
    the expected position (plus ``offset``, normalised) is off centre by more than
    ``tolerance`` and the neck is not already moving. Returns True once fixated and still.
    """
    shift = np.zeros(2) if offset is None else np.asarray(offset, dtype=float)
    for _ in range(ticks):
        yield phase
        xy = model.predict_position(bot.q_arm(), bot.q_head()) + shift
        off = float(np.hypot(*xy))
        if off <= tolerance:
            if bot.still(arm=0.05, head=0.05):
                return True
        elif bot.body.neck_speed() < 0.3:
            bot.look_towards(np.clip(xy, -1.5, 1.5))
    return False
