"""The one process pool of the project: :func:`map_runs` flies
:class:`~yak54sim.pool.records.RunJob` s and yields :class:`~yak54sim.pool.records.RunOutcome` s
as they finish, on local worker processes or on an existing Dask cluster, through the same
worker function (:func:`yak54sim.pool.worker.execute`, i.e. ``yak54sim.sim.loop.run``).

Local (default): ``workers`` spawn-context processes (all cores by default), each importing the
simulator once and flying one job at a time. A job that passes ``timeout_s`` of wall clock is
stopped (checked every loop step inside the run, ``run(stop=...)``, and the worker is killed if the
run does not get there within a grace period). A worker process that dies while it flies a job
(killed from outside, the OOM killer, a segfault) says nothing about the run: a fresh worker
takes its place and the job is flown again, up to :data:`WORKER_ATTEMPTS` times in all, each
death announced through ``note``; a job whose worker died on every attempt is yielded with the
status ``worker-died`` (the exit signal or code in the reason), never ``crashed``, which stays
an exception inside the run. Nothing a worker does stops the other jobs.

Dask (``dask_address="tcp://host:8786"``): the same jobs submitted to the cluster's scheduler
with explicit task keys (the job key plus a digest of its inputs, so equal keys are equal
computations), a bounded window of futures in flight topped up through ``as_completed``, and
``retries``; a task whose workers kept dying (``KilledWorker``) is recorded as ``worker-died``,
any other failure of the task as ``crashed``, and the batch goes on. :func:`connect` reaches the
scheduler within a stated timeout (:data:`DASK_CONNECT_TIMEOUT_S`) before a job writes anything.

Outcomes are yielded in completion order (not job order); use ``RunOutcome.key``.
"""

from __future__ import annotations

import os
import re
import sys
import time
from collections import deque
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import Any

from yak54sim.pool.records import RunJob, RunOutcome

DASK_ENV = "YAK54SIM_DASK_ADDRESS"
"""Environment variable naming a Dask scheduler when ``--dask`` is not given."""
DASK_RETRIES = 2
"""Times the scheduler resubmits a failed task before its failure is recorded."""
WORKER_ATTEMPTS = 3
"""Times a local job is flown before a worker death on every attempt is its outcome
(``worker-died``): one death and two retries, as a Dask task gets (:data:`DASK_RETRIES`)."""
WORKER_DIED = "worker-died"
"""The status of a job whose worker process died on every attempt: not the run's outcome (no
run ended), so a job's statistics leave it out and a resumed sweep flies it again."""
STOP_POLL_S = 0.25
"""Longest wait between two questions to a job's ``stop`` (s)."""
START_FAILURES = 3
"""Worker processes killed by a signal before they were ready (consecutively) before the pool
gives up: a worker that cannot start is a broken installation, not a job's outcome."""


