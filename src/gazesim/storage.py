"""Safe writing of run and sweep folders: one writer per folder, atomic files, manifests.

* :class:`FolderLock` is an advisory lock (``fcntl.flock``) on a lock file; a second process
  that asks for it is refused at once with :class:`FolderBusy`, whose message names the folder
  and the process holding it. The kernel drops the lock when its holder dies, however it dies.
* Temporary names (:func:`temp_sibling`) hold the process id and a random token, so no process
  can touch another's half-written file or folder.
* A complete run folder ends with ``manifest.json`` (every file's name, size and sha256),
  written last, before the folder is renamed into place; :func:`verify_manifest` says whether
  the files are still the ones written.

Only the standard library; no printing.
"""

from __future__ import annotations

import errno
import fcntl
import hashlib
import json
import os
import secrets
import shutil
import socket
import time
from collections.abc import Callable
from pathlib import Path
from types import TracebackType

__all__ = [
    "LOCK_FILE",
    "MANIFEST_FILE",
    "FolderBusy",
    "FolderLock",
    "atomic_write",
    "atomic_write_with",
    "clean_temporaries",
    "lock_folder",
    "lock_run",
    "manifest_of",
    "replace_folder",
    "temp_sibling",
    "verify_manifest",
    "write_manifest",
]

LOCK_FILE = ".gazesim.lock"
MANIFEST_FILE = "manifest.json"
_CHUNK = 1 << 20


class FolderBusy(RuntimeError):
    """Another process holds the folder's lock; the message names the folder and the holder."""

    def __init__(self, folder: Path, holder: str) -> None:
        super().__init__(
            f"{folder} is being written by another gazesim process ({holder}): wait for it to finish, or stop it first"
        )
        self.folder = folder
        self.holder = holder


def temp_sibling(path: Path, kind: str = "tmp") -> Path:
    """A hidden name beside ``path`` unique to this process: ``.<name>.<pid>-<token>.<kind>``."""
    return path.with_name(f".{path.name}.{os.getpid()}-{secrets.token_hex(4)}.{kind}")


def _with_path(exc: OSError, path: Path) -> OSError:
    """``exc`` naming ``path`` when it names no file (a full disk fails a write, not an open)."""
    if exc.filename is None:
        return OSError(exc.errno, exc.strerror or str(exc), str(path))
    return exc


def atomic_write_with(path: Path, write: Callable[[Path], object]) -> Path:
    """Call ``write(tmp)`` on a temporary name beside ``path``, then rename it to ``path``.

    The file gets the usual mode (0666 less the umask). On any failure the temporary file is
    removed and ``path`` is left as it was; an ``OSError`` names ``path``.
    """
    path = Path(path)
    tmp = temp_sibling(path)
    try:
        write(tmp)
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise _with_path(exc, path) from exc
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def atomic_write(path: Path, data: bytes | str) -> Path:
    """Write ``data`` (text as UTF-8) to ``path`` atomically (see :func:`atomic_write_with`)."""
    raw = data.encode("utf-8") if isinstance(data, str) else data
    return atomic_write_with(path, lambda tmp: tmp.write_bytes(raw))


def _holder() -> str:
    return json.dumps({"pid": os.getpid(), "host": socket.gethostname()})


HOLDER_WAIT_S = 0.5
"""How long a refused writer waits for the holder's pid to appear in the lock file (the holder
writes it just after taking the lock)."""


def _read_holder(fd: int) -> str:
    """The lock file's holder record, waiting up to :data:`HOLDER_WAIT_S` for the holder that
    has just taken the lock to write it."""
    deadline = time.monotonic() + HOLDER_WAIT_S
    while True:
        text = os.pread(fd, 4096, 0).decode("utf-8", "replace")
        if _describe_holder(text) != "pid unknown" or time.monotonic() >= deadline:
            return text
        time.sleep(0.01)


def _describe_holder(text: str) -> str:
    try:
        info = json.loads(text)
        return f"pid {int(info['pid'])} on {info['host']}"
    except (ValueError, KeyError, TypeError):
        return "pid unknown"


