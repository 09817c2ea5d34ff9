"""The output discipline (yak54sim/runfolder/) held by every job that writes: one parametrised
suite of faults over the jobs, not a copy per job.

Each job of :data:`JOBS` is run through the front door (``yak54sim.cli.main``, in process, or
``python -m yak54sim`` where a signal or a closed pipe is the fault) into an output of its kind:
a folder (run, sweep-rerun, reproduce, compare-flight, estimate-wind, sweep, calibrate) or a set
of files (import-log: a CSV and its sidecar; docs: the generated pages of a checkout; scenarios
copy). The
faults: an existing output of the job kept without ``--force`` and replaced whole with it; a
folder or file the job did not write never replaced; a second writer refused at once (exit 4);
a full or read-only file system (a small tmpfs; root only) leaving the earlier output as it was
with a one-line error (exit 3); leftovers of a killed job cleaned up, with a note; nothing written
beside the output; a symlinked output followed, the link kept; SIGINT keeping what finished
(exit 130, no traceback); a closed standard output changing nothing in what is written.
"""

from __future__ import annotations

import hashlib
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest
from conftest import root_only
from terminal import OnATerminal

from yak54sim import exit_codes
from yak54sim.cli import main as cli_main
from yak54sim.runfolder import OutputLock

ROOT = Path(__file__).resolve().parents[1]
LOITER = ROOT / "scenarios" / "loiter.yaml"
ULG = ROOT / "tests" / "data" / "px4_sample_log_small.ulg"
FLIGHT = ROOT / "scenarios" / "flight-sample" / "flight.csv"
TINY_SWEEP = """\
name: tiny
base: {loiter}
set:
  duration_s: 3
runs: 2
seed: 3
vary:
  wind.speed_mps: {{dist: uniform, low: 2.0, high: 5.0}}
"""


@dataclass(frozen=True)
class Job:
    """One job as the suite drives it."""

    name: str
    argv: Callable[[Path, dict], list[str]]
    """The yak54sim arguments writing to ``out`` (the folder, or the first file of a set)."""
    kind: str = "folder"
    """``folder`` (the output is one folder), ``files`` (a set of files in a folder)."""
    files: Callable[[Path], list[Path]] = lambda out: [out]
    """The files of a file-set output, given ``out``."""
    force: bool = True
    """Whether ``--force`` replaces the job's own earlier output (docs always does)."""
    long: bool = False
    """Long enough to be interrupted by a signal while it works."""


def _docs_out(tmp: Path) -> Path:
    """A minimal checkout for ``yak54sim docs --out``: the files the generators read."""
    root = tmp / "checkout"
    (root / "docs").mkdir(parents=True)
    (root / "tests").mkdir()
    shutil.copy(ROOT / "pyproject.toml", root / "pyproject.toml")
    shutil.copy(ROOT / "README.md", root / "README.md")
    shutil.copy(ROOT / "docs" / "validation.md", root / "docs" / "validation.md")
    return root


