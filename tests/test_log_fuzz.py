"""The fuzz suite that stays (issue 28 item 7): seeded corpora of fuzzed telemetry logs,
DataFlash logs, ULogs and flight-log CSVs with their sidecars (tests/fuzz_logs.py says how each
case is made and what it must do), each case run by ``import-log`` or ``estimate-wind`` in a
worker process with a time bound: exit 0, 1 or 2, one line on a refusal, nothing written on
one, no traceback, no hang.

The default suite runs a few hundred cases (:data:`DEFAULT_CASES`, seed 1); the slow suite the
large corpus (:data:`LARGE_CASES` per format, seed 2). ``python tests/fuzz_logs.py --cases N
--seed S`` prints the counts by format."""

from __future__ import annotations

import pytest
from fuzz_logs import FORMATS, Runner, run_corpus

DEFAULT_CASES = {"tlog": 70, "bin": 80, "ulg": 70, "csv": 80}
LARGE_CASES = 400


@pytest.fixture(scope="module")
def runners():
    """Two workers: the fuzz tests are serial (their time bound), so they have both cores."""
    with Runner() as a, Runner() as b:
        yield (a, b)


def _check(summary, n: int) -> None:
    assert summary.cases == n
    assert not summary.failed, "\n".join(summary.failed[:20])
    assert summary.tracebacks == 0 and summary.hangs == 0
    # the corpus reaches both sides of the importer: logs imported and logs refused
    assert summary.codes.get("0", 0) > 0 and summary.codes.get("2", 0) > 0, summary.codes


@pytest.mark.serial
@pytest.mark.xdist_group("log-fuzz")
@pytest.mark.parametrize("fmt", FORMATS)
def test_fuzzed_logs(fmt, tmp_path, runners):
    _check(run_corpus(fmt, DEFAULT_CASES[fmt], 1, tmp_path, runners), DEFAULT_CASES[fmt])


@pytest.mark.slow
@pytest.mark.serial
@pytest.mark.xdist_group("log-fuzz")
@pytest.mark.parametrize("fmt", FORMATS)
def test_fuzzed_logs_large(fmt, tmp_path, runners):
    _check(run_corpus(fmt, LARGE_CASES, 2, tmp_path, runners), LARGE_CASES)
