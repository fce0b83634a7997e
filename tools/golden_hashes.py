"""SHA-256 of the tables in timeline.parquet and fixations.parquet for the built-in scenarios.

Each digest is of a file's content, its columns' names, types and every value (floats
exactly, by their shortest round-trip form), not of its bytes, which carry the writing
library's version.

Used to show that a refactoring keeps behaviour exactly: record the hashes before the change,
compare after it. Physics or attention changes move them on purpose.

    python tools/golden_hashes.py record golden.json      # before
    python tools/golden_hashes.py check golden.json       # after: exit 1 on any difference
"""

from __future__ import annotations

import hashlib
import json
import sys
import tempfile
from pathlib import Path

import pyarrow.parquet as pq

from gazesim.runner import run_one
from gazesim.scenarios import apply_overrides, load_scenario, resolve
from gazesim.tasks import task_class

SEEDS = (0, 1, 2)
SCENARIOS = ("cup-seriation", "describe", "push-hit", "translation")  # the interaction tasks
FILES = ("timeline.parquet", "fixations.parquet")
#: One short run of each single-robot task (its first condition, seed 0), cut down so the
#: whole check takes minutes: these settings are the check's, not the tasks' defaults.
SINGLE_ROBOT: dict[str, dict] = {
    "visual-search": {"task": {"sessions_per_target": 1, "hand_samples": 20, "reach_samples": 20}},
    "ball-approach": {"task": {"rho_cm": [25.0, 45.0], "theta_deg": [50.0, 130.0], "train": False}},
    "block-transport": {"task": {"training": "tiny", "actions": ["II"], "positions": ["CC"]}},
}


def _digest(path: Path) -> str:
    """SHA-256 of a Parquet file's table: its schema without metadata, then its values."""
    table = pq.read_table(path)
    schema = table.schema.remove_metadata().to_string()
    values = json.dumps(table.to_pydict(), sort_keys=False, default=str)
    return hashlib.sha256(f"{schema}\n{values}".encode()).hexdigest()


def _single_robot_runs(tmp: Path) -> dict[str, str]:
    out: dict[str, str] = {}
    for name, overrides in SINGLE_ROBOT.items():
        base = load_scenario(name)
        condition = base.condition_names()[0]
        scenario = apply_overrides(resolve(base, condition, 0), overrides, label=name)
        if name == "block-transport":
            model = tmp / "block-transport-model"
            scenario = apply_overrides(scenario, {"task": {"model": str(model)}}, label=name)
            task_class(scenario.task.kind).train(scenario, model)
        result = run_one(scenario, tmp, record=False)
        if not result.ok:
            raise SystemExit(f"{name} {condition} s0: {result.headline}")
        for f in FILES:
            out[f"{name}/{condition}-s0/{f}"] = _digest(result.path / f)
        print(f"{name} {condition} s0", file=sys.stderr)
    return out


def hashes() -> dict[str, str]:
    out: dict[str, str] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name in SCENARIOS:
            base = load_scenario(name)
            for condition in base.condition_names():
                for seed in SEEDS:
                    result = run_one(resolve(base, condition, seed), Path(tmp), record=False)
                    if not result.ok:
                        raise SystemExit(f"{name} {condition} s{seed}: {result.headline}")
                    for f in FILES:
                        digest = _digest(result.path / f)
                        out[f"{name}/{condition}-s{seed}/{f}"] = digest
                    print(f"{name} {condition} s{seed}", file=sys.stderr)
        out.update(_single_robot_runs(Path(tmp)))
    return out


def main(argv: list[str]) -> int:
    if len(argv) != 3 or argv[1] not in ("record", "check"):
        print(__doc__, file=sys.stderr)
        return 2
    path = Path(argv[2])
    now = hashes()
    if argv[1] == "record":
        path.write_text(json.dumps(now, indent=1, sort_keys=True), encoding="utf-8")
        return 0
    before = json.loads(path.read_text(encoding="utf-8"))
    changed = sorted(k for k in before.keys() | now.keys() if before.get(k) != now.get(k))
    for k in changed:
        print(f"changed: {k}")
    print(f"{len(before) - len(changed)} of {len(before)} identical")
    return 1 if changed else 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv))
