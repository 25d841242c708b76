"""``slipkit demo [--html FILE]``: the whole pipeline on a built-in demonstration.

A simulated toaster-oven door opened with orientation slip
(``recognize.simulation.scenario.toaster_door_slip``) is recognized, planned with a
rigid and with a slipping grasp on the Panda from the same base placement,
the comparison table printed, and both plans shown side by side in meshcat:
live on 127.0.0.1, or as one page with ``--html``.

:func:`run_pipeline` is the same pipeline as a library function, for any
recording or scenario; the teaching demos in ``demos/`` spell the same steps
out with the public API (``import slipkit``).
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass

#: The two ways of holding a handle that the demo compares.
DEFAULT_STRATEGIES = ("rigid", "slip")


def register(subparsers) -> None:
    from slipkit.cli.command_help import add_command
    from slipkit.cli.view import add_output_arguments

    parser = add_command(
        subparsers, "demo", help="recognize, plan and show a built-in demonstration (toaster door, slip)",
        description="Simulate a toaster-oven door opened with orientation slip, recognize it, plan it "
                    "with a rigid and a slipping grasp, print the comparison and show both in meshcat.",
        examples=[("slipkit demo", "the whole job, shown live in your browser"),
                  ("slipkit demo --html demo.html", "the same scene as one page that opens from disk"),
                  ("slipkit demo --robot ur5 --seed 2", "another arm, another simulated demonstration")])
    parser.add_argument("--robot", default="panda", metavar="NAME", help="arm to plan for (default: panda)")
    parser.add_argument("--seed", type=int, default=0, help="simulation seed (default: 0)")
    parser.add_argument("--lesson", metavar="FILE",
                        help="write the lesson page (the demonstration explained step by step) to FILE")
    add_output_arguments(parser)
    parser.set_defaults(func=run)


def run(args) -> int:
    from recognize.simulation.scenario import toaster_door_slip
    from slipkit.cli.view import check_output_arguments

    check_output_arguments(args)
    run_pipeline(scenario=toaster_door_slip(), seed=args.seed, robot=args.robot,
                 outputs=Outputs(html_path=args.html, seconds=args.seconds, lesson_path=args.lesson,
                                 title="slipkit demo: toaster-oven door, opened with slip"))
    return 0


class Progress:
    """One line per step, with its time when it is done: ``step... 0.8 s``."""

    def __init__(self, stream=None):
        self.stream = stream or sys.stderr

    def step(self, text: str):
        return _Step(self.stream, text)


class _Step:
    def __init__(self, stream, text):
        self.stream, self.text = stream, text

    def __enter__(self):
        self.started = time.perf_counter()
        print(f"{self.text}...", end="", file=self.stream, flush=True)
        return self

    def __exit__(self, exc_type, *_):
        elapsed = time.perf_counter() - self.started
        print(f" {elapsed:.1f} s" if exc_type is None else " failed", file=self.stream, flush=True)


@dataclass(frozen=True)
class Outputs:
    """Where :func:`run_pipeline` shows its work: the page ``html_path`` (None:
    served live, for ``seconds`` or until Ctrl-C), its ``title``, the lesson page
    ``lesson_path`` (with it and no ``html_path`` nothing is served), and the
    ``stream`` the results are printed to (default: stdout)."""

    html_path: str | None = None
    seconds: float | None = None
    title: str = "slipkit"
    lesson_path: str | None = None
    stream: object = None


def run_pipeline(*, scenario=None, seed: int = 0, recording_path: str | None = None, tongs: str | None = None,
                 robot: str = "panda", strategies=DEFAULT_STRATEGIES, outputs: Outputs | None = None) -> dict:
    """Simulate (``scenario``) or read (``recording_path``), recognize, compare, show
    (where :class:`Outputs` says).

    Returns ``{"result": ..., "trajectories": {strategy: dict}, "comparison": ...}``.
    """
    import slipkit
    from recognize.readers.recording import recording_from_columns
    from slipkit.viewer.show import Report, demonstration_of
    from slipkit.viewer.sources import Sources

    outputs = outputs or Outputs()
    html_path, lesson_path, title = outputs.html_path, outputs.lesson_path, outputs.title
    stream = outputs.stream or sys.stdout
    progress = Progress()
    if scenario is not None:
        with progress.step(f"simulating a demonstration ({scenario.base}, {scenario.interaction})"):
            demonstration = slipkit.simulate(scenario, seed)
            recording = recording_from_columns(demonstration.columns, demonstration.geometry, path="<simulated>")
        source = "<simulated>"
    else:
        with progress.step(f"reading {recording_path}"):
            recording = slipkit.read_recording(recording_path, tongs)
        source = recording_path
    with progress.step("recognizing the constraint and the interaction"):
        recognition = slipkit.recognize(recording)
        result = recognition.result
    print(f"recognized: {result.base}, interaction {result.interaction}", file=stream)
    with progress.step(f"loading the {robot} model"):
        arm = slipkit.load_arm(robot)
    with progress.step(f"planning {' and '.join(strategies)} on the {robot}"):
        comparison = slipkit.compare(result, arm, strategies=tuple(strategies), source=source)
    print(comparison, file=stream)
    trajectories = {s: tr.to_dict() for s, tr in comparison.trajectories.items()}
    if lesson_path:
        from slipkit.cli.lesson import write_lesson_file

        with progress.step(f"writing the lesson {lesson_path}"):
            written = write_lesson_file(lesson_path, result, list(trajectories.values()), recognition=recognition,
                                        recording=recording, title=title.replace("slipkit demo", "slipkit lesson"),
                                        sources=Sources(source), comparison=comparison.summary())
        print(written, file=stream)
        if not html_path:
            return {"result": result, "trajectories": trajectories, "comparison": comparison}
    slipkit.view(result, list(trajectories.values()), html=html_path, seconds=outputs.seconds,
                 demonstration=demonstration_of(recording), title=title,
                 report=Report(Sources(source, [f"<{s} plan>" for s in trajectories]), stream, progress))
    return {"result": result, "trajectories": trajectories, "comparison": comparison}
