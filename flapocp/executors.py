"""Where independent study points run: in this process, a local process pool, or dask.

Points are split into contiguous chunks, one per worker, so that each chunk can warm-start
from its own previous point; a chunk is a picklable description (a validated Problem and its
points), never a CasADi object. A failed point is a row with its status, never an exception
that stops the study.
"""

from __future__ import annotations

import contextlib
import math
import multiprocessing
import os
import queue
import signal
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from pathlib import Path
from types import ModuleType
from typing import Any, TypeVar

from flapocp.optional import import_optional

Chunk = TypeVar("Chunk")


#: cgroup file system (v2 unified at the top, or v1 controllers below it; hybrid: ``unified/``).
CGROUP_ROOT = Path("/sys/fs/cgroup")


def default_workers() -> int:
    """The cores this process may use (the default of ``--workers``): the smallest of
    ``os.cpu_count()``, the CPU affinity mask (``os.sched_getaffinity``, where available) and
    the cgroup CPU quota (:func:`cgroup_cpu_limit`), at least 1."""
    counts = [os.cpu_count() or 1]
    affinity = _affinity_count()
    if affinity is not None:
        counts.append(affinity)
    quota = cgroup_cpu_limit()
    if quota is not None:
        counts.append(quota)
    return max(1, min(counts))


def _affinity_count() -> int | None:
    """Number of CPUs in this process's affinity mask; None where the platform has none."""
    getter = getattr(os, "sched_getaffinity", None)
    if getter is None:
        return None
    try:
        return len(getter(0)) or None
    except OSError:
        return None


def _read_text(path: Path) -> str | None:
    """A small kernel file's text, or None when it cannot be read."""
    try:
        return Path(path).read_text(encoding="ascii")
    except (OSError, UnicodeDecodeError):
        return None


def parse_cpu_max(text: str | None) -> float | None:
    """CPUs allowed by a cgroup v2 ``cpu.max`` line ``"QUOTA PERIOD"``: ``"200000 100000"``
    is 2.0; ``"max 100000"`` (no limit) and unreadable text are None."""
    parts = (text or "").split()
    if len(parts) < 1 or parts[0] == "max":
        return None
    try:
        quota = float(parts[0])
        period = float(parts[1]) if len(parts) > 1 else 100000.0
    except ValueError:
        return None
    return quota / period if quota > 0 and period > 0 else None


def _cgroup_dirs(controller: str) -> list[str]:
    """This process's cgroup path for a v1 ``controller`` ('' for the v2 entry ``0::PATH``),
    from ``/proc/self/cgroup``; the path and its ancestors, deepest first."""
    paths: list[str] = []
    for line in (_read_text(Path("/proc/self/cgroup")) or "").splitlines():
        hierarchy, _, rest = line.partition(":")
        controllers, _, path = rest.partition(":")
        if (controller == "" and hierarchy == "0" and controllers == "") or controller in controllers.split(","):
            paths.append(path.strip())
    out: list[str] = []
    for path in paths:
        parts = [part for part in path.split("/") if part]
        out += ["/".join(parts[:depth]) for depth in range(len(parts), -1, -1)]
    return out or [""]


def cgroup_cpu_limit() -> int | None:
    """CPUs allowed by the cgroup CPU quota, rounded up; None when no quota is set.

    cgroup v2: ``cpu.max`` of this process's cgroup and of its ancestors (the tightest wins),
    at ``/sys/fs/cgroup`` or, on hybrid systems, ``/sys/fs/cgroup/unified``. cgroup v1:
    ``cpu.cfs_quota_us`` / ``cpu.cfs_period_us`` of the ``cpu`` controller (``-1``: no quota).
    """
    limits: list[float] = []
    for root in (CGROUP_ROOT, CGROUP_ROOT / "unified"):
        for path in _cgroup_dirs(""):
            limit = parse_cpu_max(_read_text(root / path / "cpu.max"))
            if limit is not None:
                limits.append(limit)
    for folder in ("cpu", "cpu,cpuacct"):
        for path in _cgroup_dirs("cpu"):
            quota = _read_text(CGROUP_ROOT / folder / path / "cpu.cfs_quota_us")
            period = _read_text(CGROUP_ROOT / folder / path / "cpu.cfs_period_us")
            if quota is not None and quota.strip() != "-1":
                limit = parse_cpu_max(f"{quota.strip()} {(period or '100000').strip()}")
                if limit is not None:
                    limits.append(limit)
    return max(1, math.ceil(min(limits) - 1e-9)) if limits else None


