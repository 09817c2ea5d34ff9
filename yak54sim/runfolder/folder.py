"""A folder written whole (:class:`OutputFolder`): the kinds of job output and their markers
(:class:`Kind`), the temporary sibling swapped into place at the commit, an interrupted output
kept apart from a finished one, and what appeared in the folder during the job kept."""

from __future__ import annotations

import errno
import json
import os
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from yak54sim import exit_codes
from yak54sim.runfolder.claim import Claim, ClaimedOutput
from yak54sim.runfolder.paths import RunFolderError, check_name, io_message, read_json
from yak54sim.runfolder.temporaries import (
    exchange,
    free_sibling,
    fsync_dir,
    listing,
    names_text,
    rename_new,
    set_aside,
    temporary,
)

MARKER = "summary.json"
"""The file that makes a folder a (finished) run folder; always written last."""


@dataclass(frozen=True)
class Kind:
    """A kind of job output: the job that writes it and the marker file written last.

    A folder is an output of this kind when its marker is there (for the JSON markers of the
    jobs other than ``run``, when the marker also names the job)."""

    job: str
    marker: str
    what: str
    """How messages name it ("run folder", "reproduce report folder" ...)."""

    def record(self, folder: Path) -> dict[str, Any] | None:
        """The marker's record when ``folder`` is an output of this kind, else None."""
        marker = folder / self.marker
        if not (folder.is_dir() and marker.is_file()):
            return None
        try:
            doc = read_json(marker)
        except (OSError, ValueError):
            return None
        if not isinstance(doc, dict):
            return None
        if self.marker != MARKER and doc.get("job") != self.job:  # run folders: no job field
            return None
        return doc

    def owns(self, folder: Path) -> bool:
        """True when ``folder`` is a finished (or interrupted) output of this kind."""
        return self.record(folder) is not None

    def finished(self, folder: Path) -> bool:
        """True when ``folder`` is an output of this kind that is not marked interrupted."""
        doc = self.record(folder)
        return doc is not None and doc.get("status") != "interrupted"


RUN = Kind("run", MARKER, "run folder")
REPRODUCE = Kind("reproduce", "reproduce.json", "reproduce report folder")
COMPARE_FLIGHT = Kind("compare-flight", "comparison.json", "flight comparison folder")
WIND_ESTIMATE = Kind("estimate-wind", "wind.json", "wind estimate folder")
CALIBRATE = Kind("calibrate", "calibration.json", "calibration folder")


def is_run_folder(path: Path) -> bool:
    """True when ``path`` is a folder holding a run (its ``summary.json``)."""
    return RUN.owns(path)


def free_folder(parent: Path, name: str, limit: int = 10000, kind: Kind = RUN) -> OutputFolder:
    """The first usable output folder among ``parent/name``, ``parent/name-2``, ``-3`` ...,
    entered (locked, temporary folder made): the default of ``yak54sim run`` without ``--out``,
    so a rerun never destroys the earlier run and never fails for it. Folders that hold an
    output, are not outputs of this kind, or are being written by another job are passed over."""
    check_name(name)
    for i in range(1, limit + 1):
        folder = OutputFolder(Path(parent) / (name if i == 1 else f"{name}-{i}"), kind=kind)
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


