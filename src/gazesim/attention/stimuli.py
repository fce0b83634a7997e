"""What the attention system reads: the stimuli an agent perceives and its top-down cues.

:class:`Stimuli` is the array bundle of ``docs/architecture.md`` (perception fills the same
fields); :class:`TopDown` carries the cues of the attention-framework paper (n.d.), eq. 4 (gaze following), Natale et
al. (2007) (a target colour) and the task cues a task program uses to steer its own agent's attention.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from enum import IntEnum
from typing import ClassVar, cast

import numpy as np
from numpy.typing import ArrayLike

from gazesim.attention._checks import as_float_array, check_shape

__all__ = ["CONTEXT_POINTS", "StimulusKind", "Stimuli", "TopDown"]

CONTEXT_POINTS = 6
"""N, the context readings around a stimulus (the attention-framework paper, n.d., eq. 2)."""


class StimulusKind(IntEnum):
    """What a stimulus is; hands carry the skin-colour preference (the attention-framework paper, n.d., section 3.2)."""

    OBJECT = 0
    HAND = 1
    AGENT = 2
    LOCATION = 3


def _readonly(arr: np.ndarray) -> np.ndarray:
    arr.setflags(write=False)
    return arr


def _unit_interval(name: str, value, shape: tuple[int | None, ...]) -> np.ndarray:
    arr = as_float_array(name, value)
    check_shape(name, arr, shape)
    if arr.size and (arr.min() < 0.0 or arr.max() > 1.0):
        raise ValueError(f"{name}: expected RGB values in [0, 1], found {arr.min():g}..{arr.max():g}")
    return arr


@dataclass(frozen=True, eq=False)
class Stimuli:
    """The n stimuli one agent perceives at one tick (``docs/architecture.md``).

    Every array is validated and stored as a read-only copy, so the caller's arrays are never
    shared or changed. ``n`` may be 0.

    Parameters
    ----------
    ids : tuple of str, length n
        Stable, unique ids (``cup1``, ``demonstrator.hand.right``, ...).
    kinds : (n,) int
        Values of :class:`StimulusKind`.
    positions, velocities : (n, 3) float
        Centre (m, world frame) and linear velocity (m/s).
    colours : (n, 3) float in [0, 1]
        RGB of the stimulus: the reading at its location (the attention-framework paper, n.d., eq. 1).
    context_colours : (n, 6, 3) float in [0, 1]
        RGB read at the N = 6 contact points around the stimulus (the attention-framework paper, n.d., eq. 2).
    sizes : (n,) float >= 0
        Characteristic size (m).
    visible : (n,) bool
        Inside the field of view and not occluded (the attention-framework paper, n.d., eq. 1).

    Raises
    ------
    ValueError
        Naming the field that has the wrong shape, a NaN, a value out of range or a
        duplicate id.
    """

    ids: tuple[str, ...]
    kinds: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    colours: np.ndarray
    context_colours: np.ndarray
    sizes: np.ndarray
    visible: np.ndarray

    FIELDS: ClassVar[tuple[str, ...]] = (
        "ids",
        "kinds",
        "positions",
        "velocities",
        "colours",
        "context_colours",
        "sizes",
        "visible",
    )

    def __post_init__(self) -> None:
        ids = self._check_ids(self.ids)
        n = len(ids)
        set_ = object.__setattr__
        set_(self, "ids", ids)
        set_(self, "kinds", _readonly(self._check_kinds(self.kinds, n)))
        for name in ("positions", "velocities"):
            arr = as_float_array(name, getattr(self, name))
            check_shape(name, arr, (n, 3))
            set_(self, name, _readonly(arr.copy()))
        set_(self, "colours", _readonly(_unit_interval("colours", self.colours, (n, 3)).copy()))
        context = _unit_interval("context_colours", self.context_colours, (n, CONTEXT_POINTS, 3))
        set_(self, "context_colours", _readonly(context.copy()))
        sizes = as_float_array("sizes", self.sizes)
        check_shape("sizes", sizes, (n,))
        if sizes.size and sizes.min() < 0.0:
            raise ValueError("sizes: expected values >= 0")
        set_(self, "sizes", _readonly(sizes.copy()))
        set_(self, "visible", _readonly(self._check_visible(self.visible, n)))

    @staticmethod
    def _check_ids(ids) -> tuple[str, ...]:
        if isinstance(ids, str) or not isinstance(ids, Iterable):
            raise ValueError(f"ids: expected a sequence of str, got {type(ids).__name__}")
        ids = tuple(ids)
        if not all(isinstance(i, str) for i in ids):
            raise ValueError("ids: expected every id to be a str")
        if len(set(ids)) != len(ids):
            dup = sorted({i for i in ids if ids.count(i) > 1})
            raise ValueError(f"ids: expected unique ids, repeated: {dup}")
        return ids

    @staticmethod
    def _check_kinds(kinds, n: int) -> np.ndarray:
        arr = np.array(kinds)
        check_shape("kinds", arr, (n,))
        if arr.size and (not np.issubdtype(arr.dtype, np.integer)):
            raise ValueError(f"kinds: expected integer StimulusKind values, got dtype {arr.dtype}")
        if arr.size and (arr.min() < 0 or arr.max() > max(StimulusKind)):
            raise ValueError(f"kinds: expected values of StimulusKind (0..{max(StimulusKind)})")
        return arr.astype(np.int8)

    @staticmethod
    def _check_visible(visible, n: int) -> np.ndarray:
        arr = np.array(visible)
        check_shape("visible", arr, (n,))
        if arr.size and arr.dtype != np.bool_:
            if not np.isin(arr, (0, 1)).all():
                raise ValueError("visible: expected booleans (or 0/1)")
        return arr.astype(bool)

    def __len__(self) -> int:
        return len(self.ids)

    @property
    def n(self) -> int:
        """The number of stimuli."""
        return len(self.ids)

    @classmethod
    def trusted(
        cls,
        ids: tuple[str, ...],
        kinds: np.ndarray,
        positions: np.ndarray,
        velocities: np.ndarray,
        colours: np.ndarray,
        context_colours: np.ndarray,
        sizes: np.ndarray,
        visible: np.ndarray,
    ) -> Stimuli:
        """Stimuli from arrays the caller guarantees are valid, without checking or copying.

        For a perception loop that builds fresh arrays of the documented shapes, dtypes and
        ranges every tick (``gazesim.world`` does; its tests check what it returns): the
        checks of the constructor cost about as much as the attention step itself. The arrays
        are made read-only and must not be changed by the caller afterwards.
        """
        for value in (kinds, positions, velocities, colours, context_colours, sizes, visible):
            value.setflags(write=False)
        self = object.__new__(cls)
        # the frozen dataclass's fields, less its per-field object.__setattr__
        self.__dict__.update(
            ids=ids,
            kinds=kinds,
            positions=positions,
            velocities=velocities,
            colours=colours,
            context_colours=context_colours,
            sizes=sizes,
            visible=visible,
        )
        return self

    @classmethod
    def create(
        cls,
        ids: Sequence[str],
        *,
        kinds: ArrayLike,
        positions: ArrayLike,
        colours: ArrayLike,
        context_colours: ArrayLike,
        velocities: ArrayLike | None = None,
        sizes: ArrayLike | None = None,
        visible: ArrayLike | None = None,
    ) -> Stimuli:
        """Build a scene by hand, with defaults for what a static, fully visible scene needs.

        ``context_colours`` may be (n, 6, 3), one reading per stimulus (n, 3), or one
        background colour (3,) for all, broadcast to the six contact points.
        ``velocities`` default to zero, ``sizes`` to 0.08 m, ``visible`` to all True.

        Examples
        --------
        >>> s = Stimuli.create(["cup1", "hand"], kinds=[0, 1], positions=[[0, 0, 0], [0.2, 0, 0]],
        ...                    colours=[[1, 0, 0], [0.9, 0.7, 0.6]], context_colours=[0.5, 0.5, 0.5])
        >>> s.context_colours.shape
        (2, 6, 3)
        """
        n = len(ids)
        ctx = as_float_array("context_colours", context_colours)
        if ctx.shape == (3,):
            ctx = np.broadcast_to(ctx, (n, CONTEXT_POINTS, 3))
        elif ctx.shape == (n, 3):
            ctx = np.broadcast_to(ctx[:, None, :], (n, CONTEXT_POINTS, 3))
        return cls(
            ids=tuple(ids),
            kinds=cast(np.ndarray, kinds),
            positions=cast(np.ndarray, positions),
            velocities=cast(np.ndarray, np.zeros((n, 3)) if velocities is None else velocities),
            colours=cast(np.ndarray, colours),
            context_colours=ctx,
            sizes=cast(np.ndarray, np.full(n, 0.08) if sizes is None else sizes),
            visible=cast(np.ndarray, np.ones(n, bool) if visible is None else visible),
        )

    @classmethod
    def empty(cls) -> Stimuli:
        """No stimuli at all (an agent that sees nothing)."""
        return cls.create(
            (),
            kinds=np.zeros(0, np.int8),
            positions=np.zeros((0, 3)),
            colours=np.zeros((0, 3)),
            context_colours=np.zeros((0, 6, 3)),
        )


def _check_index(name: str, value) -> int | None:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name}: expected an int index or None, got {type(value).__name__}")
    if value < 0:
        raise ValueError(f"{name}={value}: expected an index >= 0")
    return int(value)


@dataclass(frozen=True)
class TopDown:
    """Top-down cues for one tick: the V_T units of the attention-framework paper (n.d.), eq. 4 (each 1 on its
    stimulus).

    Parameters
    ----------
    gaze_index : int or None
        Index of the stimulus at the location the partner fixates (gaze following);
        None when there is no gaze signal.
    target_colour : (3,) array or None
        The colour searched for (Natale et al. 2007, "S_top-down"): the unit's value is
        1 - distance / sqrt(3), so an exact match reads 1.
    named_index : int or None
        The stimulus the partner names (a verbal cue).
    task_indices : tuple of int
        Stimuli a task program cues for its own agent ("the acting cup", "the target cup");
        they share one weight, ``task``.

    Indices are checked against the number of stimuli in :meth:`AttentionSystem.step`.
    """

    gaze_index: int | None = None
    target_colour: np.ndarray | None = None
    named_index: int | None = None
    task_indices: tuple[int, ...] = field(default=())

    def __post_init__(self) -> None:
        object.__setattr__(self, "gaze_index", _check_index("gaze_index", self.gaze_index))
        object.__setattr__(self, "named_index", _check_index("named_index", self.named_index))
        if isinstance(self.task_indices, (int, np.integer)):
            raise ValueError("task_indices: expected a sequence of indices, got a single int")
        cues = tuple(_check_index("task_indices", i) for i in self.task_indices)
        object.__setattr__(self, "task_indices", cues)
        if self.target_colour is not None:
            colour = _unit_interval("target_colour", self.target_colour, (3,))
            object.__setattr__(self, "target_colour", _readonly(colour.copy()))

    def check(self, n: int) -> None:
        """Raise a ValueError naming the cue whose index is not below ``n``."""
        for name, i in (("gaze_index", self.gaze_index), ("named_index", self.named_index)):
            if i is not None and i >= n:
                raise ValueError(f"top_down.{name}={i}: out of range for {n} stimuli")
        for i in self.task_indices:
            if i >= n:
                raise ValueError(f"top_down.task_indices: {i} is out of range for {n} stimuli")

    @classmethod
    def trusted(
        cls, gaze_index: int | None = None, named_index: int | None = None, task_indices: tuple[int, ...] = ()
    ) -> TopDown:
        """Cues from indices the caller guarantees are ints >= 0 (or None), without the
        constructor's checks: for a task loop that builds its cues every tick. Whether they
        are in range is still checked by :meth:`AttentionSystem.step`."""
        self = object.__new__(cls)
        self.__dict__.update(
            gaze_index=gaze_index, target_colour=None, named_index=named_index, task_indices=task_indices
        )
        return self

    @classmethod
    def from_ids(
        cls,
        stimuli: Stimuli,
        *,
        gaze: str | None = None,
        named: str | None = None,
        task: Iterable[str] = (),
        target_colour: ArrayLike | None = None,
    ) -> TopDown:
        """The same cues given by stimulus id instead of index."""
        index = {s: i for i, s in enumerate(stimuli.ids)}

        def find(name: str, sid: str | None) -> int | None:
            if sid is None:
                return None
            if sid not in index:
                raise ValueError(f"{name}={sid!r}: no such stimulus id")
            return index[sid]

        cues = cast(tuple[int, ...], tuple(find("task", s) for s in task))
        return cls(find("gaze", gaze), cast(np.ndarray | None, target_colour), find("named", named), cues)
