"""``slipkit convert``: ROS bags to recording CSV files (contract §1).

Each bag is read as ``slipkit recognize`` reads it (``recognize.readers.rosbag``), with the
same checks, and written as ``REC.csv`` whole or not at all. The tong geometry that
applies to the bag (``--tongs``, or ``STEM.tongs.json`` beside it) is written beside
the CSV as ``REC.tongs.json``, so that the CSV is recognized like the bag. A bag that
cannot be converted gets one line on stderr; the others are still converted, and the
exit status is then 2.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from recognize.exceptions import RecognizeError
from slipkit.cli.command_help import add_command
from slipkit.cli.recognize import add_bag_arguments, bag_topics
from slipkit.core.errors import SlipkitError


def register(subparsers) -> None:
    parser = add_command(
        subparsers, "convert", help="convert ROS bags to recording CSV files",
        description="Read the tong pose and wrench topics of ROS bags (ROS 1, ROS 2 sqlite3, MCAP) and write "
        "recording CSV files (wrenches on the pose clock).",
        examples=[("slipkit convert run.bag -o run.csv --pose-topic /tongs/pose --left-wrench /pads/left "
                   "--right-wrench /pads/right", "one ROS 1 bag with both pad sensors, as a recording CSV"),
                  ("slipkit convert bags/*.mcap -o recordings/ --pose-topic /tongs/pose --wrench /tongs/wrench",
                   "several MCAP bags with a net wrench, one STEM.csv each in recordings/")])
    parser.add_argument("bags", nargs="+", metavar="BAG", help=".bag, .mcap or .db3 file, or a ROS 2 bag folder")
    parser.add_argument("-o", "--output", required=True, metavar="PATH",
                        help="the CSV file for one bag; a folder (PATH/STEM.csv) for several")
    parser.add_argument("--tongs", metavar="FILE", help="tong geometry JSON, also written beside each CSV "
                        "(default: STEM.tongs.json beside each bag, else the built-in geometry)")
    add_bag_arguments(parser)
    parser.set_defaults(func=run)


def _geometry_file(bag: str, tongs: str | None) -> Path | None:
    from recognize.readers.tongs import sidecar_path

    if tongs is not None:
        return Path(tongs)
    sidecar = sidecar_path(bag)
    return sidecar if sidecar.is_file() else None


def convert(bag: str, csv_path: Path, topics, tongs: str | None) -> None:
    """Write ``csv_path`` (and its tongs file) from ``bag``; RecognizeError when unusable."""
    from recognize.readers.csv_text import columns_csv_text
    from recognize.readers.recording import recording_from_columns
    from recognize.readers.rosbag import bag_columns, is_bag
    from recognize.readers.tongs import resolve_tongs
    from slipkit.core.files import write_text_atomically

    if not is_bag(bag):
        raise RecognizeError(f"{bag}: not a ROS bag (.bag, .mcap, .db3 or a ROS 2 bag folder)")
    if csv_path.suffix.lower() != ".csv":
        raise RecognizeError(f"{csv_path}: the recording must be named STEM.csv")
    columns = bag_columns(bag, topics)
    recording_from_columns(columns, resolve_tongs(bag, tongs)[0], bag)  # a recording's checks, before writing
    geometry = _geometry_file(bag, tongs)
    write_text_atomically(csv_path, columns_csv_text(columns))
    if geometry is not None:
        write_text_atomically(csv_path.with_suffix(".tongs.json"), geometry.read_text(encoding="utf-8"))


def run(args: argparse.Namespace) -> int:
    from recognize.corpus.batch import destination

    topics = bag_topics(args)
    if topics is None:
        raise RecognizeError("convert needs --pose-topic (and the wrench topics the bags have)")
    several = len(args.bags) > 1
    if not args.output.strip():
        raise RecognizeError("-o: empty path", key="-o")
    stems = {}
    for bag in args.bags:
        first = stems.setdefault(Path(bag).stem, bag)
        if several and first != bag:  # one CSV for both: the second would replace the first
            raise RecognizeError(f"{first} and {bag} would both write {Path(args.output) / (Path(bag).stem + '.csv')}: "
                                 "rename one, or convert them separately", key="-o")
    if several:
        try:
            Path(args.output).mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise RecognizeError(f"-o {args.output}: cannot create folder: {error.strerror or error}",
                                 key="-o") from None
    failed = False
    for bag in args.bags:
        try:
            convert(bag, destination(args.output, bag, several, ".csv"), topics, args.tongs)
        except SlipkitError as error:
            failed = True
            print(f"slipkit convert: error: {error}", file=sys.stderr, flush=True)
    return 2 if failed else 0
