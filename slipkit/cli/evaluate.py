"""``slipkit evaluate``: recognize a labelled corpus and score it (``recognize.corpus.evaluation``).

The corpus is a folder of ``STEM.csv`` recordings and a truth file (default
``DIR/truth.json``) labelling them by stem; every labelled stem is recognized
(``--workers`` / ``--dask`` as for ``slipkit recognize``) and scored. A labelled
recording that cannot be read is reported (``errors``) and left out of the figures,
and the exit status is then 2. ``--report OUT.html`` writes one page, with the
evidence plots in ``OUT.evidence/`` beside it.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from recognize.exceptions import RecognizeError
from slipkit.cli.command_help import add_command
from slipkit.cli.recognize import add_batch_arguments, parse_settings, progress_wanted
from slipkit.core.files import json_ready


def register(subparsers) -> None:
    parser = add_command(
        subparsers, "evaluate", help="score recognition on a labelled corpus",
        description="Recognize every labelled recording of a folder and print the confusion matrix, "
        "accuracies, slip true-positive rate, parameter errors, per-source scores and misses.",
        examples=[("slipkit simulate --set 5 --dir corpus", "first a labelled corpus: 5 recordings of each model"),
                  ("slipkit evaluate corpus --workers 2", "score it on two processes"),
                  ("slipkit evaluate corpus --report corpus.html", "the same as one page, with every evidence plot")])
    parser.add_argument("corpus", metavar="DIR", help="folder of STEM.csv recordings")
    parser.add_argument("--truth", metavar="FILE", help="labels by stem (default: DIR/truth.json)")
    parser.add_argument("--report", metavar="OUT.html", help="write one HTML page; evidence plots in OUT.evidence/")
    parser.add_argument("--json", action="store_true", help="print the figures as one JSON object")
    parser.add_argument("--tongs", metavar="FILE", help="tong geometry for every recording "
                        "(default: STEM.tongs.json beside each, else the built-in geometry)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="change a recognition setting, repeatable")
    add_batch_arguments(parser)
    parser.set_defaults(func=run)


def _fraction(value) -> str:
    return "n/a" if value is None else f"{value:.3f}"


def _statistics(values, unit: str, scale: float = 1.0) -> str:
    if values is None:
        return "n/a"
    return (f"median {values['median'] * scale:.2f} {unit} (p90 {values['p90'] * scale:.2f}, "
            f"max {values['max'] * scale:.2f}, n {values['n']})")


def evaluation_text(figures: dict) -> str:
    """The figures as the terminal shows them."""
    labels, counts = figures["confusion"]["labels"], figures["confusion"]["counts"]
    width = max(len(label) for label in labels)
    lines = ["confusion matrix (rows truth, columns recognized):",
             " " * (width + 2) + " ".join(f"{k:>3}" for k in range(1, len(labels) + 1))]
    lines += [f"{k:>2} {label:<{width}}" + " ".join(f"{n:>3}" for n in row)
              for k, (label, row) in enumerate(zip(labels, counts), start=1)]
    lines += ["",
              (f"recordings {figures['n']}   base accuracy {_fraction(figures['base_accuracy'])}   "
              f"overall accuracy {_fraction(figures['overall_accuracy'])} (of {figures['interaction_labelled']} "
              f"with interaction labelled)   slip TPR {_fraction(figures['slip_tpr'])} "
              f"(of {figures['slip_labelled']})"),
              (f"axis error {_statistics(figures['axis_error_deg'], 'deg')}   centre error "
               f"{_statistics(figures['centre_error_m'], 'mm', 1e3)}"),
              "", "per source:"]
    for source, scores in figures["per_source"].items():
        lines.append(f"  {source:<32} n {scores['n']:>3}   base {_fraction(scores['base_accuracy'])}   "
                     f"overall {_fraction(scores['overall_accuracy'])}   slip TPR {_fraction(scores['slip_tpr'])}")
    lines += ["", f"misses ({len(figures['misses'])}):" if figures["misses"] else "misses: none"]
    for miss in figures["misses"]:
        second = miss["runner_up"]
        detail = "" if second is None else f", runner-up {second['label']}" + (
            f" (P {second['probability']:.2f})" if "probability" in second
            else f" ({second['exceedances']} vs {second['chosen_exceedances']} exceedances)")
        lines.append(f"  {miss['stem']}: truth {miss['truth']}, recognized {miss['recognized']}{detail}")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    from recognize.corpus.batch import RecognitionJob, ordered_map
    from recognize.corpus.evaluation import evaluate, read_truth

    corpus = Path(args.corpus)
    if not corpus.is_dir():
        raise RecognizeError(f"{corpus}: not a folder")
    truth = read_truth(args.truth or corpus / "truth.json")
    stems = sorted(truth)
    paths = [str(corpus / f"{stem}.csv") for stem in stems]
    evidence_folder = None if args.report is None else Path(args.report).with_suffix(".evidence")
    if evidence_folder is not None:
        try:
            evidence_folder.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise RecognizeError(f"--report {args.report}: cannot create {evidence_folder}: "
                                 f"{error.strerror or error}", key="--report") from None
    job = RecognitionJob(tongs=args.tongs, settings=parse_settings(args.set),
                         plot=None if evidence_folder is None else str(evidence_folder), several=True)
    results, errors = {}, []
    # Drained whole before the figures are printed, so the bar is finished and closed first.
    answers = list(ordered_map(job, paths, workers=args.workers, dask_address=args.dask,
                               progress=progress_wanted(len(paths))))
    for stem, answer in zip(stems, answers):
        if "error" in answer:
            errors.append(answer)
        else:
            results[stem] = answer
    figures = evaluate(truth, results)
    figures["errors"] = errors
    if args.report is not None:
        from recognize.corpus.report import write_report

        evidence = {stem: f"{evidence_folder.name}/{stem}.evidence.png" for stem in results}
        write_report(args.report, figures, f"slipkit evaluate {corpus}", evidence)
    if args.json:
        print(json.dumps(json_ready(figures), allow_nan=False))
    else:
        print(evaluation_text(figures))
        for error in errors:
            print(f"slipkit evaluate: error: {error['error']}", file=sys.stderr)
    return 2 if errors else 0
