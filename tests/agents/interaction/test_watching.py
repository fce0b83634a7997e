"""The imitator's watching (:mod:`gazesim.agents.interaction.watching`) on hand-built percept
streams, no pybullet: hand events (grasp, carry, place) from perceived positions, the percept
memory of occluded stimuli, the precedence link's strength from the gaze dwell, and the
recovered sequence of a small demonstration, with a step missed when the eyes were elsewhere.

Every stream runs at 16 ticks a second (``DT = 1/16`` s, exact in binary), so tick times and
dwells are exact and the thresholds are checked one tick either side. A demonstration step is
17 ticks: a 4-tick reach (the cup still), an 8-tick carry (cup and hand move together, lifted
in an arc) and 5 ticks of rest, the last of which is the release (0.25 s of rest >= RESTING_S =
0.2 s; 4 ticks, 0.1875 s, are not enough).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gazesim.agents.interaction.watching import (
    HandEventDetector,
    PerceptMemory,
    Segment,
    Watcher,
    mean_positions,
    object_features,
)
from gazesim.attention import Fixation, StimulusKind

DT = 1 / 16
STIMULI = ("cup1", "cup2", "cup3", "cup4", "demonstrator.hand.left", "demonstrator.hand.right", "demonstrator")
CUP1, CUP2, CUP3, CUP4, LEFT, RIGHT, _FACE = range(7)
CUPS = (CUP1, CUP2, CUP3, CUP4)
KINDS = np.array([0, 0, 0, 0, 1, 1, 2], np.int64)
SIZES = np.array([0.060, 0.072, 0.084, 0.096, 0.08, 0.08, 0.30])
COLOURS = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [0.9, 0.7, 0.6], [0.9, 0.7, 0.6], [0.5, 0.5, 0.5]])
HOME = np.array(
    [
        [0.0, 0.30, 0.03],
        [0.0, 0.10, 0.03],
        [0.0, -0.10, 0.03],
        [0.0, -0.30, 0.03],
        [0.35, 0.25, 0.15],
        [0.35, -0.25, 0.15],
        [0.60, 0.00, 0.50],
    ]
)
REACH, CARRY, REST = 4, 8, 5  # ticks of one step; the release is the last rest tick
STEP = REACH + CARRY + REST
NEST = 0.01  # m: a cup set into another rests this much higher


def fixation(look: str | None, positions: np.ndarray, t: float) -> Fixation:
    """The imitator's fixation on ``look`` (None: nothing), as its attention system gives it."""
    n = len(STIMULI)
    if look is None:
        return Fixation(-1, "none", None, 0.0, np.zeros(n), np.zeros(n), np.full(3, np.nan), t)
    i = STIMULI.index(look)
    return Fixation(i, look, StimulusKind(int(KINDS[i])), 0.5, np.zeros(n), np.zeros(n), positions[i].copy(), t)


class Demo:
    """A hand-built percept stream: ``ticks`` of (t, observation) as the task gives the imitator
    (:meth:`gazesim.agents.interaction.task.InteractionTask.observation`'s keys and dtypes), and the
    ``grasps`` and ``rests`` tick times of each step (when the carry starts, when the cups stop)."""

    def __init__(self, home: np.ndarray = HOME) -> None:
        self.positions = home.astype(float).copy()
        self.visible = np.ones(len(STIMULI), bool)
        self.ticks: list[tuple[float, dict]] = []
        self.grasps: list[float] = []
        self.rests: list[float] = []

    def tick(self, new: np.ndarray, look: str | None) -> float:
        t = len(self.ticks) * DT
        velocities = (new - self.positions) / DT
        self.positions = new.copy()
        fix = fixation(look, self.positions, t)
        obs = {
            "positions": self.positions.astype(np.float32),
            "velocities": velocities.astype(np.float32),
            "colours": COLOURS.astype(np.float32),
            "sizes": SIZES.astype(np.float32),
            "kinds": KINDS.copy(),
            "visible": self.visible.astype(np.int8),
            "fixation": int(fix.index + 1),
        }
        self.ticks.append((t, obs))
        return t

    def idle(self, n: int, look=None) -> None:
        for k in range(n):
            self.tick(self.positions, _at(look, k))

    def step(
        self,
        objs: list[int],
        target: int | None = None,
        *,
        look=None,
        to: np.ndarray | None = None,
        arc: float = 0.1,
        hand: int = RIGHT,
    ) -> None:
        """Reach for ``objs[0]`` (the grasped cup; the others are inside it), carry them into
        ``target`` (or to the point ``to``) in an arc ``arc`` m high, let them rest. ``look``:
        one stimulus name for every tick, or a list of ``STEP`` names (None: nothing fixated)."""
        looks = [_at(look, k) for k in range(STEP)]
        start = self.positions[hand].copy()
        for k in range(REACH):
            new = self.positions.copy()
            new[hand] = start + (self.positions[objs[0]] - start) * (k + 1) / REACH
            self.tick(new, looks[k])
        origin = self.positions[objs].copy()
        goal = to if target is None else np.append(self.positions[target][:2], self.positions[target][2] + NEST)
        for k in range(CARRY):
            f = (k + 1) / CARRY
            lead = origin[0] + (goal - origin[0]) * f + np.array([0.0, 0.0, arc * np.sin(np.pi * f)])
            new = self.positions.copy()
            new[objs] = lead + (origin - origin[0])
            new[hand] = lead
            t = self.tick(new, looks[REACH + k])
            if k == 0:
                self.grasps.append(t)
        for k in range(REST):
            t = self.tick(self.positions, looks[REACH + CARRY + k])
            if k == 0:
                self.rests.append(t)


