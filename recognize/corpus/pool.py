"""A local process pool whose workers die with the process that started them.

Decisions:

- On Linux the pool forks (the start method that costs no re-import of numpy and
  scipy per worker: on a 2-core machine a spawned worker's imports cost as much as
  dozens of recordings); elsewhere the platform's default.
- Each worker asks the kernel for SIGTERM when its parent dies (``prctl
  PR_SET_PDEATHSIG`` on Linux; elsewhere a thread that watches the parent), so that
  a parent ended by SIGTERM, SIGHUP or SIGKILL leaves no worker behind blocked on a
  pipe. SIGTERM rather than SIGKILL: a worker half-way through writing a file then
  removes its temporary file (``slipkit.core.files``).
- At most :data:`MAX_WORKERS_PER_CPU` workers per CPU core: more only costs memory
  (600 files with ``--workers 10000`` would fork 600 processes).
- Files are handed to the pool in small chunks: fewer round trips, and still a
  steady progress bar.
- A worker that dies (the kernel's out-of-memory killer, a crash in native code)
  breaks the pool: the files not yet answered get ``job.lost(file, reason)``.
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys
import threading
import time

from recognize.exceptions import RecognizeError

#: Most workers per CPU core of this machine.
MAX_WORKERS_PER_CPU = 4

#: ``prctl`` option (linux/prctl.h): the signal a process gets when its parent dies.
_PR_SET_PDEATHSIG = 1

#: Seconds between two looks at the parent where the kernel cannot be asked.
_WATCH_INTERVAL_S = 0.5


def max_workers() -> int:
    """The most workers this machine takes: :data:`MAX_WORKERS_PER_CPU` per CPU core."""
    return MAX_WORKERS_PER_CPU * (os.cpu_count() or 1)


def check_workers(workers: int) -> None:
    """A one-line error unless 1 <= ``workers`` <= :func:`max_workers`."""
    if workers < 1:
        raise RecognizeError(f"--workers {workers}: must be 1 or more", key="--workers")
    if workers > max_workers():
        raise RecognizeError(f"--workers {workers}: at most {max_workers()} on this machine "
                             f"({MAX_WORKERS_PER_CPU} per CPU core)", key="--workers")


def _pool_context():
    import multiprocessing

    return multiprocessing.get_context("fork") if sys.platform.startswith("linux") else None


def _chunk_size(count: int, workers: int) -> int:
    return max(1, min(8, count // (8 * workers)))


def _kernel_ends_us_with_parent() -> bool:
    """Ask Linux for SIGTERM when the parent dies; False where that cannot be asked."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGTERM), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def watch_parent(parent_pid: int, interval_s: float = _WATCH_INTERVAL_S) -> None:
    """End this process with SIGTERM once ``parent_pid`` is no longer its parent (it died)."""
    while os.getppid() == parent_pid:
        time.sleep(interval_s)
    os.kill(os.getpid(), signal.SIGTERM)


def start_worker(parent_pid: int) -> None:
    """Pool initializer: die with the parent; Ctrl-C (sent to the whole process group)
    is left to the parent, which stops the pool."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if not _kernel_ends_us_with_parent():
        threading.Thread(target=watch_parent, args=(parent_pid,), daemon=True).start()
    if os.getppid() != parent_pid:  # the parent died before the kernel was asked
        os.kill(os.getpid(), signal.SIGTERM)


def pool_answers(job, items: list, workers: int):
    """``job(item)`` for each item on ``workers`` processes, in input order.

    The workers are forked now, before any progress-bar thread exists; they are
    stopped when the answers are drained, or abandoned (the generator closed).
    """
    # Imported here, not with the module: a one-process batch (the usual) would pay for them
    # at every start. recognizer: imported once, inherited by every forked worker.
    from concurrent.futures import ProcessPoolExecutor
    from concurrent.futures.process import BrokenProcessPool

    from recognize import recognizer  # noqa: F401

    pool = ProcessPoolExecutor(min(workers, len(items)), mp_context=_pool_context(),
                               initializer=start_worker, initargs=(os.getpid(),))
    answers = pool.map(job, items, chunksize=_chunk_size(len(items), workers))

    def drain():
        done = 0
        try:
            for answer in answers:
                yield answer
                done += 1
        except BrokenProcessPool:
            lost = getattr(job, "lost", None)
            if lost is None:
                raise RecognizeError("a worker process died (out of memory?): the batch cannot go on") from None
            for item in items[done:]:
                yield lost(item, "a worker process died (out of memory, or killed) before answering")
        finally:
            pool.shutdown(cancel_futures=True)

    return drain()
