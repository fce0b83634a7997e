"""The object model of Natale et al. (2007) ("Learning about Objects", eq. 15-18; Natale et al. (2005), section V, eq.
4-6).

An object is a collection of proto-objects (blobs) around a central one. While the robot holds
the object and fixates it, each training frame is one observation: the fixated central blob
B_c, the parts (the valid blobs of the held object adjacent to it, the local measurements M_i
of eq. 16: "B_i given B_c and B_i adjacent to B_c"; a blob of B_c's own hue is B_c in another
shade, not a part) and the background (the valid blobs that are not the held object, by depth
when the caller knows it; without, Natale et al.'s (2007) "the blobs not adjacent to the central
blob"). The held object's blobs that do not touch B_c are neither. Natale et al. (2007) assume
B_c "constant across fixations of the same object"; the model's B_c is the colour prototype
most often central, and the frames that fixated another part are left out.

Blobs are identified across frames by colour: each blob is assigned to the nearest *colour
prototype* within ``colour_tolerance`` (a new prototype otherwise). The colours are the blobs'
mean RGB, compared up to shading (a face lit less brightly has the same chromaticity, darker):
the feature (:func:`colour_feature`) is the balanced opponent pair (R - G, Y - B) divided by
the brightness, and a weak log-brightness term, so a pale khaki is not the grey floor and a
dark wheel is not a shadow-free grey. Natale et al. (2007) do not say how blobs are matched across frames.
For each prototype j the model counts the frames in which a blob of it was a part (beside
B_c) and the frames in which one was beside a background blob of another hue (the same pair,
measured off the object); with n training frames, Lidstone's law of succession for this
two-valued event (eq. 17, v = 2, lambda = 1 / n after Kohavi et al.) gives

    P(M_j | O)  = (count_adjacent_j + lambda) / (n + 2 lambda),
    P(M_j | ~O) = (count_apart_j + lambda) / (n + 2 lambda).

At a fixation, with the measurements independent (Natale et al. 2007) and P(O) = P(~O) = 0.5 (eq. 15),

    P(O | M_1..M_k) = prod P(M_i | O) / (prod P(M_i | O) + prod P(M_i | ~O)),

over the distinct prototypes seen adjacent to the fixated blob (colours never seen in training
and B_c's own hue left out); the object is detected when
this exceeds ``threshold`` and the fixated blob itself matches the model's central colour (the
model is of pairs with *that* B_c: Natale et al. (2007) assume "B_c constant across fixations"). Figure-ground
segmentation (eq. 18): an adjacent blob belongs to the object when P(B_i | B_c, adjacent),
approximated by P(M_j | O), exceeds 0.5.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["Match", "ObjectModel", "colour_feature"]

CHROMA_WEIGHT = 4.0
BRIGHTNESS_WEIGHT = 0.35


def colour_feature(rgb: ArrayLike) -> np.ndarray:
    """(n, 3): 4 (R - G) / S, 4 ((R + G) / 2 - B) / S and 0.35 ln((S / 3 + 10) / 128), S = R + G + B.

    RGB on the 0-255 scale. The first two are the balanced opponent channels of Natale et al.'s (2007) retina
    (R+G- and B+Y- without the achromatic part the unbalance adds) per unit of brightness;
    the third is the brightness, compressed.

    Examples
    --------
    Two shades of one red are close; the table's tan and a pale khaki are not:

    >>> f = colour_feature([[220.0, 40.0, 40.0], [150.0, 27.0, 27.0], [158.0, 122.0, 84.0], [179.0, 168.0, 143.0]])
    >>> round(float(np.linalg.norm(f[0] - f[1])), 2), round(float(np.linalg.norm(f[2] - f[3])), 2)
    (0.12, 0.49)
    """
    c = np.asarray(rgb, dtype=np.float64)
    total = np.maximum(c.sum(axis=-1), 1.0)
    rg = (c[..., 0] - c[..., 1]) / total
    yb = (0.5 * (c[..., 0] + c[..., 1]) - c[..., 2]) / total
    light = np.log((total / 3.0 + 10.0) / 128.0)
    return np.stack([CHROMA_WEIGHT * rg, CHROMA_WEIGHT * yb, BRIGHTNESS_WEIGHT * light], axis=-1)


def _colours(name: str, value: ArrayLike) -> np.ndarray:
    c = np.asarray(value, dtype=np.float64)
    if c.ndim != 2 or c.shape[1] != 3 or not np.isfinite(c).all():
        raise ValueError(f"{name}: expected finite (n, 3) colours, got shape {c.shape}")
    return c


def _mask(name: str, value: ArrayLike | None, n: int, default: bool) -> np.ndarray:
    if value is None:
        return np.full(n, default)
    m = np.asarray(value)
    if m.shape != (n,) or m.dtype != np.bool_:
        raise ValueError(f"{name}: expected a ({n},) bool array, got {m.dtype} {m.shape}")
    return m


@dataclass(frozen=True)
class _Frame:
    """One training frame: B_c's prototype, the parts beside it, the prototypes seen beside a
    background blob."""

    centre: int
    parts: frozenset[int]
    beside: frozenset[int]


def _lidstone(counts: np.ndarray, prototypes: ArrayLike, n: int) -> np.ndarray:
    """Lidstone's law of succession for a two-valued event, lambda = 1 / n (Natale et al. 2007, eq. 17)."""
    j = np.asarray(prototypes, dtype=np.int64)
    if np.any(j >= len(counts)):
        raise ValueError(f"prototypes: indices beyond the {len(counts)} prototypes")
    hits = np.zeros(j.shape)
    known = j >= 0
    hits[known] = counts[j[known]]
    lam = 1.0 / max(n, 1)
    return (hits + lam) / (n + 2.0 * lam)


