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
from slipkit.core.files import check_output_folder, check_output_option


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
    """Write ``csv_path`` and its tongs file from ``bag``; RecognizeError when unusable.

    The tongs file beside the CSV always belongs to it: the bag's geometry is written
    there, or, when the built-in geometry applies, a tongs file left there by an earlier
    conversion is removed, together with writing the CSV (``write_together``)."""
    from recognize.readers.csv_text import columns_csv_text
    from recognize.readers.frames import frame_up
    from recognize.readers.recording import recording_from_columns
    from recognize.readers.rosbag import bag_columns_and_frame, is_bag
    from recognize.readers.tongs import read_text, resolve_tongs
    from slipkit.core.files import write_together

    if not is_bag(bag):
        raise RecognizeError(f"{bag}: not a ROS bag (.bag, .mcap, .db3 or a ROS 2 bag folder)")
    if csv_path.suffix.lower() != ".csv":
        raise RecognizeError(f"{csv_path}: the recording must be named STEM.csv")
    columns, frame = bag_columns_and_frame(bag, topics)
    recording_from_columns(columns, resolve_tongs(bag, tongs)[0], bag)  # a recording's checks, before writing
    geometry = _geometry_file(bag, tongs)
    csv = columns_csv_text(columns).encode("utf-8")
    beside = None if geometry is None else read_text(geometry, "tong geometry").encode("utf-8")
    write_together([(csv_path.with_suffix(".tongs.json"), beside),
                    (csv_path, csv)], RecognizeError)
    up = frame_up(frame)
    if up is not None:  # the contract's CSV names no frame: say what the bag's frame said
        print(f"slipkit convert: note: {bag}: the poses' frame '{frame}' has up {' '.join(f'{x:g}' for x in up)}; "
              f"{csv_path} cannot say it: recognize it with --up {' '.join(f'{x:g}' for x in up)}",
              file=sys.stderr, flush=True)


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
        check_output_folder("-o", args.output, RecognizeError)
    else:
        check_output_option("-o", args.output, RecognizeError)
        if Path(args.output).suffix.lower() == ".csv":  # else refused by convert()
            check_output_option("-o", str(Path(args.output).with_suffix(".tongs.json")), RecognizeError)
    failed = False
    for bag in args.bags:
        try:
            convert(bag, destination(args.output, bag, several, ".csv"), topics, args.tongs)
        except SlipkitError as error:
            failed = True
            print(f"slipkit convert: error: {error}", file=sys.stderr, flush=True)
    return 2 if failed else 0
