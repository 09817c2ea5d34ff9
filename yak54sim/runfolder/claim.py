"""The claim every job takes on its output before any work (:class:`Claim`), what the outputs
written at a commit share about it (:class:`ClaimedOutput`), and the folder that grows in place
under it (:class:`InPlaceFolder`: a sweep)."""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

from yak54sim import exit_codes
from yak54sim.runfolder.locks import OutputLock
from yak54sim.runfolder.paths import RunFolderError, absolute, io_message
from yak54sim.runfolder.temporaries import (
    made_parents,
    names_text,
    probe_space,
    remove,
    remove_leftovers,
    remove_made,
    set_aside,
)


class Claim:
    """One output claimed by a job, before any work: the path checked (:func:`check_path`), the
    missing parent folders made, the lock taken, the leftovers of killed jobs removed (listed in
    :attr:`notes`), and with ``probe`` a probe file written where the output goes (a read-only
    or full file system is then found at once). Leaving it releases the lock and, unless
    :attr:`kept` was set, removes the parent folders it made where they are empty. The one
    cleanup-and-lock step of :class:`OutputFolder`, :class:`OutputFiles` and
    :class:`InPlaceFolder`; use as a context manager."""

    def __init__(
        self,
        target: Path,
        what: str = "output",
        inside: Sequence[str] = (),
        probe: bool = True,
        anchor: Path | None = None,
    ) -> None:
        self.given = Path(target)
        self.target = self.given
        self.what = what
        self.inside = tuple(inside)
        self.probe = probe
        self.anchor = anchor
        """The path whose temporary siblings are the leftovers (default: the target)."""
        self.notes: list[str] = []
        self.kept = False
        self._lock: OutputLock | None = None
        self._made: list[Path] = []

    def __enter__(self) -> Claim:
        self.target = absolute(self.given)
        self._made = made_parents(self.target)
        try:
            self._lock = OutputLock(self.target, self.what).__enter__()
            if self.probe:
                try:
                    probe_space(self.target.parent)
                except OSError as exc:
                    raise RunFolderError(
                        io_message(exc, self.target.parent, "write into"),
                        exit_codes.OUTPUT_ERROR,
                    ) from None
            anchor = self.target if self.anchor is None else absolute(self.anchor)
            self.notes = remove_leftovers(anchor, self.inside)
        except BaseException:
            self.__exit__()
            raise
        return self

    def __exit__(self, *exc_info: Any) -> None:
        if self._lock is not None:
            self._lock.__exit__()
            self._lock = None
        if not self.kept:
            remove_made(self._made)

    @property
    def held(self) -> bool:
        return self._lock is not None


class ClaimedOutput:
    """What :class:`OutputFolder` and :class:`OutputFiles` share: the :class:`Claim` they hold
    from their ``__enter__`` until :meth:`_release`, which keeps the parent folders it made only
    when the output was committed."""

    committed: bool
    _claim: Claim | None

    def _release(self) -> None:
        if self._claim is not None:
            self._claim.kept = self.committed
            self._claim.__exit__()
            self._claim = None

    @contextlib.contextmanager
    def _released_on_error(self, where: Path) -> Iterator[None]:
        """The rest of an ``__enter__`` after the claim: a :class:`RunFolderError` or an
        OSError releases the claim (an OSError becomes a one-line :class:`RunFolderError`
        naming ``where``, exit 3)."""
        try:
            yield
        except RunFolderError:
            self._release()
            raise
        except OSError as exc:
            self._release()
            raise RunFolderError(
                io_message(exc, where, "write into"), exit_codes.OUTPUT_ERROR
            ) from None


class InPlaceFolder(Claim):
    """A folder that grows in place, each of its files written whole (a sweep folder: its plan
    first, one record per finished row): claimed as every output is (:class:`Claim`; the
    temporaries of killed jobs inside it, in it and in its subfolders ``inside``, removed too).

    ``own``: the names this job writes in the folder. :meth:`replace` moves an earlier output
    aside (``--force``) until the new one stands: when the job ends, what the earlier folder held
    beyond ``own`` (the user's files) is moved into the new folder and the rest removed; when it
    ends on an output error (:meth:`fail`), the earlier folder is put back, and without one what
    the job wrote is removed unless its ``marker`` is there (a sweep ``--resume`` can finish). A
    folder the job created and left without a file of its own is removed (the user's files are
    never touched)."""

    def __init__(
        self,
        target: Path,
        what: str,
        own: Sequence[str],
        inside: Sequence[str] = (),
        marker: str | None = None,
    ) -> None:
        super().__init__(target, what, inside=inside)
        self.own = tuple(own)
        self.marker = marker
        """The file that makes the folder worth keeping (a sweep's record: resumable)."""
        self.aside: Path | None = None
        self._existed = False
        self._failed = False

    def __enter__(self) -> InPlaceFolder:
        super().__enter__()
        self._existed = self.target.is_dir()
        return self

    def replace(self) -> None:
        """Move the earlier output in the target aside (to ``.<name>.old-<pid>``)."""
        self.aside = set_aside(self.target)
        os.rename(self.target, self.aside)

    def fail(self) -> None:
        """The job could not write its output: put an earlier output back."""
        self._failed = True

    def _own_entries(self) -> list[Path]:
        return [self.target / n for n in self.own if os.path.lexists(self.target / n)]

    def __exit__(self, *exc_info: Any) -> None:
        try:
            if self._failed:
                self._undo()
            elif self.aside is not None:
                self._carry_over()
            elif not self._existed and self.target.is_dir():
                if not any(n in self.own for n in os.listdir(self.target)):
                    with contextlib.suppress(OSError):
                        self.target.rmdir()  # made here, nothing written (empty only)
        finally:
            self.kept = self.target.is_dir()
            super().__exit__(*exc_info)

    def _carry_over(self) -> None:
        """The new output stands: the earlier one's files that are not the job's own go into it
        (never replacing one of the new output's), then the earlier one is removed."""
        assert self.aside is not None
        for entry in sorted(self.aside.iterdir()):
            if entry.name in self.own:
                continue
            if not os.path.lexists(self.target / entry.name):
                with contextlib.suppress(OSError):
                    os.rename(entry, self.target / entry.name)
        left = [e.name for e in self.aside.iterdir() if e.name not in self.own]
        if left:
            self.notes.append(
                f"{self.aside}: kept (it holds {names_text(left)}, which the job did not write)"
            )
        else:
            remove(self.aside)
        self.aside = None

    def _undo(self) -> None:
        """Put an earlier output back, what this job wrote removed (what appeared meanwhile is
        moved into it); without one, remove what this job wrote unless the folder is worth
        keeping (its :attr:`marker` written: a sweep that ``--resume`` finishes)."""
        if self.aside is None and self.marker and (self.target / self.marker).is_file():
            return
        for entry in self._own_entries():
            remove(entry)
        if self.aside is None:
            if not self._existed and self.target.is_dir():
                with contextlib.suppress(OSError):
                    self.target.rmdir()
            return
        if self.target.is_dir():
            for entry in sorted(self.target.iterdir()):
                if not os.path.lexists(self.aside / entry.name):
                    with contextlib.suppress(OSError):
                        os.rename(entry, self.aside / entry.name)
            with contextlib.suppress(OSError):
                self.target.rmdir()
        if not os.path.lexists(self.target):
            os.rename(self.aside, self.target)
            self.aside = None