JOBS = [
    Job(
        "run",
        lambda out, ctx: [
            "run",
            str(LOITER),
            "--duration",
            "2",
            "--no-plots",
            "--quiet",
            "--out",
            str(out),
        ],  # noqa: E501
        long=True,
    ),
    Job(
        "sweep-rerun",
        lambda out, ctx: [
            "sweep-rerun",
            str(ctx["sweep"]),
            ctx["key"],
            "--no-plots",
            "--quiet",
            "--out",
            str(out),
        ],  # noqa: E501
    ),
    Job(
        "reproduce",
        lambda out, ctx: [
            "reproduce",
            "--only",
            "ch3_sigma_p_small",
            "--jobs",
            "1",
            "--quiet",
            "--out",
            str(out),
        ],  # noqa: E501
        long=True,
    ),
    Job(
        "compare-flight",
        lambda out, ctx: [
            "compare-flight",
            str(ctx["run_csv"]),
            "--sim",
            str(ctx["run_csv"]),
            "--quiet",
            "--out",
            str(out),
        ],  # noqa: E501
    ),
    Job(
        "estimate-wind",
        lambda out, ctx: ["estimate-wind", str(FLIGHT), "--quiet", "--out", str(out)],
    ),
    Job(
        "sweep",
        lambda out, ctx: [
            "sweep",
            str(ctx["sweep_file"]),
            "--workers",
            "1",
            "--quiet",
            "--out",
            str(out),
        ],  # noqa: E501
        long=True,
    ),
    Job(
        "calibrate",
        lambda out, ctx: [
            "calibrate",
            "--training",
            "ch3_sigma_p_small",
            "--models",
            "cg",
            "--cy0=-0.013",
            "--mass-scale",
            "1.0",
            "--gm-std",
            "1.0,2.5",
            "--gps-std",
            "1.7",
            "--seeds",
            "1",
            "--jobs",
            "1",
            "--quiet",
            "--out",
            str(out),
        ],  # two grid points at one seed: a fit with a choice, in seconds (the default grid,
        # 9 points at five seeds, is 45 runs, which the output protocol does not need)
        long=True,
    ),
    Job(
        "import-log",
        lambda out, ctx: ["import-log", str(ULG), "--quiet", "--out", str(out)],
        kind="files",
        files=lambda out: [out, out.with_suffix(".json")],
    ),
    Job(
        "scenarios-copy",
        lambda out, ctx: ["scenarios", "copy", "sweeps/ci_wind", str(out.parent), "--quiet"],
        kind="files",
        files=lambda out: [out.parent / "sweeps" / "ci_wind.yaml", out.parent / "loiter.yaml"],
        force=False,
    ),
]
FOLDER_JOBS = [j for j in JOBS if j.kind == "folder"]
BY_NAME = {j.name: j for j in JOBS}


def flown(jobs: list[Job]) -> list:
    """``jobs`` as parameters for a fault that lets the job do its whole work: the reproduction
    (tens of seconds a time) is marked slow there, run in CI with the acceptance runs."""
    return [
        pytest.param(j, id=j.name, marks=pytest.mark.slow if j.name == "reproduce" else ())
        for j in jobs
    ]


def _target(job: Job, where: Path) -> Path:
    """The output path of ``job`` under the folder ``where``."""
    return where / ("flight.csv" if job.name == "import-log" else "out")


@pytest.fixture(scope="module")
def ctx(tmp_path_factory) -> dict:
    """Inputs the jobs need: a short run's log and a tiny sweep with one row to rerun."""
    base = tmp_path_factory.mktemp("inputs")
    run = base / "run"
    assert (
        cli_main(
            ["run", str(LOITER), "--duration", "20", "--no-plots", "--quiet", "--out", str(run)]
        )
        == 0
    )  # noqa: E501
    sweep_file = base / "tiny.yaml"
    sweep_file.write_text(TINY_SWEEP.format(loiter=LOITER))
    sweep = base / "sweep"
    assert (
        cli_main(["sweep", str(sweep_file), "--workers", "1", "--quiet", "--out", str(sweep)]) == 0
    )  # noqa: E501
    return {
        "run_csv": run / "run.csv",
        "sweep": sweep,
        "key": "r00000-base",
        "sweep_file": sweep_file,
    }


def _run(job: Job, out: Path, ctx: dict, *extra: str) -> int:
    return cli_main([*job.argv(out, ctx), *extra])


