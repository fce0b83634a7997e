"""Fixtures of the analysis tests: headless Chromium for the report's browser test."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

_CANDIDATES = ("/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome")


def _find() -> str | None:
    for path in _CANDIDATES:
        if Path(path).exists():
            return path
    return shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.fixture(scope="session")
def chromium() -> str:
    """Path of a headless-capable Chromium, installed with apt-get when missing and root."""
    found = _find()
    if found is None and hasattr(os, "geteuid") and os.geteuid() == 0 and shutil.which("apt-get"):
        env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
        try:
            subprocess.run(["apt-get", "update", "-q"], env=env, check=True, capture_output=True,
                           timeout=600)
            subprocess.run(["apt-get", "install", "-y", "-q", "chromium"], env=env, check=True,
                           capture_output=True, timeout=1200)
        except (subprocess.SubprocessError, OSError) as exc:
            pytest.skip(f"Chromium is missing and could not be installed with apt-get: {exc}")
        found = _find()
    if found is None:
        pytest.skip("Chromium is missing and cannot be installed here (needs root and apt-get)")
    return found