def _at(look, k: int):
    return look[k] if isinstance(look, list) else look


def watch(demo: Demo, *, vigilance: float = 0.9) -> Watcher:
    watcher = Watcher(STIMULI, KINDS, "demonstrator", vigilance=vigilance)
    for t, obs in demo.ticks:
        watcher.observe(t, DT, obs)
    return watcher


def seriation(looks=(None, None, None)) -> Demo:
    """cup1 → cup2, (cup1, cup2) → cup3, (cup1, cup2, cup3) → cup4, one idle tick first."""
    demo = Demo()
    demo.idle(1)
    demo.step([CUP1], CUP2, look=looks[0])
    demo.step([CUP2, CUP1], CUP3, look=looks[1])
    demo.step([CUP3, CUP2, CUP1], CUP4, look=looks[2])
    return demo


def watched(acting: str, target: str) -> list[str]:
    """The gaze of a watcher that follows the action: the cup during reach and carry, the goal
    while the cup settles."""
    return [acting] * (REACH + CARRY) + [target] * REST


# (a) grasp, carry, place ---------------------------------------------------------------------


def test_grasp_carry_and_place_are_detected_from_positions():
    demo = Demo()
    demo.idle(3)
    demo.step([CUP1], CUP2)
    detector = HandEventDetector([LEFT, RIGHT], list(CUPS))
    events = []
    for t, obs in demo.ticks:
        event = detector.update(t, obs["positions"], obs["velocities"], obs["visible"].astype(bool), obs["sizes"])
        if event is not None:
            events.append((t, *event))
    # the grasp when cup1 first moves with the hand (tick 3 + 4 of reach), the release 0.25 s
    # after it stops (tick 3 + 4 + 8 = 15, released at 19)
    assert demo.grasps == [7 * DT] and demo.rests == [15 * DT]
    assert events == [(7 * DT, "grasp", [CUP1]), (19 * DT, "release", [CUP1])]


def test_a_carry_into_a_cup_becomes_a_segment():
    demo = Demo()
    demo.idle(3)
    demo.step([CUP1], CUP2, look="cup1")
    (seg,) = watch(demo).segments
    assert (seg.acting, seg.structure, seg.target) == ("cup1", ["cup1"], "cup2")
    assert (seg.grasp_t, seg.release_t) == (7 * DT, 19 * DT)
    assert seg.landing == pytest.approx((0.0, 0.10))  # cup2's place
    # the displacement is counted from where cup1 was at the grasp tick: 1/8 of the way from
    # (0, 0.30) to (0, 0.10) already travelled
    assert seg.displacement == pytest.approx((0.0, 0.10 - (0.30 - 0.20 / 8)), abs=1e-6)
    assert seg.lifted and seg.kind == "carry"


def test_a_nested_structure_moves_as_one():
    demo = seriation()
    segments = watch(demo).segments
    assert [(s.acting, s.structure, s.target) for s in segments] == [
        ("cup1", ["cup1"], "cup2"),
        ("cup2", ["cup1", "cup2"], "cup3"),
        ("cup3", ["cup1", "cup2", "cup3"], "cup4"),
    ]
    assert [s.grasp_t for s in segments] == [(1 + REACH + k * STEP) * DT for k in range(3)]
    assert [s.release_t for s in segments] == [(k + 1) * STEP * DT for k in range(3)]


def test_the_structure_is_ordered_by_size_not_by_stimulus_order():
    demo = Demo()
    demo.step([CUP4], CUP3)
    demo.step([CUP3, CUP4], CUP2)
    for _, obs in demo.ticks:  # cup4 the smallest, cup1 the largest
        obs["sizes"][list(CUPS)] = obs["sizes"][[CUP4, CUP3, CUP2, CUP1]]
    first, second = watch(demo).segments
    assert (first.acting, first.structure, first.target) == ("cup4", ["cup4"], "cup3")
    assert (second.acting, second.structure, second.target) == ("cup3", ["cup4", "cup3"], "cup2")


def test_the_receiver_is_the_smallest_larger_cup_around_the_landing():
    demo = Demo()
    demo.step([CUP2], CUP3)
    demo.step([CUP1], CUP2)  # into cup2, which stands in cup3
    _, seg = watch(demo).segments
    assert (seg.acting, seg.target) == ("cup1", "cup2")


