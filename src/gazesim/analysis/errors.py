"""Exceptions raised by :mod:`gazesim.analysis` for user mistakes (bad paths, corrupt files)."""

from __future__ import annotations

from pathlib import Path

__all__ = ["AnalysisError", "LoadError"]


class AnalysisError(Exception):
    """A user-facing error of the analysis: the CLI prints its message and exits with status 2."""


class LoadError(AnalysisError):
    """A run folder or one of its files is missing, unreadable or does not follow the contract.

    Parameters
    ----------
    path
        The file or folder at fault; it is named in the message.
    reason
        What is wrong with it.
    """

    def __init__(self, path: Path | str, reason: str) -> None:
        self.path = Path(path)
        self.reason = reason
        super().__init__(f"{self.path}: {reason}")
