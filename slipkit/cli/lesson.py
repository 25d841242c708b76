"""``slipkit lesson REC.csv|RESULT.json [--robot NAME] [--rollout ROLLOUT.json] -o lesson.html``.

One self-contained page that explains a demonstration step by step beside
the robot (:mod:`slipkit.viewer.lesson`): from a recording, it is recognized
(the page then shows the per-sample evidence) and planned rigid and slip on
the arm; from a result file, only planned (the page says that the per-sample
evidence needs the recording). ``--rollout`` adds a physics rollout's verdict
(``slipkit rollout``'s JSON) beside the formula's. The page is written whole
or not at all; exit status 2 on bad input, with one line naming the file.
"""

from __future__ import annotations

LESSON_STRATEGIES = ("rigid", "slip")


def register(subparsers) -> None:
    from slipkit.cli.command_help import add_command

    parser = add_command(
        subparsers, "lesson", help="write a lesson page: the demonstration explained step by step beside the robot",
        description="Recognize (from REC.csv) and plan rigid and slip, then write one page that opens from disk: "
                    "the scene with a time slider, the evidence over time, the decision in steps, and a grip "
                    "window with mu and grip-force sliders.",
        examples=[("slipkit lesson door.csv -o door.lesson.html",
                   "recognize, plan on the Panda and explain it all in one page"),
                  ("slipkit lesson door.result.json --robot ur5 -o door.lesson.html",
                   "from a result file: the plans and the decision, without the per-sample evidence"),
                  ("slipkit lesson door.csv --rollout door.rollout.json -o door.lesson.html",
                   "with a physics rollout's verdict beside the formula's")])
    parser.add_argument("input", metavar="REC.csv|RESULT.json", help="a recording (contract §1) or a result (§3)")
    parser.add_argument("--tongs", metavar="FILE", help="tong geometry for REC.csv (default: STEM.tongs.json or built in)")
    parser.add_argument("--robot", default="panda", metavar="NAME", help="arm to plan for (default: panda)")
    parser.add_argument("--rollout", metavar="ROLLOUT.json", help="a physics rollout to show beside the formula's verdict")
    parser.add_argument("-o", "--output", metavar="lesson.html", required=True, help="the page to write")
    parser.set_defaults(func=run)


def run(args) -> int:
    import slipkit
    from slipkit.core.validation import read_json
    from slipkit.viewer.sources import Sources

    rollouts = None
    if args.rollout:
        from slipkit.viewer.lesson import read_rollout

        rollouts = read_rollout(args.rollout)
    recognition = recording = None
    if args.input.lower().endswith(".json"):
        result = read_json(args.input)
    else:
        recording = slipkit.read_recording(args.input, args.tongs)
        recognition = slipkit.recognize(recording)
        result = recognition.result.to_dict()
    comparison = slipkit.compare(result, slipkit.load_arm(args.robot), strategies=LESSON_STRATEGIES,
                                 source=args.input)
    trajectories = [t.to_dict() for t in comparison.trajectories.values()]
    print(write_lesson_file(args.output, result, trajectories, recognition=recognition, recording=recording,
                            rollouts=rollouts, title=f"slipkit lesson: {args.input}", sources=Sources(args.input),
                            comparison=comparison.summary()))
    return 0


def write_lesson_file(path: str, result: dict, trajectories: list[dict], **options) -> str:
    """Write the lesson page with the planner's grip settings; returns the line that says so."""
    import dataclasses

    from execute.grip import GripSettings
    from slipkit.viewer.lesson import write_lesson

    size = write_lesson(path, result, trajectories, grip=dataclasses.asdict(GripSettings()), **options)
    return (f"wrote {path} (lesson, {size / 1e6:.1f} MB; {', '.join(t['strategy'] for t in trajectories)}): "
            "open it in a browser")
