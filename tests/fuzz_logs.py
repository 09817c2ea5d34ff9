"""Fuzzed flight logs (issue 28 item 7): seeded corpora of MAVLink telemetry logs (.tlog),
ArduPilot DataFlash logs (.bin), PX4 ULogs (.ulg) and flight-log CSVs with their sidecars, each
case run through the command a user runs on it, in a worker process with a time bound.

**Seeds.** The real logs of ``tests/data`` and the flight sample: the DataFlash log and the
ULog as they are; of the telemetry log its parameters, its home position and the last 15 % of
its records (ground, VTOL take-off, transition and automatic flight in 2,900 records), a PX4
VTOL's telemetry written here with pymavlink's encoder, and the first 40 s of the fixed-wing
AUTO flight of ``tests/flight_sim_tlog.py`` (its mission: MISSION_COUNT, MISSION_ITEM_INT,
MISSION_CURRENT; issue 25); the flight sample's CSV and sidecar.

**Cases.** Each case is one seeded draw (``random.Random`` of the format, seed and index) of
one to three edits:

* ``.tlog``: *field edits*, a message's field (any type in the file, mostly the ones the
  importer reads) set to a hostile value for its MAVLink type (extremes of the integer type,
  NaN, infinities, the largest float, text) and the message re-encoded with pymavlink's MAVLink
  writer; record edits (a type dropped, records duplicated, reordered, a receive time set to 0
  or far ahead); *mission edits* (a mission item dropped, two swapped, one repeated with
  other contents, the MISSION_COUNT changed); *byte edits*;
* ``.bin``: *field edits* through the file's own FMT records (a field of a record packed with
  a hostile value of its format character; an FMT record's length, format characters, name or
  column names changed; a type's records dropped); *byte edits*;
* ``.ulg``: *field edits* through pyulog (a topic's field set to a hostile value of its dtype
  in one sample or all, timestamps, a topic or a field dropped, a parameter changed) written
  back with ``ULog.write_ulog``; *byte edits* (mostly in the definitions section);
* CSV: a cell, a column, the header or rows edited (hostile numbers and text, 309-digit
  integers, repeated or reversed rows, a cut line, a BOM, NUL bytes); or the sidecar (a key
  dropped or given a wrong type, a NaN, an origin off the globe, deep nesting, not JSON).

*Byte edits* are random bytes overwritten, runs zeroed or set to FF, bytes inserted, chunks
deleted or duplicated, the file cut.

**Commands.** ``yak54sim import-log CASE --out DIR/out/flight.csv`` (sometimes ``--rate-hz``,
``--json``, ``--allow-truncated``); ``yak54sim estimate-wind CASE.csv`` (sometimes ``--out``).

**What every case must do** (:func:`problems`): exit 0, 1 or 2 within :data:`TIME_BOUND_S`;
on 2 print exactly one line on stderr, the command's ``error:`` line, and nothing on stdout
(the input is refused before any work); on 1 end stderr with that one ``error:`` line (after
any warnings about the data the job used); on 0 print only warnings on stderr; never a
traceback, never the importer's line for an error no check names (``importing.UNFORESEEN``);
on 1 or 2 write nothing (the output folder and its parents not created); on 0 the import's CSV
and sidecar are there.

``python tests/fuzz_logs.py [--cases N] [--seed S] [FORMAT ...]`` runs the corpora and prints
the counts by format (cases, exit codes, the longest case, tracebacks, hangs).
"""

from __future__ import annotations

import copy
import json
import math
import multiprocessing
import os
import random
import shutil
import struct
import sys
import tempfile
import time
import traceback
from collections import Counter
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

HERE = Path(__file__).resolve().parent
DATA = HERE / "data"
SAMPLE = HERE.parent / "scenarios" / "flight-sample"
FORMATS = ("tlog", "bin", "ulg", "csv")
TIME_BOUND_S = 120.0
"""Longest a case may take (the readers' own budget is 30 s plus 10 s per MB, and an import
of the most rows it writes takes about 40 s on a loaded 2-core machine); a case still running
then is a hang."""


@dataclass(frozen=True)
class Case:
    """One fuzzed input and the command run on it."""

    format: str
    index: int
    what: str
    """The edits, in words (to reproduce a failure: the format, seed and index)."""
    argv: tuple[str, ...]
    folder: str
    """The case's folder: its input, and the output the command must not write on a refusal."""
    out: str
    """The output the command writes on success ("" when it writes none)."""


@dataclass(frozen=True)
class Outcome:
    case: Case
    code: int | None
    """The exit code; None for a hang (killed at the time bound)."""
    stdout: str
    stderr: str
    seconds: float
    escaped: str
    """The traceback of an exception that escaped the command ("" normally)."""
    files: tuple[str, ...]
    """The files in the case's folder after the command (relative)."""


# ---- the worker: runs the cases with a time bound -----------------------------------------


def _run_one(case: Case) -> dict[str, Any]:
    from yak54sim.cli import main as cli

    out_f, err_f = tempfile.TemporaryFile(), tempfile.TemporaryFile()
    sys.stdout.flush()
    sys.stderr.flush()
    saved = (os.dup(1), os.dup(2))
    os.dup2(out_f.fileno(), 1)
    os.dup2(err_f.fileno(), 2)
    escaped = ""
    code: int | None = None
    start = time.monotonic()
    try:
        code = cli(list(case.argv))
    except SystemExit as exc:  # argparse
        code = exc.code if isinstance(exc.code, int) else 2
    except BaseException:  # noqa: B036 - a case must never raise: record what escaped
        escaped = traceback.format_exc()
    finally:
        seconds = time.monotonic() - start
        sys.stdout.flush()
        sys.stderr.flush()
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        os.close(saved[0])
        os.close(saved[1])
    texts = []
    for f in (out_f, err_f):
        f.seek(0)
        texts.append(f.read().decode("utf-8", errors="replace"))
        f.close()
    folder = Path(case.folder)
    files = tuple(sorted(str(p.relative_to(folder)) for p in folder.rglob("*")))
    return {
        "code": code,
        "stdout": texts[0],
        "stderr": texts[1],
        "seconds": seconds,
        "escaped": escaped,
        "files": files,
    }