def _one_tick(speed: float, distance: float, visible: bool = True):
    """A detector's answer to cup1 moving at ``speed`` with the right hand ``distance`` away."""
    positions = HOME.copy()
    positions[RIGHT] = positions[CUP1] + [distance, 0.0, 0.0]
    velocities = np.zeros_like(positions)
    velocities[CUP1] = [0.0, speed, 0.0]
    seen = np.ones(len(STIMULI), bool)
    seen[CUP1] = visible
    return HandEventDetector([LEFT, RIGHT], list(CUPS)).update(1.0, positions, velocities, seen, SIZES)


@pytest.mark.parametrize(
    ("speed", "distance", "visible", "grasp"),
    [
        (0.0401, 0.1599, True, True),
        (0.0399, 0.1599, True, False),  # MOVING_SPEED = 0.04
        (0.0401, 0.1601, True, False),  # NEAR_HAND = 0.16
        (0.5, 0.0, False, False),  # not seen moving
    ],
)
def test_a_grasp_needs_a_seen_object_moving_near_a_hand(speed, distance, visible, grasp):
    assert _one_tick(speed, distance, visible) == (("grasp", [CUP1]) if grasp else None)


def _carry_then(speeds: list[float], times: list[float]):
    """A detector that saw cup1 grasped at t = 0, then cup1 at ``speeds`` at ``times``."""
    detector = HandEventDetector([LEFT, RIGHT], list(CUPS))
    positions = HOME.copy()
    positions[RIGHT] = positions[CUP1]
    velocities = np.zeros_like(positions)
    velocities[CUP1] = [0.0, 0.5, 0.0]
    seen = np.ones(len(STIMULI), bool)
    assert detector.update(0.0, positions, velocities, seen, SIZES) == ("grasp", [CUP1])
    events = []
    for v, t in zip(speeds, times):
        velocities[CUP1] = [v, 0.0, 0.0]
        events.append(detector.update(t, positions, velocities, seen, SIZES))
    return events


def test_a_release_needs_resting_speed():
    assert _carry_then([0.01499] * 5, [0.25, 0.3, 0.35, 0.4, 0.45]) == [None] * 4 + [("release", [CUP1])]
    assert _carry_then([0.01501] * 5, [0.25, 0.3, 0.35, 0.4, 0.45]) == [None] * 5  # RESTING_SPEED = 0.015


def test_a_release_needs_resting_s_of_rest():
    assert _carry_then([0.0, 0.0], [0.25, 0.45]) == [None, ("release", [CUP1])]  # 0.45 - 0.25 == 0.2
    assert _carry_then([0.0, 0.0], [0.25, 0.4499]) == [None, None]
    # a tick of motion starts the rest again
    assert _carry_then([0.0, 0.1, 0.0, 0.0], [0.25, 0.3, 0.35, 0.5]) == [None, None, None, None]


def _cup2_lifted_by_the_right_hand_cup1_in_it():
    """A detector, and cup2 moving at the right hand with cup1 nested in it (cup1 still)."""
    detector = HandEventDetector([LEFT, RIGHT], list(CUPS))
    positions = HOME.copy()
    positions[RIGHT] = positions[CUP2]
    positions[CUP1] = positions[CUP2] + [0.0, 0.0, NEST]
    velocities = np.zeros_like(positions)
    velocities[CUP2] = [0.0, 0.5, 0.0]
    return detector, positions, velocities, np.ones(len(STIMULI), bool)


@pytest.mark.parametrize(("lag", "joins"), [(0.5, True), (0.5 + DT, False)])
def test_a_cup_lifted_with_the_grasped_one_joins_within_join_s(lag, joins):
    detector, positions, velocities, seen = _cup2_lifted_by_the_right_hand_cup1_in_it()
    assert detector.update(1.0, positions, velocities, seen, SIZES) == ("grasp", [CUP2])
    velocities[CUP1] = velocities[CUP2]
    assert detector.update(1.0 + lag, positions, velocities, seen, SIZES) is None
    assert detector.carried == ([CUP2, CUP1] if joins else [CUP2])


# the grasp tick already sees the cup sin(pi/8) of the arc up; the arc's top is 1 - sin(pi/8) higher
LIFT_OF_ARC = 1 - np.sin(np.pi / 8)


@pytest.mark.parametrize(("lift", "kind"), [(0.0201, "carry"), (0.0199, "push")])  # LIFT = 0.02 m
def test_a_move_lifted_by_less_than_lift_to_a_free_spot_is_a_push(lift, kind):
    demo = Demo()
    demo.step([CUP1], to=np.array([0.15, 0.30, 0.03]), arc=lift / LIFT_OF_ARC, look="cup1")
    (seg,) = watch(demo).segments
    assert seg.target is None and seg.lifted is (kind == "carry") and seg.kind == kind
    assert seg.displacement == pytest.approx((0.15 * 7 / 8, 0.0), abs=1e-6)


