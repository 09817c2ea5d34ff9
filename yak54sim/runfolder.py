"""Run folders that are never lost or mixed up.

A run folder holds one run: ``run.csv``, the resolved ``scenario.yaml``, the figures and, last,
``summary.json`` (a folder with ``summary.json`` is a run folder; one without is not). The rules:

* The run is written into a temporary sibling folder (``.<name>.part-<pid>``) and renamed into
  place only when complete, so a reader sees the old run or the new one, never a mix. Replacing
  an existing run folder swaps the two atomically where the kernel can (Linux
  ``renameat2(RENAME_EXCHANGE)``); elsewhere the old folder is moved aside first and removed
  after, and a crash in between leaves it beside the target as ``.<name>.old-<pid>``.
* An existing run folder is kept unless the caller asks (``force``); a folder that is not a run
  folder (no ``summary.json``: ``docs/img``, a home directory) is never emptied or replaced,
  ``force`` or not; an empty folder may be used.
* The folder name is one path component: ``.``, ``..`` and names with a path separator are bad
  input.
* A lock (``flock`` on ``.<name>.lock`` beside the target, held from before flying until the
  rename) makes runs into one folder exclusive: the second fails at once with
  :data:`~yak54sim.exit_codes.BUSY`, before it flies.
* The temporary folder is made before flying, so a read-only or missing parent is found at
  once, not after the whole run. Permission and disk-full errors become one
  :class:`RunFolderError` naming the path, with :data:`~yak54sim.exit_codes.OUTPUT_ERROR`.

Single files outside a run folder (a sweep's parts and tables, a report's ``results.json``, a
flight-log CSV) are written with :func:`atomic_write`: through a temporary sibling and a
rename, so a reader sees the old file or the new one, never half of one.
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import errno
import fcntl
import json
import os
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

from yak54sim import exit_codes

MARKER = "summary.json"
"""The file that makes a folder a (finished) run folder; always written last."""


class RunFolderError(Exception):
    """The run folder cannot be used or written; ``code`` is the exit code to return."""

    def __init__(self, message: str, code: int) -> None:
        super().__init__(message)
        self.code = code


def check_name(name: str, what: str = "run folder name") -> str:
    """``name`` if it is a usable single folder name, else :class:`RunFolderError` (exit 2)."""
    if name in ("", ".", "..") or "/" in name or "\\" in name or os.sep in name or "\0" in name:
        raise RunFolderError(
            f"{what} {name!r}: must be one folder name (not '.', '..', empty, or with a path "
            "separator)",
            exit_codes.BAD_INPUT,
        )
    return name


def is_run_folder(path: Path) -> bool:
    """True when ``path`` is a folder holding a run (its ``summary.json``)."""
    return path.is_dir() and (path / MARKER).is_file()


def _io_message(exc: OSError, path: Path, doing: str) -> str:
    if exc.errno == errno.ENOSPC:
        why = "no space left on the device"
    elif exc.errno == errno.EDQUOT:
        why = "disk quota exceeded"
    elif exc.errno in (errno.EACCES, errno.EPERM):
        why = "permission denied"
    elif exc.errno == errno.EROFS:
        why = "read-only file system"
    else:
        why = exc.strerror or str(exc)
    return f"cannot {doing} {path}: {why}"


def atomic_write(path: Path, writer: Callable[[Path], object]) -> Path:
    """Call ``writer(tmp)`` for the hidden sibling ``.<name>.<pid>.part`` of ``path``, then rename
    it onto ``path`` (atomic on POSIX). If ``writer`` or the rename fails, the temporary file is
    removed and the error raised; ``path`` is left as it was. Returns ``path``."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.part")
    try:
        writer(tmp)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise
    return path


def atomic_write_bytes(path: Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary sibling and a rename."""
    return atomic_write(path, lambda tmp: tmp.write_bytes(data))


def atomic_write_text(path: Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` through a temporary sibling and a rename."""
    return atomic_write(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))


def _exchange(a: Path, b: Path) -> bool:
    """Atomically swap two paths (Linux renameat2 RENAME_EXCHANGE); False where unsupported."""
    name = ctypes.util.find_library("c")
    if name is None:
        return False
    try:
        libc = ctypes.CDLL(name, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    res = renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange)
    if res == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP):
        return False
    raise OSError(err, os.strerror(err), str(b))


