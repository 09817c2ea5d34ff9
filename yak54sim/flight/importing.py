"""Importing a flight log: :func:`import_log` picks the importer by the file's first bytes (a PX4
ULog, an ArduPilot DataFlash log or a MAVLink telemetry log) and returns its
:class:`~yak54sim.flight.imported.ImportResult`.

Rows by default (``rate_hz`` None), per format (docs/flight-log-format.md, "Rows, rates and
gaps"): a ULog resampled at :data:`ULOG_DEFAULT_RATE_HZ` (its attitude runs at 100-250 Hz: the
grid drops samples, invents none); a DataFlash log and a tlog at their attitude messages' own
times (10-25 Hz and a few Hz: a faster grid would repeat samples).

Every reader is bounded (:mod:`yak54sim.flight.bounded`: a time budget, a progress guard, its
printing caught) and every field range-checked (:mod:`yak54sim.flight.imported`); an error that
no check names still becomes one :class:`LogImportError` (exit 2, never a traceback), saying
so (:data:`UNFORESEEN`).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from yak54sim.flight.format import one_line
from yak54sim.flight.imported import ImportResult, LogImportError

ULOG_MAGIC = b"ULog\x01\x12\x35"
"""First bytes of a PX4 ULog file."""
DATAFLASH_MAGIC = b"\xa3\x95"
"""First bytes of an ArduPilot DataFlash message (its header)."""
ULOG_DEFAULT_RATE_HZ = 50.0
"""A ULog's default row rate, Hz."""
MAX_RATE_HZ = 1000.0
"""The highest row rate asked for (`rate_hz`, `--rate-hz`), Hz."""
UNFORESEEN = "a corrupt log that no check of the importer names"
"""Said by the one-line error of a failure inside an importer that no check caught (the fuzz
tests count these: there are none on their corpus)."""


def import_log(
    path: str | Path,
    rate_hz: float | None = None,
    throws_deg: Mapping[str, float] | None = None,
    allow_truncated: bool = False,
    channels: Mapping[str, int] | None = None,
) -> ImportResult:
    """Import a PX4 ULog (``.ulg``), an ArduPilot DataFlash log (``.bin``) or a MAVLink
    telemetry log (``.tlog``), chosen by the file's first bytes (a ULog starts with ``ULog``, a
    DataFlash record with A3 95, a tlog record with an 8-byte timestamp and a MAVLink packet
    marker FE or FD, at the start or after bytes that are not a record, as pymavlink resyncs),
    not by its name. ``rate_hz`` None: the format's default rows (module text);
    ``allow_truncated``: a tlog that ends inside a record is imported up to it; ``channels``:
    surface (aileron, elevator, rudder, throttle) -> output channel, over the log's own map
    (ArduPilot's outputs; a ULog has none)."""
    path = Path(path)
    try:
        with open(path, "rb") as f:
            head = f.read(65536)
    except FileNotFoundError:
        raise LogImportError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise LogImportError(f"{path}: is a directory, not a log file") from None
    except OSError as exc:
        raise LogImportError(f"{path}: cannot read: {exc.strerror or exc}") from None
    if not head:
        raise LogImportError(f"{path}: empty file")
    if rate_hz is not None and not (0 < rate_hz <= MAX_RATE_HZ):
        raise LogImportError(f"rate {rate_hz} Hz: allowed 0 < rate <= {MAX_RATE_HZ:g} Hz")
    try:
        # a corrupt value is a NaN or inf that the range checks take out, not a warning printed
        with np.errstate(all="ignore"):
            return _import(path, head, rate_hz, throws_deg, allow_truncated, channels)
    except LogImportError as exc:
        text = one_line(str(exc))  # a corrupt file's text in the message: still one line
        if text == str(exc):
            raise
        raise LogImportError(text) from None
    except Exception as exc:  # MemoryError too: one line, with the cause kept for the API
        what = " ".join(str(exc).split())[:200]
        raise LogImportError(
            f"{path}: the import failed ({type(exc).__name__}: {what}): {UNFORESEEN}; nothing "
            "written"
        ) from exc


def _import(
    path: Path,
    head: bytes,
    rate_hz: float | None,
    throws_deg: Mapping[str, float] | None,
    allow_truncated: bool,
    channels: Mapping[str, int] | None = None,
) -> ImportResult:
    if head.startswith(b"ULog"):
        from yak54sim.flight.ulog import import_ulog

        if channels:
            raise LogImportError(
                f"{path}: --channels: a PX4 ULog logs normalized controls, not output channels"
            )
        rate = ULOG_DEFAULT_RATE_HZ if rate_hz is None else rate_hz
        return import_ulog(path, rate_hz=rate, throws_deg=throws_deg)
    if head[:2] == DATAFLASH_MAGIC:
        from yak54sim.flight.dataflash import import_dataflash

        return import_dataflash(path, rate_hz=rate_hz, throws_deg=throws_deg, channels=channels)
    from yak54sim.flight.tlog import import_tlog, looks_like_tlog

    if looks_like_tlog(head):
        return import_tlog(
            path,
            rate_hz=rate_hz,
            throws_deg=throws_deg,
            allow_truncated=allow_truncated,
            channels=channels,
        )
    raise LogImportError(
        f"{path}: not a PX4 ULog (starts with 'ULog'), an ArduPilot DataFlash log (starts with "
        "bytes A3 95) or a MAVLink telemetry log (an 8-byte timestamp, then a packet starting "
        "FE or FD)"
    )