@pytest.mark.parametrize(("dx", "kind"), [(0.25, "push"), (0.2501, "hit")])  # HIT_DISTANCE = 0.25 m
def test_an_unlifted_move_beyond_hit_distance_is_a_hit(dx, kind):
    seg = Segment("cup1", ["cup1"], None, 0.0, 1.0, displacement=(dx, 0.0), lifted=False)
    assert seg.kind == kind
    assert Segment("cup1", ["cup1"], "cup2", 0.0, 1.0, displacement=(dx, 0.0), lifted=False).kind == "carry"


# (b) occlusion and the percept memory --------------------------------------------------------


def test_percept_memory_remembers_for_memory_s_then_forgets():
    memory = PerceptMemory(3)
    p = np.array([[0.1, 0.2, 0.3], [0.4, 0.5, 0.6], [9.0, 9.0, 9.0]])
    v = np.array([[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]])
    where, motion = memory.update(0.5, p, v, np.array([True, True, False]))
    assert np.array_equal(where[:2], p[:2]) and np.isnan(where[2]).all()  # never seen: unknown
    assert np.array_equal(motion[:2], v[:2]) and np.isnan(motion[2]).all()
    garbage = np.full((3, 3), 7.0)  # what an unseen stimulus's percept holds is not used
    for t, remembered in ((1.5, True), (2.5, True), (np.nextafter(2.5, 3.0), False)):  # MEMORY_S = 2.0 s
        where, motion = memory.update(t, garbage, garbage, np.array([False, True, False]))
        assert np.array_equal(where[1], garbage[1]) and np.array_equal(motion[1], garbage[1])
        assert np.isnan(motion[0]).all()  # an unseen stimulus's motion is not seen
        if remembered:
            assert np.array_equal(where[0], p[0])
        else:
            assert np.isnan(where[0]).all()
    where, _ = memory.update(3.0, p, v, np.array([True, False, False]))  # seen again
    assert np.array_equal(where[0], p[0]) and np.array_equal(where[1], garbage[1])


def test_percept_memory_duration_is_a_parameter():
    memory = PerceptMemory(1, memory_s=0.5)
    memory.update(1.0, np.ones((1, 3)), np.zeros((1, 3)), np.array([True]))
    assert np.array_equal(memory.update(1.5, np.zeros((1, 3)), np.zeros((1, 3)), np.array([False]))[0], np.ones((1, 3)))
    assert np.isnan(
        memory.update(np.nextafter(1.5, 2.0), np.zeros((1, 3)), np.zeros((1, 3)), np.array([False]))[0]
    ).all()


@pytest.mark.parametrize(("unseen_ticks", "target"), [(32, "cup2"), (33, None)])
def test_an_occluded_goal_is_the_receiver_while_remembered(unseen_ticks, target):
    """cup2 is last seen ``unseen_ticks`` ticks before the release: 32 ticks (2.0 s = MEMORY_S)
    before it, it is remembered; 33 ticks (2.0625 s), forgotten."""
    demo = Demo()
    demo.idle(30)
    demo.step([CUP1], CUP2, look="cup1")
    release = len(demo.ticks) - 1
    for _, obs in demo.ticks[release - unseen_ticks + 1 :]:
        obs["visible"][CUP2] = 0
    (seg,) = watch(demo).segments
    assert seg.release_t == release * DT and seg.target == target


def test_a_cup_gone_from_sight_into_a_resting_cup_is_released():
    demo = Demo()
    demo.step([CUP1], CUP3, look="cup1")  # passes cup2 by; cup3 is larger
    for _, obs in demo.ticks[REACH + CARRY :]:  # inside cup3 from the first tick of rest
        obs["visible"][CUP1] = 0
    (seg,) = watch(demo).segments
    assert (seg.acting, seg.target, seg.release_t) == ("cup1", "cup3", (STEP - 1) * DT)


@pytest.mark.parametrize(
    ("cup", "to"),
    [
        (CUP1, np.array([0.2, 0.3, 0.03])),  # a free spot
        (CUP3, HOME[CUP1] + [0.0, 0.0, 0.05]),  # over the smaller cup1: not into it
    ],
)
def test_a_cup_gone_from_sight_elsewhere_is_released_only_when_seen_at_rest(cup, to):
    demo = Demo()
    demo.step([cup], look=STIMULI[cup], to=to)
    demo.idle(12, look=STIMULI[cup])
    hidden = range(REACH + CARRY, REACH + CARRY + 10)  # out of sight for 10 ticks of rest
    for k in hidden:
        demo.ticks[k][1]["visible"][cup] = 0
    watcher = watch(demo)
    (seg,) = watcher.segments
    # seen again at rest at tick 22: released 0.25 s later, at tick 26
    assert seg.release_t == (hidden[-1] + 1 + 4) * DT and seg.target is None


# (c) a link's strength from its dwell --------------------------------------------------------


def _one_step(looks: list[str | None]) -> Watcher:
    demo = Demo()
    demo.step([CUP1], CUP2, look=looks)
    return watch(demo)


