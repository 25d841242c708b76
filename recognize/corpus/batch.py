"""Recognizing many recordings: in this process, on a local process pool, or on a Dask cluster.

:class:`RecognitionJob` is what is done to each file (read a CSV or a bag, recognize,
write the result and evidence files it was asked for); it never raises for a bad file
but returns its error, so a batch goes on and loses nothing. :func:`ordered_map` runs
any such picklable job over the files and yields the answers in input order, whatever
order the workers finish in, so the output of N workers is the output of one.

The local pool is :mod:`~recognize.corpus.pool` (workers that die with their parent),
the cluster :mod:`~recognize.corpus.dask_cluster`. A job may have ``lost(item, reason)``:
the answer for an item that a dead worker or a lost cluster left unanswered.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING

from recognize.corpus.pool import check_workers, pool_answers
from recognize.exceptions import RecognizeError
from recognize.settings import Settings
from slipkit.core.errors import SlipkitError
from slipkit.core.files import write_json_atomically

if TYPE_CHECKING:
    from recognize.readers.rosbag import BagTopics


def read_source(path, tongs=None, topics: BagTopics | None = None):
    """A :class:`~recognize.readers.recording.Recording` from a CSV file or a ROS bag (by its name)."""
    from recognize.readers.recording import read_recording

    # The bag reader only for what may be a bag (``rosbag.is_bag``): a batch of CSV files does
    # not pay for importing it in every process.
    if Path(path).suffix.lower() != ".csv" or Path(path).is_dir():
        from recognize.readers.rosbag import is_bag, read_bag

        if is_bag(path):
            if topics is None:
                raise RecognizeError(f"{path}: a ROS bag needs --pose-topic (and the wrench topics it has)",
                                     file=str(path), key="--pose-topic")
            return read_bag(path, topics, tongs)
    return read_recording(path, tongs)


def destination(option: str | None, path: str, several: bool, suffix: str, root: str | None = None) -> Path | None:
    """Where a file for recording ``path`` goes: ``option`` itself for one recording,
    ``option/STEM{suffix}`` for several (the caller makes the folder, once). With
    ``root``, STEM is ``path`` relative to ``root`` less its suffix (``sub/x``), so that
    ``sub/x.csv`` and ``sub2/x.csv`` keep apart."""
    if option is None:
        return None
    if not several:
        return Path(option)
    name = Path(path).stem if root is None else Path(path).relative_to(root).with_suffix("").as_posix()
    return Path(option) / f"{name}{suffix}"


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
        root: name the files in those folders by the path relative to ``root``
            (:func:`destination`), in subfolders made as needed.
        up: the world's up in every recording's frame (``slipkit recognize --up``),
            replacing what a bag's frame says; None: the recording's own (a CSV has none).
    """

    tongs: str | None = None
    topics: BagTopics | None = None
    settings: Settings = field(default_factory=Settings)
    engaged: tuple[float, float] | None = None
    output: str | None = None
    plot: str | None = None
    several: bool = False
    root: str | None = None
    up: tuple[float, float, float] | None = None

    def __call__(self, path: str) -> dict:
        """``{"file": path, **result}``, or ``{"file": path, "error": one line}``."""
        from recognize import recognizer

        try:
            recording = read_source(path, self.tongs, self.topics)
            if self.up is not None:
                import numpy as np

                recording = replace(recording, up=np.array(self.up, dtype=float))
            recognition = recognizer.recognize(recording, self.settings, engaged=self.engaged)
            # The result's own trees, not a deep copy: the result is dropped once answered.
            answer = {"file": path, **recognition.result.json_object()}
            output = self._destination(self.output, path, ".result.json")
            if output is not None:
                write_json_atomically(output, answer)
            plot = self._destination(self.plot, path, ".evidence.png")
            if plot is not None:
                from recognize.plot import plot_evidence

                plot_evidence(recognition, plot)
        except SlipkitError as error:
            return {"file": path, "error": str(error)}
        except MemoryError as error:  # one file too big for this machine: its line, the batch goes on
            return {"file": path, "error": f"{path}: out of memory in recognition ({error or 'MemoryError'})"}
        except Exception as error:  # a bug: this file's answer says so, the batch goes on
            return {"file": path, "error": f"{path}: unexpected {type(error).__name__} in recognition: {error} "
                                           "(a bug in slipkit: please report it with this recording)"}
        return answer

    def _destination(self, option: str | None, path: str, suffix: str) -> Path | None:
        where = destination(option, path, self.several, suffix, self.root)
        if where is not None and self.root is not None:
            try:
                where.parent.mkdir(parents=True, exist_ok=True)
            except OSError as error:
                raise RecognizeError(f"{where.parent}: cannot create folder: {error.strerror or error}") from None
        return where

    def lost(self, path: str, reason: str) -> dict:
        """The answer for ``path`` when the batch could not run it: ``reason``."""
        return {"file": path, "error": f"{path}: not recognized: {reason}"}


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
        RecognizeError: ``workers`` out of range (:func:`~recognize.corpus.pool.check_workers`),
            or the Dask cluster unusable.
    """
    items = list(items)
    check_workers(workers)
    if dask_address is not None:
        from recognize.corpus.dask_cluster import dask_answers  # its sockets only for a cluster

        answers = dask_answers(job, items, dask_address)
    elif workers == 1 or len(items) < 2:
        answers = map(job, items)
    else:
        answers = pool_answers(job, items, workers)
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