class FolderLock:
    """An exclusive, non-blocking advisory lock on ``lock_path``, for the writer of ``folder``.

    Use as a context manager. The lock file holds the holder's pid and host; it is removed on
    release (a holder killed outright leaves it behind, unlocked, for the next one to take).
    """

    def __init__(self, lock_path: Path, folder: Path) -> None:
        self.lock_path = Path(lock_path)
        self.folder = Path(folder)
        self._fd: int | None = None

    def acquire(self) -> FolderLock:
        """Take the lock or raise :class:`FolderBusy` at once."""
        if self._fd is not None:
            raise RuntimeError(f"{self.lock_path}: this lock is held already")
        self.lock_path.parent.mkdir(parents=True, exist_ok=True)
        while True:
            fd = os.open(self.lock_path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError as exc:
                busy = exc.errno in (errno.EAGAIN, errno.EACCES)
                holder = _read_holder(fd) if busy else ""
                os.close(fd)
                if busy:
                    raise FolderBusy(self.folder, _describe_holder(holder)) from None
                raise
            if self._same_file(fd):  # not a file its last holder removed while we opened it
                break
            os.close(fd)
        os.ftruncate(fd, 0)
        os.pwrite(fd, _holder().encode("utf-8"), 0)
        self._fd = fd
        return self

    def _same_file(self, fd: int) -> bool:
        try:
            return os.stat(self.lock_path).st_ino == os.fstat(fd).st_ino
        except FileNotFoundError:
            return False

    def release(self) -> None:
        """Remove the lock file and drop the lock (the file goes first, while still held)."""
        if self._fd is None:
            return
        try:
            self.lock_path.unlink(missing_ok=True)
        finally:
            os.close(self._fd)
            self._fd = None

    def __enter__(self) -> FolderLock:
        return self.acquire()

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None) -> None:
        self.release()


def lock_folder(folder: Path) -> FolderLock:
    """The lock of a whole folder (a sweep folder): ``<folder>/.gazesim.lock``."""
    return FolderLock(Path(folder) / LOCK_FILE, Path(folder))


def lock_run(final: Path) -> FolderLock:
    """The lock of one run folder, beside it (the folder itself is renamed into place)."""
    final = Path(final)
    return FolderLock(final.with_name(f".{final.name}.lock"), final)


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as handle:
        while chunk := handle.read(_CHUNK):
            digest.update(chunk)
    return digest.hexdigest()


def manifest_of(folder: Path) -> dict[str, dict[str, int | str]]:
    """Every file below ``folder`` except the manifest: relative name → size and sha256."""
    folder = Path(folder)
    files = sorted(p for p in folder.rglob("*") if p.is_file() and p.name != MANIFEST_FILE)
    return {p.relative_to(folder).as_posix(): {"size": p.stat().st_size, "sha256": _sha256(p)} for p in files}


def write_manifest(folder: Path) -> Path:
    """Write ``manifest.json`` for the files now in ``folder`` (the last file of a run)."""
    text = json.dumps({"files": manifest_of(folder)}, indent=1, sort_keys=True) + "\n"
    return atomic_write(Path(folder) / MANIFEST_FILE, text)


def verify_manifest(folder: Path) -> str | None:
    """``None`` when every file the manifest lists is there with its size and sha256; else
    the first reason it is not (no manifest, a file missing, truncated or altered).

    Files the manifest does not list (an export written later, say) are not checked.
    """
    folder = Path(folder)
    try:
        listed = json.loads((folder / MANIFEST_FILE).read_text(encoding="utf-8"))["files"]
    except FileNotFoundError:
        return f"no {MANIFEST_FILE}"
    except (OSError, ValueError, KeyError, TypeError) as exc:
        return f"unreadable {MANIFEST_FILE} ({type(exc).__name__})"
    for name, entry in sorted(listed.items()):
        path = folder / name
        if not path.is_file():
            return f"{name} is missing"
        size = path.stat().st_size
        if size != entry.get("size"):
            return f"{name} has {size} bytes, the manifest {entry.get('size')}"
        if _sha256(path) != entry.get("sha256"):
            return f"{name} was altered (its sha256 differs from the manifest's)"
    return None


def clean_temporaries(final: Path) -> None:
    """Remove the temporary and old copies of ``final`` left by killed writers.

    Call it only while holding ``final``'s lock: then no live process is writing them.
    """
    final = Path(final)
    if not final.parent.is_dir():
        return
    for kind in ("tmp", "old"):
        for stale in final.parent.glob(f".{final.name}.*.{kind}"):
            _remove(stale)
        legacy = final.with_name(f".{final.name}.{kind}")  # the fixed name of older versions
        if legacy.exists() or legacy.is_symlink():
            _remove(legacy)


def _remove(path: Path) -> None:
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path, ignore_errors=True)
    else:
        path.unlink(missing_ok=True)


def replace_folder(tmp: Path, final: Path) -> None:
    """Put the complete folder ``tmp`` in place of ``final``.

    An old ``final`` is first renamed aside (never deleted before the new one is in place); a
    symbolic link at ``final`` is removed, not followed.
    """
    tmp, final = Path(tmp), Path(final)
    old = None
    if final.is_symlink():
        final.unlink()
    elif final.exists():
        old = temp_sibling(final, "old")
        final.rename(old)
    tmp.rename(final)
    if old is not None:
        _remove(old)
