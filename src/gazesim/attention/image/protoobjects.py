"""Proto-objects: a watershed of the log-polar edge map into blobs, and each blob's statistics.

Natale et al. (2007), "Visual attention": a watershed (rainfalling in Natale et al. (2007), after Vincent and Soille
1991) on the edge map splits the image into blobs of uniform colour or uniform colour gradient; each
blob is tagged with its mean colour (the colour-quantised image, smoothed into the next frame);
blobs too small or too large are discarded from the saliency computation.

The log-polar image wraps around its sectors: a basin that crosses the seam gets one label.
The per-cell loops (each cell's drain, the sinks, the labels' raster order, the per-blob sums
and boxes) are compiled with numba; they add and compare in the order numpy did, so the
outputs are the same to the bit.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numba
import numpy as np
from numpy.typing import ArrayLike
from scipy import ndimage as ndi

from gazesim.attention.image.logpolar import LogPolarMap
from gazesim.attention.image.opponent import SURROUND_RATIO, opponent_colour

__all__ = ["Blobs", "blob_adjacency", "blob_statistics", "quantised_image", "watershed_blobs"]

_CROSS = ndi.generate_binary_structure(2, 1)


def _check_edges(edges: ArrayLike) -> np.ndarray:
    e = np.asarray(edges)
    if e.ndim != 2 or e.shape[1] < 4:
        raise ValueError(f"edges: expected a (rings, sectors) map with sectors >= 4, got shape {e.shape}")
    if not np.issubdtype(e.dtype, np.number):
        raise ValueError(f"edges: expected numbers, got dtype {e.dtype}")
    return e


def watershed_blobs(edges: ArrayLike, *, marker_level: float = 24.0) -> np.ndarray:
    """Label every cell of a log-polar edge map with its watershed basin, 1..n (rainfalling).

    Natale et al. (2007): a rainfalling watershed (Vincent and Soille 1991; De Smet and Pires 2000). Each
    cell drains to its lowest 4-neighbour (itself if none is lower) and takes the label of
    the sink its drop ends in: basins meet at the crests of the edge map, each cell on the
    side it slopes down to. The connected regions below ``marker_level`` (uniform colour)
    are one sink each, so a uniform region is one blob however flat; any other local minimum
    is a sink of its own. Sectors wrap around; the first and last rings have no neighbour
    beyond.

    Parameters
    ----------
    edges : (rings, sectors) array, 0-255 (:func:`~gazesim.attention.image.edge_map`)
    marker_level : float
        Cells below it are flat ground.

    Returns
    -------
    (rings, sectors) int32, consecutive labels from 1 in raster order of their first cell.
    """
    e = _check_edges(edges).astype(np.float64)
    rings, sectors = e.shape
    n_cells = rings * sectors
    flat_ground = e < marker_level
    ground, n_ground = ndi.label(flat_ground, structure=_CROSS)
    if n_ground:
        ground = _merge(ground, np.stack([ground[:, 0], ground[:, -1]], axis=1))
    idx, neighbours = _neighbours(rings, sectors)
    drain = _lowest_neighbour(e.ravel(), neighbours.reshape(5, n_cells))
    sink_label = np.zeros(n_cells, np.int64)
    on_ground = ground.ravel() > 0
    sink_label[on_ground] = ground.ravel()[on_ground]
    drain[on_ground] = idx.ravel()[on_ground]  # the flat ground drains nowhere
    own = (drain == np.arange(n_cells)) & ~on_ground
    if own.any():  # local minima; adjacent ones (a plateau: equal heights) are one sink
        pits, _ = ndi.label(own.reshape(rings, sectors), structure=_CROSS)
        pits = _merge(pits, np.stack([pits[:, 0], pits[:, -1]], axis=1))
        sink_label[own] = int(ground.max(initial=0)) + pits.ravel()[own]
    labels = sink_label[_sinks(drain)].reshape(rings, sectors)
    return _renumber(labels)


@numba.njit(cache=True, nogil=True)
def _lowest_neighbour(heights: np.ndarray, neighbours: np.ndarray) -> np.ndarray:
    """Per cell, the candidate of ``neighbours`` (5, cells; the cell itself first) with the
    lowest height, the first of equals (numpy's ``argmin`` over the candidates)."""
    n = heights.shape[0]
    out = np.empty(n, np.int64)
    for i in range(n):
        best = neighbours[0, i]
        low = heights[best]
        for k in range(1, 5):
            j = neighbours[k, i]
            if heights[j] < low:
                low = heights[j]
                best = j
        out[i] = best
    return out


@numba.njit(cache=True, nogil=True)
def _sinks(drain: np.ndarray) -> np.ndarray:
    """Where each cell's drop ends: ``drain`` followed to its fixed point (every path ends at
    a cell that drains to itself)."""
    n = drain.shape[0]
    out = np.empty(n, np.int64)
    for i in range(n):
        j = i
        while drain[j] != j:
            j = drain[j]
        out[i] = j
    return out


@lru_cache(maxsize=16)
def _neighbours(rings: int, sectors: int) -> tuple[np.ndarray, np.ndarray]:
    """Flat cell indices (rings, sectors) and of each cell, its 4-neighbours (5, rings, sectors)."""
    idx = np.arange(rings * sectors).reshape(rings, sectors)
    out = np.stack(
        [
            idx,
            np.roll(idx, 1, axis=1),
            np.roll(idx, -1, axis=1),
            np.vstack([idx[:1], idx[:-1]]),
            np.vstack([idx[1:], idx[-1:]]),
        ]
    )
    idx.flags.writeable = False
    out.flags.writeable = False
    return idx, out


def _merge(labels: np.ndarray, pairs: np.ndarray) -> np.ndarray:
    """``labels`` with the labels of each pair (a, b), both > 0, made one (the smaller)."""
    root = np.arange(int(max(labels.max(), pairs.max(initial=0))) + 1)
    pairs = pairs[(pairs[:, 0] != pairs[:, 1]) & (pairs > 0).all(axis=1)]
    while len(pairs):
        a, b = root[pairs[:, 0]], root[pairs[:, 1]]
        diff = a != b
        if not diff.any():
            break
        np.minimum.at(root, np.maximum(a[diff], b[diff]), np.minimum(a[diff], b[diff]))
        root = root[root[root]]
    return root[labels]


def _renumber(labels: np.ndarray) -> np.ndarray:
    """Labels 1..n in raster order of each label's first cell."""
    flat = np.ascontiguousarray(labels.ravel()).astype(np.int64)
    return _first_seen_order(flat, int(flat.max(initial=0))).reshape(labels.shape)


@numba.njit(cache=True, nogil=True)
def _first_seen_order(flat: np.ndarray, top: int) -> np.ndarray:
    new = np.zeros(top + 1, np.int32)
    out = np.empty(flat.shape[0], np.int32)
    count = 0
    for i in range(flat.shape[0]):
        v = flat[i]
        if new[v] == 0:
            count += 1
            new[v] = count
        out[i] = new[v]
    return out


@dataclass(frozen=True, eq=False)
class Blobs:
    """The proto-objects of one frame; row k describes label k + 1 of ``labels``.

    Attributes
    ----------
    labels : (rings, sectors) int32, 1..n
    count : (n,) cells
    area : (n,) Cartesian area, pixels^2
    centroid : (n, 2) Cartesian centre of mass (x, y), area-weighted, pixels
    anchor : (n, 2) the centre of the blob's own cell nearest its centre of mass: the centre of
        mass itself, moved onto the blob when the blob is not convex (a ring around the fovea,
        a crescent) so that a saccade to it lands on the blob
    mean_rgb : (n, 3) mean colour of the blob's cells, 0-255
    mean_opponent : (n, 3) mean R+G-, G+R-, B+Y- of its cells (the centre-surround readings:
        for a small blob they depend on what surrounds it)
    colour : (n, 3) the opponent reading of its mean colour as a uniform region, the same
        wherever the blob is (``opponent_colour(mean_rgb)``): what the top-down term and the
        object model compare
    ring_range : (n, 2) first and last ring of the bounding box
    sector_start, sector_width : (n,) the bounding box's sectors, start + width wrapping
    valid : (n,) bool, neither too small nor too large (the proto-objects proper)
    """

    labels: np.ndarray = field(repr=False)
    count: np.ndarray
    area: np.ndarray
    centroid: np.ndarray
    anchor: np.ndarray
    mean_rgb: np.ndarray
    mean_opponent: np.ndarray
    colour: np.ndarray
    ring_range: np.ndarray
    sector_start: np.ndarray
    sector_width: np.ndarray
    valid: np.ndarray

    def __len__(self) -> int:
        return len(self.count)

    def at(self, ring: int, sector: int) -> int:
        """Row of the blob holding cell (ring, sector)."""
        return int(self.labels[ring, sector]) - 1

    def central(self) -> int:
        """Row of the blob at the fovea: the most frequent label of the innermost ring."""
        return int(np.bincount(self.labels[0]).argmax()) - 1


def blob_statistics(
    labels: ArrayLike,
    image: ArrayLike,
    opponent: ArrayLike,
    lp: LogPolarMap,
    *,
    min_cells: int = 4,
    max_area_fraction: float = 0.2,
    surround_ratio: float = SURROUND_RATIO,
) -> Blobs:
    """Size, centre of mass, mean colour and bounding box of each basin (Natale et al. 2007).

    Parameters
    ----------
    labels : (rings, sectors) int, 1..n (:func:`watershed_blobs`)
    image : (rings, sectors, 3) log-polar RGB, 0-255
    opponent : (3, rings, sectors) opponent channels
    lp : LogPolarMap, for the cells' Cartesian positions and areas
    min_cells : int
        Blobs of fewer cells are too small (noise at the resolution of the retina).
    max_area_fraction : float in (0, 1]
        Blobs covering more of the retina's disc (Cartesian area) are too large: table top,
        floor, wall. Cartesian, so a small object at the fovea, magnified over many cells,
        is kept.
    surround_ratio : float
        b / a of the opponent channels, for :attr:`Blobs.colour`.
    """
    lab = np.asarray(labels)
    if lab.shape != lp.cortical_shape:
        raise ValueError(f"labels: expected shape {lp.cortical_shape}, got {lab.shape}")
    img = np.asarray(image, dtype=np.float64)
    if img.shape != lp.cortical_shape + (3,):
        raise ValueError(f"image: expected shape {lp.cortical_shape + (3,)}, got {img.shape}")
    opp = np.asarray(opponent, dtype=np.float64)
    if opp.shape != (3,) + lp.cortical_shape:
        raise ValueError(f"opponent: expected shape {(3,) + lp.cortical_shape}, got {opp.shape}")
    if not 0.0 < max_area_fraction <= 1.0:
        raise ValueError(f"max_area_fraction={max_area_fraction!r}: expected a value in (0, 1]")
    flat = np.ascontiguousarray(lab.ravel()).astype(np.int64)
    if flat.min() < 1:
        raise ValueError("labels: expected every cell labelled 1..n")
    n = int(flat.max())
    m = flat.size
    geometry = _geometry(lp)
    sums, rings, boxes = _blob_sums(
        flat,
        n,
        lp.sectors,
        geometry,
        np.ascontiguousarray(img.reshape(m, 3)),
        np.ascontiguousarray(opp.reshape(3, m)),
    )
    count, area = sums[0], sums[1]
    cx, cy = sums[2] / area, sums[3] / area
    rgb = (sums[4:7] / count).T
    opp_mean = (sums[7:10] / count).T
    anchor = _anchors(flat, np.stack([cx, cy], axis=1), lp)
    ring_lo, ring_hi = rings[0], rings[1]
    start, width = _narrowest_sectors(boxes, lp.sectors)
    valid = (count >= min_cells) & (area <= max_area_fraction * np.pi * lp.r_max**2)
    return Blobs(
        labels=lab,
        count=count.astype(np.int64),
        area=area,
        centroid=np.stack([cx, cy], axis=1),
        anchor=anchor,
        mean_rgb=rgb,
        mean_opponent=opp_mean,
        colour=opponent_colour(rgb, surround_ratio=surround_ratio),
        ring_range=np.stack([ring_lo, ring_hi], axis=1),
        sector_start=start,
        sector_width=width,
        valid=valid,
    )


@numba.njit(cache=True, nogil=True)
def _blob_sums(
    flat: np.ndarray, n: int, sectors: int, geometry: np.ndarray, rgb: np.ndarray, opp: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One pass over the cells (raster order, so every sum adds in the order a weighted
    ``bincount`` does): per label the 10 sums (cells; area, area x, area y; R, G, B; the three
    opponent channels), its first and last ring, and its first and last sector read from
    sector 0 and from sector ``sectors // 2`` (the two seams of :func:`_narrowest_sectors`)."""
    m = flat.shape[0]
    sums = np.zeros((10, n))
    rings = np.empty((2, n), np.int64)
    rings[0, :] = m
    rings[1, :] = -1
    boxes = np.empty((4, n), np.int64)
    boxes[0, :] = sectors
    boxes[1, :] = -1
    boxes[2, :] = sectors
    boxes[3, :] = -1
    half = sectors // 2
    for i in range(m):
        k = flat[i] - 1
        sums[0, k] += 1.0
        sums[1, k] += geometry[0, i]
        sums[2, k] += geometry[1, i]
        sums[3, k] += geometry[2, i]
        for c in range(3):
            sums[4 + c, k] += rgb[i, c]
            sums[7 + c, k] += opp[c, i]
        ring, sector = i // sectors, i % sectors
        rings[0, k] = min(rings[0, k], ring)
        rings[1, k] = max(rings[1, k], ring)
        boxes[0, k] = min(boxes[0, k], sector)
        boxes[1, k] = max(boxes[1, k], sector)
        shifted = (sector - half) % sectors
        boxes[2, k] = min(boxes[2, k], shifted)
        boxes[3, k] = max(boxes[3, k], shifted)
    return sums, rings, boxes


def _narrowest_sectors(boxes: np.ndarray, sectors: int) -> tuple[np.ndarray, np.ndarray]:
    """The narrower of a label's two sector intervals (read from sector 0, then from the
    middle: the first on a tie), as (start, width)."""
    half = sectors // 2
    plain, shifted = boxes[1] - boxes[0] + 1, boxes[3] - boxes[2] + 1
    use = shifted < plain
    start = np.where(use, (boxes[2] + half) % sectors, boxes[0])
    return start.astype(np.int64), np.minimum(np.where(use, shifted, plain), sectors).astype(np.int64)


def _anchors(flat: np.ndarray, centroid: np.ndarray, lp: LogPolarMap) -> np.ndarray:
    """Per label, the Cartesian centre of its cell nearest to its centroid."""
    x, y = lp.cell_x.ravel(), lp.cell_y.ravel()
    d = (x - centroid[flat - 1, 0]) ** 2 + (y - centroid[flat - 1, 1]) ** 2
    order = np.argsort(flat * (1.0 + d.max()) + d)  # by label, then by distance
    first = order[np.searchsorted(flat[order], np.arange(1, len(centroid) + 1))]
    return np.stack([x[first], y[first]], axis=1)


def _geometry(lp: LogPolarMap) -> np.ndarray:
    """(3, cells): each cell's area and area-weighted x and y, cached on the map."""
    cached = lp.__dict__.get("_geometry_planes")
    if cached is None:
        area = lp.cell_area.ravel()
        cached = np.stack([area, area * lp.cell_x.ravel(), area * lp.cell_y.ravel()])
        cached.flags.writeable = False
        object.__setattr__(lp, "_geometry_planes", cached)
    return cached


def quantised_image(blobs: Blobs) -> np.ndarray:
    """The colour-quantised log-polar image: every cell painted with its blob's mean colour."""
    return np.take(blobs.mean_rgb.astype(np.float32), blobs.labels - 1, axis=0)


def blob_adjacency(labels: ArrayLike) -> np.ndarray:
    """Pairs (i, j), i < j, of blob rows that share a cell boundary (4-neighbours, sectors wrap).

    Returns an (m, 2) int array of rows (label - 1), sorted.

    Examples
    --------
    >>> blob_adjacency(np.array([[1, 1, 2, 2], [3, 3, 3, 3]]))
    array([[0, 1],
           [0, 2],
           [1, 2]])
    """
    lab = np.asarray(labels)
    if lab.ndim != 2:
        raise ValueError(f"labels: expected a 2-d label image, got shape {lab.shape}")
    a = np.concatenate([lab.ravel(), lab[:-1].ravel()])
    b = np.concatenate([np.roll(lab, -1, axis=1).ravel(), lab[1:].ravel()])
    keep = a != b
    lo, hi = np.minimum(a[keep], b[keep]), np.maximum(a[keep], b[keep])
    top = int(lab.max()) + 1
    codes = np.unique(lo.astype(np.int64) * top + hi)
    return np.stack([codes // top - 1, codes % top - 1], axis=1)
