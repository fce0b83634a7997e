"""What the imitator learns while it watches: hand events, action segments, precedence links.

The attention-framework paper (n.d.), section 5: by following the demonstrator's gaze the imitator "learns how to
segment the sequence of behaviors" and "the amount of time spent in gazing each object or segment of
behavior determines the strength of the precedence links created". Objects in the focus of
attention activate nodes of a categorical layer with a vigilance parameter (section 2.2,
:class:`gazesim.attention.art.FuzzyART`); segments are stored by category, not by identity, so
the imitator can find the same kinds of objects again when the layout has changed.

Everything here reads only what the imitator perceives: the stimuli it sees now, a short
memory of where it last saw the others (:class:`PerceptMemory`), their sizes and colours, and
its own fixation. An object it does not see is not known to move: a carry it does not watch is
noticed when it looks again.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import cast

import numpy as np

from gazesim.attention import StimulusKind
from gazesim.attention.art import FuzzyART

__all__ = ["HandEventDetector", "PerceptMemory", "Segment", "StableReadings", "Watcher", "object_features"]

MOVING_SPEED = 0.04  # m/s: an object faster than this is moving
RESTING_SPEED = 0.015  # m/s: slower than this, resting
RESTING_S = 0.2  # s of rest that end a carry
NEAR_HAND = 0.16  # m: a moving object this close to a demonstrator's hand is being carried
JOIN_S = 0.5  # s after a grasp in which objects moving with the hand join the carry
HIT_DISTANCE = 0.25  # m: an unlifted object that travelled further than this was struck
LIFT = 0.02  # m: an object raised more than this was carried
JOSTLE = 0.02  # m: an unlifted object that ends less than this from where it started was jostled, not moved
SIZE_SCALE = 0.25  # m: sizes are divided by this for the categorical memory
MEMORY_S = 2.0  # s: how long the imitator remembers where it last saw a stimulus
LINK_SHARE = 0.5  # a precedence link holds when the segment got this share of the object gaze


def object_features(colour: np.ndarray, size: float) -> np.ndarray:
    """The categorical memory's input: RGB and scaled size, each in [0, 1]."""
    return np.clip(np.append(colour, size / SIZE_SCALE), 0.0, 1.0)


def row_norms(x: np.ndarray) -> np.ndarray:
    """The Euclidean norm of each row of a real 2-d array: ``np.linalg.norm(x, axis=1)``, the
    same products and sums, without its checks and dispatch."""
    return np.sqrt(np.add.reduce(x * x, axis=1))


def mean_positions(ticks: list[np.ndarray]) -> np.ndarray:
    """Each row's mean over the ``ticks`` (arrays of the same shape) where it is known (not
    NaN); NaN where it never is."""
    stack = np.stack(ticks)
    known = ~np.isnan(stack)
    counts = known.sum(axis=0)
    sums = np.where(known, stack, 0.0).sum(axis=0)
    return np.where(counts > 0, sums / np.maximum(counts, 1), np.nan)


class PerceptMemory:
    """Where each stimulus was last seen, kept for ``memory_s`` seconds.

    :meth:`update` returns positions (seen now, or remembered; NaN when never seen or
    forgotten) and velocities (NaN for a stimulus not seen now: its motion is not seen).
    """

    def __init__(self, n: int, memory_s: float = MEMORY_S) -> None:
        self.memory_s = memory_s
        self.positions = np.full((n, 3), np.nan)
        self.seen_at = np.full(n, -np.inf)

    def update(self, t: float, positions: np.ndarray, velocities: np.ndarray, visible: np.ndarray):
        seen = visible.astype(bool)
        np.copyto(self.positions, positions, where=seen[:, None])
        self.seen_at[seen] = t
        known = t - self.seen_at <= self.memory_s
        where = np.where(known[:, None], self.positions, np.nan)
        motion = np.where(seen[:, None], velocities, np.nan)
        return where, motion


