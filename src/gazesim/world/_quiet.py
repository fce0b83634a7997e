"""Import pybullet without its banner.

pybullet's C module prints "pybullet build time: …" on standard error when it is first
imported, which would land in front of every command's messages. The first import goes
through :func:`import_pybullet`, with file descriptors 1 and 2 pointed at /dev/null; later
``import pybullet`` statements reuse the loaded module and print nothing.
"""

from __future__ import annotations

import os
import sys
from types import ModuleType


def _flush_c_streams() -> None:
    try:
        import ctypes
        import ctypes.util

        ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6").fflush(None)
    except (OSError, AttributeError, TypeError):
        pass


def import_pybullet() -> ModuleType:
    """Import and return pybullet, its import-time banner discarded."""
    if "pybullet" in sys.modules:
        return sys.modules["pybullet"]
    sys.stdout.flush()
    sys.stderr.flush()
    try:
        saved = [os.dup(1), os.dup(2)]
    except OSError:  # no standard descriptors (an embedded interpreter): accept the banner
        import pybullet

        return pybullet
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        import pybullet

        _flush_c_streams()  # a banner still in C's stdio buffers goes to /dev/null too
    finally:
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, devnull):
            os.close(fd)
    return pybullet