def default_workers() -> int:
    """Cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not Linux
        return max(1, os.cpu_count() or 1)


def map_runs(
    jobs: Iterable[RunJob],
    workers: int | None = None,
    timeout_s: float | None = None,
    dask_address: str | None = None,
    progress: bool | None = None,
    preload: Sequence[str] = (),
    note: Callable[[str], None] | None = None,
    dask_timeout_s: float | None = None,
    stop: Callable[[], bool] | None = None,
) -> Iterator[RunOutcome]:
    """Fly ``jobs`` and yield each outcome as it finishes.

    ``workers``: local processes (default: all cores; ignored with Dask). ``timeout_s``: wall
    clock per run. ``dask_address``: a running Dask scheduler. ``progress``: show the bar (None:
    when stderr is a terminal). ``preload``: modules every worker imports first (user laws).
    ``note``: where a line saying a worker died and its job is flown again goes (default:
    stderr, above the bar). ``dask_timeout_s``: how long the scheduler has to answer (default
    :data:`DASK_CONNECT_TIMEOUT_S`; :class:`SchedulerError` past it). ``stop``: asked at
    least every :data:`STOP_POLL_S` (a job's :class:`yak54sim.process.JobSignals`); once it
    answers True, the runs in flight are stopped and the iteration ends, yielding nothing more.
    Closing the iterator early stops the workers too.
    """
    from yak54sim.pool.progress import ProgressBar

    jobs = list(jobs)
    keys = [j.key for j in jobs]
    if len(set(keys)) != len(keys):
        dup = sorted({k for k in keys if keys.count(k) > 1})
        raise ValueError(f"map_runs: duplicate job keys {dup[:5]}")
    if timeout_s is not None and not timeout_s > 0:
        raise ValueError(f"map_runs: timeout_s = {timeout_s}: must be > 0")
    bar = ProgressBar(len(jobs), progress)
    say = bar.note if note is None else note
    try:
        if dask_address:
            wait_s = DASK_CONNECT_TIMEOUT_S if dask_timeout_s is None else dask_timeout_s
            source = _dask_map(jobs, dask_address, timeout_s, tuple(preload), wait_s, stop)
        else:
            n = default_workers() if workers is None else int(workers)
            if n < 1:
                raise ValueError(f"map_runs: workers = {workers}: must be >= 1")
            source = _local_map(
                jobs, min(n, max(1, len(jobs))), timeout_s, tuple(preload), say, stop
            )
        try:
            for outcome in source:
                bar.update(outcome.ok)
                yield outcome
        finally:
            source.close()
    finally:
        bar.close()


# --------------------------------------------------------------------------------------------
# local processes
# --------------------------------------------------------------------------------------------


def _worker_main(conn: Any, timeout_s: float | None, modules: tuple[str, ...]) -> None:
    """Body of a local worker process: import once, say ready, then fly jobs until told to stop.

    Ctrl-C reaches the whole process group; the parent stops the workers, so they ignore it.
    A parent that is gone (killed) ends the worker at its next message."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    from yak54sim.pool import worker

    try:
        worker.warm_up(modules)
        conn.send("ready")
        while True:
            job = conn.recv()
            if job is None:
                return
            conn.send(worker.execute(job, timeout_s))
    except (EOFError, OSError):  # the parent went away
        return


class _Proc:
    """A local worker process and the job it is flying."""

    def __init__(self, ctx: Any, timeout_s: float | None, modules: tuple[str, ...]) -> None:
        self.conn, child = ctx.Pipe(duplex=True)
        self.proc = ctx.Process(target=_worker_main, args=(child, timeout_s, modules), daemon=True)
        self.proc.start()
        child.close()
        self.ready = False
        self.job: RunJob | None = None
        self.sent_at = 0.0

    def send(self, job: RunJob) -> None:
        self.job = job
        self.sent_at = time.perf_counter()
        self.conn.send(job)

    def kill(self) -> None:
        if self.proc.is_alive():
            self.proc.kill()
        self.proc.join(5.0)
        self.conn.close()

    def stop(self) -> None:
        try:
            self.conn.send(None)
        except (OSError, ValueError):
            pass
        self.proc.join(2.0)
        if self.proc.is_alive():
            self.proc.kill()
            self.proc.join(5.0)
        self.conn.close()


def _how(proc: Any) -> str:
    """How a worker process ended: ``SIGKILL, signal 9`` or ``exit code 1``."""
    import signal

    code = proc.exitcode
    if code is not None and code < 0:
        try:
            return f"{signal.Signals(-code).name}, signal {-code}"
        except ValueError:
            return f"signal {-code}"
    return f"exit code {code}"


def worker_died(key: str, how: str, attempts: int | None, wall_s: float) -> RunOutcome:
    """The outcome of a job whose worker process died on each of its ``attempts`` (None: as
    many as the Dask scheduler allows)."""
    times = "" if attempts is None else f" on each of {attempts} attempts"
    return RunOutcome(
        key, WORKER_DIED, f"worker process died ({how}){times}", {}, wall_s, None, None
    )


def _local_map(
    jobs: list[RunJob],
    n_workers: int,
    timeout_s: float | None,
    modules: tuple[str, ...],
    note: Callable[[str], None],
    stop: Callable[[], bool] | None = None,
) -> Iterator[RunOutcome]:
    import multiprocessing as mp

    pool = _LocalPool(mp.get_context("spawn"), jobs, n_workers, timeout_s, modules, note)
    try:
        while pool.busy():
            if stop is not None and stop():
                return  # the runs in flight are stopped below
            pool.dispatch()
            ready = pool.wait(1.0 if stop is None else STOP_POLL_S)
            for i in range(len(pool.procs)):
                yield from pool.serve(i, ready)
    finally:
        pool.close()


class _LocalPool:
    """The local worker processes of one :func:`_local_map` and the jobs still to fly, with
    the steps of its loop: hand jobs to idle workers, wait for a message, a worker's end or the
    next hard timeout, then serve each worker (its outcome, its death, its overrun)."""

    def __init__(
        self,
        ctx: Any,
        jobs: list[RunJob],
        n_workers: int,
        timeout_s: float | None,
        modules: tuple[str, ...],
        note: Callable[[str], None],
    ) -> None:
        from yak54sim.pool.worker import hard_grace_s

        self.ctx = ctx
        self.timeout_s = timeout_s
        self.modules = modules
        self.note = note
        self.pending = deque(jobs)
        self.procs = [self._new() for _ in range(n_workers)]
        self.hard = None if timeout_s is None else timeout_s + hard_grace_s(timeout_s)
        """Wall clock after which a worker still flying its job is killed (s)."""
        self.deaths: dict[str, int] = {}
        """Worker deaths so far while flying each job (by key)."""
        self.start_failures = 0
        """Consecutive workers killed by a signal before they were ready."""

    def _new(self) -> _Proc:
        return _Proc(self.ctx, self.timeout_s, self.modules)

    def busy(self) -> bool:
        """Jobs are left to fly or in flight."""
        return bool(self.pending) or any(p.job is not None for p in self.procs)

    def dispatch(self) -> None:
        """A pending job to each ready, idle worker."""
        for p in self.procs:
            if p.ready and p.job is None and self.pending:
                p.send(self.pending.popleft())

    def wait(self, longest_s: float) -> set[Any]:
        """The connections and process sentinels that are ready, waiting at most ``longest_s``
        and no longer than the first hard timeout of a job in flight."""
        from multiprocessing.connection import wait

        wait_s = longest_s
        if self.hard is not None:
            now = time.perf_counter()
            busy = [p.sent_at + self.hard - now for p in self.procs if p.job is not None]
            if busy:
                wait_s = max(0.0, min(min(busy), wait_s))
        objs = [p.conn for p in self.procs] + [p.proc.sentinel for p in self.procs]
        return set(wait(objs, timeout=wait_s))

    def serve(self, i: int, ready: set[Any]) -> Iterator[RunOutcome]:
        """Worker ``i``: its message (ready, or a job's outcome, yielded), then its replacement
        when it died, else its kill when its job is past the hard timeout."""
        p = self.procs[i]
        replace = False
        if p.conn in ready:
            try:
                msg = p.conn.recv()
            except (EOFError, OSError):
                msg = None
                replace = True
            if msg == "ready":
                p.ready = True
                self.start_failures = 0
            elif isinstance(msg, RunOutcome):
                p.job = None
                yield msg
        elif p.proc.sentinel in ready and not p.proc.is_alive():
            replace = True
        if replace or not p.proc.is_alive():
            yield from self._replace_dead(i)
        elif self.hard is not None and p.job is not None:
            if time.perf_counter() - p.sent_at > self.hard:
                yield self._kill_overdue(i)

    def _replace_dead(self, i: int) -> Iterator[RunOutcome]:
        """Worker ``i`` died: its job flown again (or, after :data:`WORKER_ATTEMPTS` deaths,
        yielded ``worker-died``), or a worker that died starting counted (RuntimeError after
        :data:`START_FAILURES`, or at once when it was not killed by a signal); a fresh worker
        in its place."""
        p = self.procs[i]
        p.proc.join(1.0)
        if p.job is not None:  # died flying a job: not the run's outcome
            job, how = p.job, _how(p.proc)
            n = self.deaths[job.key] = self.deaths.get(job.key, 0) + 1
            if n < WORKER_ATTEMPTS:
                self.note(
                    f"the worker process flying {job.key} died ({how}); flying it "
                    f"again on a fresh worker (attempt {n + 1} of {WORKER_ATTEMPTS})"
                )
                self.pending.appendleft(job)
            else:
                yield worker_died(job.key, how, n, time.perf_counter() - p.sent_at)
        elif not p.ready:
            code = p.proc.exitcode
            self.start_failures += 1
            if code is None or code >= 0 or self.start_failures >= START_FAILURES:
                raise RuntimeError(f"a pool worker process failed to start ({_how(p.proc)})")
            self.note(f"a worker process died while starting ({_how(p.proc)}); replaced")
        p.kill()
        self.procs[i] = self._new()

    def _kill_overdue(self, i: int) -> RunOutcome:
        """Worker ``i``'s job passed the hard timeout: the worker killed and replaced, the job's
        outcome ``timeout``."""
        p = self.procs[i]
        job, wall = p.job, time.perf_counter() - p.sent_at
        assert job is not None
        p.kill()
        self.procs[i] = self._new()
        return RunOutcome(
            job.key,
            "timeout",
            f"wall-clock timeout {self.timeout_s:g} s (worker killed)",
            {},
            wall,
            None,
            None,
        )

    def close(self) -> None:
        """Stop every worker: killed when it is flying a job, told to stop when it is idle."""
        for p in self.procs:
            if p.job is not None:
                p.kill()
            else:
                p.stop()


# --------------------------------------------------------------------------------------------
# Dask distributed
# --------------------------------------------------------------------------------------------


def _dask_task(job: RunJob, timeout_s: float | None, modules: tuple[str, ...]) -> RunOutcome:
    from yak54sim.pool.worker import execute_in_thread

    return execute_in_thread(job, timeout_s, modules)


DASK_CONNECT_TIMEOUT_S = 10.0
"""How long a job waits for the Dask scheduler to answer before it says so (s)."""
_ADDRESS = re.compile(
    r"^(?:(?P<scheme>[a-z]+)://)?(?P<host>\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9][A-Za-z0-9.\-]*)"
    r":(?P<port>[0-9]{1,5})$"
)
DASK_SCHEMES = ("tcp", "tls")


class SchedulerError(RuntimeError):
    """A Dask scheduler address that is not one, or a scheduler that did not answer."""


def check_dask_address(address: str) -> str:
    """``address`` if it is a Dask scheduler address, ``[tcp|tls]://HOST:PORT`` or ``HOST:PORT``
    (tcp); :class:`SchedulerError` saying what is expected otherwise. Nothing is contacted."""
    m = _ADDRESS.match(address.strip())
    hint = "expected tcp://HOST:PORT, e.g. tcp://127.0.0.1:8786"
    if m is None:
        raise SchedulerError(f"{address!r} is not a Dask scheduler address; {hint}")
    scheme = m["scheme"] or "tcp"
    if scheme not in DASK_SCHEMES:
        raise SchedulerError(
            f"{address!r}: scheme {scheme}:// is not one of {', '.join(DASK_SCHEMES)}; {hint}"
        )
    if not 1 <= int(m["port"]) <= 65535:
        raise SchedulerError(f"{address!r}: port {m['port']} is not in 1-65535; {hint}")
    return f"{scheme}://{m['host']}:{m['port']}"


def connect(address: str, timeout_s: float = DASK_CONNECT_TIMEOUT_S) -> dict[str, Any]:
    """Reach the Dask scheduler at ``address`` and ask who it is, within ``timeout_s`` in all;
    returns its identity (``n_workers`` among it). :class:`SchedulerError` naming the address
    and the timeout when nothing answers, or something that is not a Dask scheduler does."""
    import asyncio

    from distributed.comm import connect as comm_connect

    address = check_dask_address(address)

    async def probe() -> Any:
        comm = await comm_connect(address, timeout=timeout_s)
        try:
            await comm.write({"op": "identity", "reply": True})
            return await comm.read()
        finally:
            comm.abort()

    try:
        ident = asyncio.run(asyncio.wait_for(probe(), timeout_s))
    except (asyncio.TimeoutError, TimeoutError) as exc:
        raise SchedulerError(
            f"no Dask scheduler answered at {address} within {timeout_s:g} s ({exc or 'timeout'})"
        ) from None
    except Exception as exc:  # refused, unresolvable, or not speaking Dask's protocol
        text = str(exc).splitlines()[0] if str(exc) else ""
        raise SchedulerError(
            f"no Dask scheduler answered at {address} within {timeout_s:g} s "
            f"({type(exc).__name__}: {text})"
        ) from None
    if not isinstance(ident, dict) or ident.get("type") != "Scheduler":
        raise SchedulerError(f"{address} answered, but not as a Dask scheduler")
    return ident


def dask_key(job: RunJob) -> str:
    """The explicit Dask task key of a job: its key and a digest of its inputs."""
    return f"yak54sim-run-{job.key}-{job.digest()}"


def _client(address: str, timeout_s: float) -> Any:
    """A ``distributed.Client`` of the scheduler at ``address``; :class:`SchedulerError` when
    it does not answer within ``timeout_s``."""
    import gc

    from distributed import Client

    address = check_dask_address(address)
    try:
        return Client(address, timeout=timeout_s, set_as_default=False)
    except Exception as exc:
        text = str(exc).splitlines()[0] if str(exc) else ""
        problem = f"{type(exc).__name__}: {text}"
    hook = sys.unraisablehook  # the half-made client's __del__ would print a traceback
    sys.unraisablehook = lambda unraisable: None
    try:
        gc.collect()
    finally:
        sys.unraisablehook = hook
    raise SchedulerError(
        f"no Dask scheduler answered at {address} within {timeout_s:g} s ({problem})"
    )


def _completed(ac: Any, stop: Callable[[], bool] | None) -> Iterator[Any]:
    """The futures of ``ac`` (a ``distributed.as_completed``) as they complete; with ``stop``,
    asked every :data:`STOP_POLL_S` while none is ready, until it answers True."""
    if stop is None:
        yield from ac
        return
    while not ac.is_empty():
        if stop():
            return
        if ac.has_ready():
            yield next(ac)
        else:
            time.sleep(STOP_POLL_S / 5)


def _dask_map(
    jobs: list[RunJob],
    address: str,
    timeout_s: float | None,
    modules: tuple[str, ...],
    connect_timeout_s: float = DASK_CONNECT_TIMEOUT_S,
    stop: Callable[[], bool] | None = None,
) -> Iterator[RunOutcome]:
    from distributed import as_completed

    client = _client(address, connect_timeout_s)
    try:
        threads = sum(client.nthreads().values()) or 1
        window = max(4, 2 * threads)
        pending = deque(jobs)
        by_future: dict[Any, RunJob] = {}

        def submit() -> Any:
            job = pending.popleft()
            fut = client.submit(
                _dask_task,
                job,
                timeout_s,
                modules,
                key=dask_key(job),
                pure=False,
                retries=DASK_RETRIES,
            )
            by_future[fut] = job
            return fut

        first = [submit() for _ in range(min(window, len(pending)))]
        ac = as_completed(first, loop=client.loop)
        for fut in _completed(ac, stop):
            job = by_future.pop(fut)
            t0 = time.perf_counter()
            try:
                outcome = fut.result()
            except Exception as exc:  # a lost task: recorded, the batch goes on
                if type(exc).__name__ == "KilledWorker":  # its workers kept dying
                    outcome = worker_died(
                        job.key,
                        f"KilledWorker on the Dask cluster: {exc}",
                        None,
                        time.perf_counter() - t0,
                    )
                else:
                    outcome = RunOutcome(
                        job.key,
                        "crashed",
                        f"{type(exc).__name__} on the Dask cluster: {exc}",
                        {},
                        time.perf_counter() - t0,
                        None,
                        None,
                    )
            fut.release()
            if pending:
                ac.add(submit())
            yield outcome
    finally:
        for fut in list(locals().get("by_future", {})):
            fut.cancel()
        client.close()