def split_chunks(items: Sequence[Any], count: int) -> list[list[Any]]:
    """``items`` in ``count`` contiguous, nearly equal chunks (no empty chunk)."""
    count = max(1, min(count, len(items)))
    size, extra = divmod(len(items), count)
    chunks, start = [], 0
    for index in range(count):
        stop = start + size + (1 if index < extra else 0)
        chunks.append(list(items[start:stop]))
        start = stop
    return chunks


#: Where :func:`report_item` sends an item: the ``on_item`` of :func:`run_chunks` in this
#: process, a queue's ``put`` in a pool worker, None when nobody listens.
_item_sink: list[Callable[[dict], None] | None] = [None]
#: How often the parent looks for finished items while pool workers run (s).
ITEM_POLL_S = 0.1


def report_item(item: dict) -> None:
    """Tell the caller of :func:`run_chunks` that one item of a chunk finished (a study point,
    as a small dict of plain values), before the whole chunk is done: directly when the chunk
    runs in this process, through a queue from a pool worker. Nothing happens on dask or when
    the caller passed no ``on_item``."""
    sink = _item_sink[0]
    if sink is not None:
        sink(item)


def run_chunks(
    function: Callable[[Chunk], list[dict]],
    chunks: Sequence[Chunk],
    workers: int = 1,
    dask_address: str | None = None,
    local: Callable[[Chunk], list[dict]] | None = None,
    on_item: Callable[[dict], None] | None = None,
) -> Iterator[tuple[int, list[dict]]]:
    """Yield ``(chunk index, rows)`` as chunks finish: serially, in processes or on dask.

    ``local`` replaces ``function`` when the chunks run in this process (it may hold state the
    processes cannot share, such as the caller's built OCPs). ``on_item`` is called in this
    process with what the chunk function passes to :func:`report_item`, as each item finishes
    (serially and in the pool; not on dask, where only whole chunks come back). An item may
    arrive after its chunk's rows: callers that need each once de-duplicate.
    """
    if dask_address is not None:
        yield from _run_dask(function, chunks, dask_address)
        return
    if workers <= 1 or len(chunks) <= 1:
        previous, _item_sink[0] = _item_sink[0], on_item
        try:
            for index, chunk in enumerate(chunks):
                yield index, (local or function)(chunk)
        finally:
            _item_sink[0] = previous
        return
    items = multiprocessing.get_context().Queue() if on_item is not None else None
    # the workers ignore Ctrl-C (SIGINT reaches the whole process group): the parent gets the
    # KeyboardInterrupt and stops them, so no worker prints a traceback or finishes its chunk
    pool = ProcessPoolExecutor(max_workers=workers, initializer=_init_worker, initargs=(items,))
    try:
        futures = {pool.submit(function, chunk): index for index, chunk in enumerate(chunks)}
        pending: set[Future] = set(futures)
        while pending:
            done, pending = wait(pending, timeout=ITEM_POLL_S, return_when=FIRST_COMPLETED)
            _drain(items, on_item)
            for future in done:
                yield futures[future], future.result()
    except BaseException:  # KeyboardInterrupt, a failed chunk, or the consumer closing the generator
        _stop(pool)
        raise
    finally:
        if items is not None:
            items.close()
            items.cancel_join_thread()
    pool.shutdown(wait=True)


