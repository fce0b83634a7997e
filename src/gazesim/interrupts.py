"""Ctrl-C and ``SIGTERM`` held while a sweep starts, raised once its runs are dispatched.

A ``KeyboardInterrupt`` raised asynchronously inside an import is not safe: the library being
imported may swallow it or turn it into an ``ImportError`` (a C extension's initialisation does;
numpy, pandas and numba import optional parts under ``try``). A sweep driver spends its first
second or two importing, so a scheduler's ``SIGTERM`` there could be lost (the sweep then ran to
the end) or end in a traceback. While :class:`HeldInterrupts` is entered, both signals are only
recorded; :meth:`HeldInterrupts.release` turns them back into ``KeyboardInterrupt`` — at once if
one arrived — at a point where the driver's imports are done and the sweep folder is open, so
that the interruption is reported and resumable like any other; :meth:`HeldInterrupts.finish`
lets either end the process outright once the sweep is complete.
"""

from __future__ import annotations

import signal
from types import FrameType, TracebackType
from typing import Any

__all__ = ["HeldInterrupts", "raise_interrupt"]

_SIGNALS = (signal.SIGINT, signal.SIGTERM)


def raise_interrupt(signum: int, frame: FrameType | None) -> None:
    """A handler that stops the driver as Ctrl-C does (``SIGTERM`` included)."""
    raise KeyboardInterrupt


class HeldInterrupts:
    """Record Ctrl-C and ``SIGTERM`` until :meth:`release`; restore the handlers on exit.

    Examples
    --------
    >>> import os
    >>> with HeldInterrupts() as held:
    ...     os.kill(os.getpid(), signal.SIGTERM)  # recorded, not raised
    ...     held.pending == signal.SIGTERM
    True
    """

    def __init__(self) -> None:
        self.pending: int | None = None
        self._previous: dict[int, Any] = {}

    def __enter__(self) -> HeldInterrupts:
        for sig in _SIGNALS:
            self._previous[sig] = signal.signal(sig, self._hold)
        return self

    def _hold(self, signum: int, frame: FrameType | None) -> None:
        if self.pending is None:
            self.pending = signum

    def release(self) -> None:
        """Raise ``KeyboardInterrupt`` on either signal from now on, and now if one arrived."""
        for sig in _SIGNALS:
            signal.signal(sig, raise_interrupt)
        if self.pending is not None:
            raise KeyboardInterrupt

    def finish(self) -> None:
        """The sweep is complete on disk: either signal now ends the process at once (what
        follows, the report, is written under a temporary name)."""
        for sig in _SIGNALS:
            signal.signal(sig, signal.SIG_DFL)

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None, tb: TracebackType | None) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