class StableReadings:
    """Each object's last stable reading: its colour and size when it was seen on a tick and
    the tick before with the same colour and size.

    Under acuity a foveal reading is stable (it is kept while the object stays in view) and a
    peripheral one, with fresh noise each tick, is not; under the ideal sight every reading of
    an object in view is.
    """

    def __init__(self, objects: list[int]) -> None:
        self.objects = objects
        self._rows = np.asarray(objects, dtype=np.intp)
        self.readings: dict[int, tuple[np.ndarray, float]] = {}
        self._previous: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None

    def update(self, colours: np.ndarray, sizes: np.ndarray, visible: np.ndarray) -> None:
        """Take one tick's readings (rows of all stimuli; only ``objects`` are kept)."""
        colours, sizes, visible = np.array(colours), np.array(sizes), np.array(visible, dtype=bool)
        before = self._previous
        if before is not None:
            same = visible & before[2] & (before[1] == sizes) & (before[0] == colours).all(axis=1)
            for i in np.flatnonzero(same[self._rows]):
                row = int(self._rows[i])
                self.readings[row] = (colours[row], float(sizes[row]))
        self._previous = (colours, sizes, visible)

    def unchanged(self, row: int, colour: np.ndarray, size: float) -> bool:
        """Whether ``row``'s reading is the one it had on the tick before (True before the
        first tick)."""
        before = self._previous
        return before is None or (float(before[1][row]) == size and np.array_equal(before[0][row], colour))

    def features(self, row: int, colours: np.ndarray, sizes: np.ndarray) -> np.ndarray:
        """Object ``row``'s input to the categorical memory (:func:`object_features`): its last
        stable reading, else its reading in ``colours`` and ``sizes``."""
        colour, size = self.readings.get(row, (colours[row], float(sizes[row])))
        return object_features(np.asarray(colour, float), float(size))

    def sizes(self, now: np.ndarray) -> np.ndarray:
        """Every row's size: its stable reading where it has one, else ``now``'s."""
        out = np.array(now, dtype=float)
        for i, (_, size) in self.readings.items():
            out[i] = size
        return out


@dataclass
class Segment:
    """One demonstrated action: ``structure`` (smallest first, the grasped cup last) into
    ``target``, with the imitator's gaze on it: ``dwell`` on its objects (s) and ``strength``,
    that dwell's share of all the gaze it gave objects during the segment (the precedence
    link's strength, the attention-framework paper (n.d.), section 5). Its objects are the
    grasped cup, the target and the cups the target rests in."""

    acting: str
    structure: list[str]
    target: str | None
    grasp_t: float
    release_t: float
    strength: float = 0.0
    dwell: float = 0.0
    acting_category: int | None = None
    target_category: int | None = None
    landing: tuple[float, float] | None = None
    displacement: tuple[float, float] = (0.0, 0.0)
    lifted: bool = True

    @property
    def kind(self) -> str:
        """``carry`` (lifted and set down), ``push`` (slid with the hand) or ``hit`` (struck
        and sent off, moving far beyond the hand's stroke)."""
        if self.lifted or self.target is not None:
            return "carry"
        return "hit" if float(np.hypot(*self.displacement)) > HIT_DISTANCE else "push"


@dataclass
class HandEventDetector:
    """Grasp (a still object starts moving with a demonstrator's hand) and release (the carried
    objects come to rest) events, from perceived positions alone."""

    hand_indices: list[int]
    object_indices: list[int]
    carried: list[int] = field(default_factory=list)
    resting_since: float | None = None
    grasp_t: float = 0.0
    start: np.ndarray | None = None
    highest: np.ndarray | None = None

    def update(
        self,
        t: float,
        positions: np.ndarray,
        velocities: np.ndarray,
        visible: np.ndarray,
        sizes: np.ndarray | None = None,
    ):
        """Return ("grasp", indices) or ("release", indices) when one happens, else None.

        ``positions`` and ``velocities`` are what the imitator perceives (NaN where it does
        not know). A carried object it does not see is at rest only when it was last seen
        inside the rim of a larger object that it sees at rest (it went into it); otherwise
        the release waits until the imitator looks.
        """
        speed = row_norms(velocities)
        fast = speed > MOVING_SPEED  # NaN (not seen now) is not fast
        hands = positions[self.hand_indices]
        if not self.carried:
            seen_fast = fast & visible.astype(bool)
            moving = [
                i
                for i in self.object_indices
                if seen_fast[i] and np.fmin.reduce(row_norms(hands - positions[i])) < NEAR_HAND
            ]
            if moving:
                self.carried, self.resting_since, self.grasp_t = moving, None, t
                self.start = positions.copy()
                self.highest = positions[:, 2].copy()
                return "grasp", moving
            return None
        assert self.highest is not None
        self.highest = np.fmax(self.highest, positions[:, 2])
        now_moving = [i for i in self.object_indices if fast[i] and i not in self.carried]
        for i in now_moving:  # a structure lifted with the grasped cup joins the carry
            if t - self.grasp_t <= JOIN_S and np.fmin.reduce(row_norms(hands - positions[i])) < NEAR_HAND:
                self.carried.append(i)
        if self.carried and all(self._resting(i, speed, positions, visible, sizes) for i in self.carried):
            self.resting_since = t if self.resting_since is None else self.resting_since
            if t - self.resting_since >= RESTING_S:
                done, self.carried = self.carried, []
                return "release", done
        else:
            self.resting_since = None
        return None

    def _resting(
        self, i: int, speed: np.ndarray, positions: np.ndarray, visible: np.ndarray, sizes: np.ndarray | None
    ) -> bool:
        if visible[i] or sizes is None:
            return bool(speed[i] < RESTING_SPEED)
        for j in self.object_indices:  # gone from view into a larger object that rests
            if j != i and visible[j] and sizes[j] > sizes[i] and speed[j] < RESTING_SPEED:
                if np.hypot(*(positions[i][:2] - positions[j][:2])) < 0.5 * sizes[j]:
                    return True
        return False