@pytest.mark.parametrize(
    ("on_cup1", "on_cup2", "on_cup4", "strength", "recovered"),
    [
        (3, 1, 4, 4 / 8, True),  # share exactly LINK_SHARE = 0.5
        (3, 1, 5, 4 / 9, False),  # just below the share
        (4, 1, 4, 5 / 9, True),
        (2, 1, 0, 1.0, False),  # 0.1875 s: just below the 0.2 s dwell
        (3, 1, 0, 1.0, True),  # 0.25 s
        (1, 3, 3, 4 / 7, True),  # the goal's gaze counts with the cup's
        (0, 4, 0, 1.0, False),  # the cup never fixated: not categorised
        (4, 0, 0, 1.0, False),  # the goal never fixated: not categorised
        (0, 0, 0, 0.0, False),  # no gaze on objects at all
    ],
)
def test_link_strength_is_the_share_of_object_gaze(on_cup1, on_cup2, on_cup4, strength, recovered):
    """strength = dwell on (acting, target) / dwell on all objects in the segment; the other
    ticks fixate the demonstrator's hand, which does not count."""
    looks = ["cup1"] * on_cup1 + ["cup2"] * on_cup2 + ["cup4"] * on_cup4
    looks += ["demonstrator.hand.right"] * (STEP - len(looks))
    watcher = _one_step(looks)
    (seg,) = watcher.segments
    assert seg.dwell == (on_cup1 + on_cup2) * DT
    assert seg.strength == pytest.approx(strength)
    assert watcher.recovered(0.2) == ([seg] if recovered else [])
    fixated = {name for name, n in (("cup1", on_cup1), ("cup2", on_cup2), ("cup4", on_cup4)) if n}
    assert watcher.ever_fixated == fixated and len(watcher.memory) == len(fixated)  # the hand is not an object


def test_link_thresholds_are_inclusive():
    watcher = _one_step(["cup1"] * 3 + ["cup2"] + ["cup4"] * 4 + [None] * (STEP - 8))
    (seg,) = watcher.segments
    assert (seg.dwell, seg.strength) == (0.25, 0.5)
    assert watcher.recovered(0.25) == [seg]
    assert watcher.recovered(np.nextafter(0.25, 1.0)) == []
    assert watcher.recovered(0.25, min_share=0.5) == [seg]
    assert watcher.recovered(0.25, min_share=np.nextafter(0.5, 1.0)) == []


def test_gaze_on_a_cup_inside_the_structure_does_not_count():
    """What the action is about is the cup grasped and its goal: in (cup1, cup2) → cup3 the
    inner cup1 is not."""
    demo = Demo()
    demo.step([CUP1], CUP2, look="cup1")
    demo.step([CUP2, CUP1], CUP3, look=["cup2"] * 4 + ["cup1"] * (STEP - 4))
    _, seg = watch(demo).segments
    assert (seg.dwell, seg.strength) == (4 * DT, 4 / STEP)


def test_the_reach_before_the_grasp_counts_and_each_segment_starts_afresh():
    """The dwell is counted from the previous release (the reach included), and reset there."""
    demo = Demo()
    demo.step([CUP1], CUP2, look=["cup1"] * REACH + [None] * (STEP - REACH))  # gaze on the reach only
    demo.step([CUP2, CUP1], CUP3, look=["cup3"] * 2 + ["cup4"] * 6 + [None] * (STEP - 8))
    first, second = watch(demo).segments
    assert (first.dwell, first.strength) == (REACH * DT, 1.0)
    assert (second.dwell, second.strength) == (2 * DT, 2 / 8)


# (d) the recovered sequence of a small demonstration -----------------------------------------


def test_a_watched_seriation_is_recovered_in_order():
    demo = seriation((watched("cup1", "cup2"), watched("cup2", "cup3"), watched("cup3", "cup4")))
    watcher = watch(demo)
    recovered = watcher.recovered(0.2)
    assert [(s.acting, s.target) for s in recovered] == [("cup1", "cup2"), ("cup2", "cup3"), ("cup3", "cup4")]
    # the first segment's dwell includes the idle tick before the reach (nothing fixated)
    assert [(s.dwell, s.strength) for s in recovered] == [(STEP * DT, 1.0)] * 3
    # a category per cup, in the order they were first fixated
    assert [(s.acting_category, s.target_category) for s in recovered] == [(0, 1), (1, 2), (2, 3)]
    assert len(watcher.memory) == 4
    assert watcher.ever_fixated == {"cup1", "cup2", "cup3", "cup4"}


def test_categories_are_found_again_by_features():
    demo = seriation((watched("cup1", "cup2"), watched("cup2", "cup3"), watched("cup3", "cup4")))
    memory = watch(demo).memory
    found = [memory.classify(object_features(COLOURS[i], SIZES[i])) for i in CUPS]
    assert found == [0, 1, 2, 3]
    assert memory.classify(object_features(np.array([0.0, 1.0, 1.0]), 0.2)) is None  # a cyan pot: new


