"""Inhibition of return: the inhibitory unit of the attention-framework paper (n.d.), eq. 6 and the object-based IOR of
Natale et al. (2007).

Eq. 6, as we read it (the OCR copy garbles it): while unit i wins,

    V_I(t) = (exp(t / f(V_SA) - a) - b) * V_SA,

t the time since it began to win. "Starts at 0" gives b = e^-a; the curve reaches V_SA (and
shunts the saliency unit) at t* = f(V_SA) (a + ln(1 + e^-a)). We take
f(V) = hold_time_s * V / (a + ln(1 + e^-a)), so that t* = hold_time_s * V_SA: a unit of
saliency V is held for hold_time_s * V seconds, and a more salient winner holds longer
("the larger the value of the saliency winner unit, the longer it will stay active"). Past t*
the inhibition stays at V_SA, its maximum. Reaching it "shunts down the salient unit": the
:class:`~gazesim.attention.AttentionSystem` shuts the winner down at the tick it gets there
(it cannot win that tick, whatever its drive), so every winner is released at t*, even one
that out-drives all others by more than the inhibition can take away. Once the unit loses,
V_I <- tau V_I per step with tau = 2^(-dt / half_life_s), so the decay per second does not
depend on the control rate.
A unit that wins again with inhibition I0 left climbs the same curve from I0 to V_SA
(see :func:`inhibition_rise`).
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numpy.typing import ArrayLike

from gazesim.attention._checks import as_float_array, check_non_negative, check_positive, check_shape

__all__ = [
    "ObjectIOR",
    "inhibition_decay",
    "inhibition_rise",
    "shunt_time",
    "update_inhibition",
]


def _peak(a: float) -> float:
    """x* = a + ln(1 + e^-a): where exp(x - a) - e^-a reaches 1."""
    return a + math.log1p(math.exp(-a))


def _rise_args(saliency: ArrayLike, hold_time_s: float, a: float) -> tuple[np.ndarray, float, float]:
    v = as_float_array("saliency", saliency)
    if v.size and (v.min() < 0.0 or v.max() > 1.0):
        raise ValueError("saliency: expected values in [0, 1] (outputs of eq. 4)")
    return v, check_positive("hold_time_s", hold_time_s), check_positive("a", a)


def shunt_time(saliency: ArrayLike, *, hold_time_s: float) -> np.ndarray:
    """t*, the time a winner of saliency V_SA takes to be shunted: hold_time_s * V_SA (eq. 6)."""
    v = as_float_array("saliency", saliency)
    return check_positive("hold_time_s", hold_time_s) * v


def inhibition_rise(
    elapsed: ArrayLike, saliency: ArrayLike, *, onset: ArrayLike = 0.0, hold_time_s: float, a: float
) -> np.ndarray:
    """The inhibition of a winning unit after ``elapsed`` seconds of winning (the attention-framework paper, n.d., eq.
    6).

    V_I = I0 + (V - I0) * min(exp(t / f(V) - a) - e^-a, 1),  f(V) = hold_time_s V / (a + ln(1 +
    e^-a)): I0 at t = 0, V at t* = hold_time_s * V, and V after. With I0 = 0 this is eq. 6; a
    unit that wins again before its inhibition has decayed starts the curve from the
    inhibition it has left (``onset``) instead of jumping back to 0, and is held for t* again.

    Parameters
    ----------
    elapsed : array >= 0, s
    saliency : array in [0, 1], V_SA (broadcast with ``elapsed``)
    onset : array >= 0, I0
        The unit's inhibition when it began to win.
    hold_time_s : float > 0
    a : float > 0
        Shape: larger a keeps the inhibition low for longer, then rises more steeply.

    Examples
    --------
    A winner of saliency 0.5 with hold_time_s = 1 is shunted at t* = 0.5 s:

    >>> inhibition_rise([0.0, 0.25, 0.4, 0.5, 0.6], 0.5, hold_time_s=1.0, a=3.0).round(3)
    array([0.   , 0.089, 0.26 , 0.5  , 0.5  ])
    """
    t = as_float_array("elapsed", elapsed)
    if t.size and t.min() < 0.0:
        raise ValueError("elapsed: expected times >= 0")
    v, hold, a = _rise_args(saliency, hold_time_s, a)
    i0 = as_float_array("onset", onset)
    if i0.size and i0.min() < 0.0:
        raise ValueError("onset: expected inhibition values >= 0")
    x = np.divide(t * _peak(a), hold * v, out=np.full(np.broadcast(t, v).shape, np.inf), where=v > 0)
    rise = np.where(x >= _peak(a), 1.0, np.exp(np.minimum(x, _peak(a)) - a) - math.exp(-a))
    return i0 + (v - i0) * rise


def inhibition_decay(inhibition: ArrayLike, dt: float, *, half_life_s: float) -> np.ndarray:
    """V_I <- tau V_I with tau = 2^(-dt / half_life_s): the losers' branch of eq. 6.

    Examples
    --------
    >>> inhibition_decay([0.8, 0.0], 0.5, half_life_s=0.5)
    array([0.4, 0. ])
    """
    inh = as_float_array("inhibition", inhibition)
    if inh.size and inh.min() < 0.0:
        raise ValueError("inhibition: expected values >= 0")
    dt = check_non_negative("dt", dt)
    return inh * 2.0 ** (-dt / check_positive("half_life_s", half_life_s))


def update_inhibition(
    inhibition: ArrayLike,
    saliency: ArrayLike,
    winner: int,
    elapsed: float,
    dt: float,
    *,
    onset: float = 0.0,
    hold_time_s: float,
    a: float,
    half_life_s: float,
) -> np.ndarray:
    """One step of eq. 6 for all units: the winner rises along the curve, the others decay.

    Parameters
    ----------
    inhibition : (n,) array >= 0
        V_I at the previous step.
    saliency : (n,) array in [0, 1]
        V_SA at this step.
    winner : int
        The index of the winning unit (-1: none).
    elapsed : float >= 0
        The time the winner has been winning, including this step (s).
    dt : float >= 0
        The time since the previous step (s).
    onset : float >= 0
        The winner's inhibition when it began to win.

    Returns
    -------
    (n,) array, a new array (the input is not changed).
    """
    inh = as_float_array("inhibition", inhibition)
    check_shape("inhibition", inh, (None,))
    v = as_float_array("saliency", saliency)
    check_shape("saliency", v, (len(inh),))
    if not -1 <= winner < len(inh):
        raise ValueError(f"winner={winner}: out of range for {len(inh)} units")
    out = inhibition_decay(inh, dt, half_life_s=half_life_s)
    if winner >= 0:
        out[winner] = inhibition_rise(elapsed, v[winner], onset=onset, hold_time_s=hold_time_s, a=a)
    return out


class ObjectIOR:
    """Object-based inhibition of return (Natale et al. 2007, "(2) IOR").

    A first-in first-out list of the last ``capacity`` (5 in Natale et al. (2007), after Wolfe 2003) fixated
    stimuli with the colour and position they had when last fixated. Natale et al. (2007) inhibit a stimulus
    only while it "presents the same colour that is stored in the list; in case the object
    moves or its colour changes, it becomes available for fixation".

    How it gates eq. 6 (our choice; Natale et al. (2007) have no eq. 6 and the attention-framework paper (n.d.) no
    list): the list *releases* inhibition. When a listed stimulus is seen with a colour farther than
    ``colour_tolerance`` (RGB distance) from its record, or farther than
    ``move_tolerance_m`` from its recorded position, its record is dropped and its eq. 6
    inhibition is reset to 0. A stimulus that merely falls off the end of the list keeps its
    decaying eq. 6 memory: with seven stimuli and five records, releasing those too would let
    the oldest record always out-compete the least salient object, which then would never be
    visited (against behaviours 3 and 4 of docs/attention.md, "Behaviours the model must show").

    The records are kept in one preallocated (capacity, 6) array, and the per-tick check of
    :meth:`released` is compiled (:func:`_ior_status`), deciding exactly as numpy's
    ``d @ d > tol`` would.
    """

    def __init__(self, capacity: int = 5, *, colour_tolerance: float = 0.05, move_tolerance_m: float = 0.1) -> None:
        if isinstance(capacity, bool) or not isinstance(capacity, (int, np.integer)) or capacity < 0:
            raise ValueError(f"capacity={capacity!r}: expected an int >= 0")
        self.capacity = int(capacity)
        self.colour_tolerance = check_non_negative("colour_tolerance", colour_tolerance)
        self.move_tolerance_m = check_positive("move_tolerance_m", move_tolerance_m)
        self.clear()

    def __len__(self) -> int:
        return len(self._ids)

    def __contains__(self, sid: object) -> bool:
        return sid in self._ids

    @property
    def ids(self) -> tuple[str, ...]:
        """The listed stimuli, oldest first."""
        return tuple(self._ids)

    @property
    def colours(self) -> np.ndarray:
        """(len, 3) the colour recorded for each listed stimulus, oldest first (a copy)."""
        return self._records[: len(self._ids), :3].copy()

    @property
    def positions(self) -> np.ndarray:
        """(len, 3) the position recorded for each listed stimulus, oldest first (a copy)."""
        return self._records[: len(self._ids), 3:].copy()

    def clear(self) -> None:
        """Forget every record."""
        self._ids: list[str] = []
        # row k: the colour (3) and position (3) recorded for self._ids[k]; rows past the list are unused
        self._records = np.zeros((self.capacity, 6))
        self._rows = np.zeros(self.capacity, dtype=np.int64)  # scratch: each record's row in a call's arrays
        self._status = np.zeros(self.capacity, dtype=np.int8)  # scratch: what the kernel found per record

    def record(self, sid: str, colour: np.ndarray, position: np.ndarray) -> None:
        """Note that ``sid`` is fixated now: refresh its record and move it to the newest end."""
        if self.capacity == 0:
            return
        c, p = _row(colour), _row(position)
        n = len(self._ids)
        if n and self._ids[-1] == sid:  # the focus held: refresh in place
            _store(self._records, n - 1, c, p)
            return
        ids = self._ids
        # the row that leaves: sid's old record, else the oldest when the list is full
        gone = ids.index(sid) if sid in ids else (0 if n == self.capacity else -1)
        if gone >= 0:
            del ids[gone]
        ids.append(sid)
        _push(self._records, n, gone, c, p)

    def released(
        self,
        index: dict[str, int],
        colours: np.ndarray,
        positions: np.ndarray,
        visible: np.ndarray,
        *,
        skip: str | None = None,
    ) -> list[int]:
        """Indices of listed stimuli whose colour changed or which moved; their records go.

        ``index`` maps the present stimuli's ids to their rows in ``colours``, ``positions``
        and ``visible``; listed stimuli that are absent or not visible (whose readings say
        nothing) are kept for when they are seen again, and so is ``skip`` (the stimulus
        being fixated, whose record is refreshed at every tick).
        """
        ids = self._ids
        if not ids:
            return []
        rows, status = self._rows, self._status
        get, n_rows, in_range = index.get, len(visible), True
        for k, sid in enumerate(ids):
            i = None if sid == skip else get(sid)
            if i is None:
                rows[k] = -1
            else:
                in_range = in_range and 0 <= i < n_rows
                rows[k] = i
        tol_c, tol_p = self.colour_tolerance**2, self.move_tolerance_m**2
        if in_range and colours.dtype is _F64 and positions.dtype is _F64 and visible.dtype is _BOOL:
            flagged = _ior_status(
                rows, len(ids), self._records, colours, positions, visible, tol_c, tol_p, _MARGIN, status
            )
            if not flagged:
                return []
        else:  # other dtypes or rows: every seen record is decided by numpy below
            for k, sid in enumerate(ids):
                i = get(sid)
                status[k] = _KEEP if i is None or sid == skip or not visible[i] else _UNDECIDED
                rows[k] = -1 if i is None else i
        out, drop = [], []
        for k in range(len(ids)):
            s, i = status[k], int(rows[k])
            if s == _KEEP:
                continue
            if (
                s == _RELEASE
                or _beyond(colours[i], self._records[k, :3], tol_c)
                or _beyond(positions[i], self._records[k, 3:], tol_p)
            ):
                out.append(i)
                drop.append(k)
        if drop:
            keep = [k for k in range(len(ids)) if k not in drop]
            self._ids = [ids[k] for k in keep]
            self._records[: len(keep)] = self._records[keep]
        return out


_F64 = np.dtype(np.float64)
_BOOL = np.dtype(np.bool_)
_KEEP, _RELEASE, _UNDECIDED = 0, 1, 2  # what :func:`_ior_status` finds for a record


def _row(value) -> np.ndarray:
    """A recorded colour or position as a (3,) float64 array."""
    if type(value) is np.ndarray and value.dtype is _F64 and value.shape == (3,):
        return value
    return np.asarray(value, dtype=np.float64).reshape(3)


@numba.njit(cache=True, nogil=True)
def _store(records: np.ndarray, k: int, colour: np.ndarray, position: np.ndarray) -> None:  # pragma: no cover
    """Row ``k`` of the IOR records: ``colour`` then ``position``."""
    for j in range(3):
        records[k, j] = colour[j]
        records[k, 3 + j] = position[j]


@numba.njit(cache=True, nogil=True)
def _verdict(
    now: np.ndarray, i: int, records: np.ndarray, k: int, base: int, tol: float, margin: float
) -> int:  # pragma: no cover - compiled
    """1 when d @ d > tol for d = now[i] - records[k, base : base + 3], 0 when not, 2 when the
    sum lies within ``margin`` (relative) of ``tol``."""
    d0 = now[i, 0] - records[k, base]
    d1 = now[i, 1] - records[k, base + 1]
    d2 = now[i, 2] - records[k, base + 2]
    sq = d0 * d0 + d1 * d1 + d2 * d2
    if sq > tol * (1.0 + margin):
        return 1
    if sq < tol * (1.0 - margin):
        return 0
    return 2


@numba.njit(cache=True, nogil=True)
def _push(records: np.ndarray, n: int, gone: int, colour: np.ndarray, position: np.ndarray) -> None:  # pragma: no cover
    """Drop row ``gone`` (-1: none) of the first ``n`` records, moving the later ones up, and
    store ``colour`` and ``position`` after the rest."""
    if gone >= 0:
        for k in range(gone, n - 1):
            for j in range(6):
                records[k, j] = records[k + 1, j]
        n -= 1
    _store(records, n, colour, position)


@numba.njit(cache=True, nogil=True)
def _ior_status(
    rows: np.ndarray,
    n: int,
    records: np.ndarray,
    colours: np.ndarray,
    positions: np.ndarray,
    visible: np.ndarray,
    tol_c: float,
    tol_p: float,
    margin: float,
    status: np.ndarray,
) -> int:  # pragma: no cover - compiled
    """For each of the ``n`` records, whose stimulus is row ``rows[k]`` (-1: absent or
    skipped) of ``colours``, ``positions`` and ``visible``: ``_KEEP`` when it is not seen or
    neither its colour nor its position moved past its tolerance, ``_RELEASE`` when one did,
    and ``_UNDECIDED`` when a squared distance lies within ``margin`` (relative) of its
    tolerance, where numpy's summation order must decide (see :func:`_beyond`). Returns
    how many records are not ``_KEEP``."""
    flagged = 0
    for k in range(n):
        i = rows[k]
        status[k] = 0
        if i < 0 or not visible[i]:
            continue
        colour = _verdict(colours, i, records, k, 0, tol_c, margin)
        status[k] = colour if colour == 1 else max(colour, _verdict(positions, i, records, k, 3, tol_p, margin))
        flagged += status[k] != 0
    return flagged


_MARGIN = 1e-9  # relative; far above the few ulps by which two summation orders can differ


def _beyond(now: np.ndarray, recorded: np.ndarray, tol: float) -> bool:
    """``d @ d > tol`` for d = now - recorded, as numpy computes it."""
    d = now - recorded
    return bool(d @ d > tol)
