"""``slipkit recognize``: recognize recordings (contract §5).

Each recording is read, recognized and reported on its own: one that cannot
be read gets its error (a JSON line with ``"error"``, or one line on stderr)
and the others are still processed; the exit status is then 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from recognize.exceptions import RecognizeError
from slipkit.core.errors import SlipkitError
from slipkit.core.files import json_ready, write_json_atomically


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "recognize", help="recognize base articulation, interaction and parameters of recordings",
        description="Fit the nine constraint models to each recording and select one (paper §IV).")
    parser.add_argument("recordings", nargs="+", metavar="REC.csv", help="tong recordings (contract §1)")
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
    parser.set_defaults(func=run)


def _settings(assignments):
    from recognize.settings import Settings

    pairs = {}
    for item in assignments:
        key, sep, value = item.partition("=")
        if not sep:
            raise RecognizeError(f"--set {item!r}: expected KEY=VALUE")
        pairs[key.strip()] = value.strip()
    return Settings().replaced(pairs)


def _destination(option: str | None, csv_path: str, several: bool, suffix: str) -> Path | None:
    if option is None:
        return None
    if not several:
        return Path(option)
    return Path(option) / f"{Path(csv_path).stem}{suffix}"


def _check_destinations(args) -> None:
    """Refuse, before anything is recognized, outputs that cannot all be written:
    an empty path, a file where several recordings need a folder, and two
    recordings with one stem (they would write one file, the second replacing
    the first)."""
    several = len(args.recordings) > 1
    for flag, option, suffix in (("-o", args.output, ".result.json"), ("--plot", args.plot, ".evidence.png")):
        if option is None:
            continue
        if not option.strip():
            raise RecognizeError(f"{flag}: empty path", key=flag)
        if not several:
            continue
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
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise RecognizeError(f"{flag} {option}: cannot create folder: {error.strerror or error}",
                                 key=flag) from None


def _recognize_one(path, args, settings, several):
    from recognize.recognizer import recognize
    from recognize.recording import read_recording

    recognition = recognize(read_recording(path, args.tongs), settings, engaged=args.engaged)
    output = _destination(args.output, path, several, ".result.json")
    if output is not None:
        write_json_atomically(output, {"file": path, **recognition.result})
    plot = _destination(args.plot, path, several, ".evidence.png")
    if plot is not None:
        from recognize.plot import plot_evidence

        plot_evidence(recognition, plot)
    return recognition.result


def _report_error(path, message: str, as_json: bool) -> None:
    if as_json:
        print(json.dumps({"file": path, "error": message}), flush=True)
    else:
        print(f"slipkit recognize: error: {message}", file=sys.stderr, flush=True)


def run(args: argparse.Namespace) -> int:
    from recognize.summary import summary

    settings = _settings(args.set)
    _check_destinations(args)
    several = len(args.recordings) > 1
    failed = False
    for path in args.recordings:
        try:
            result = _recognize_one(path, args, settings, several)
        except SlipkitError as error:
            failed = True
            _report_error(path, str(error), args.json)
            continue
        except (KeyboardInterrupt, MemoryError):
            raise
        except Exception as error:  # a bug: this file's answer says so, the batch goes on
            failed = True
            _report_error(path, f"{path}: unexpected {type(error).__name__} in recognition: {error} "
                          f"(a bug in slipkit: please report it with this recording)", args.json)
            continue
        if args.json:
            print(json.dumps(json_ready({"file": path, **result}), allow_nan=False), flush=True)
        else:
            print(summary(path, result) + ("\n" if several else ""), flush=True)
    return 2 if failed else 0