def test_flush_closes_a_carry_still_settling_when_the_demonstration_ends():
    demo = Demo()
    demo.step([CUP1], CUP2, look="cup1")
    del demo.ticks[-2:]  # ends 3 ticks into the rest, 0.125 s: not yet released
    watcher = watch(demo)
    assert watcher.segments == []
    t, obs = demo.ticks[-1]
    watcher.flush(t, obs)
    (seg,) = watcher.segments
    assert (seg.acting, seg.target, seg.release_t, seg.dwell) == ("cup1", "cup2", t, (STEP - 2) * DT)
    assert watcher.detector.carried == []


# (e) a step missed while the eyes were elsewhere ---------------------------------------------


@pytest.mark.parametrize("elsewhere", ["demonstrator", "demonstrator.hand.right", "cup4", None])
def test_a_step_watched_elsewhere_is_detected_but_not_recovered(elsewhere):
    demo = seriation((watched("cup1", "cup2"), elsewhere, watched("cup3", "cup4")))
    watcher = watch(demo)
    missed = watcher.segments[1]
    assert (missed.acting, missed.target, missed.dwell, missed.strength) == ("cup2", "cup3", 0.0, 0.0)
    assert [(s.acting, s.target) for s in watcher.recovered(0.2)] == [("cup1", "cup2"), ("cup3", "cup4")]
    # cup2 was categorised as step 1's goal; cup3 is not yet when step 2 closes
    assert (missed.acting_category, missed.target_category) == (1, None)


GRID = [(x, y) for x in (-0.3, -0.1, 0.1, 0.3) for y in (-0.3, -0.1, 0.1, 0.3)]


@st.composite
def layouts(draw):
    """Four cups on distinct cells of a 0.2 m grid (jittered by up to 1 cm), the acting cup and
    its goal, and an idle prefix before the step."""
    cells = draw(st.lists(st.sampled_from(GRID), min_size=4, max_size=4, unique=True))
    jitter = draw(st.lists(st.floats(-0.01, 0.01), min_size=8, max_size=8))
    home = HOME.copy()
    for c, ((x, y), dx, dy) in enumerate(zip(cells, jitter[::2], jitter[1::2])):
        home[c] = [x + dx, y + dy, 0.03]
    acting, goal = draw(st.lists(st.sampled_from(CUPS), min_size=2, max_size=2, unique=True))
    return home, acting, goal, draw(st.integers(0, 8))


@settings(max_examples=60, deadline=None)
@given(
    layouts(),
    st.lists(st.sampled_from([*STIMULI, None]), min_size=STEP + 8, max_size=STEP + 8),
    st.floats(0.0, 1.0),
    st.floats(0.0, 1.0),
)
def test_a_cup_never_fixated_is_never_recovered(layout, gaze, min_dwell, min_share):
    home, acting, goal, idle = layout
    name = STIMULI[acting]
    looks = [g for g in gaze if g != name] + [None] * (STEP + 8)
    demo = Demo(home)
    demo.idle(idle, looks[:idle])
    demo.step([acting], goal, look=looks[idle : idle + STEP])
    watcher = watch(demo)
    (seg,) = watcher.segments  # the step is seen...
    assert seg.acting == name and seg.target == (STIMULI[goal] if SIZES[goal] > SIZES[acting] else None)
    assert seg.acting_category is None  # ...but its cup is not categorised...
    assert watcher.recovered(min_dwell, min_share=min_share) == []  # ...and not recovered


@settings(max_examples=40, deadline=None)
@given(layouts())
def test_a_fully_watched_step_is_recovered_whatever_the_layout(layout):
    home, acting, goal, idle = layout
    demo = Demo(home)
    demo.idle(idle)
    into = SIZES[goal] > SIZES[acting]  # else the cup is set down on a smaller one: no receiver
    demo.step([acting], goal, look=watched(STIMULI[acting], STIMULI[goal] if into else STIMULI[acting]))
    watcher = watch(demo)
    (seg,) = watcher.recovered(0.2)
    assert (seg.acting, seg.structure, seg.dwell, seg.strength) == (STIMULI[acting], [STIMULI[acting]], STEP * DT, 1.0)
    assert seg.target == (STIMULI[goal] if into else None)
    assert seg.landing == pytest.approx(tuple(home[goal][:2]), abs=1e-6)


def test_a_cup_never_fixated_is_not_categorised_even_when_it_looks_like_one_that_was():
    demo = Demo()
    demo.step([CUP3], CUP4, look=["cup1"] * 4 + ["cup4"] * (STEP - 4))
    for _, obs in demo.ticks:  # cup3 looks like cup1
        obs["colours"][CUP3], obs["sizes"][CUP3] = obs["colours"][CUP1], obs["sizes"][CUP1]
    watcher = watch(demo)
    (seg,) = watcher.segments
    assert (seg.acting, seg.target, seg.dwell, seg.strength) == ("cup3", "cup4", (STEP - 4) * DT, 13 / 17)
    assert seg.acting_category is None and seg.target_category == 1
    assert watcher.recovered(0.2) == []


