"""The per-fixation traces of the searches as a table: ``search_traces.parquet`` in a run folder.

One row per fixation after a saccade, in every trial of every session: which session and toy,
the trial, the saccade's number, what the eye fixated (pybullet's mask at the image centre),
whose blob the model was matched on, whether that blob was B_c's colour, the parts seen around
it, P(O | M) (Natale et al. 2007, eq. 15), whether it was a detection, and the saccade winner's
saliency. The schema is :data:`TRACE_SCHEMA`; the file is written through
:func:`gazesim.storage.atomic_write_with` (a temporary name, then a rename), like the run's
other files.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq

from gazesim.storage import atomic_write_with

__all__ = ["TRACE_FILE", "TRACE_SCHEMA", "trace_table", "write_traces"]

TRACE_FILE = "search_traces.parquet"
TRACE_SCHEMA = pa.schema(
    [
        ("session", pa.int32()),
        ("target", pa.string()),
        ("trial", pa.int32()),
        ("saccade", pa.int32()),
        ("fixated", pa.string()),
        ("blob_of", pa.string()),
        ("central", pa.bool_()),
        ("parts", pa.int32()),
        ("probability", pa.float64()),
        ("detected", pa.bool_()),
        ("saliency", pa.float64()),
    ]
)
"""The columns of ``search_traces.parquet``."""

_FIXATION_KEYS = ("saccade", "fixated", "blob_of", "central", "parts", "probability", "detected", "saliency")


def trace_table(sessions: Iterable[Mapping]) -> pa.Table:
    """One row per fixation of every search of ``sessions`` (:meth:`SessionResult.as_dict`)."""
    columns: dict[str, list] = {name: [] for name in TRACE_SCHEMA.names}
    for s in sessions:
        for trial, fixations in enumerate(s.get("searches", ()), start=1):
            for f in fixations:
                columns["session"].append(int(s["session"]))
                columns["target"].append(str(s["target"]))
                columns["trial"].append(trial)
                for key in _FIXATION_KEYS:
                    columns[key].append(f[key])
    return pa.Table.from_pydict(columns, schema=TRACE_SCHEMA)


def write_traces(folder: Path, sessions: Iterable[Mapping]) -> Path:
    """Write :func:`trace_table` to ``folder / TRACE_FILE`` atomically; returns the path."""
    table = trace_table(sessions)
    return atomic_write_with(
        Path(folder) / TRACE_FILE,
        lambda tmp: pq.write_table(table, tmp, compression="zstd", write_statistics=False),
    )