def _tree(path: Path) -> dict[str, str]:
    """Digest of every file under ``path`` (or of the file ``path``)."""
    if path.is_file():
        return {path.name: hashlib.sha256(path.read_bytes()).hexdigest()}
    return {
        str(p.relative_to(path)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(path.rglob("*"))
        if p.is_file()
    }


def _state(job: Job, out: Path) -> dict[str, str]:
    if job.kind == "folder":
        return _tree(out)
    return {
        str(f.relative_to(out.parent)): hashlib.sha256(f.read_bytes()).hexdigest()
        for f in job.files(out)
    }


def _no_leftovers(parent: Path) -> None:
    left = [p.name for p in parent.rglob(".*") if ".part-" in p.name or ".old-" in p.name]
    assert left == []


# ---- an existing output ------------------------------------------------------------------------


@pytest.mark.parametrize("job", flown([j for j in JOBS if j.force]))
def test_its_own_output_is_kept_without_force_and_replaced_whole_with_it(job, ctx, tmp_path):
    out = _target(job, tmp_path)
    assert _run(job, out, ctx) == 0
    before = _state(job, out)
    assert _run(job, out, ctx) == exit_codes.BAD_INPUT
    assert _state(job, out) == before  # refused: untouched
    assert _run(job, out, ctx, "--force") == 0
    assert set(_state(job, out)) == set(before)  # the same files, written anew
    _no_leftovers(tmp_path)


def test_scenario_copy_keeps_its_own_copy_and_never_replaces_an_edited_one(ctx, tmp_path, capsys):
    job = BY_NAME["scenarios-copy"]
    out = _target(job, tmp_path)
    assert _run(job, out, ctx) == 0
    before = _state(job, out)
    capsys.readouterr()
    loud = [a for a in job.argv(out, ctx) if a != "--quiet"]
    assert cli_main(loud) == 0  # its own earlier copy, byte for byte: recognised, kept
    assert capsys.readouterr().out.count("kept ") == len(job.files(out))
    assert _state(job, out) == before
    edited = job.files(out)[1]
    edited.write_text(edited.read_text() + "# my change\n")
    before = _state(job, out)
    capsys.readouterr()
    assert _run(job, out, ctx) == exit_codes.BAD_INPUT
    err = capsys.readouterr().err
    assert "never replaced" in err and str(edited) in err and err.strip().count("\n") == 0
    assert _state(job, out) == before


@pytest.mark.parametrize("force", [False, True], ids=["plain", "force"])
@pytest.mark.parametrize("job", JOBS, ids=lambda j: j.name)
def test_a_folder_or_file_it_did_not_write_is_never_replaced(job, ctx, tmp_path, force, capsys):
    out = _target(job, tmp_path)
    if job.kind == "folder":
        out.mkdir()
        (out / "report.md").write_text("the user's own notes\n")  # e.g. another job's report
    else:
        for f in job.files(out):
            f.parent.mkdir(parents=True, exist_ok=True)
            f.write_text("the user's own file\n")
    before = _state(job, out) if job.kind == "files" else _tree(out)
    extra = ("--force",) if force and job.force else ()
    assert _run(job, out, ctx, *extra) == exit_codes.BAD_INPUT
    err = capsys.readouterr().err
    assert "never replaced" in err and err.strip().count("\n") == 0
    assert (_state(job, out) if job.kind == "files" else _tree(out)) == before


def test_docs_write_only_into_a_checkout(tmp_path, capsys):
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "README.md").write_text("my own readme\n")
    assert cli_main(["docs", "--out", str(foreign)]) == exit_codes.BAD_INPUT
    assert "not a yak54sim source checkout" in capsys.readouterr().err
    assert (foreign / "README.md").read_text() == "my own readme\n"
    assert sorted(p.name for p in foreign.iterdir()) == ["README.md"]
    root = _docs_out(tmp_path)
    assert cli_main(["docs", "--quiet", "--out", str(root)]) == 0
    assert cli_main(["docs", "--check", "--out", str(root)]) == 0
    _no_leftovers(root)