class OutputFolder(ClaimedOutput):
    """An output folder being written; use as a context manager.

    ``__enter__`` checks the target, claims it (:class:`Claim`: lock, leftovers of killed jobs
    listed in :attr:`notes`, full or read-only disk found) and makes the temporary folder
    (:attr:`path`, where every file is written); :meth:`commit` writes the marker last and swaps
    the folder into place. Leaving the block without a commit (an error, Ctrl-C) removes the
    temporary folder and leaves the target as it was.
    """

    def __init__(self, target: Path, force: bool = False, kind: Kind = RUN) -> None:
        self.given = Path(target)
        self.target = self.given
        self.kind = kind
        self.force = force
        self.path: Path = self.target  # the temporary folder once entered
        self.committed = False
        self.notes: list[str] = []
        self._claim: Claim | None = None
        self._before: frozenset[str] | None = None

    # ---- checks before any work -------------------------------------------------------------

    def _check_target(self) -> None:
        t = self.target
        check_name(t.name)
        if t.exists() and not t.is_dir():
            raise RunFolderError(
                f"--out {self.given}: exists and is not a folder", exit_codes.BAD_INPUT
            )
        if t.is_dir():
            if self.kind.owns(t):
                if not self.force:
                    raise RunFolderError(
                        f"{self.given} already holds a {self.kind.what}; use --force to replace "
                        "it, or --out another folder",
                        exit_codes.BAD_INPUT,
                    )
            elif any(t.iterdir()):
                raise RunFolderError(
                    f"{self.given} is a folder that is not a {self.kind.what} (it holds no "
                    f"{self.kind.marker} written by `yak54sim {self.kind.job}`): it is never "
                    "replaced; "
                    "choose another --out",
                    exit_codes.BAD_INPUT,
                )

    def __enter__(self) -> OutputFolder:
        if self._claim is not None:  # entered already (free_folder)
            return self
        check_name(self.given.name)
        claim = self._claim = Claim(self.given, self.kind.what).__enter__()
        self.target = claim.target
        with self._released_on_error(self.target.parent):
            self._check_target()
            self.notes = list(claim.notes)
            self._before = listing(self.target)
            self.path = temporary(self.target)
            self.path.mkdir()
        return self

    def __exit__(self, *exc_info: Any) -> None:
        if not self.committed and self.path != self.target:
            shutil.rmtree(self.path, ignore_errors=True)
        self._release()

    # ---- writing -----------------------------------------------------------------------------

    def write(self, name: str, writer: Any) -> Path:
        """Call ``writer(path)`` for the file ``name`` in the temporary folder; an OSError
        becomes a :class:`RunFolderError` naming the path (exit 3)."""
        path = self.path / name
        try:
            writer(path)
        except OSError as exc:
            raise RunFolderError(
                io_message(exc, self.target / name, "write"), exit_codes.OUTPUT_ERROR
            ) from None
        return path

    def write_text(self, name: str, text: str) -> Path:
        """Write a text file into the output (UTF-8)."""
        return self.write(name, lambda p: p.write_text(text, encoding="utf-8"))

    def _interrupted_target(self) -> Path:
        """Where an interrupted output goes when the target holds a finished one: the first of
        ``<name>.interrupted``, ``<name>.interrupted-2`` ... that is free or an interrupted
        output of this kind (replaced); never a folder that is something else."""
        base = self.target.with_name(self.target.name + ".interrupted")
        for i in range(1, 10000):
            cand = base if i == 1 else base.with_name(f"{base.name}-{i}")
            if (
                not cand.exists()
                or self.kind.owns(cand)
                or (cand.is_dir() and not any(cand.iterdir()))
            ):
                return cand
        raise RunFolderError(
            f"{base}: no free name for the interrupted output", exit_codes.BAD_INPUT
        )

    def destination(self, status: str | None) -> Path:
        """Where :meth:`commit` puts an output of this ``status``: the target, or for an
        interrupted output while the target holds a finished one, its ``.interrupted``
        sibling."""
        if status == "interrupted" and self.kind.finished(self.target):
            return self._interrupted_target()
        return self.target

    def commit(self, summary: dict[str, Any]) -> Path:
        """Write the marker (``summary`` as JSON; for the kinds other than ``run`` with the
        job's name added) last, then move the output into place (atomically where the kernel
        can). Returns the final folder.

        An output whose ``status`` is ``interrupted`` never replaces an existing finished output
        of its kind: it goes to the sibling ``<name>.interrupted`` instead (see
        :meth:`_interrupted_target`); :attr:`target` says where it went. What appeared in the
        target while the job worked is never deleted (:meth:`_into_place`).
        """
        final = self.destination(summary.get("status"))
        if final != self.target:
            if final != self.target.with_name(self.target.name + ".interrupted"):
                self.notes.append(
                    f"{self.target.name}.interrupted holds something else: the interrupted "
                    f"output went to {final.name}"
                )
            self._before = listing(final)
            self.target = final
        if self.kind.marker != MARKER:
            summary = {"job": self.kind.job, **summary}
        text = json.dumps(summary, indent=2, allow_nan=False) + "\n"

        def write_summary(path: Path) -> None:
            with open(path, "w", encoding="utf-8") as fh:
                fh.write(text)
                fh.flush()
                os.fsync(fh.fileno())

        self.write(self.kind.marker, write_summary)
        fsync_dir(self.path)
        try:
            self._into_place()
        except OSError as exc:
            raise RunFolderError(
                io_message(exc, self.target, f"move the {self.kind.what} into"),
                exit_codes.OUTPUT_ERROR,
            ) from None
        self.committed = True
        self.path = self.target
        fsync_dir(self.target.parent)
        return self.target

    def _into_place(self) -> None:
        """Move the temporary folder onto the target. The target is swapped with it; the folder
        swapped out is removed only when it holds nothing that appeared during the job (nothing
        beyond what was there when the job began). Otherwise the swap is undone and the new
        output is moved in beside what appeared, when the target was free when the job began
        and no name clashes (the marker last); else :class:`RunFolderError` (exit 4), both
        kept, the new output in ``<name>.new``."""
        target = self.target
        if not os.path.lexists(target):
            try:
                rename_new(self.path, target)
                return
            except FileExistsError:
                pass  # made meanwhile: swapped below
            except OSError as exc:
                if exc.errno not in (errno.ENOTEMPTY, errno.EEXIST):
                    raise
        old = set_aside(target)
        swapped = exchange(self.path, target)
        if not swapped:
            os.rename(target, old)
            os.rename(self.path, target)
        out_now = self.path if swapped else old
        appeared = (listing(out_now) or frozenset()) - (self._before or frozenset())
        if not appeared:
            shutil.rmtree(out_now, ignore_errors=True)  # the old output, now swapped out
            return
        # something the job did not write: swap back, then beside it or refuse
        if swapped:
            exchange(self.path, target)
        else:
            os.rename(target, self.path)
            os.rename(old, target)
        mine = sorted(os.listdir(self.path))
        clash = [n for n in mine if os.path.lexists(target / n)]
        if not self._before and not clash:
            for name in [n for n in mine if n != self.kind.marker] + [self.kind.marker]:
                rename_new(self.path / name, target / name)
            os.rmdir(self.path)
            self.notes.append(
                f"{target} was made or filled while the job worked ({names_text(appeared)}): kept; "
                f"the {self.kind.what} was moved in beside it"
            )
            return
        new = free_sibling(target, ".new")
        os.rename(self.path, new)
        self.path = new
        self.committed = True  # kept: never removed
        raise RunFolderError(
            f"{target} changed while the job worked ({names_text(appeared)} appeared"
            + (f"; {names_text(clash)} would be replaced" if clash else "")
            + f"): it is kept as it is, and the new {self.kind.what} is in {new}",
            exit_codes.BUSY,
        )


class RunFolder(OutputFolder):
    """A run folder being written (:class:`OutputFolder` of :data:`RUN`)."""

    def __init__(self, target: Path, force: bool = False) -> None:
        super().__init__(target, force=force, kind=RUN)