def _fsync_dir(path: Path) -> None:
    with contextlib.suppress(OSError):
        fd = os.open(path, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def free_folder(parent: Path, name: str, limit: int = 10000) -> RunFolder:
    """The first usable run folder among ``parent/name``, ``parent/name-2``, ``-3`` ...,
    entered (locked, temporary folder made): the default of ``yak54sim run`` without ``--out``,
    so a rerun never destroys the earlier run and never fails for it. Folders that hold a run,
    are not run folders, or are being written by another run are passed over."""
    check_name(name)
    for i in range(1, limit + 1):
        folder = RunFolder(Path(parent) / (name if i == 1 else f"{name}-{i}"))
        try:
            return folder.__enter__()
        except RunFolderError as exc:
            if exc.code == exit_codes.BUSY or (
                exc.code == exit_codes.BAD_INPUT and folder.target.is_dir()
            ):
                continue
            raise
    raise RunFolderError(
        f"{parent}: {name}, {name}-2 ... {name}-{limit} are all taken", exit_codes.BAD_INPUT
    )


class RunFolder:
    """A run folder being written; use as a context manager.

    ``__enter__`` checks the target, takes the lock and makes the temporary folder
    (:attr:`path`, where every file of the run is written); :meth:`commit` writes
    ``summary.json`` last and moves the folder into place. Leaving the block without a commit
    (an error, Ctrl-C) removes the temporary folder and leaves the target as it was.
    """

    def __init__(self, target: Path, force: bool = False) -> None:
        self.target = Path(target)
        self.force = force
        self.path: Path = self.target  # the temporary folder once entered
        self.committed = False
        self._lock_fd: int | None = None

    # ---- checks before flying ---------------------------------------------------------------

    def _check_target(self) -> None:
        t = self.target
        check_name(t.name)
        if t.exists() and not t.is_dir():
            raise RunFolderError(f"--out {t}: exists and is not a folder", exit_codes.BAD_INPUT)
        if t.is_dir():
            if is_run_folder(t):
                if not self.force:
                    raise RunFolderError(
                        f"{t} already holds a run; use --force to replace it, or --out another "
                        "folder",
                        exit_codes.BAD_INPUT,
                    )
            elif any(t.iterdir()):
                raise RunFolderError(
                    f"{t} is a folder that is not a run folder (no {MARKER}): it is never "
                    "replaced; choose another --out",
                    exit_codes.BAD_INPUT,
                )

    def __enter__(self) -> RunFolder:
        if self._lock_fd is not None:  # entered already (free_folder)
            return self
        parent = self.target.parent
        try:
            parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise RunFolderError(
                _io_message(exc, parent, "create"), exit_codes.OUTPUT_ERROR
            ) from None
        lock = parent / f".{self.target.name}.lock"
        try:
            fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as exc:
            raise RunFolderError(
                _io_message(exc, parent, "write into"), exit_codes.OUTPUT_ERROR
            ) from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(fd)
            raise RunFolderError(
                f"{self.target} is being written by another run (lock {lock}); wait for it or "
                "use another --out",
                exit_codes.BUSY,
            ) from None
        self._lock_fd = fd
        try:
            self._check_target()
            self.path = parent / f".{self.target.name}.part-{os.getpid()}"
            if self.path.exists():
                shutil.rmtree(self.path)
            self.path.mkdir()
        except RunFolderError:
            self._unlock()
            raise
        except OSError as exc:
            self._unlock()
            raise RunFolderError(
                _io_message(exc, parent, "write into"), exit_codes.OUTPUT_ERROR
            ) from None
        return self

    def __exit__(self, *exc_info: Any) -> None:
        if not self.committed and self.path != self.target:
            shutil.rmtree(self.path, ignore_errors=True)
        self._unlock()

    def _unlock(self) -> None:
        if self._lock_fd is not None:
            fcntl.flock(self._lock_fd, fcntl.LOCK_UN)
            os.close(self._lock_fd)
            self._lock_fd = None

    # ---- writing -----------------------------------------------------------------------------

    def write(self, name: str, writer: Any) -> Path:
        """Call ``writer(path)`` for the file ``name`` in the temporary folder; an OSError
        becomes a :class:`RunFolderError` naming the path (exit 3)."""
        path = self.path / name
        try:
            writer(path)
        except OSError as exc:
            raise RunFolderError(
                _io_message(exc, self.target / name, "write"), exit_codes.OUTPUT_ERROR
            ) from None
        return path

    def write_text(self, name: str, text: str) -> Path:
        """Write a text file into the run (UTF-8)."""
        return self.write(name, lambda p: p.write_text(text, encoding="utf-8"))

    def commit(self, summary: dict[str, Any]) -> Path:
        """Write ``summary.json`` last, then move the run into place (atomically where the
        kernel can). Returns the final folder.

        A run whose ``status`` is ``interrupted`` never replaces an existing run folder: it goes
        to the sibling ``<name>.interrupted`` instead (replacing an older interrupted run there),
        so the earlier complete run stays intact; :attr:`target` says where it went.
        """
        if summary.get("status") == "interrupted" and is_run_folder(self.target):
            self.target = self.target.with_name(self.target.name + ".interrupted")
            if (
                self.target.exists()
                and not is_run_folder(self.target)
                and any(self.target.iterdir())
            ):
                raise RunFolderError(
                    f"{self.target} is a folder that is not a run folder: it is never replaced",
                    exit_codes.BAD_INPUT,
                )
        text = json.dumps(summary, indent=2, allow_nan=False) + "\n"

        def write_summary(path: Path) -> None:
            with open(path, "w", encoding="utf-8") as fh:
                fh.write(text)
                fh.flush()
                os.fsync(fh.fileno())

        self.write(MARKER, write_summary)
        _fsync_dir(self.path)
        try:
            if self.target.exists():
                if not _exchange(self.path, self.target):
                    old = self.target.parent / f".{self.target.name}.old-{os.getpid()}"
                    os.rename(self.target, old)
                    os.rename(self.path, self.target)
                    self.path = old
                shutil.rmtree(self.path, ignore_errors=True)  # the old run, now swapped out
            else:
                os.rename(self.path, self.target)
        except OSError as exc:
            raise RunFolderError(
                _io_message(exc, self.target, "move the run into"), exit_codes.OUTPUT_ERROR
            ) from None
        self.committed = True
        self.path = self.target
        _fsync_dir(self.target.parent)
        return self.target