@pytest.mark.serial
@pytest.mark.parametrize("job", JOBS, ids=lambda j: j.name)
def test_an_output_name_over_the_file_systems_limit_is_refused_at_once(job, ctx, tmp_path, capsys):
    long = "x" * 300  # over NAME_MAX (255 bytes): is_symlink() raised ENAMETOOLONG
    out = tmp_path / (long + ".csv" if job.name == "import-log" else long)
    if job.name == "scenarios-copy":
        out = tmp_path / long / "out"  # the copy goes into out.parent
    t0 = time.perf_counter()
    try:
        code = _run(job, out, ctx)
    except SystemExit as exc:  # argparse's usage error (--out's type)
        code = exc.code
    assert code == exit_codes.BAD_INPUT
    assert time.perf_counter() - t0 < 5.0
    err = capsys.readouterr().err
    assert "bytes long" in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


def test_docs_out_over_the_limit_is_refused(tmp_path, capsys):
    with pytest.raises(SystemExit) as info:
        cli_main(["docs", "--out", str(tmp_path / ("x" * 300))])
    assert info.value.code == exit_codes.BAD_INPUT
    assert "bytes long" in capsys.readouterr().err


# ---- another writer ----------------------------------------------------------------------------


@pytest.mark.serial  # refused within 5 s of wall time
@pytest.mark.parametrize("job", JOBS, ids=lambda j: j.name)
def test_a_second_writer_is_refused_at_once(job, ctx, tmp_path, capsys):
    out = _target(job, tmp_path)
    held = job.files(out)[0] if job.kind == "files" else out
    with OutputLock(held):
        t0 = time.perf_counter()
        assert _run(job, out, ctx) == exit_codes.BUSY
        assert time.perf_counter() - t0 < 5.0  # nothing was flown or imported first
    assert "another job" in capsys.readouterr().err
    assert not out.exists()


def test_docs_second_writer_is_refused(tmp_path, capsys):
    root = _docs_out(tmp_path)
    with OutputLock(root / "docs" / "scenarios.md"):
        assert cli_main(["docs", "--quiet", "--out", str(root)]) == exit_codes.BUSY
    assert "another job" in capsys.readouterr().err


# ---- leftovers and what is written beside --------------------------------------------------------


@pytest.mark.parametrize("job", flown(JOBS))
def test_leftovers_of_a_killed_job_are_removed_with_a_note(job, ctx, tmp_path, capsys):
    out = _target(job, tmp_path)
    first = job.files(out)[0] if job.kind == "files" else out
    out.parent.mkdir(parents=True, exist_ok=True)
    left = out.parent / f".{first.name}.part-999999"  # temporary folders live beside --out
    left.mkdir()
    (left / "half.csv").write_text("1,2\n")
    assert _run(job, out, ctx) == 0
    assert not left.exists()
    assert f"removed {left}" in capsys.readouterr().err


@pytest.mark.parametrize("job", flown(JOBS))
def test_nothing_is_written_beside_the_output(job, ctx, tmp_path):
    where = tmp_path / "parent"
    where.mkdir()
    out = _target(job, where)
    assert _run(job, out, ctx) == 0
    expected = (
        {out.name}
        if job.kind == "folder"
        else {f.relative_to(where).parts[0] for f in job.files(out)}
    )  # noqa: E501
    assert {p.name for p in where.iterdir()} == expected


@pytest.mark.parametrize("job", flown([j for j in FOLDER_JOBS if j.force]))
def test_a_symlinked_output_is_followed_and_the_link_kept(job, ctx, tmp_path):
    real = tmp_path / "real"
    assert _run(job, real, ctx) == 0
    link = tmp_path / "link"
    link.symlink_to(real, target_is_directory=True)
    assert _run(job, link, ctx, "--force") == 0
    assert link.is_symlink() and link.resolve() == real.resolve()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link", "real"]


# ---- full and read-only file systems (a real tmpfs: root only) ---------------------------------


@root_only
@pytest.mark.parametrize("job", flown([j for j in JOBS if j.force]))
def test_a_full_disk_leaves_the_earlier_output_as_it_was(job, ctx, tmpfs, capsys):
    fs = tmpfs("size=16m")
    out = _target(job, fs)
    assert _run(job, out, ctx) == 0
    before = _state(job, out)
    filler = fs / "filler"
    subprocess.run(["dd", "if=/dev/zero", f"of={filler}", "bs=64k"], capture_output=True)  # noqa: S603,S607
    capsys.readouterr()
    code = _run(job, out, ctx, "--force")
    err = capsys.readouterr().err
    assert code == exit_codes.OUTPUT_ERROR, err
    assert "no space left" in err and err.strip().count("\n") == 0
    assert _state(job, out) == before
    _no_leftovers(fs)


