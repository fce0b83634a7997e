"""One agent's attention: features, saliency, winner-take-all and inhibition, tick by tick.

Per tick (time t, dt since the previous tick):

1. The drive of each stimulus, sum_j w_j V_j (the attention-framework paper, n.d., eq. 4 without inhibition), from the
   contrast units (eq. 1-3) and the top-down units.
2. Object-based IOR (Natale et al. 2007) releases listed stimuli whose colour changed or which moved.
3. Saliency V_SA = F(drive - g V_I) with the previous tick's V_I (V_SA and V_I depend on each
   other; the lag of one tick breaks the loop). While the winner's inhibitory unit is still
   charging (t < t*), eq. 4 sees no inhibition for it: its rising inhibition acts when it
   reaches V_SA and shunts the unit, at t* (within the tick that crosses t*). So a winner
   holds the focus for t* = hold_time_s * V_SA unless another stimulus becomes more salient
   than it (a hand starts to move, the partner looks elsewhere), and "a more salient winner
   holds longer" (eq. 6). Strict eq. 5 with a rising V_I would switch between two equal
   hands at every tick.
   The shunt "shuts down the salient unit" (the attention-framework paper, n.d.): at the tick it happens the unit's
   output is 0 and it cannot win, however far its drive exceeds the others' (with
   ``inhibition_gain`` 0 there is no inhibition and no shunt). From the next tick on only its
   decaying V_I holds it off (eq. 4), so a unit that out-drives every other by more than
   g V_I wins back at once: the focus leaves it for one tick every t*.
4. Winner-take-all over the visible stimuli (eq. 5), the current winner keeping ties; a
   shunted winner is not eligible, and with nothing else visible no stimulus wins that tick.
5. Eq. 6: the winner's inhibition climbs the curve from where it stood when it won (see
   :func:`~gazesim.attention.inhibition_rise`), the others' decays by 2^(-dt / half_life).

State is keyed by stimulus id, so stimuli may come and go between ticks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.special import expit

from gazesim.attention.config import AttentionConfig
from gazesim.attention.features import F0, F1, MAX_COLOUR_DISTANCE, _colour_contrast, _contrast_drive, _motion_contrast
from gazesim.attention.inhibition import ObjectIOR, _peak
from gazesim.attention.selection import _saliency_winner, select
from gazesim.attention.stimuli import Stimuli, StimulusKind, TopDown

__all__ = ["AttentionSystem", "Fixation"]

_KINDS = tuple(StimulusKind)
_HAND = np.array(int(StimulusKind.HAND), np.int8)  # 0-d: cheaper to compare with than a Python int
_F64 = np.dtype(np.float64)
_FORGET = 1e-9  # inhibition below this is dropped from the memory of absent stimuli


@dataclass(frozen=True, eq=False)
class Fixation:
    """What one agent attends at one tick.

    Attributes
    ----------
    index : int
        Row of the winner in the stimuli, -1 when nothing is visible (or the only visible
        stimulus is being shut down at this tick).
    target : str
        The winner's id, or ``"none"``.
    kind : StimulusKind or None
    saliency : float
        The winner's V_SA (eq. 4); 0.0 when there is no winner.
    saliencies, inhibition : (n,) arrays
        V_SA and V_I of every stimulus (read-only, new at every tick).
    point : (3,) array
        The fixated point (the winner's position); NaN when there is no winner.
    t : float
        The tick's time (s).
    """

    index: int
    target: str
    kind: StimulusKind | None
    saliency: float
    saliencies: np.ndarray
    inhibition: np.ndarray
    point: np.ndarray
    t: float

    @property
    def target_kind(self) -> str:
        """``object``, ``hand``, ``agent``, ``location`` or ``none`` (the timeline's column)."""
        return "none" if self.kind is None else self.kind.name.lower()


class AttentionSystem:
    """The attention system of one agent (the attention-framework paper, n.d., section 3; its IOR after Natale et al.
    2007).

    Parameters
    ----------
    config : AttentionConfig, optional
        Default ``AttentionConfig()`` (the ``gaze`` condition's settings).
    rng : numpy.random.Generator, optional
        Used only with ``tie_break="random"``; default ``numpy.random.default_rng(0)``.

    Examples
    --------
    >>> from gazesim.attention import Stimuli
    >>> scene = Stimuli.create(["cup", "hand"], kinds=[0, 1], positions=[[0, 0, 0], [0.3, 0, 0]],
    ...                        colours=[[0.8, 0.1, 0.1], [0.9, 0.7, 0.6]],
    ...                        context_colours=[0.5, 0.45, 0.4])
    >>> system = AttentionSystem(AttentionConfig(preset="no-gaze"))
    >>> system.step(scene, 0.0).target
    'hand'
    """

    def __init__(self, config: AttentionConfig | None = None, *, rng: np.random.Generator | None = None):
        self.config = AttentionConfig() if config is None else config
        if rng is not None and not isinstance(rng, np.random.Generator):
            raise ValueError(f"rng: expected a numpy.random.Generator, got {type(rng).__name__}")
        c = self.config
        self.weights = c.weights
        self._rng = (rng or np.random.default_rng(0)) if c.tie_break == "random" else None
        w = self.weights
        self._w = (w.colour, w.motion, w.skin * F0, w.skin * F1, w.gaze, w.target_colour, w.verbal, w.task)
        self._scale = c.speed_scale_m_s
        self._w_bottom_up = np.array(self._w[:4])  # colour, motion, skin off and on a visible hand
        self._hold, self._a, self._peak = c.hold_time_s, c.rise_shape, _peak(c.rise_shape)
        self._ea = math.exp(-c.rise_shape)
        self._half, self._gain = c.inhibition_half_life_s, c.inhibition_gain
        self._ior = ObjectIOR(
            c.ior_capacity, colour_tolerance=c.ior_colour_tolerance, move_tolerance_m=c.ior_move_tolerance_m
        )
        self.reset()

    def reset(self) -> None:
        """Forget everything: time, inhibition, the focus and the IOR list."""
        self._t: float | None = None
        self._ids: tuple[str, ...] = ()
        self._index: dict[str, int] = {}
        self._inh = np.zeros(0)
        self._away: dict[str, tuple[float, float]] = {}  # absent id -> (V_I, time of that value)
        self._focus: str | None = None
        self._elapsed = 0.0  # s the focus has been winning, on the eq. 6 curve
        self._onset = 0.0  # the focus's V_I when it won
        self._shunted = False
        self._ior.clear()

    @property
    def focus(self) -> str | None:
        """The id of the current winner, or None."""
        return self._focus

    def step(self, stimuli: Stimuli, t: float, top_down: TopDown | None = None) -> Fixation:
        """Attend for one tick at time ``t`` (s, non-decreasing); see the module docstring.

        Raises
        ------
        ValueError
            When ``t`` is not finite or goes back in time, or a top-down index is out of range.
        """
        if not isinstance(stimuli, Stimuli):
            raise ValueError(f"stimuli: expected a Stimuli, got {type(stimuli).__name__}")
        if top_down is not None and not isinstance(top_down, TopDown):
            raise ValueError(f"top_down: expected a TopDown or None, got {type(top_down).__name__}")
        t_prev = self._t
        dt = self._advance(t)
        assert self._t is not None
        inh = self._align(stimuli, self._t if t_prev is None else t_prev)
        drive = self._drive(stimuli, top_down)
        if len(self._ior):
            released = self._ior.released(
                self._index, stimuli.colours, stimuli.positions, stimuli.visible, skip=self._focus
            )
            if released:
                inh = inh.copy()
                inh[released] = 0.0
        focus = self._index.get(self._focus, -1) if self._focus is not None else -1
        inh, seen, shunted_now = self._charge(focus, inh, drive, dt)
        s, winner = self._saliency_winner(
            drive, seen, stimuli.visible, focus if shunted_now and self._gain else -1, focus
        )
        new = inh * 2.0 ** (-dt / self._half) if dt > 0.0 else inh.copy()
        if shunted_now and winner != focus:
            new[focus] = inh[focus]  # shunted within this tick: it starts decaying from V_SA
        if winner >= 0:
            new[winner] = self._win(winner == focus, float(inh[winner]), float(s[winner]), dt)
            self._ior.record(stimuli.ids[winner], stimuli.colours[winner], stimuli.positions[winner])
        self._focus = stimuli.ids[winner] if winner >= 0 else None
        new.setflags(write=False)
        s.setflags(write=False)
        self._inh = new
        return self._fixation(stimuli, winner, s, new)

    def _advance(self, t: float) -> float:
        t = float(t)
        if not math.isfinite(t):
            raise ValueError(f"t={t}: expected a finite time in seconds")
        if self._t is not None and t < self._t:
            raise ValueError(f"t={t}: time went back (previous step at t={self._t})")
        dt = 0.0 if self._t is None else t - self._t
        self._t = t
        return dt

    def _align(self, stimuli: Stimuli, t_prev: float) -> np.ndarray:
        """Last tick's V_I in the order of ``stimuli`` (0 for new ids, decayed for returning)."""
        ids = stimuli.ids
        if ids is self._ids or ids == self._ids:
            return self._inh
        old = dict(zip(self._ids, self._inh.tolist()))
        values = np.zeros(len(ids))
        for i, sid in enumerate(ids):
            if sid in old:
                values[i] = old.pop(sid)
            elif sid in self._away:
                value, since = self._away.pop(sid)
                values[i] = value * 2.0 ** (-(t_prev - since) / self._half)
        for sid, value in old.items():  # gone from view: remember when, to decay on return
            if value > _FORGET:
                self._away[sid] = (value, t_prev)
        half = self._half
        self._away = {k: v for k, v in self._away.items() if v[0] * 2.0 ** ((v[1] - t_prev) / half) > _FORGET}
        self._ids, self._index = ids, {sid: i for i, sid in enumerate(ids)}
        return values

    def _drive(self, stimuli: Stimuli, top_down: TopDown | None) -> np.ndarray:
        """sum_j w_j V_j of eq. 4 for every stimulus (the inhibition comes later)."""
        wg, wt, wv, wk = self._w[4:]
        vis = stimuli.visible
        colours, context, velocities = stimuli.colours, stimuli.context_colours, stimuli.velocities
        if colours.dtype is _F64 and context.dtype is _F64 and velocities.dtype is _F64:
            drive = np.empty(len(vis))
            _contrast_drive(colours, context, velocities, stimuli.kinds, vis, self._scale, self._w_bottom_up, drive)
        else:  # other float dtypes: numpy's arithmetic in their precision
            colour = _colour_contrast(colours, context, vis)
            motion = _motion_contrast(velocities, vis, self._scale)
            hands = (stimuli.kinds == _HAND) & vis
            drive = colour * self._w[0]
            drive += motion * self._w[1]
            drive += np.where(hands, self._w[3], self._w[2])
        if top_down is None:
            return drive
        top_down.check(len(stimuli))
        if top_down.gaze_index is not None:
            drive[top_down.gaze_index] += wg
        if top_down.target_colour is not None:
            d = np.sqrt(((stimuli.colours - top_down.target_colour) ** 2).sum(axis=1))
            drive += wt * (1.0 - d / MAX_COLOUR_DISTANCE) * vis
        if top_down.named_index is not None:
            drive[top_down.named_index] += wv
        for i in set(top_down.task_indices):
            drive[i] += wk
        return drive

    def _charge(self, focus: int, inh: np.ndarray, drive: np.ndarray, dt: float):
        """The inhibition eq. 4 sees: none for a charging winner, V_SA once it is shunted.

        A winner whose curve reaches V_SA within this tick (elapsed + dt >= t*) is shunted
        now (and shut down by :meth:`step`), so a fixation lasts t* rounded up to a whole
        tick, at any control rate.
        """
        if focus < 0 or self._shunted:
            return inh, inh, False
        v = 1.0 / (1.0 + math.exp(-float(drive[focus])))
        if self._elapsed + dt >= self._hold * v:
            inh = inh.copy()
            inh[focus], self._shunted = v, True
            return inh, inh, True
        seen = inh.copy()  # inh itself is left as it is (it may be last tick's read-only V_I)
        seen[focus] = 0.0
        return inh, seen, False

    def _saliency_winner(
        self, drive: np.ndarray, seen: np.ndarray, visible: np.ndarray, shut: int, focus: int
    ) -> tuple[np.ndarray, int]:
        """V_SA of every stimulus (eq. 4) and the winner (eq. 5, -1: none); ``shut`` (-1:
        none) is shut down: it reads 0 and cannot win this tick, whatever its drive."""
        if self._rng is None and drive.dtype is _F64 and seen.dtype is _F64:
            s = np.empty(len(drive))
            return s, _saliency_winner(drive, seen, float(self._gain), visible, shut, focus, s)
        s = (drive - (seen if self._gain == 1.0 else self._gain * seen)) if self._gain else drive
        expit(s, out=s)
        eligible = visible
        if shut >= 0:
            s[shut] = 0.0
            eligible = eligible.copy()
            eligible[shut] = False
        return s, select(s, eligible, focus, self._rng)

    def _win(self, held: bool, inhibition: float, v: float, dt: float) -> float:
        """Eq. 6 for the winner (see :func:`inhibition_rise`): its new V_I; advances the clock."""
        if held:
            self._elapsed += dt
        else:
            self._elapsed, self._onset, self._shunted = 0.0, inhibition, False
        x = self._elapsed * self._peak / (self._hold * v) if v > 0.0 else math.inf
        if x >= self._peak:
            self._shunted = True
            return v
        return self._onset + (v - self._onset) * (math.exp(x - self._a) - self._ea)

    def _fixation(self, stimuli: Stimuli, i: int, s: np.ndarray, inh: np.ndarray) -> Fixation:
        assert self._t is not None
        # Fixation's own __init__, less the frozen dataclass's per-field object.__setattr__
        fixation = object.__new__(Fixation)
        if i < 0:
            fixation.__dict__.update(
                index=-1,
                target="none",
                kind=None,
                saliency=0.0,
                saliencies=s,
                inhibition=inh,
                point=np.full(3, np.nan),
                t=self._t,
            )
        else:
            fixation.__dict__.update(
                index=i,
                target=stimuli.ids[i],
                kind=_KINDS[stimuli.kinds[i]],
                saliency=float(s[i]),
                saliencies=s,
                inhibition=inh,
                point=stimuli.positions[i].copy(),
                t=self._t,
            )
        return fixation
