"""A set of files written together (:class:`OutputFiles`: a flight log and its sidecar, the
generated pages of a checkout, a scenario copy, a sweep's report): staged in a temporary folder,
renamed into place at the commit, the main file last; a file that appeared at a target during
the job never replaced; a linked file followed."""

from __future__ import annotations

import os
import shutil
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from yak54sim import exit_codes
from yak54sim.runfolder.claim import Claim, ClaimedOutput
from yak54sim.runfolder.paths import RunFolderError, absolute, check_path, io_message
from yak54sim.runfolder.temporaries import free_sibling, identity, move, rename_new, temporary


def _follow(path: Path) -> Path:
    """``path``, or where it points when it is a symbolic link (the file it names is written;
    the link is kept)."""
    return Path(os.path.realpath(path)) if path.is_symlink() else path


class OutputFiles(ClaimedOutput):
    """A set of files in one folder written together (a flight-log CSV and its sidecar; the
    generated pages of a checkout), with the output discipline of a folder: claimed (locked,
    leftovers removed, parents made), every file written first into a temporary folder in
    :attr:`root` (``.<first name>.part-<pid>``, :attr:`path`, where the files keep their names
    relative to :attr:`root`) and all renamed into place at :meth:`commit`, the first named (the
    main file, whose name the lock and the temporary folder take) last. Existing files are
    replaced only with ``force`` and only when ``owned()`` says they are this job's own; a file
    that appears at a target (or is replaced there) while the job works is never replaced. A
    target that is a symbolic link is followed. Use as a context manager; leaving without a
    commit removes the temporary folder and leaves the targets as they were."""

    def __init__(
        self,
        targets: Sequence[Path],
        owned: Callable[[], bool],
        force: bool = False,
        what: str = "output",
        root: Path | None = None,
    ) -> None:
        self.given = [Path(t) for t in targets]
        self.root_given = Path(root) if root is not None else self.given[0].parent
        self.targets = self.given
        self.owned = owned
        self.force = force
        self.what = what
        self.root = self.root_given
        self.path = self.root
        self.committed = False
        self.notes: list[str] = []
        self._claim: Claim | None = None
        self._real: dict[Path, Path] = {}
        self._before: dict[Path, tuple[int, int] | None] = {}

    def _relative(self, target: Path) -> Path:
        return self.root / os.path.relpath(
            os.path.abspath(target), os.path.abspath(self.root_given)
        )

    def __enter__(self) -> OutputFiles:
        for t in self.given:
            check_path(t)
        self.root = absolute(self.root_given)
        self.targets = [self._relative(t) for t in self.given]
        for given, t in zip(self.given, self.targets, strict=True):
            real = _follow(t)
            if real.exists() and not real.is_file():
                raise RunFolderError(f"{given}: exists and is not a file", exit_codes.BAD_INPUT)
            self._real[t] = real
        first = self.targets[0]
        claim = self._claim = Claim(first, self.what, anchor=self.root / first.name).__enter__()
        with self._released_on_error(self.root):
            there = [g for g, t in zip(self.given, self.targets, strict=True) if t.exists()]
            if there:
                if not self.owned():
                    raise RunFolderError(
                        f"{', '.join(map(str, there))}: already there and not a {self.what} "
                        "written by yak54sim: never replaced; remove it or write elsewhere",
                        exit_codes.BAD_INPUT,
                    )
                if not self.force:
                    raise RunFolderError(
                        f"{', '.join(map(str, there))}: already there; use --force to replace "
                        f"the {self.what}, or --out another file",
                        exit_codes.BAD_INPUT,
                    )
            self.notes = list(claim.notes)
            self._before = {t: identity(self._real[t]) for t in self.targets}
            self.path = temporary(self.root / first.name)
            self.path.mkdir()
        return self

    def staged(self, target: Path) -> Path:
        """Where one of the targets is written before the commit."""
        t = self._relative(target)
        if t not in self.targets:
            raise ValueError(f"{target} is not one of this output's files")
        return self.path / t.relative_to(self.root)

    def drop(self, target: Path) -> None:
        """Leave out one of the targets (not the first) that the job decided not to write: it is
        left as it was."""
        t = self._relative(target)
        if t in self.targets[1:]:
            self.targets = [x for x in self.targets if x != t]

    def stage(self, target: Path, writer: Callable[[Path], object]) -> Path:
        """Write one of the targets into the temporary folder (``writer(path)``)."""
        tmp = self.staged(target)
        try:
            tmp.parent.mkdir(parents=True, exist_ok=True)
            writer(tmp)
        except OSError as exc:
            raise RunFolderError(
                io_message(exc, target, "write"), exit_codes.OUTPUT_ERROR
            ) from None
        return tmp

    def _refuse(self, changed: Sequence[Path]) -> None:
        """Keep what appeared and the new files: the staged folder becomes ``<first>.new``."""
        new = free_sibling(self.root / self.targets[0].name, ".new")
        os.rename(self.path, new)
        self.path = self.root
        raise RunFolderError(
            f"{', '.join(str(c) for c in changed)}: appeared or changed while the job worked: "
            f"kept as it is; the new {self.what} is in {new}",
            exit_codes.BUSY,
        )

    def commit(self) -> list[Path]:
        """Rename every staged file onto its target (a link's file): the others in their order,
        then the first (the main file: a flight log's CSV after its sidecar, a sweep file after
        its base). A target that appeared or was replaced during the job is never replaced
        (:class:`RunFolderError`, exit 4, the new files kept in ``<first>.new``)."""
        missing = [t for t in self.targets if not (self.path / t.relative_to(self.root)).is_file()]
        if missing:
            raise ValueError(f"not staged: {missing}")
        changed = [t for t in self.targets if identity(self._real[t]) != self._before[t]]
        if changed:
            self._refuse(changed)
        t = self.targets[0]
        try:
            for t in [*self.targets[1:], self.targets[0]]:
                real = self._real[t]
                real.parent.mkdir(parents=True, exist_ok=True)
                staged = self.path / t.relative_to(self.root)
                if self._before[t] is None:
                    rename_new(staged, real)
                else:
                    move(staged, real)
        except FileExistsError:
            self._refuse([t])
        except OSError as exc:
            raise RunFolderError(io_message(exc, t, "write"), exit_codes.OUTPUT_ERROR) from None
        self.committed = True
        shutil.rmtree(self.path, ignore_errors=True)
        return list(self.targets)

    def __exit__(self, *exc_info: Any) -> None:
        if self.path != self.root:
            shutil.rmtree(self.path, ignore_errors=True)
        self._release()


def write_whole(
    out_dir: Path, names: Sequence[str], writer: Callable[[Path], object], what: str = "report"
) -> list[Path]:
    """Write the files ``names`` (relative to ``out_dir``, e.g. a report's ``report.md``,
    ``report.html`` and ``figures/*.png``) by ``writer(folder)`` into a temporary folder, then
    rename them all into place (the first named last): a failure leaves the earlier files as
    they were, and no mix of old and new."""
    out_dir = Path(out_dir)
    with OutputFiles(
        [out_dir / n for n in names], owned=lambda: True, force=True, what=what, root=out_dir
    ) as files:
        writer(files.path)
        return files.commit()
