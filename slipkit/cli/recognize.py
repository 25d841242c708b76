"""``slipkit recognize``: recognize recordings and ROS bags (contract §5).

Each recording is read, recognized and reported on its own: one that cannot
be read gets its error (a JSON line with ``"error"``, or one line on stderr)
and the others are still processed; the exit status is then 2. With
``--workers N`` or ``--dask ADDRESS`` the files are shared out
(``recognize.corpus.batch``) and reported in input order, exactly as one worker would.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass
from pathlib import Path

from recognize.exceptions import RecognizeError
from slipkit.cli.command_help import add_command
from slipkit.core.files import check_output_folder, check_output_option, json_ready


def register(subparsers) -> None:
    parser = add_command(
        subparsers, "recognize", help="recognize base articulation, interaction and parameters of recordings",
        description="Fit the nine constraint models to each recording and select one (paper §IV).",
        examples=[("slipkit recognize demos/data/kitchen-M2U00389.csv",
                   "a real kitchen door: the model, its parameters and the evidence, as text"),
                  ("slipkit recognize door.csv -o door.result.json", "the result as JSON, for slipkit plan"),
                  ("slipkit recognize recordings/*.csv --json --workers 2",
                   "a batch on two processes, one JSON line per recording")])
    parser.add_argument("recordings", nargs="+", metavar="REC.csv|BAG", help="tong recordings (contract §1), "
                        "or ROS bags (.bag, .mcap, .db3, or a ROS 2 bag folder) with --pose-topic")
    parser.add_argument("--tongs", metavar="FILE", help="tong geometry JSON for every recording "
                        "(default: STEM.tongs.json beside each recording, else the built-in geometry)")
    parser.add_argument("--json", action="store_true", help="print one JSON object per line (JSON Lines)")
    parser.add_argument("-o", "--output", metavar="PATH", help="also write each result as JSON: to PATH for "
                        "one recording, to PATH/STEM.result.json for several")
    parser.add_argument("--plot", metavar="FILE.png", help="draw the evidence (one recording), or into "
                        "PATH/STEM.evidence.png for several")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="change a recognition setting (see recognize/settings.py), repeatable")
    parser.add_argument("--engaged", nargs=2, type=float, metavar=("START", "END"),
                        help="use only this part of each recording (s, the recording's own time); "
                        "default: found from the grip force or the motion")
    parser.add_argument("--up", nargs=3, type=float, metavar=("X", "Y", "Z"),
                        help="the world's up in the recordings' frame, written as the result's 'up' "
                        "(default: none for a CSV; a bag's frame where it says, e.g. 0 -1 0 in a camera's optical frame)")
    add_bag_arguments(parser)
    add_batch_arguments(parser)
    parser.set_defaults(func=run)


def add_bag_arguments(parser) -> None:
    """The flags that say which topics of a ROS bag hold the pose and the wrenches."""
    group = parser.add_argument_group("ROS bags (ROS 1, ROS 2 sqlite3 or MCAP)")
    group.add_argument("--pose-topic", metavar="TOPIC", help="tong pose: geometry_msgs PoseStamped or "
                       "TransformStamped, or tf2_msgs TFMessage (with --pose-frame)")
    group.add_argument("--pose-frame", metavar="FRAME", help="on a TFMessage topic, the tongs' child_frame_id")
    group.add_argument("--left-wrench", metavar="TOPIC", help="left pad sensor, geometry_msgs WrenchStamped")
    group.add_argument("--right-wrench", metavar="TOPIC", help="right pad sensor, geometry_msgs WrenchStamped")
    group.add_argument("--wrench", metavar="TOPIC", help="net wrench on the object at the grasp point, world "
                       "frame (WrenchStamped), instead of the pads")


def bag_topics(args):
    """The ``recognize.readers.rosbag.BagTopics`` the flags name; None without --pose-topic (a wrench
    flag alone is an error)."""
    if args.pose_topic is None:
        given = [flag for flag, value in (("--pose-frame", args.pose_frame), ("--left-wrench", args.left_wrench),
                                          ("--right-wrench", args.right_wrench), ("--wrench", args.wrench)) if value]
        if given:
            raise RecognizeError(f"{given[0]} needs --pose-topic")
        return None
    from recognize.readers.rosbag import BagTopics  # (a bag's reader only for bags)

    return BagTopics(args.pose_topic, args.pose_frame, args.left_wrench, args.right_wrench, args.wrench)


def add_batch_arguments(parser) -> None:
    """The flags that share a batch out to worker processes or a Dask cluster."""
    group = parser.add_argument_group("batches")
    group.add_argument("--workers", type=int, default=1, metavar="N",
                       help="recognize on N local processes (default 1); output as with one")
    group.add_argument("--dask", metavar="ADDRESS", help="recognize on the Dask cluster whose scheduler is "
                       "ADDRESS (tcp://host:port; needs slipkit[dask], and the files on every worker)")


def parse_settings(assignments):
    """Settings with the ``--set KEY=VALUE`` changes."""
    from recognize.settings import Settings

    pairs = {}
    for item in assignments:
        key, sep, value = item.partition("=")
        if not sep:
            raise RecognizeError(f"--set {item!r}: expected KEY=VALUE")
        pairs[key.strip()] = value.strip()
    return Settings().replaced(pairs)


def _check_destinations(args) -> None:
    """Refuse, before anything is recognized, outputs that cannot all be written:
    an empty path, a file where several recordings need a folder, and two
    recordings with one stem (they would write one file, the second replacing
    the first)."""
    several = len(args.recordings) > 1
    for flag, option, suffix in (("-o", args.output, ".result.json"), ("--plot", args.plot, ".evidence.png")):
        if option is None:
            continue
        if not several:
            check_output_option(flag, option, RecognizeError)
            continue
        if not option.strip():
            raise RecognizeError(f"{flag}: empty path", key=flag)
        folder = Path(option)
        if folder.exists() and not folder.is_dir():
            raise RecognizeError(f"{flag} {option}: is not a folder: with several recordings {flag} names the "
                                 f"folder that gets one STEM{suffix} each", key=flag)
        by_stem = {}
        for path in args.recordings:
            first = by_stem.setdefault(Path(path).stem, path)
            if first != path:
                raise RecognizeError(f"{first} and {path} would both write {folder / (Path(path).stem + suffix)}: "
                                     "rename one, or recognize them separately", key=flag)
        check_output_folder(flag, option, RecognizeError)


@dataclass(frozen=True)
class PrintedRecognition:
    """A recording recognized and rendered as its output line(s), in the worker: ``(ok, text)``."""

    job: object  # recognize.corpus.batch.RecognitionJob
    as_json: bool

    def __call__(self, path: str) -> tuple[bool, str]:
        answer = self.job(path)
        if "error" in answer:
            return self._error(answer)
        if self.as_json:
            return True, _json_line(answer)
        from recognize.corpus.summary import summary

        result = {key: value for key, value in answer.items() if key != "file"}
        return True, summary(path, result) + ("\n" if self.job.several else "")

    def lost(self, path: str, reason: str) -> tuple[bool, str]:
        """The lines for a file the batch could not run (a dead worker, a lost cluster)."""
        return self._error(self.job.lost(path, reason))

    def _error(self, answer: dict) -> tuple[bool, str]:
        return False, json.dumps(answer) if self.as_json else f"slipkit recognize: error: {answer['error']}"


def _json_line(answer: dict) -> str:
    """``answer`` as one JSON line; straight away when it holds only plain finite values
    (what ``recognize.result`` makes), else through ``json_ready`` (NaN as null, numpy
    values as numbers): the same text, without a walk over every number."""
    try:
        return json.dumps(answer, allow_nan=False)
    except (TypeError, ValueError):
        return json.dumps(json_ready(answer), allow_nan=False)


def progress_wanted(count: int) -> bool:
    """A progress bar only for a batch, and only where someone watches (stderr a terminal)."""
    return count > 1 and sys.stderr.isatty()


def run(args: argparse.Namespace) -> int:
    from recognize.corpus.batch import RecognitionJob, ordered_map
    from recognize.corpus.pool import check_workers
    from slipkit.core.result import checked_up

    check_workers(args.workers)
    up = None if args.up is None else tuple(float(x) for x in checked_up(args.up, "--up", key=None))
    if args.engaged is not None:
        from recognize.engaged import check_interval

        check_interval(*args.engaged)
    several = len(args.recordings) > 1
    job = RecognitionJob(tongs=args.tongs, topics=bag_topics(args), settings=parse_settings(args.set),
                         engaged=None if args.engaged is None else tuple(args.engaged),
                         output=args.output, plot=args.plot, several=several, up=up)
    _check_destinations(args)
    progress = progress_wanted(len(args.recordings))
    failed = False
    answers = ordered_map(PrintedRecognition(job, args.json), args.recordings, workers=args.workers,
                          dask_address=args.dask, progress=progress)
    for ok, text in answers:
        failed |= not ok
        stream = sys.stdout if ok or args.json else sys.stderr
        if progress:
            from tqdm import tqdm

            tqdm.write(text, file=stream)
        else:
            print(text, file=stream, flush=True)
    return 2 if failed else 0


