"""Rules for the whole test session.

- **A stale compiled build is refused** before any test is collected, with the message of
  :func:`yak54sim.sim.compiled.check_fresh`: after an edit to a compiled module's source (for
  example ``guidance/fosmc.py`` in a ``YAK54SIM_COMPILE=1`` checkout) the tests would import the
  old extension module and test the old code.
- **Tests run in parallel** (pytest-xdist, ``-n auto`` in pyproject.toml's ``addopts``). A test
  marked ``serial`` (it holds a wall-clock bound or a timeout that a second test sharing the
  cores could break) runs alone: its call (where the bound is held; its fixtures are set up
  beside other tests) waits until the tests running on the other workers are over, and they
  wait for it. The serial tests of a module are collected after its other tests, so they run
  one after the other, each waiting only for another short serial test. Under ``-n 0`` the
  mark changes nothing. tests/test_serial_marks.py finds every assertion on elapsed wall time
  under :data:`HANG_GUARD_S` and asks for the mark; a longer limit is a hang guard (it only
  stops a test that would otherwise wait forever) and needs none.
- **Hypothesis has no deadline**: examples are timed by the machine's load (parallel workers,
  other jobs), and timing goals are benchmarks (``benchmarks/``), never test assertions.
"""

from __future__ import annotations

import fcntl
import os
import subprocess
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
from hypothesis import settings

settings.register_profile("yak54sim", deadline=None)
settings.load_profile("yak54sim")

HANG_GUARD_S = 60.0
"""A wall-clock limit of a test at or above this is a hang guard, not a bound (it is set far
above what the step it waits for takes, to fail a test that would otherwise wait forever); a
limit below it is a bound and the test is marked ``serial``."""


root_only = pytest.mark.skipif(
    os.geteuid() != 0, reason="mounting a tmpfs needs root (CI runs as root)"
)
"""The mark of a test that mounts a real file system (:func:`tmpfs`): ``from conftest import
root_only``."""


@pytest.fixture
def tmpfs(tmp_path: Path) -> Iterator[Callable[[str], Path]]:
    """``tmpfs(options)`` mounts a tmpfs (``mount -o options``: ``size=16m``, ``ro,size=64k``)
    on a new folder of ``tmp_path`` and returns it; every mount is lazily unmounted after the
    test (a real full or read-only file system; root only: :data:`root_only`)."""
    mounts: list[Path] = []

    def mount(options: str) -> Path:
        where = tmp_path / f"fs{len(mounts)}"
        where.mkdir()
        subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(where)], check=True)
        mounts.append(where)
        return where

    yield mount
    for where in mounts:
        subprocess.run(["umount", "-l", str(where)], check=False)


@pytest.fixture
def fault_laws() -> Iterator[None]:
    """The fault-injection laws of ``tests/sweep_faults.py`` registered in this process for one
    test (the pool's workers import them)."""
    import sweep_faults

    sweep_faults.register()
    yield
    sweep_faults.unregister()


def pytest_configure(config: pytest.Config) -> None:
    from yak54sim.sim.compiled import StaleBuildError, check_fresh

    try:
        check_fresh()
    except StaleBuildError as exc:
        raise pytest.UsageError(str(exc)) from None


class _SerialLock:
    """A readers-writer lock between the xdist workers of one session, on two files in the
    session's base temporary folder: every test holds it shared, a ``serial`` test exclusive.
    A worker waiting to run a ``serial`` test holds the turnstile, so the others stop taking
    new tests and the wait ends after the tests already running."""

    def __init__(self, folder: Path) -> None:
        self.turnstile = open(folder / "serial-turnstile.lock", "a+b")
        self.lock = open(folder / "serial.lock", "a+b")

    def acquire(self, exclusive: bool) -> None:
        fcntl.flock(self.turnstile, fcntl.LOCK_EX)
        if exclusive:
            fcntl.flock(self.lock, fcntl.LOCK_EX)
            fcntl.flock(self.turnstile, fcntl.LOCK_UN)
        else:
            fcntl.flock(self.turnstile, fcntl.LOCK_UN)
            fcntl.flock(self.lock, fcntl.LOCK_SH)

    def release(self) -> None:
        fcntl.flock(self.lock, fcntl.LOCK_UN)


_LOCK: list[_SerialLock] = []


def _serial_lock(config: pytest.Config) -> _SerialLock | None:
    """This worker's lock, or None outside xdist (nothing runs beside the test)."""
    if not hasattr(config, "workerinput") or config.option.basetemp is None:
        return None
    if not _LOCK:
        # xdist gives each worker a base temp folder inside the controller's: the parent is
        # shared by the workers of this session and no other
        _LOCK.append(_SerialLock(Path(config.option.basetemp).parent))
    return _LOCK[0]


def _is_serial(item: pytest.Item) -> bool:
    return item.get_closest_marker("serial") is not None


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """The serial tests of each module after its other tests (the same order on every worker:
    a stable sort), so they run back to back."""
    order: dict[str, int] = {}
    for k, item in enumerate(items):
        module = item.nodeid.split("::", 1)[0]
        first = order.setdefault(module, k)
        item.stash[_ORDER] = (first, _is_serial(item), k)
    items.sort(key=lambda item: item.stash[_ORDER])


_ORDER = pytest.StashKey[tuple[int, bool, int]]()


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item: pytest.Item, nextitem: pytest.Item | None) -> Iterator[None]:
    """Every test but a serial one holds the lock shared from its setup to its teardown."""
    lock = _serial_lock(item.config)
    if lock is None or _is_serial(item):
        yield
        return
    lock.acquire(exclusive=False)
    try:
        yield
    finally:
        lock.release()


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_call(item: pytest.Item) -> Iterator[None]:
    """A serial test holds the lock exclusive while it is called."""
    lock = _serial_lock(item.config)
    if lock is None or not _is_serial(item):
        yield
        return
    lock.acquire(exclusive=True)
    try:
        yield
    finally:
        lock.release()


def pytest_unconfigure(config: pytest.Config) -> None:
    """Where browser tests failed for want of the browser, say once, on the last line, what to
    run."""
    from html_check import MISSING

    reporter = config.pluginmanager.get_plugin("terminalreporter")
    failed = reporter.stats.get("failed", []) if reporter is not None else []
    if any(MISSING in str(getattr(r, "longrepr", "")) for r in failed):
        reporter.write_line(MISSING, red=True, bold=True)