@root_only
@pytest.mark.serial  # found within 5 s of wall time
@pytest.mark.parametrize("job", JOBS, ids=lambda j: j.name)
def test_a_read_only_file_system_is_found_before_any_work(job, ctx, tmpfs, capsys):
    ro = tmpfs("ro,size=64k")
    t0 = time.perf_counter()
    code = _run(job, _target(job, ro / "sub"), ctx)
    err = capsys.readouterr().err
    assert code == exit_codes.OUTPUT_ERROR, err
    assert time.perf_counter() - t0 < 5.0
    assert "read-only file system" in err and err.strip().count("\n") == 0


# ---- signals and a closed standard output -------------------------------------------------------


def _cli(args: list[str], **kw) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "yak54sim", *args],
        cwd=ROOT,
        stderr=subprocess.PIPE,
        text=True,
        **kw,
    )


def _long(job: Job, out: Path, ctx: dict) -> list[str]:
    """The job's arguments, made long enough to be stopped while it works."""
    args = job.argv(out, ctx)
    if job.name == "run":
        # the longest flight a scenario allows: minutes of wall time however fast the machine
        args = [a for a in args if a not in ("--duration", "2")] + ["--set", "duration_s=7200"]
    if job.name == "reproduce":
        args[args.index("ch3_sigma_p_small")] = "ch3_*"  # seven experiments, one at a time
    if job.name == "calibrate":  # seven experiments on six grid points, one run at a time
        from yak54sim.reproduce.experiments import by_key

        ch3 = [key for key in by_key() if key.startswith("ch3_")]  # reproduce's ch3_*
        args[args.index("ch3_sigma_p_small")] = ",".join(ch3)
        args[args.index("cg")] = "cg,fin"
        args[args.index("--cy0=-0.013")] = "--cy0=-0.013,-0.007"
    if job.name == "sweep":
        long_file = out.parent / "long.yaml"
        long_file.write_text(
            TINY_SWEEP.format(loiter=LOITER)
            .replace("runs: 2", "runs: 40")
            .replace("duration_s: 3", "duration_s: 120")
        )
        args[1] = str(long_file)
    return args


@pytest.mark.parametrize("job", [j for j in JOBS if j.long], ids=lambda j: j.name)
def test_sigint_keeps_what_finished_without_a_traceback(job, ctx, tmp_path):
    """SIGINT once the job shows a first piece of work finished on its terminal (a simulated
    second flown, a sweep row recorded, an experiment completed), not after a fixed sleep."""
    out = _target(job, tmp_path)
    cli = OnATerminal(*[a for a in _long(job, out, ctx) if a != "--quiet"])
    cli.wait_for()
    cli.proc.send_signal(signal.SIGINT)
    err = cli.finish()
    assert cli.proc.returncode == exit_codes.INTERRUPTED_SIGINT, err
    assert "Traceback" not in err
    assert out.is_dir()  # what finished is kept
    _no_leftovers(tmp_path)


@pytest.mark.parametrize("job", flown(JOBS))
def test_a_closed_stdout_changes_nothing_written(job, ctx, tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir()
    b.mkdir()
    assert _run(job, _target(job, a), ctx) == 0
    args = [x for x in job.argv(_target(job, b), ctx) if x != "--quiet"]
    proc = _cli(args, stdout=subprocess.PIPE)
    proc.stdout.close()  # the reader went away before the job printed anything
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    assert "Broken pipe" not in err and "Traceback" not in err
    assert set(_state(job, _target(job, b))) == set(_state(job, _target(job, a)))