class Watcher:
    """Segments a demonstration into actions and links them by the gaze they received.

    Parameters
    ----------
    stimuli
        The imitator's stimulus ids (fixed for the episode).
    kinds
        Their kinds (0 object, 1 hand, 2 agent).
    demonstrator
        The demonstrator's name (its hands are watched).
    vigilance
        The categorical memory's vigilance (the attention-framework paper, n.d., section 2.2).
    """

    def __init__(self, stimuli: tuple[str, ...], kinds: np.ndarray, demonstrator: str, *, vigilance: float) -> None:
        self.stimuli = stimuli
        hands = [i for i, s in enumerate(stimuli) if s.startswith(f"{demonstrator}.hand.")]
        objects = [i for i, k in enumerate(kinds) if int(k) == StimulusKind.OBJECT]
        self.detector = HandEventDetector(hands, objects)
        self.percepts = PerceptMemory(len(stimuli))
        self.objects = objects
        self.stable = StableReadings(objects)  # what is learned, and the sizes segments are judged by
        self.memory = FuzzyART(4, vigilance=vigilance)
        self.segments: list[Segment] = []
        self.dwell: dict[str, float] = {}
        self.ever_fixated: set[str] = set()
        self._settled: tuple[str, bytes, float] | None = None  # an input _learn need not present again
        self._at_rest: list[np.ndarray] = []  # perceived positions on each tick the carried objects rested

    def observe(self, t: float, dt: float, obs: dict) -> None:
        """Take one tick of observation (the imitator's own fixation included)."""
        fixation = int(obs["fixation"]) - 1
        if fixation >= 0:
            fixated = self.stimuli[fixation]
            self.dwell[fixated] = self.dwell.get(fixated, 0.0) + dt
            if int(obs["kinds"][fixation]) == StimulusKind.OBJECT:
                self.ever_fixated.add(fixated)
                colour, size = obs["colours"][fixation], float(obs["sizes"][fixation])
                # only a stable reading is learned: under acuity a foveal one is (it is kept while
                # the object stays in view) and a peripheral one, drawn afresh each tick, is not;
                # under the ideal sight every reading is, so the memory learns as without the test
                if self.stable.unchanged(fixation, colour, size):
                    self._learn(colour, size)
        visible = obs["visible"].astype(bool)
        self.stable.update(obs["colours"], obs["sizes"], visible)
        positions, velocities = self.percepts.update(t, obs["positions"], obs["velocities"], visible)
        event = self.detector.update(t, positions, velocities, visible, obs["sizes"])
        if event is not None and event[0] == "release":
            # averaged where known now: what is forgotten at the release stays so
            settled = np.where(np.isnan(positions), np.nan, mean_positions([*self._at_rest, positions]))
            self._at_rest = []
            self._close_segment(t, {**obs, "positions": positions}, event[1], settled=settled)
        elif self.detector.carried and self.detector.resting_since is not None:
            self._at_rest.append(positions)
        else:
            self._at_rest = []

    def flush(self, t: float, obs: dict) -> None:
        """End of watching: a carry whose objects are still settling when the demonstration
        ends is closed where they lie."""
        if self.detector.carried:
            carried, self.detector.carried = self.detector.carried, []
            positions, _ = self.percepts.update(t, obs["positions"], obs["velocities"], obs["visible"].astype(bool))
            self._close_segment(t, {**obs, "positions": positions}, carried)

    def _learn(self, colour: np.ndarray, size: float) -> None:
        """Present a fixated object to the categorical memory.

        Learning is a deterministic function of the memory's prototypes and the input, so an
        input whose presentation left every prototype as it was (fast learning settles in one
        presentation) would leave them so again: it is not presented again until another
        input has been (the memory learns only through here).
        """
        key = (colour.dtype.str, colour.tobytes(), size)
        if key == self._settled:
            return
        before = self.memory.weights.copy()  # learning updates a prototype in place
        self.memory.learn(object_features(colour.astype(float), size))
        after = self.memory.weights
        self._settled = key if after.shape == before.shape and np.array_equal(after, before) else None

    def _feature(self, obs: dict, i: int) -> np.ndarray:
        return self.stable.features(i, obs["colours"], obs["sizes"])

    def _close_segment(self, t: float, obs: dict, indices: list[int], *, settled: np.ndarray | None = None) -> None:
        """Close the carry of ``indices``: a segment of the largest of them into the object it
        came to rest in, none when it was only jostled. Sizes are judged by their stable
        readings (a peripheral size under acuity may make a cup look larger than the one around
        it) and what rests in what by ``settled``, the positions averaged over the rest that
        ended the carry (a peripheral position is drawn afresh each tick), else by ``obs``'s."""
        sizes = self.stable.sizes(obs["sizes"])
        obs = {**obs, "sizes": sizes}
        judged = obs if settled is None else {**obs, "positions": settled}
        structure = sorted(indices, key=lambda i: float(sizes[i]))
        acting = structure[-1]
        target = self._receiver(judged, acting, set(indices))
        names = [self.stimuli[i] for i in structure]
        lx, ly = obs["positions"][acting][:2]
        seg = Segment(
            acting=self.stimuli[acting],
            structure=names,
            target=self.stimuli[target] if target is not None else None,
            grasp_t=self.detector.grasp_t,
            release_t=t,
            landing=(float(lx), float(ly)),
        )
        det = self.detector
        if det.start is not None and np.isfinite(det.start[acting]).all():
            dx, dy = obs["positions"][acting][:2] - det.start[acting][:2]
            seg.displacement = (float(dx), float(dy))
            assert det.highest is not None
            seg.lifted = bool(det.highest[acting] - det.start[acting][2] > LIFT)
            if not seg.lifted and float(np.hypot(dx, dy)) < JOSTLE:
                return  # knocked by a hand or by a cup dropped into it: no action (the gaze goes on counting)
        # what the action is about: the cup grasped and its goal, with the cups the goal rests in
        # (a look into a nest cannot tell its cups apart)
        gazed = cast(set[str], {seg.acting, seg.target} - {None})
        outer = target
        while outer is not None and (outer := self._receiver(judged, outer, set(indices))) is not None:
            gazed.add(self.stimuli[outer])
        on_objects = sum(v for k, v in self.dwell.items() if k in self._object_ids)
        seg.dwell = sum(self.dwell.get(s, 0.0) for s in gazed)
        seg.strength = seg.dwell / on_objects if on_objects > 0 else 0.0
        if seg.acting in self.ever_fixated:
            seg.acting_category = self.memory.classify(self._feature(obs, acting))
        if target is not None and seg.target in self.ever_fixated:
            seg.target_category = self.memory.classify(self._feature(obs, target))
        self.segments.append(seg)
        self.dwell = {}

    def _receiver(self, obs: dict, acting: int, carried: set[int]) -> int | None:
        """The smallest larger object whose rim the acting object came to rest inside."""
        positions, sizes = obs["positions"], obs["sizes"]
        candidates = [
            i
            for i in self.detector.object_indices
            if i not in carried
            and sizes[i] > sizes[acting]
            and np.hypot(*(positions[i][:2] - positions[acting][:2])) < 0.5 * sizes[i]
        ]
        return min(candidates, key=lambda i: float(sizes[i])) if candidates else None

    @property
    def _object_ids(self) -> set[str]:
        return {self.stimuli[i] for i in self.objects}

    def recovered(self, min_dwell: float, min_share: float = LINK_SHARE) -> list[Segment]:
        """The segments whose precedence link is strong — their objects got at least
        ``min_share`` of the gaze the imitator gave objects during the segment, and at least
        ``min_dwell`` seconds — and whose objects were categorised, in the order they were
        demonstrated. An even spread of attention leaves every link weak (the attention-framework paper, n.d., fig.
        3b)."""
        return [
            s
            for s in self.segments
            if s.strength >= min_share
            and s.dwell >= min_dwell
            and s.acting_category is not None
            and (s.target is None or s.target_category is not None)
        ]