@dataclass(frozen=True)
class Match:
    """The model matched at one fixation.

    ``probability`` is P(O | M_1..M_k) (0 when the fixated blob is not the model's central
    colour); ``central_matches`` says whether it is; ``prototypes`` are the distinct
    prototypes seen adjacent (-1: unknown colour); ``detected`` applies the threshold;
    ``figure`` marks the blobs segmented as the object (eq. 18), the central one included.
    """

    probability: float
    central_matches: bool
    prototypes: tuple[int, ...]
    detected: bool
    figure: np.ndarray


class ObjectModel:
    """P(O | M) of one object from blob pairs around its central blob (Natale et al. 2007, eq. 15-18).

    Parameters
    ----------
    colour_tolerance : float > 0
        Distance in :func:`colour_feature` space within which two blobs are the same prototype.
    threshold : float in (0, 1)
        Detection threshold on P(O | M_1..M_k) (Natale et al. 2007: "a fixed threshold").
    """

    def __init__(self, *, colour_tolerance: float = 0.25, threshold: float = 0.7) -> None:
        if not np.isfinite(colour_tolerance) or colour_tolerance <= 0:
            raise ValueError(f"colour_tolerance={colour_tolerance!r}: expected a value > 0")
        if not 0.0 < threshold < 1.0:
            raise ValueError(f"threshold={threshold!r}: expected a value in (0, 1)")
        self.colour_tolerance = float(colour_tolerance)
        self.threshold = float(threshold)
        self.prototypes = np.zeros((0, 3))
        self._weight = np.zeros(0)
        self._frames: list[_Frame] = []
        self._central_colours: list[np.ndarray] = []

    # -- prototypes ---------------------------------------------------------------------------
    def assign(self, colours: ArrayLike, *, grow: bool = False) -> np.ndarray:
        """Prototype of each colour (nearest within tolerance; -1, or a new one when ``grow``)."""
        c = colour_feature(_colours("colours", colours))
        out = np.full(len(c), -1, np.int64)
        for i, colour in enumerate(c):
            if len(self.prototypes):
                d = np.linalg.norm(self.prototypes - colour, axis=1)
                j = int(np.argmin(d))
                if d[j] <= self.colour_tolerance:
                    out[i] = j
            if out[i] < 0 and grow:
                out[i] = len(self.prototypes)
                self.prototypes = np.vstack([self.prototypes, colour])
                self._weight = np.append(self._weight, 0.0)
            if out[i] >= 0 and grow:  # the prototype follows the mean of its members
                j = out[i]
                self._weight[j] += 1.0
                self.prototypes[j] += (colour - self.prototypes[j]) / self._weight[j]
        return out

    @property
    def central_prototype(self) -> int:
        """The prototype of the central blob in most training frames: the object's B_c."""
        if not self._frames:
            raise ValueError("the model has no training frames yet")
        return int(np.bincount([f.centre for f in self._frames]).argmax())

    @property
    def central_colour(self) -> np.ndarray:
        """The mean colour (RGB) of B_c over its frames (Natale et al. 2007: "the color of the central blob
        B_c will be stored to be used during visual search to bias the salience map")."""
        c = self.central_prototype
        return np.mean(
            [col for f, col in zip(self._frames, self._central_colours, strict=True) if f.centre == c], axis=0
        )

    def _consistent(self) -> list[_Frame]:
        if not self._frames:
            return []
        c = self.central_prototype
        return [f for f in self._frames if f.centre == c]

    @property
    def frames(self) -> int:
        """n: the training frames whose central blob is B_c (Natale et al. 2007 assume B_c "constant across
        fixations"; a frame fixating another part of the object is left out)."""
        return len(self._consistent())

    @property
    def adjacent_counts(self) -> np.ndarray:
        """Per prototype, the frames in which it was adjacent to B_c (a part of the object)."""
        out = np.zeros(len(self.prototypes), np.int64)
        for f in self._consistent():
            out[list(f.parts)] += 1
        return out

    @property
    def apart_counts(self) -> np.ndarray:
        """Per prototype, the frames in which it was beside a background blob (of another hue)."""
        out = np.zeros(len(self.prototypes), np.int64)
        for f in self._consistent():
            out[list(f.beside)] += 1
        return out

    # -- training -----------------------------------------------------------------------------
    def observe(
        self,
        colours: ArrayLike,
        central: int,
        pairs: ArrayLike,
        *,
        valid: ArrayLike | None = None,
        held: ArrayLike | None = None,
    ) -> None:
        """Count one training frame (the object held and fixated; Natale et al. 2007, eq. 16-17).

        The parts (the measurements M_i of eq. 16, "B_i given B_c and B_i adjacent to B_c")
        are the valid blobs adjacent to the central one that are of the held object, less those
        of the central blob's own colour (another face of B_c is B_c, not a blob beside it).
        The background is the valid blobs that are not of the held object: a colour seen beside
        a background blob (of another hue) in the frame is a measurement given ~O, the same
        pair, B_i beside a blob, measured off the object; like P(M | O), P(M | ~O) counts frames.

        Parameters
        ----------
        colours : (n, 3) the frame's blob colours (mean RGB, 0-255)
        central : int, the row of the fixated central blob
        pairs : (m, 2) int, the rows of adjacent blobs (:func:`~gazesim.attention.image.blob_adjacency`)
        valid : (n,) bool, the proto-objects that are measurements (default: all)
        held : (n,) bool, the blobs of the held object (e.g. by depth; default: the central
            blob and those adjacent to it, Natale et al.'s (2007) "the blobs not adjacent to the
            central blob" being the rest)
        """
        c = _colours("colours", colours)
        n = len(c)
        if not 0 <= central < n:
            raise ValueError(f"central={central!r}: out of range for {n} blobs")
        pr = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
        if pr.size and (pr.min() < 0 or pr.max() >= n):
            raise ValueError(f"pairs: rows out of range for {n} blobs")
        ok = _mask("valid", valid, n, True)
        adj = np.zeros((n, n), bool)
        adj[pr[:, 0], pr[:, 1]] = adj[pr[:, 1], pr[:, 0]] = True
        obj = _mask("held", held, n, True) if held is not None else adj[central].copy()
        obj[central] = True
        protos = np.full(n, -1, np.int64)
        protos[central] = self.assign(c[central : central + 1], grow=True)[0]
        rest = np.flatnonzero(ok)
        rest = rest[rest != central]
        protos[rest] = self.assign(c[rest], grow=True)
        centre = int(protos[central])
        self._central_colours.append(c[central].copy())
        feats = colour_feature(c)
        near = adj[central] & ok & obj & ~self._same_hue(feats, feats[central])
        parts = {int(j) for j in protos[near]}
        back = ok & ~obj
        beside: set[int] = set()
        for b in np.flatnonzero(back):
            beside.update(int(j) for j in protos[adj[b] & back & ~self._same_hue(feats, feats[b])])
        self._frames.append(_Frame(centre, frozenset(parts), frozenset(beside)))

    def _same_hue(self, feats: np.ndarray, ref: np.ndarray) -> np.ndarray:
        """(n,) bool: the colours (:func:`colour_feature` rows) whose chromaticity is within the
        tolerance of ``ref``'s: the same colour in another shade (a face of a blob turned from
        the light is that blob, not a blob beside it)."""
        return np.linalg.norm(feats[:, :2] - ref[:2], axis=1) <= self.colour_tolerance

    # -- probabilities ------------------------------------------------------------------------
    @property
    def smoothing(self) -> float:
        """Lidstone's lambda = 1 / n, n the training frames (Natale et al. 2007 after Kohavi et al.)."""
        return 1.0 / max(self.frames, 1)

    def p_given_object(self, prototypes: ArrayLike) -> np.ndarray:
        """P(M_j | O) of eq. 17: (frames with j beside B_c + lambda) / (n + 2 lambda), lambda = 1 / n
        (Natale et al. 2007, eq. 17; -1, a colour never seen: lambda only)."""
        return _lidstone(self.adjacent_counts, prototypes, self.frames)

    def p_given_background(self, prototypes: ArrayLike) -> np.ndarray:
        """P(M_j | ~O) of eq. 17: (frames with j beside a background blob + lambda) / (n + 2 lambda),
        lambda = 1 / n (Natale et al. 2007, eq. 17)."""
        return _lidstone(self.apart_counts, prototypes, self.frames)

    def posterior(self, prototypes: ArrayLike) -> float:
        """P(O | M_1..M_k) of eq. 15 with independent measurements and P(O) = P(~O) = 1/2
        (Natale et al. 2007, eq. 15-16); colours never seen in training (-1) say nothing."""
        j = np.unique(np.asarray(prototypes, dtype=np.int64))
        j = j[j >= 0]
        if j.size == 0:
            return 0.5
        log_o = np.log(self.p_given_object(j)).sum()
        log_b = np.log(self.p_given_background(j)).sum()
        return float(1.0 / (1.0 + np.exp(log_b - log_o)))

    def background_similarity(self) -> float:
        """How alike the object's parts and the background are, to this model, in [0, 1].

        The mean, over the parts (the prototypes ever seen adjacent to B_c, B_c's own colour
        left out), of the Bhattacharyya coefficient between the two-valued distributions
        P(M_j | O) and P(M_j | ~O) of eq. 17: sqrt(p q) + sqrt((1 - p)(1 - q)). 1 means the
        part is as likely beside a background blob as beside B_c (it says nothing), 0 that it
        tells them apart for sure; NaN for a model with no parts. Our measure of Natale et al.'s
        (2007) "more similar (by virtue of its color and number of blobs) to the background".
        """
        parts = np.flatnonzero(self.adjacent_counts > 0)
        if not parts.size:
            return float("nan")
        p, q = self.p_given_object(parts), self.p_given_background(parts)
        return float(np.mean(np.sqrt(p * q) + np.sqrt((1 - p) * (1 - q))))

    @property
    def parts_per_frame(self) -> float:
        """The mean number of distinct parts (prototypes adjacent to B_c) per training frame."""
        frames = self._consistent()
        return float(np.mean([len(f.parts) for f in frames])) if frames else 0.0

    # -- at a fixation ------------------------------------------------------------------------
    def match(self, colours: ArrayLike, central: int, adjacent: ArrayLike, *, valid: ArrayLike | None = None) -> Match:
        """Match the model against the fixated blob and its surround (detection and eq. 18)."""
        if self.frames == 0:
            raise ValueError("the model has no training frames yet")
        c = _colours("colours", colours)
        n = len(c)
        if not 0 <= central < n:
            raise ValueError(f"central={central!r}: out of range for {n} blobs")
        adj = _mask("adjacent", adjacent, n, False)
        ok = _mask("valid", valid, n, True)
        near = adj & ok
        near[central] = False
        protos = self.assign(c[near])
        central_ok = bool(self.assign(c[central : central + 1])[0] == self.central_prototype)
        own = self._same_hue(colour_feature(c[near]), self.prototypes[self.central_prototype])
        parts = protos[~own]  # B_c's own colour, in any shade, is not a part
        p = self.posterior(parts) if central_ok else 0.0
        figure = np.zeros(n, bool)
        if central_ok:
            figure[central] = True
            rows = np.flatnonzero(near)
            figure[rows] = (self.p_given_object(protos) > 0.5) | own
        distinct = tuple(int(v) for v in np.unique(parts))
        return Match(
            probability=p,
            central_matches=central_ok,
            prototypes=distinct,
            detected=central_ok and p > self.threshold,
            figure=figure,
        )