def _init_worker(items: "multiprocessing.queues.Queue | None") -> None:
    """A pool worker: Ctrl-C ignored; :func:`report_item` puts on the parent's queue."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _item_sink[0] = items.put if items is not None else None


def _drain(items: "multiprocessing.queues.Queue | None", on_item: Callable[[dict], None] | None) -> None:
    """Pass every item waiting in ``items`` to ``on_item``."""
    if items is None or on_item is None:
        return
    while True:
        try:
            item = items.get_nowait()
        except queue.Empty:
            return
        on_item(item)


def _stop(pool: ProcessPoolExecutor) -> None:
    """Cancel the pending chunks and terminate the running ones (their rows are discarded)."""
    with shielded():
        processes = list((getattr(pool, "_processes", None) or {}).values())  # private; public only in 3.14
        pool.shutdown(wait=False, cancel_futures=True)
        for process in processes:
            if process.is_alive():
                process.terminate()
        for process in processes:
            process.join(timeout=5)


_shield_depth = [0]


@contextlib.contextmanager
def shielded() -> Iterator[None]:
    """A block that a Ctrl-C re-delivered by the command line (``cli._CtrlC``) does not break:
    clean-up that must finish, such as stopping worker processes or removing temporary files."""
    _shield_depth[0] += 1
    try:
        yield
    finally:
        _shield_depth[0] -= 1


def is_shielded() -> bool:
    """True inside :func:`shielded`."""
    return _shield_depth[0] > 0


#: What a missing dask extra says (flapocp is not on the package index: the extra is installed
#: from a checkout).
DASK_HINT = "--dask needs dask.distributed: pip install '.[dask]' (from the flapocp folder)"
#: Its ``(allowed: ...)`` tail.
WITHOUT_DASK = "no --dask (local workers), or the dask extra installed"


class DaskInputError(Exception):
    """``--dask`` cannot be used: the extra is missing, or no scheduler answers at the address.

    Bad input, not a bug; the layers above :mod:`flapocp.spec` (which this module may not import)
    report it as they report a ``ProblemError``: the CLI prints ``error: {self}`` and exits 2.
    ``str()`` is ``[--dask: VALUE: ]MESSAGE (allowed: ALLOWED)``.
    """

    def __init__(self, value: str, message: str, allowed: str) -> None:
        super().__init__(value, message, allowed)
        self.value, self.message, self.allowed = value, message, allowed

    def __str__(self) -> str:
        where = f"--dask: {self.value}: " if self.value else ""
        return f"{where}{self.message} (allowed: {self.allowed})"


def require_dask() -> ModuleType:
    """The ``dask.distributed`` module.

    Raises
    ------
    DaskInputError
        It cannot be imported.
    """
    return import_optional("dask.distributed", DaskInputError("", DASK_HINT, WITHOUT_DASK))


def _run_dask(function: Callable[[Chunk], list[dict]], chunks: Sequence[Chunk], address: str) -> Iterator[tuple[int, list[dict]]]:
    distributed = require_dask()
    Client, dask_completed = distributed.Client, distributed.as_completed
    try:
        client = Client(address)
    except (OSError, ValueError, TypeError) as error:
        # no scheduler there (OSError) or no address at all (foo://x:1, localhost:abc: ValueError
        # from dask's address parser): the address is the user's, not a bug
        reason = "cannot connect to a dask scheduler" if isinstance(error, OSError) else "not a dask scheduler address"
        raise DaskInputError(address, f"{reason} ({(str(error).splitlines() or [type(error).__name__])[0]})",
                             "the address of a running dask.distributed scheduler, e.g. tcp://HOST:8786") from None
    with client:
        futures = client.map(function, list(chunks), pure=False)
        index_of = {future.key: index for index, future in enumerate(futures)}
        for future in dask_completed(futures):
            yield index_of[future.key], future.result()