def test_a_goal_never_fixated_is_not_categorised_even_when_it_looks_like_one_that_was():
    demo = Demo()
    demo.step([CUP1], CUP3, look=["cup1"] * (REACH + CARRY) + ["cup2"] * REST)
    for _, obs in demo.ticks:  # cup3 looks like cup2 (and is still larger than cup1)
        obs["colours"][CUP3], obs["sizes"][CUP3] = obs["colours"][CUP2], obs["sizes"][CUP2]
    watcher = watch(demo)
    (seg,) = watcher.segments
    assert (seg.acting, seg.target, seg.dwell, seg.strength) == ("cup1", "cup3", 12 * DT, 12 / 17)
    assert seg.acting_category == 0 and seg.target_category is None
    assert watcher.recovered(0.2) == []


def test_object_features_are_colour_and_scaled_size():
    assert np.array_equal(object_features(np.array([1.0, 0.5, 0.0]), 0.05), [1.0, 0.5, 0.0, 0.2])  # SIZE_SCALE 0.25
    assert np.array_equal(object_features(np.array([1.0, 0.5, 0.0]), 0.3), [1.0, 0.5, 0.0, 1.0])  # clipped


# one hand unknown (never seen, or forgotten after MEMORY_S): the other still grasps --------------


def test_a_grasp_is_detected_while_the_other_hand_is_unknown():
    demo = Demo()
    demo.step([CUP1], CUP2, look="cup1")
    for _, obs in demo.ticks:  # the left hand out of sight throughout
        obs["visible"][LEFT] = 0
    assert [(s.acting, s.target) for s in watch(demo).segments] == [("cup1", "cup2")]


def test_a_cup_joins_the_carry_while_the_other_hand_is_unknown():
    detector, positions, velocities, seen = _cup2_lifted_by_the_right_hand_cup1_in_it()
    detector.update(1.0, positions, velocities, seen, SIZES)  # grasped while both hands are seen
    positions[LEFT] = np.nan  # then the left hand is forgotten
    velocities[CUP1] = velocities[CUP2]
    detector.update(1.25, positions, velocities, seen, SIZES)
    assert detector.carried == [CUP2, CUP1]


# (f) readings under acuity: only a stable one is learned -----------------------------------


def _noisy(demo: Demo, row: int, rng: np.random.Generator, ticks: set[int]) -> Demo:
    """``demo`` with a fresh colour reading of ``row`` on each of ``ticks`` (a peripheral draw)."""
    for k, (_, obs) in enumerate(demo.ticks):
        if k in ticks:
            colours = obs["colours"].copy()
            colours[row] = np.clip(COLOURS[row] + rng.normal(0.0, 0.2, 3), 0.0, 1.0)
            obs["colours"] = colours
    return demo


def test_a_reading_renewed_every_tick_is_never_learned():
    demo = Demo()
    demo.idle(1)  # the first tick's readings count as stable: nothing is fixated on it
    demo.idle(20, look="cup1")
    watcher = watch(_noisy(demo, CUP1, np.random.default_rng(0), set(range(21))))
    assert len(watcher.memory) == 0  # fixated on 20 ticks, never the same reading twice


def test_a_fixation_is_learned_from_its_first_stable_reading():
    # the first three ticks of the fixation are peripheral draws; from tick 3 the reading holds
    demo = Demo()
    demo.idle(1)
    demo.idle(10, look="cup1")
    watcher = watch(_noisy(demo, CUP1, np.random.default_rng(1), {0, 1, 2, 3}))
    assert len(watcher.memory) == 1
    assert watcher.memory.classify(object_features(COLOURS[CUP1], SIZES[CUP1])) == 0


def test_stable_readings_learn_what_every_reading_learns_under_the_ideal_sight():
    demo = seriation((watched("cup1", "cup2"), watched("cup2", "cup3"), watched("cup3", "cup4")))
    watcher = watch(demo)
    every = Watcher(STIMULI, KINDS, "demonstrator", vigilance=0.9)
    for _, obs in demo.ticks:  # what learning every fixated reading gives
        i = int(obs["fixation"]) - 1
        if i >= 0 and KINDS[i] == 0:
            every.memory.learn(object_features(obs["colours"][i].astype(float), float(obs["sizes"][i])))
    assert np.array_equal(watcher.memory.weights, every.memory.weights)


# (g) no action where nothing moved; sizes from stable readings ------------------------------


def _jostle(demo: Demo, cup: int, offset: float, *, lift: float = 0.0) -> None:
    """Right after the last release, ``cup`` (resting where it was put) knocked ``offset`` m
    sideways by the withdrawing hand, raised ``lift`` m on the way, then at rest again."""
    start = demo.positions.copy()
    for k in range(4):
        new = demo.positions.copy()
        f = (k + 1) / 4
        new[cup] = start[cup] + np.array([offset * f, 0.0, lift * np.sin(np.pi * f)])
        new[RIGHT] = start[cup] + np.array([0.05, 0.0, 0.05])  # the hand beside it
        demo.tick(new, "cup2")
    demo.idle(REST, look="cup2")


