"""Natale et al.'s (2007) Table 1 over many robot lives: recognition, saccades, background similarity, time.

Prints one JSON line per figure: {"name": ..., "value": ..., "unit": ...}. Run by hand, one
process, one thread:

    python benchmarks/bench_visual_search.py --seeds 100-104          # validation
    python benchmarks/bench_visual_search.py --seeds 0-4 --out runs/  # held out

Each seed is one robot life of the built-in scenario's condition (``balanced`` unless
``--condition``): development (hand and reach learning), then ``--sessions`` sessions per toy
(Natale et al. 2007, Table 1: 50). Per toy:

- ``recognition``: sessions whose first detection was the toy, over all sessions of all seeds
  (the mean over seeds, each seed having the same number of sessions), with the 95 % Wilson
  score interval over those sessions and the lowest and highest seed;
- ``saccades``: mean and standard deviation (ddof 1) of the saccades when recognised, pooled,
  beside Natale et al.'s (2007) 3.19 +- 2.17 (car) and 3.02 +- 2.84 (airplane);
- ``background_similarity``: the mean over the sessions' object models of
  :meth:`~gazesim.agents.visual_search.ObjectModel.background_similarity` (1: the parts say
  nothing against the background) and ``parts_per_frame``, the blobs around B_c in a training
  frame: Natale et al.'s (2007) "more similar (by virtue of its color and number of blobs) to the
  background";
- false detections and searches that found nothing.

And the wall time of each seed's condition (development and all sessions). With ``--out``, each
seed's sessions go to ``<out>/<condition>-s<seed>/`` as ``sessions.json`` and the per-fixation
traces ``search_traces.parquet``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from gazesim.agents.visual_search import VisualSearchConfig, run_visual_search  # noqa: E402
from gazesim.agents.visual_search.table import PAPER_TABLE1  # noqa: E402
from gazesim.agents.visual_search.traces import write_traces  # noqa: E402
from gazesim.storage import atomic_write  # noqa: E402

Z95 = 1.959963984540054


def wilson(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval of a binomial proportion (Wilson 1927).

    >>> [round(v, 3) for v in wilson(45, 50)]
    [0.786, 0.957]
    """
    if n == 0:
        return (math.nan, math.nan)
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (centre - half, centre + half)


def seeds_arg(text: str) -> list[int]:
    """``"0-4"`` or ``"0,3,7"`` to a list of seeds."""
    out: list[int] = []
    for part in text.split(","):
        lo, _, hi = part.partition("-")
        out.extend(range(int(lo), int(hi) + 1) if hi else [int(lo)])
    return out


def emit(name: str, value, unit: str) -> None:
    print(json.dumps({"name": name, "value": value, "unit": unit}), flush=True)


def run_seed(seed: int, args: argparse.Namespace) -> tuple[list[dict], float]:
    t0 = time.perf_counter()
    results, _, _ = run_visual_search(
        VisualSearchConfig(sessions_per_target=args.sessions), seed=seed, condition=args.condition
    )
    wall = time.perf_counter() - t0
    sessions = results["sessions"]
    if args.out is not None:
        folder = Path(args.out) / f"{args.condition}-s{seed}"
        folder.mkdir(parents=True, exist_ok=True)
        write_traces(folder, sessions)
        brief = [{k: v for k, v in s.items() if k != "searches"} for s in sessions]
        atomic_write(folder / "sessions.json", json.dumps({"seed": seed, "sessions": brief}, indent=1))
    return sessions, wall


def per_toy(by_seed: dict[int, list[dict]], toy: str, prefix: str) -> None:
    rows = {seed: [s for s in sessions if s["target"] == toy] for seed, sessions in by_seed.items()}
    flat = [s for r in rows.values() for s in r]
    hits = sum(bool(s["recognised"]) for s in flat)
    lo, hi = wilson(hits, len(flat))
    rates = [float(np.mean([s["recognised"] for s in r])) for r in rows.values() if r]
    emit(f"{prefix}/{toy}/recognition", hits / len(flat), "fraction")
    emit(f"{prefix}/{toy}/recognition_wilson95", [round(lo, 4), round(hi, 4)], "fraction")
    emit(f"{prefix}/{toy}/recognition_seed_range", [min(rates), max(rates)], "fraction")
    emit(f"{prefix}/{toy}/recognition_per_seed", {str(k): v for k, v in zip(rows, rates, strict=True)}, "fraction")
    emit(f"{prefix}/{toy}/sessions", len(flat), "sessions")
    sacc = [s["saccades"] for s in flat if s["recognised"]]
    paper = PAPER_TABLE1[toy]
    emit(
        f"{prefix}/{toy}/saccades_when_recognised",
        {
            "mean": float(np.mean(sacc)) if sacc else None,
            "sd": float(np.std(sacc, ddof=1)) if len(sacc) > 1 else None,
            "paper_mean": paper["saccades_mean"],
            "paper_sd": paper["saccades_sd"],
        },
        "saccades",
    )
    emit(f"{prefix}/{toy}/paper_recognition", paper["recognition_rate"], "fraction")
    sim = [s["background_similarity"] for s in flat if s.get("background_similarity") is not None]
    emit(f"{prefix}/{toy}/background_similarity", float(np.mean(sim)) if sim else None, "Bhattacharyya")
    emit(f"{prefix}/{toy}/parts_per_frame", float(np.mean([s["parts_per_frame"] for s in flat])), "blobs")
    emit(f"{prefix}/{toy}/false_detections", sum(s["detected"] and not s["recognised"] for s in flat), "sessions")
    emit(f"{prefix}/{toy}/nothing_detected", sum(not s["detected"] for s in flat), "sessions")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=seeds_arg, default=seeds_arg("0-4"))
    parser.add_argument("--sessions", type=int, default=50, help="sessions per toy")
    parser.add_argument("--condition", default="balanced")
    parser.add_argument("--label", default=None, help="name prefix (default: the seeds)")
    parser.add_argument("--out", default=None, help="folder for each seed's sessions and traces")
    args = parser.parse_args(argv)
    prefix = args.label or f"visual_search/{args.condition}/seeds-{min(args.seeds)}-{max(args.seeds)}"
    by_seed: dict[int, list[dict]] = {}
    walls = []
    for seed in args.seeds:
        by_seed[seed], wall = run_seed(seed, args)
        walls.append(wall)
        emit(f"{prefix}/seed-{seed}/wall_per_condition", round(wall, 1), "s")
        print(f"seed {seed} done in {wall:.0f} s", file=sys.stderr, flush=True)
    for toy in PAPER_TABLE1:
        per_toy(by_seed, toy, prefix)
    emit(f"{prefix}/wall_per_condition_mean", round(float(np.mean(walls)), 1), "s")
    emit(f"{prefix}/wall_per_condition_max", round(float(np.max(walls)), 1), "s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