def _worker(conn: Any) -> None:
    import yak54sim.cli  # noqa: F401 - loaded once, before the first case's clock starts
    import yak54sim.flight.cli.estimate_wind  # noqa: F401
    import yak54sim.flight.cli.import_log  # noqa: F401
    import yak54sim.flight.dataflash  # noqa: F401
    import yak54sim.flight.tlog  # noqa: F401
    import yak54sim.flight.ulog  # noqa: F401

    while (case := conn.recv()) is not None:
        conn.send(_run_one(case))


class Runner:
    """A worker process that runs cases one at a time; a case that outlives ``bound_s`` is a
    hang: the worker is killed and a new one started."""

    def __init__(self, bound_s: float = TIME_BOUND_S) -> None:
        self.bound_s = bound_s
        self._ctx = multiprocessing.get_context("spawn")
        self._proc: Any = None
        self._conn: Any = None

    def _start(self) -> None:
        parent, child = self._ctx.Pipe()
        self._proc = self._ctx.Process(target=_worker, args=(child,), daemon=True)
        self._proc.start()
        child.close()
        self._conn = parent

    def submit(self, case: Case) -> None:
        """Hand ``case`` to the worker (started if it is not running); :meth:`collect` waits."""
        if self._proc is None or not self._proc.is_alive():
            self._start()
        self._conn.send(case)
        self._case, self._sent = case, time.monotonic()

    def collect(self) -> Outcome:
        """The outcome of the submitted case; a hang when it outlives ``bound_s`` from its
        submission (the worker is killed)."""
        case = self._case
        left = self.bound_s - (time.monotonic() - self._sent)
        if not self._conn.poll(max(0.0, left)):
            self._proc.kill()
            self._proc.join()
            self._proc = None
            return Outcome(case, None, "", "", self.bound_s, "", ())
        r = self._conn.recv()
        return Outcome(
            case, r["code"], r["stdout"], r["stderr"], r["seconds"], r["escaped"], r["files"]
        )

    def close(self) -> None:
        if self._proc is not None and self._proc.is_alive():
            self._conn.send(None)
            self._proc.join(10)
            if self._proc.is_alive():
                self._proc.kill()
        self._proc = None

    def __enter__(self) -> Runner:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def problems(o: Outcome) -> list[str]:
    """What is wrong with a case's outcome (empty when it behaved)."""
    from yak54sim.flight.importing import UNFORESEEN

    c = o.case
    out: list[str] = []
    if o.code is None:
        return [f"hang: still running after {o.seconds:.0f} s"]
    if o.escaped:
        return ["traceback: " + o.escaped.strip().splitlines()[-1]]
    if o.code not in (0, 1, 2):
        out.append(f"exit {o.code}")
    if o.seconds > TIME_BOUND_S:
        out.append(f"took {o.seconds:.1f} s")
    err = o.stderr.strip().splitlines()
    if "Traceback" in o.stderr or "Traceback" in o.stdout:
        out.append("a traceback printed")
    if UNFORESEEN in o.stderr:
        out.append("an error no check names: " + o.stderr.strip()[:300])
    job = c.argv[0]
    if o.code in (1, 2):
        # exit 2, bad input: one line; exit 1, the job ran and could not answer: one error
        # line, after the warnings it printed about the data it used
        warned = err[:-1] if o.code == 1 else []
        if (
            not err
            or not err[-1].startswith(f"yak54sim {job}: error: ")
            or any(not w.startswith(f"yak54sim {job}: warning: ") for w in warned)
            or (o.code == 2 and len(err) != 1)
        ):
            out.append(f"{len(err)} stderr lines on exit {o.code}: {o.stderr[:300]!r}")
        if o.code == 2 and o.stdout.strip():
            out.append(f"stdout on exit 2: {o.stdout[:200]!r}")
        written = [f for f in o.files if not f.startswith("in")]
        if written:
            out.append(f"wrote {written} on exit {o.code}")
    if o.code == 0:
        noise = [line for line in err if not line.startswith(f"yak54sim {job}: warning: ")]
        if noise:
            out.append(f"stderr besides warnings: {noise[:3]}")
        if c.out and not (Path(c.out).is_file() and Path(c.out).with_suffix(".json").is_file()):
            out.append("exit 0 without the CSV and its sidecar")
    return out


@dataclass(frozen=True)
class Summary:
    """The counts of one corpus."""

    format: str
    cases: int
    codes: dict[str, int]
    max_seconds: float
    tracebacks: int
    hangs: int
    failed: tuple[str, ...]
    """One line per case with a problem (format, index, edits, problems)."""


def summarize(fmt: str, results: list[tuple[Outcome, list[str]]]) -> Summary:
    """The counts of a corpus from its outcomes and their :func:`problems`."""
    outcomes = [o for o, _ in results]
    codes = Counter("hang" if o.code is None else str(o.code) for o in outcomes)
    return Summary(
        format=fmt,
        cases=len(outcomes),
        codes=dict(sorted(codes.items())),
        max_seconds=max((o.seconds for o in outcomes), default=0.0),
        tracebacks=sum(1 for o in outcomes if o.escaped or "Traceback" in o.stderr),
        hangs=codes.get("hang", 0),
        failed=tuple(
            f"{fmt} #{o.case.index} ({o.case.what}): {'; '.join(p)}" for o, p in results if p
        ),
    )