@pytest.mark.parametrize(
    ("offset", "lift", "segments"),
    [
        (0.012, 0.0, 1),  # knocked 1.2 cm and never raised: a jostle, no action
        (0.019, 0.0, 1),
        (0.030, 0.0, 2),  # 3 cm: a push
        (0.012, 0.1, 2),  # raised 3 cm above where the grasp saw it (more than LIFT): a carry
    ],
)
def test_an_object_knocked_less_than_jostle_and_never_lifted_is_no_action(offset, lift, segments):
    demo = Demo()
    demo.idle(3)
    demo.step([CUP1], CUP2, look="cup1")
    _jostle(demo, CUP2, offset, lift=lift)
    found = watch(demo).segments
    assert len(found) == segments
    assert (found[0].acting, found[0].target) == ("cup1", "cup2")


def test_the_gaze_during_a_jostle_counts_for_the_next_action():
    demo = Demo()
    demo.idle(3)
    demo.step([CUP1], CUP2, look="cup1")
    _jostle(demo, CUP2, 0.01)  # 9 ticks on cup2
    demo.step([CUP2, CUP1], CUP3, look=watched("cup2", "cup3"))
    first, second = watch(demo).segments
    assert (second.acting, second.target) == ("cup2", "cup3")
    assert second.dwell == pytest.approx((9 + STEP) * DT)  # the jostle's 9 ticks on cup2 too


def test_the_receiver_is_judged_by_stable_sizes_not_by_a_noisy_one():
    # cup3 is carried into cup4, which sits inside cup5; from the grasp on, cup4's size is read
    # peripherally, afresh each tick, and larger than cup5's: its stable reading decides
    stimuli = (*STIMULI[:4], "cup5", *STIMULI[4:])
    kinds = np.insert(KINDS, 4, 0)
    sizes = np.insert(SIZES, 4, 0.108)
    colours = np.insert(COLOURS, 4, [0.5, 0.0, 0.5], axis=0)
    home = np.insert(HOME, 4, HOME[CUP4] - [0.0, 0.0, NEST], axis=0)  # cup4 already inside cup5
    watcher = Watcher(stimuli, kinds, "demonstrator", vigilance=0.9)
    positions = home.copy()
    right = 6

    def observe(k: int, new: np.ndarray, size4: float) -> None:
        nonlocal positions
        obs = {
            "positions": new.astype(np.float32),
            "velocities": ((new - positions) / DT).astype(np.float32),
            "colours": colours.astype(np.float32),
            "sizes": np.where(np.arange(len(sizes)) == 3, size4, sizes).astype(np.float32),
            "kinds": kinds,
            "visible": np.ones(len(stimuli), np.int8),
            "fixation": 3,  # cup3
        }
        positions = new.copy()
        watcher.observe(k * DT, DT, obs)

    k = 0
    for _ in range(3):  # cup4 read stably at its size
        observe(k, positions, float(sizes[3]))
        k += 1
    origin = positions[2].copy()
    goal = positions[3] + [0.0, 0.0, NEST]
    for j in range(CARRY):
        f = (j + 1) / CARRY
        new = positions.copy()
        new[2] = origin + (goal - origin) * f + [0.0, 0.0, 0.1 * np.sin(np.pi * f)]
        new[right] = new[2]
        observe(k, new, 0.120 + 0.001 * k)  # cup4 now read peripherally, afresh each tick
        k += 1
    for _ in range(REST):
        observe(k, positions, 0.120 + 0.001 * k)
        k += 1
    (seg,) = watcher.segments
    assert (seg.acting, seg.target) == ("cup3", "cup4")


def test_mean_positions_averages_each_row_where_known():
    a = np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [np.nan] * 3])
    b = np.array([[2.0, 4.0, 6.0], [np.nan] * 3, [np.nan] * 3])
    mean = mean_positions([a, b])
    assert np.array_equal(mean[:2], [[1.0, 2.0, 3.0], [1.0, 1.0, 1.0]])
    assert np.isnan(mean[2]).all()


@pytest.mark.parametrize(
    ("offsets", "target"),
    [
        ([0.02, -0.02, 0.02, -0.02, 0.06], "cup2"),  # 6 cm off on the release tick, 1.2 cm on average
        ([0.06, 0.06, 0.06, 0.06, 0.06], None),  # 6 cm off throughout: beyond cup2's rim (3.6 cm)
    ],
)
def test_the_receiver_is_judged_by_positions_averaged_over_the_rest(offsets, target):
    # during the rest that ends the carry cup2's perceived position is drawn afresh each tick
    demo = Demo()
    demo.idle(3)
    demo.step([CUP1], CUP2, look="cup1")
    for (_, obs), offset in zip(demo.ticks[-REST:], offsets, strict=True):
        positions = obs["positions"].copy()
        positions[CUP2] = HOME[CUP2] + [offset, 0.0, 0.0]
        obs["positions"] = positions
    (seg,) = watch(demo).segments
    assert seg.target == target
    assert seg.landing == pytest.approx((0.0, 0.10), abs=1e-6)  # cup1's own landing, from the release tick
