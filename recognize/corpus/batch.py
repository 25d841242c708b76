"""Recognizing many recordings: in this process, on a local process pool, or on a Dask cluster.

:class:`RecognitionJob` is what is done to each file (read a CSV or a bag, recognize,
write the result and evidence files it was asked for); it never raises for a bad file
but returns its error, so a batch goes on and loses nothing. :func:`ordered_map` runs
any such picklable job over the files and yields the answers in input order, whatever
order the workers finish in, so the output of N workers is the output of one.

Decisions:

- On Linux the pool forks (the start method that costs no re-import of numpy and
  scipy per worker: on a 2-core machine a spawned worker's imports cost as much as
  dozens of recordings); elsewhere the platform's default.
- Files are handed to the pool in small chunks: fewer round trips, and still a
  steady progress bar.
- With Dask, every worker reads the files itself: the paths must name the same files
  on every machine of the cluster (a shared file system), and slipkit must be
  installed there.
"""

from __future__ import annotations

import multiprocessing
import signal
import sys
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

from recognize.exceptions import RecognizeError
from recognize.readers.rosbag import BagTopics, is_bag, read_bag
from recognize.settings import Settings
from slipkit.core.errors import SlipkitError
from slipkit.core.files import write_json_atomically

#: Seconds to wait for a Dask scheduler before giving up with a one-line error.
DASK_CONNECT_TIMEOUT_S = 10


def read_source(path, tongs=None, topics: BagTopics | None = None):
    """A :class:`~recognize.readers.recording.Recording` from a CSV file or a ROS bag (by its name)."""
    from recognize.readers.recording import read_recording

    if is_bag(path):
        if topics is None:
            raise RecognizeError(f"{path}: a ROS bag needs --pose-topic (and the wrench topics it has)", file=str(path), key="--pose-topic")
        return read_bag(path, topics, tongs)
    return read_recording(path, tongs)


def destination(option: str | None, path: str, several: bool, suffix: str) -> Path | None:
    """Where a file for recording ``path`` goes: ``option`` itself for one recording,
    ``option/STEM{suffix}`` for several (the caller makes the folder, once)."""
    if option is None:
        return None
    if not several:
        return Path(option)
    return Path(option) / f"{Path(path).stem}{suffix}"


@dataclass(frozen=True)
class RecognitionJob:
    """Recognize one recording; picklable, so that worker processes can run it.

    Attributes:
        tongs: the ``--tongs`` file for every recording, or None.
        topics: the bag topics (for bags), or None.
        settings: recognition settings.
        engaged: ``(start, end)`` s: recognize only this part of each recording; None:
            found by recognition (``recognize.recognizer.recognize``'s ``engaged``).
        output, plot: as ``slipkit recognize -o`` and ``--plot`` (see :func:`destination`).
        several: whether ``output`` and ``plot`` are folders.
    """

    tongs: str | None = None
    topics: BagTopics | None = None
    settings: Settings = field(default_factory=Settings)
    engaged: tuple[float, float] | None = None
    output: str | None = None
    plot: str | None = None
    several: bool = False

    def __call__(self, path: str) -> dict:
        """``{"file": path, **result}``, or ``{"file": path, "error": one line}``."""
        from recognize import recognizer

        try:
            recognition = recognizer.recognize(read_source(path, self.tongs, self.topics), self.settings,
                                               engaged=self.engaged)
            output = destination(self.output, path, self.several, ".result.json")
            if output is not None:
                write_json_atomically(output, {"file": path, **recognition.result.to_dict()})
            plot = destination(self.plot, path, self.several, ".evidence.png")
            if plot is not None:
                from recognize.plot import plot_evidence

                plot_evidence(recognition, plot)
        except SlipkitError as error:
            return {"file": path, "error": str(error)}
        except MemoryError:
            raise
        except Exception as error:  # a bug: this file's answer says so, the batch goes on
            return {"file": path, "error": f"{path}: unexpected {type(error).__name__} in recognition: {error} "
                                           "(a bug in slipkit: please report it with this recording)"}
        return {"file": path, **recognition.result.to_dict()}


def _pool_context():
    return multiprocessing.get_context("fork") if sys.platform.startswith("linux") else None


def _chunk_size(count: int, workers: int) -> int:
    return max(1, min(8, count // (8 * workers)))


def _dask_answers(job, items: list, address: str):
    try:
        from distributed import Client
    except ImportError:
        raise RecognizeError("--dask needs the optional extra: pip install 'slipkit[dask]'", key="--dask") from None
    try:
        client = Client(address, timeout=DASK_CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError, ValueError) as error:
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise RecognizeError(f"--dask {address}: cannot reach the Dask scheduler: {reason}", key="--dask") from None
    with client:
        # pure=False: two equal paths are still two files to answer.
        for future in client.map(job, items, pure=False):
            yield future.result()


def ordered_map(job, items, *, workers: int = 1, dask_address: str | None = None, progress: bool = False):
    """``job(item)`` for each item, yielded in input order.

    Args:
        job: a picklable callable (a module-level class instance or function).
        items: the inputs (file paths).
        workers: processes of the local pool; 1 runs in this process.
        dask_address: a Dask scheduler (``tcp://host:port``): run there instead.
        progress: draw a progress bar on stderr (tqdm); the caller decides whether
            stderr is a terminal. Print beside it with ``tqdm.write``.

    Raises:
        RecognizeError: ``workers`` below 1, or the Dask cluster unusable.
    """
    items = list(items)
    if workers < 1:
        raise RecognizeError(f"--workers {workers}: must be 1 or more", key="--workers")
    if dask_address is not None:
        answers = _dask_answers(job, items, dask_address)
    elif workers == 1 or len(items) < 2:
        answers = map(job, items)
    else:
        answers = _pool_answers(job, items, workers)
    if not progress:
        yield from answers
        return
    from tqdm import tqdm

    with tqdm(total=len(items), file=sys.stderr, unit="file", dynamic_ncols=True) as bar:
        for answer in answers:
            # Counted before it is handed on: a consumer that stops once it has as many
            # answers as inputs (zip with them) never resumes this generator.
            bar.update()
            yield answer


def _leave_interrupts_to_the_parent() -> None:
    """Ctrl-C reaches the whole process group: the parent stops the pool, workers stay quiet."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _pool_answers(job, items: list, workers: int):
    """The pool's answers; the workers are forked now, before any progress-bar thread exists."""
    from recognize import recognizer  # noqa: F401  (imported once here, inherited by every forked worker)

    pool = ProcessPoolExecutor(min(workers, len(items)), mp_context=_pool_context(),
                               initializer=_leave_interrupts_to_the_parent)
    answers = pool.map(job, items, chunksize=_chunk_size(len(items), workers))

    def drain():
        try:
            yield from answers
        finally:
            pool.shutdown(cancel_futures=True)

    return drain()