# ---- hostile values -------------------------------------------------------------------------

INT_RANGES = {
    "int8_t": (-(2**7), 2**7 - 1),
    "uint8_t": (0, 2**8 - 1),
    "int16_t": (-(2**15), 2**15 - 1),
    "uint16_t": (0, 2**16 - 1),
    "int32_t": (-(2**31), 2**31 - 1),
    "uint32_t": (0, 2**32 - 1),
    "int64_t": (-(2**63), 2**63 - 1),
    "uint64_t": (0, 2**64 - 1),
}
F32_MAX = 3.4028234663852886e38
FLOATS32 = (math.nan, math.inf, -math.inf, F32_MAX, -F32_MAX, 1e30, -1e-30, 0.0, 1e9, -7.0)
FLOATS64 = (*FLOATS32, 1.7976931348623157e308, 7.4e303, -1e300)


def _hostile_int(rng: random.Random, lo: int, hi: int) -> int:
    pick = rng.random()
    if pick < 0.5:
        return rng.choice((lo, hi, 0, 1, hi // 2, max(lo, -1)))
    return rng.randint(lo, hi)


def _hostile_float(rng: random.Random, wide: bool = False) -> float:
    if rng.random() < 0.8:
        return rng.choice(FLOATS64 if wide else FLOATS32)
    return rng.uniform(-1e6, 1e6)


def _hostile_text(rng: random.Random, size: int) -> bytes:
    return rng.choice(
        (
            b"",
            b"\xff" * size,
            bytes(rng.randrange(256) for _ in range(size)),
            b"ArduPlane V99.9 " + b"x" * max(0, size - 16),
            b"PX4 v1" + b"\x00" * max(0, size - 6),
        )
    )[:size]


# ---- byte edits (every binary format) -------------------------------------------------------


def byte_edits(rng: random.Random, data: bytes, head: int = 16, hot: int = 0) -> tuple[bytes, str]:
    """One to three byte edits past the first ``head`` bytes (the format's magic, kept most of
    the time); half the offsets in the first ``hot`` bytes when given."""
    b = bytearray(data)
    done = []
    for _ in range(rng.randint(1, 3)):
        if len(b) <= head + 1:
            break
        lo = 0 if rng.random() < 0.05 else head
        hi = len(b) - 1
        if hot and rng.random() < 0.5:
            hi = min(hi, hot)
        at = rng.randint(lo, max(lo, hi))
        kind = rng.choice(("flip", "zero", "ff", "insert", "delete", "duplicate", "cut"))
        n = rng.choice((1, 2, 4, 8, 16, 64, 512))
        if kind == "flip":
            for _ in range(n):
                b[rng.randint(lo, len(b) - 1)] = rng.randrange(256)
        elif kind == "zero":
            b[at : at + n] = bytes(len(b[at : at + n]))
        elif kind == "ff":
            b[at : at + n] = b"\xff" * len(b[at : at + n])
        elif kind == "insert":
            b[at:at] = bytes(rng.randrange(256) for _ in range(n))
        elif kind == "delete":
            del b[at : at + n]
        elif kind == "duplicate":
            b[at:at] = b[rng.randint(0, len(b) - 1) :][: n * 8]
        else:
            del b[at:]
        done.append(f"{kind} {n} at {at}")
    return bytes(b), "bytes: " + ", ".join(done)


# ---- .tlog ----------------------------------------------------------------------------------


def _tlog_records(path: Path) -> list[tuple[float, Any]]:
    from pymavlink import mavutil

    m = mavutil.mavlogfile(str(path))
    out = []
    while (msg := m.recv_msg()) is not None:
        if msg.get_type() != "BAD_DATA":
            out.append((msg._timestamp, msg))
    m.close()
    return out


def _tlog_bytes(records: list[tuple[float, bytes]]) -> bytes:
    return b"".join(
        struct.pack(">Q", max(0, int(round(t * 1e6))) % 2**64) + buf for t, buf in records
    )


def _px4_seed() -> list[tuple[float, bytes]]:
    """60 s at 2 Hz of a PX4 standard VTOL: landed, hover, transition, MISSION (pymavlink's
    encoder), with its actuator controls, wind and parameters."""
    from pymavlink import mavutil

    ml = mavutil.mavlink
    mav = ml.MAVLink(None, srcSystem=1, srcComponent=1)
    mission = (mavutil.PX4_CUSTOM_MAIN_MODE_AUTO << 16) | (
        mavutil.PX4_CUSTOM_SUB_MODE_AUTO_MISSION << 24
    )
    recs = []
    for k, (name, value) in enumerate((("SYS_HAS_NUM_ASPD", 1.0), ("MAV_TYPE", 22.0))):
        p = mav.param_value_encode(name.encode(), value, 9, 2, k)
        recs.append((1.7e9 - 1.0 + k * 0.01, bytes(p.pack(mav))))
    north = 0.0
    for k in range(120):
        t = 0.5 * k
        air = t >= 10.0
        vtol = 3 if t < 20.0 else 1 if t < 25.0 else 4
        speed = 0.0 if t < 20.0 else 20.0
        north += 0.5 * speed
        mode = (mavutil.PX4_CUSTOM_MAIN_MODE_POSCTL << 16) if t < 20.0 else mission
        lat = int(round((47.0 + north / 111195.0) * 1e7))
        msgs = [
            mav.heartbeat_encode(22, ml.MAV_AUTOPILOT_PX4, 129, mode, 4 if air else 3),
            mav.attitude_encode(int(t * 1000), 0.1, 0.05, 0.2, 0.01, 0.0, 0.02),
            mav.gps_raw_int_encode(
                int(t * 1e6), 3, lat, 80000000, 500000, 100, 100, int(speed * 100), 0, 10
            ),
            mav.global_position_int_encode(
                int(t * 1000), lat, 80000000, 500000, 0, int(speed * 100), 0, 0, 0
            ),
            mav.extended_sys_state_encode(vtol, 2 if air else 1),
            mav.vfr_hud_encode(speed + 2.0, speed, 0, 60, 500.0, 0.0),
            mav.scaled_pressure_encode(int(t * 1000), 950.0, 0.5, 2000),
            mav.wind_cov_encode(int(t * 1e6), -2.0, 0.5, 0.0, 0, 0, 0, 0, 0),
            mav.actuator_control_target_encode(
                int(t * 1e6), 0, [0.1, -0.05, 0.02, 0.6, 0, 0, 0, 0]
            ),
            mav.nav_controller_output_encode(5.0, 0.0, 0, 0, 0, 10.0, 0.0, 1.5),
            mav.system_time_encode(int((1.7e9 + t) * 1e6), int(t * 1000)),
        ]
        recs += [(1.7e9 + t + 0.001 * i, bytes(m.pack(mav))) for i, m in enumerate(msgs)]
    return recs


class TlogSeeds:
    """The telemetry seeds as (receive time, message) records (parsed once)."""

    def __init__(self, work: Path) -> None:
        from yak54sim.flight import tlog

        real = _tlog_records(DATA / "arduplane_quadplane_2016.tlog")
        start = int(0.85 * len(real))
        home = max(i for i, (_, m) in enumerate(real[:start]) if m.get_type() == "HOME_POSITION")
        keep = set(tlog.WANTED)
        cut = [
            (t, m)
            for i, (t, m) in enumerate(real)
            if m.get_type() in ("PARAM_VALUE", "STATUSTEXT")
            or i == home
            or (i >= start and m.get_type() in keep)
        ]
        px4 = work / "px4-seed.tlog"
        px4.write_bytes(_tlog_bytes(_px4_seed()))
        from flight_sim_tlog import write

        plane = write(work / "plane-seed.tlog", max_s=40.0).path  # 40 s: its mission, cheap
        self.seeds = [cut, _tlog_records(px4), _tlog_records(plane)]
        self.wanted = keep | tlog.MISSION_TRANSFER


def _repack(msg: Any, field: str, value: Any) -> bytes:
    from pymavlink import mavutil

    mav = mavutil.mavlink.MAVLink(
        None, srcSystem=msg.get_srcSystem(), srcComponent=msg.get_srcComponent()
    )
    mav.seq = msg.get_seq()
    values = []
    for name in msg.get_fieldnames():
        v = value if name == field else getattr(msg, name)
        values.append(v.encode("latin-1", errors="replace") if isinstance(v, str) else v)
    return bytes(type(msg)(*values).pack(mav))


def _field_value(rng: random.Random, msg: Any, field: str) -> Any:
    cls = type(msg)
    kind = cls.fieldtypes[cls.fieldnames.index(field)]
    current = getattr(msg, field)
    if isinstance(current, str):
        return _hostile_text(rng, max(1, len(current) or 16)).decode("latin-1")
    if isinstance(current, (list, tuple)):
        return [_scalar(rng, kind) for _ in current]
    return _scalar(rng, kind)


def _scalar(rng: random.Random, kind: str) -> Any:
    if kind in INT_RANGES:
        return _hostile_int(rng, *INT_RANGES[kind])
    if kind == "char":
        return rng.choice((b"\x00", b"\xff", b"A"))
    return _hostile_float(rng, wide=kind == "double")


def tlog_case(rng: random.Random, seeds: TlogSeeds) -> tuple[bytes, str]:
    """A telemetry log with field, record or byte edits."""
    recs = list(rng.choice(seeds.seeds))
    pick = rng.random()
    if pick < 0.25:
        data = _tlog_bytes([(t, bytes(m.get_msgbuf())) for t, m in recs])
        return byte_edits(rng, data, head=0)
    done = []
    raw: list[tuple[float, bytes]] = [(t, bytes(m.get_msgbuf())) for t, m in recs]
    mission = [i for i, (_, m) in enumerate(recs) if m.get_type() == "MISSION_ITEM_INT"]
    if mission and pick < 0.32:
        return _mission_edit(rng, recs, raw, mission)
    if pick < 0.4:  # record edits
        kind = rng.choice(("drop type", "duplicate", "reorder", "receive time"))
        if kind == "drop type":
            gone = rng.choice(sorted({m.get_type() for _, m in recs}))
            raw = [r for r, (_, m) in zip(raw, recs, strict=True) if m.get_type() != gone]
            done.append(f"{gone} dropped")
        elif kind == "duplicate":
            i = rng.randrange(len(raw))
            raw[i:i] = [raw[i]] * rng.choice((2, 50, 2000))
            done.append(f"record {i} repeated")
        elif kind == "reorder":
            i = rng.randrange(len(raw))
            window = raw[i : i + 200]
            rng.shuffle(window)
            raw[i : i + 200] = window
            done.append(f"records {i}.. shuffled")
        else:
            i = rng.randrange(len(raw))
            t = rng.choice((0.0, 1e10, 1.8e13, raw[i][0] - 1e6))
            raw[i] = (t, raw[i][1])
            done.append(f"record {i} received at {t:g}")
        return _tlog_bytes(raw), "records: " + ", ".join(done)
    for _ in range(rng.randint(1, 3)):  # field edits, re-encoded
        idx = [i for i, (_, m) in enumerate(recs) if m.get_type() in seeds.wanted]
        i = rng.choice(idx) if idx and rng.random() < 0.85 else rng.randrange(len(recs))
        msg = recs[i][1]
        field = rng.choice(msg.get_fieldnames())
        every = rng.random() < 0.2
        targets = (
            [j for j, (_, m) in enumerate(recs) if m.get_type() == msg.get_type()] if every else [i]
        )
        value = _field_value(rng, msg, field)
        for j in targets:
            try:
                raw[j] = (raw[j][0], _repack(recs[j][1], field, value))
            except (struct.error, TypeError, ValueError, OverflowError):
                break  # a value the type cannot hold: the message as it was
        shown = repr(value)[:30]
        done.append(f"{msg.get_type()}.{field} = {shown}" + (" (all)" if every else f" (#{i})"))
    return _tlog_bytes(raw), "fields: " + ", ".join(done)


def _mission_edit(
    rng: random.Random, recs: list, raw: list[tuple[float, bytes]], items: list[int]
) -> tuple[bytes, str]:
    """A mission transfer made corrupt: an item dropped, two swapped, one sent again with other
    contents, or the announced count changed."""
    kind = rng.choice(("drop", "swap", "repeat", "count"))
    i = rng.choice(items)
    if kind == "drop":
        del raw[i]
    elif kind == "swap" and len(items) > 1:
        j = rng.choice([k for k in items if k != i])
        raw[i], raw[j] = raw[j], raw[i]
    elif kind == "repeat":
        msg = recs[i][1]
        other = _repack(msg, "command", rng.choice((16, 177, 189, 21, 65535)))
        raw.insert(i + 1, (raw[i][0], other))
    else:
        c = next(k for k, (_, m) in enumerate(recs) if m.get_type() == "MISSION_COUNT")
        raw[c] = (raw[c][0], _repack(recs[c][1], "count", rng.choice((0, 1, 8, 10, 65535))))
    return _tlog_bytes(raw), f"mission: {kind} (item record {i})"


# ---- .bin -----------------------------------------------------------------------------------

DF_STRUCT = {
    "b": "b", "B": "B", "h": "h", "H": "H", "i": "i", "I": "I", "f": "f", "d": "d",
    "n": "4s", "N": "16s", "Z": "64s", "c": "h", "C": "H", "e": "i", "E": "I", "L": "i",
    "M": "B", "q": "q", "Q": "Q", "a": "64s",
}  # fmt: skip
"""DataFlash format characters -> struct codes (pymavlink's DFReader table)."""
DF_RANGES = {"b": "int8_t", "B": "uint8_t", "M": "uint8_t", "h": "int16_t", "c": "int16_t",
             "H": "uint16_t", "C": "uint16_t", "i": "int32_t", "e": "int32_t", "L": "int32_t",
             "I": "uint32_t", "E": "uint32_t", "q": "int64_t", "Q": "uint64_t"}  # fmt: skip
DF_READ = (
    "ATT",
    "GPS",
    "IMU",
    "NKF1",
    "NKF2",
    "AETR",
    "CTUN",
    "NTUN",
    "MODE",
    "STAT",
    "ORGN",
    "MSG",
    "PARM",
    "RCOU",
    "CMD",
    "POS",
)


def _df_records(
    data: bytes,
) -> tuple[list[tuple[int, int, int]], dict[int, tuple[str, int, str, str]]]:
    """(offset, type, length) of every record, and the FMT of each type (name, length, format,
    columns), by walking the file as DFReader does."""
    formats: dict[int, tuple[str, int, str, str]] = {
        0x80: ("FMT", 89, "BBnNZ", "Type,Length,Name,Format,Columns")
    }
    records = []
    ofs = 0
    while ofs + 3 <= len(data):
        if data[ofs] != 0xA3 or data[ofs + 1] != 0x95 or data[ofs + 2] not in formats:
            ofs += 1
            continue
        kind = data[ofs + 2]
        length = formats[kind][1]
        if length < 3 or ofs + length > len(data):
            break
        records.append((ofs, kind, length))
        if kind == 0x80:
            t, ln, name, f, cols = struct.unpack("<BB4s16s64s", data[ofs + 3 : ofs + 89])
            text = [x.rstrip(b"\0").decode("latin-1") for x in (name, f, cols)]
            formats[t] = (text[0], ln, text[1], text[2])
        ofs += length
    return records, formats


def _df_value(rng: random.Random, ch: str) -> Any:
    code = DF_STRUCT[ch]
    if ch in DF_RANGES:
        return _hostile_int(rng, *INT_RANGES[DF_RANGES[ch]])
    if ch in "fd":
        return _hostile_float(rng, wide=ch == "d")
    size = struct.calcsize(code)
    return rng.choice((b"", b"\xff" * size, b"NaN", bytes(rng.randrange(256) for _ in range(size))))


def bin_case(rng: random.Random, seed: bytes, parsed: Any) -> tuple[bytes, str]:
    """A DataFlash log with field, FMT, record or byte edits."""
    if rng.random() < 0.4:
        return byte_edits(rng, seed, head=3, hot=16_000)
    records, formats = parsed
    b = bytearray(seed)
    done = []
    names = {v[0]: k for k, v in formats.items()}
    for _ in range(rng.randint(1, 3)):
        pick = rng.random()
        if pick < 0.3:  # an FMT record
            fmts = [(o, k, n) for o, k, n in records if k == 0x80]
            o = rng.choice(fmts)[0]
            what = rng.choice(("length", "format", "name", "columns"))
            if what == "length":
                b[o + 4] = rng.choice((0, 1, 3, 4, 255, b[o + 4] + 1, b[o + 4] - 1)) % 256
            elif what == "format":
                i = o + 9 + rng.randrange(16)
                b[i] = ord(rng.choice("bBhHiIfdnNZcCeELMqQa?\0"))
            elif what == "name":
                b[o + 5 : o + 9] = rng.choice(
                    (b"\0\0\0\0", b"ATT\0", b"GPS\0", b"\xff\xff\xff\xff")
                )
            else:
                i = o + 25 + rng.randrange(64)
                b[i] = ord(rng.choice("X,\0\xff"))
            done.append(f"FMT at {o}: {what}")
        elif pick < 0.85:  # a data record's field
            kind = rng.choice([names[n] for n in DF_READ if n in names])
            name, length, form, cols = formats[kind]
            recs = [o for o, k, _ in records if k == kind]
            if not recs or not form:
                continue
            j = rng.randrange(len(form))
            ch = form[j]
            if ch not in DF_STRUCT:
                continue
            at = 3 + sum(struct.calcsize(DF_STRUCT[c]) for c in form[:j] if c in DF_STRUCT)
            every = rng.random() < 0.3
            value = _df_value(rng, ch)
            packed = struct.pack("<" + DF_STRUCT[ch], value)
            for o in recs if every else [rng.choice(recs)]:
                b[o + at : o + at + len(packed)] = packed
            col = cols.split(",")[j] if j < len(cols.split(",")) else f"#{j}"
            done.append(f"{name}.{col} = {repr(value)[:24]}" + (" (all)" if every else ""))
        else:  # a type's records dropped
            kind = rng.choice([names[n] for n in DF_READ if n in names])
            keep = bytearray()
            last = 0
            for o, k, n in records:
                if k == kind:
                    keep += b[last:o]
                    last = o + n
            b = keep + b[last:]
            records, formats = _df_records(bytes(b))
            done.append(f"{formats.get(kind, ('?',))[0]} records dropped")
    return bytes(b), "fields: " + ", ".join(done)


# ---- .ulg -----------------------------------------------------------------------------------

ULOG_READ = (
    "vehicle_attitude", "vehicle_angular_velocity", "vehicle_local_position",
    "vehicle_gps_position", "actuator_controls_0", "airspeed_validated", "wind_estimate",
    "vehicle_attitude_setpoint", "position_controller_status", "vehicle_status",
    "vtol_vehicle_status", "vehicle_land_detected",
)  # fmt: skip


def _ulog_value(rng: random.Random, dtype: np.dtype) -> Any:
    if dtype.kind in "iu":
        info = np.iinfo(dtype)
        return _hostile_int(rng, int(info.min), int(info.max))
    if dtype.kind == "f":
        v = _hostile_float(rng, wide=dtype.itemsize == 8)
        return v if dtype.itemsize == 8 or not math.isfinite(v) or abs(v) <= F32_MAX else F32_MAX
    return 0


def ulg_case(rng: random.Random, seed_path: Path, seed: bytes, out: Path) -> str:
    """A ULog with field edits written back by pyulog, or byte edits; written to ``out``."""
    if rng.random() < 0.5:
        data, what = byte_edits(rng, seed, head=16, hot=60_000)
        out.write_bytes(data)
        return what
    from pyulog import ULog

    u = ULog(str(seed_path))
    done = []
    topics = {d.name: d for d in u.data_list if d.multi_id == 0}
    for _ in range(rng.randint(1, 2)):
        pick = rng.random()
        name = rng.choice([t for t in ULOG_READ if t in topics])
        d = topics[name]
        if pick < 0.65:
            fields = [f.field_name for f in d.field_data]
            field = rng.choice(fields)
            arr = d.data[field] = np.array(d.data[field], copy=True)
            value = _ulog_value(rng, arr.dtype)
            if rng.random() < 0.3:
                arr[:] = value
                where = "all"
            else:
                i = rng.randrange(len(arr))
                arr[i] = value
                where = f"#{i}"
            done.append(f"{name}.{field}[{where}] = {repr(value)[:24]}")
        elif pick < 0.75:
            u._data_list = [x for x in u.data_list if x is not d]
            done.append(f"{name} dropped")
        elif pick < 0.85:
            f = rng.choice([f for f in d.field_data if f.field_name != "timestamp"])
            old = f.field_name
            d.data[old + "_x"] = d.data.pop(old)
            f.field_name = old + "_x"
            mf = u.message_formats[d.name]
            mf.fields = [(ty, ar, old + "_x" if n == old else n) for ty, ar, n in mf.fields]
            done.append(f"{name}.{old} renamed")
        else:
            key = rng.choice(("MAV_TYPE", "CA_SV_CS0_TRQ_R", "SYS_HAS_NUM_ASPD"))
            value = rng.choice((math.nan, math.inf, 2, -1, 2**31 - 1, 1e38))
            u._initial_parameters[key] = value
            done.append(f"parameter {key} = {value!r}")
    try:
        u.write_ulog(str(out))
    except (struct.error, OverflowError, ValueError, TypeError, KeyError) as exc:
        shutil.copy(seed_path, out)  # pyulog cannot write the edit: the seed as it is
        done.append(f"(not writable: {type(exc).__name__}; the seed)")
    return "fields: " + ", ".join(done)


# ---- CSV and sidecar ------------------------------------------------------------------------

CELLS = (
    "", "nan", "inf", "-inf", "1e400", "-1e400", "9" * 309, "-" + "9" * 309, "1" + "0" * 308,
    "1e308", "abc", "0x1F", "1,5", '"', "\u0661\u0662", " 1 ", "1e-400", "True", "--1",
    "\x00", "1e9", "-1e9", "3.15", "360", "99999", "1" * 25,
)  # fmt: skip


def _edit_cell(rng: random.Random, lines: list[str], header: list[str]) -> str:
    if len(lines) < 2:  # an earlier edit kept the header alone
        return "cell (no data row left)"
    r = rng.randrange(1, len(lines))
    c = rng.randrange(len(header))
    row = lines[r].rstrip("\n").split(",")
    if c < len(row):
        row[c] = rng.choice(CELLS)
        lines[r] = ",".join(row) + "\n"
    return f"{header[c]} row {r} = {row[c][:12]!r}" if c < len(row) else "cell"


def _edit_column(rng: random.Random, lines: list[str], header: list[str]) -> str:
    c = rng.randrange(len(header))
    value = rng.choice(CELLS)
    for r in range(1, len(lines)):
        row = lines[r].rstrip("\n").split(",")
        if c < len(row):
            row[c] = value
        lines[r] = ",".join(row) + "\n"
    return f"{header[c]} all = {value[:12]!r}"


def _edit_header(rng: random.Random, lines: list[str], header: list[str]) -> str:
    h = list(header)
    what = rng.choice(("drop", "duplicate", "rename", "empty"))
    i = rng.randrange(len(h))
    if what == "drop":
        del h[i]
    elif what == "duplicate":
        h.append(h[i])
    elif what == "rename":
        h[i] = h[i].upper()
    else:
        h[i] = ""
    lines[0] = ",".join(h) + "\n"
    return f"header: {what} {header[i]}"


def _edit_rows(rng: random.Random, lines: list[str]) -> tuple[list[str], str]:
    what = rng.choice(
        ("first rows", "repeat", "reverse", "cut line", "garbage", "bom", "crlf", "nul")
    )
    if what in ("repeat", "cut line", "garbage", "nul") and len(lines) < 2:
        return lines, f"rows: {what} (no data row left)"  # an earlier edit kept the header alone
    if what == "first rows":
        lines = lines[: rng.choice((1, 2, 3, 10))]
    elif what == "repeat":
        i = rng.randrange(1, len(lines))
        lines[i:i] = [lines[i]] * rng.choice((1, 5))
    elif what == "reverse":
        lines = [lines[0], *reversed(lines[1:])]
    elif what == "cut line":
        i = rng.randrange(1, len(lines))
        lines = lines[:i] + [lines[i][: rng.randrange(1, len(lines[i]))]]
    elif what == "garbage":
        lines.insert(
            rng.randrange(1, len(lines)),
            "".join(chr(rng.randrange(32, 0x2FF)) for _ in range(40)) + "\n",
        )
    elif what == "bom":
        lines[0] = "\ufeff" + lines[0]
    elif what == "crlf":
        lines = [x.replace("\n", "\r\n") for x in lines]
    else:
        i = rng.randrange(1, len(lines))
        lines[i] = lines[i][:5] + "\x00" + lines[i][5:]
    return lines, f"rows: {what}"


SIDECAR_EDITS = (
    "drop key",
    "wrong type",
    "nan",
    "origin",
    "nested",
    "not json",
    "big int",
    "unknown key",
    "segments",
    "none",
)


def _edit_sidecar(rng: random.Random, side: dict[str, Any]) -> tuple[str | None, bool, str]:
    """One edit of the sidecar ``side`` (in place): (the sidecar's text instead of ``side``,
    or None; no sidecar at all; what was done)."""
    what = rng.choice(SIDECAR_EDITS)
    key = rng.choice(sorted(side))
    text, none = None, False
    if what == "drop key":
        side.pop(key, None)
    elif what == "wrong type":
        side[key] = rng.choice(([1, 2], "text", 7, None, {"a": 1}))
    elif what == "nan":
        text = json.dumps(side).replace('"time_offset_s": 0.0', '"time_offset_s": NaN')
    elif what == "origin":
        side["origin"] = {
            **side["origin"],
            rng.choice(("lat_deg", "lon_deg", "alt_msl_m")): rng.choice(
                (91.0, -181.0, 1e308, 20000.0)
            ),
        }
    elif what == "nested":
        text = "[" * rng.choice((10, 100_000))
    elif what == "not json":
        text = rng.choice(("", "{", "\xff\xfe", "null"))
    elif what == "big int":
        text = json.dumps({**side, "schema_version": 0}).replace(
            '"schema_version": 0', '"schema_version": ' + "9" * rng.choice((50, 5000))
        )
    elif what == "unknown key":
        side["extra"] = 1
    elif what == "segments":
        side["segments"] = [{"index": -1, "phase": "auto", "start_s": math.inf, "end_s": 0}]
    else:
        none = True
    return (
        text,
        none,
        f"sidecar: {what} {key if what in ('drop key', 'wrong type') else ''}".rstrip(),
    )


def csv_case(rng: random.Random, csv: str, side: dict[str, Any], folder: Path) -> str:
    """The flight sample with one or two edits of a cell, a column, the header, the rows or
    the sidecar, written as ``folder/flight.csv`` (and ``flight.json``)."""
    lines = csv.splitlines(keepends=True)
    header = lines[0].rstrip("\n").split(",")
    side = copy.deepcopy(side)
    side_text: str | None = None
    no_sidecar = False
    done = []
    for _ in range(rng.randint(1, 2)):
        pick = rng.random()
        if pick < 0.35:
            done.append(_edit_cell(rng, lines, header))
        elif pick < 0.5:
            done.append(_edit_column(rng, lines, header))
        elif pick < 0.6:
            done.append(_edit_header(rng, lines, header))
        elif pick < 0.75:
            lines, what = _edit_rows(rng, lines)
            done.append(what)
        else:
            text, none, what = _edit_sidecar(rng, side)
            side_text = text if text is not None else side_text
            no_sidecar = no_sidecar or none
            done.append(what)
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "flight.csv").write_text("".join(lines), encoding="utf-8", errors="surrogatepass")
    if no_sidecar:
        pass
    elif side_text is not None:
        (folder / "flight.json").write_text(side_text, encoding="utf-8", errors="surrogatepass")
    else:
        (folder / "flight.json").write_text(json.dumps(side), encoding="utf-8")
    return "; ".join(done)


# ---- the corpora ----------------------------------------------------------------------------


def cases(fmt: str, n: int, seed: int, work: Path) -> Iterator[Case]:
    """``n`` cases of format ``fmt`` (seeded: the same ``seed`` gives the same cases), their
    files written under ``work``."""
    work.mkdir(parents=True, exist_ok=True)
    make = _maker(fmt, work)
    for i in range(n):
        rng = random.Random(f"{fmt}-{seed}-{i}")
        folder = work / f"{fmt}-{i:04d}"
        (folder / "in").mkdir(parents=True)
        what, path = make(rng, folder / "in")
        if fmt == "csv":
            argv = ["estimate-wind", str(path)]
            out = ""
            if rng.random() < 0.15:
                argv += ["--out", str(folder / "out" / "wind")]
        else:
            out = str(folder / "out" / "sub" / "flight.csv")
            argv = ["import-log", str(path), "--out", out]
            pick = rng.random()
            if pick < 0.15:
                argv += ["--rate-hz", rng.choice(("1", "10", "50", "200"))]
            elif pick < 0.25:
                argv += ["--json"]
            elif pick < 0.35 and fmt == "tlog":
                argv += ["--allow-truncated"]
        yield Case(fmt, i, what, tuple(argv), str(folder), out)


def _maker(fmt: str, work: Path) -> Callable[[random.Random, Path], tuple[str, Path]]:
    if fmt == "tlog":
        seeds = TlogSeeds(work)

        def make(rng: random.Random, folder: Path) -> tuple[str, Path]:
            data, what = tlog_case(rng, seeds)
            path = folder / "log.tlog"
            path.write_bytes(data)
            return what, path

    elif fmt == "bin":
        seed = (DATA / "ardupilot_test.BIN").read_bytes()
        parsed = _df_records(seed)

        def make(rng: random.Random, folder: Path) -> tuple[str, Path]:
            data, what = bin_case(rng, seed, parsed)
            path = folder / "log.bin"
            path.write_bytes(data)
            return what, path

    elif fmt == "ulg":
        seed_path = DATA / "px4_sample_log_small.ulg"
        seed = seed_path.read_bytes()

        def make(rng: random.Random, folder: Path) -> tuple[str, Path]:
            path = folder / "log.ulg"
            return ulg_case(rng, seed_path, seed, path), path

    elif fmt == "csv":
        text = (SAMPLE / "flight.csv").read_text(encoding="utf-8")
        side = json.loads((SAMPLE / "flight.json").read_text(encoding="utf-8"))

        def make(rng: random.Random, folder: Path) -> tuple[str, Path]:
            return csv_case(rng, text, side, folder), folder / "flight.csv"

    else:
        raise ValueError(f"format {fmt!r}: one of {FORMATS}")
    return make


def run_corpus(fmt: str, n: int, seed: int, work: Path, runners: Sequence[Runner]) -> Summary:
    """Build and run ``n`` cases of ``fmt``, one case in flight per runner (a serial test has
    the machine to itself: two runners use both cores, each case still alone on one); each
    case's folder is removed once it passed; the outcomes in the cases' order."""
    results = []
    busy: list[Runner] = []

    def take(r: Runner) -> None:
        o = r.collect()
        p = problems(o)
        results.append((o, p))
        if not p:
            shutil.rmtree(o.case.folder, ignore_errors=True)

    for case in cases(fmt, n, seed, work):
        if len(busy) == len(runners):
            r = busy.pop(0)
            take(r)
            if sum(1 for x, _ in results if x.code is None) >= 3:
                break  # three hangs: the rest would only take as long
        else:
            r = runners[len(busy)]
        r.submit(case)
        busy.append(r)
    for r in busy:
        take(r)
    return summarize(fmt, results)


def table(summaries: list[Summary]) -> str:
    lines = [
        "| format | cases | exit 0 | exit 1 | exit 2 | other | longest case (s) | tracebacks "
        "| hangs | problems |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for s in summaries:
        other = sum(v for k, v in s.codes.items() if k not in ("0", "1", "2"))
        lines.append(
            f"| {s.format} | {s.cases} | {s.codes.get('0', 0)} | {s.codes.get('1', 0)} | "
            f"{s.codes.get('2', 0)} | {other} | {s.max_seconds:.2f} | {s.tracebacks} | "
            f"{s.hangs} | {len(s.failed)} |"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    import argparse

    ap = argparse.ArgumentParser(description="Run the fuzzed-log corpora and print the counts.")
    ap.add_argument("formats", nargs="*", metavar="FORMAT", help=f"of {FORMATS} (default all)")
    ap.add_argument("--cases", type=int, default=400, help="cases per format (default 400)")
    ap.add_argument("--seed", type=int, default=2, help="corpus seed (the slow test's: 2)")
    args = ap.parse_args(argv)
    summaries = []
    with tempfile.TemporaryDirectory(prefix="yak54sim-fuzz-") as tmp, Runner() as a, Runner() as b:
        for fmt in args.formats or FORMATS:
            summaries.append(run_corpus(fmt, args.cases, args.seed, Path(tmp) / fmt, (a, b)))
    print(table(summaries))
    for s in summaries:
        for line in s.failed:
            print(line)
    return 1 if any(s.failed for s in summaries) else 0


if __name__ == "__main__":
    sys.path.insert(0, str(HERE))
    sys.exit(main())
