"""``slipkit simulate``: write simulated tong demonstrations with their truth.

One recording::

    slipkit simulate BASE INTERACTION -o OUT.csv [--seed N] [--envelope] ...
    slipkit simulate toaster -o OUT.csv        # the built-in toaster-door demonstration

A set, N recordings of each of the nine models, named ``BASE-INTERACTION-KKK.csv``::

    slipkit simulate --set N --dir DIR [--seed S] [--envelope] ...

Real-world phenomena: ``--realistic`` (approach, release, wobble drawn as the
benchmark draws them), or each by hand: ``--approach M --release M --wobble M``,
a camera tracker's ``--orientation-lag S --orientation-scale S`` with
``--marker`` (the tracked point on the handle), a small door ``--swing-deg D``,
a bent rail ``--rail-bend-deg D``.

Each recording comes with ``STEM.tongs.json`` and ``STEM.truth.json``; ``--set`` also writes
``DIR/truth.json``, the labels by stem that ``slipkit evaluate DIR`` reads.
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

from recognize.exceptions import RecognizeError
from slipkit.cli.command_help import add_command
from slipkit.core.files import write_json_atomically

# Flag -> (Scenario field, type); None-valued flags leave the drawn scenario alone.
_OVERRIDES = {
    "duration": ("duration_s", float), "rate": ("rate_hz", float), "glitches": ("glitches", int),
    "dropouts": ("dropout_fraction", float), "columns": ("columns", str),
    "slip_deg": ("slip_deg", float), "drift_deg": ("rigid_drift_deg", float), "mu_k": ("mu_k", float),
    # what real recordings have (recognize.simulation.phases)
    "approach": ("approach_m", float), "release": ("release_m", float), "wobble": ("wobble_m", float),
    "orientation_lag": ("orientation_lag_s", float), "orientation_scale": ("orientation_scale", float),
    "swing_deg": ("swing_deg", float), "travel": ("travel_m", float), "rail_bend_deg": ("rail_bend_deg", float),
}
_NOISE_OVERRIDES = {"noise_position": "position_m", "noise_orientation": "orientation_deg",
                    "noise_force": "force_N", "noise_moment": "moment_Nm"}


def register(subparsers) -> None:
    parser = add_command(
        subparsers, "simulate", help="write simulated tong demonstrations with ground truth",
        description="Simulate tong demonstrations of the nine models (base axial|prismatic|planar "
        "x interaction rigid|slip|free), or 'toaster' for the built-in demonstration.",
        examples=[("slipkit simulate toaster -o toaster.csv", "the built-in toaster-oven door, opened with slip"),
                  ("slipkit simulate prismatic rigid -o drawer.csv --seed 3", "a drawer pulled with a firm grasp"),
                  ("slipkit simulate --set 5 --dir corpus", "5 of each of the nine models, with truth.json")])
    parser.add_argument("base", nargs="?", help="axial, prismatic, planar, or toaster")
    parser.add_argument("interaction", nargs="?", help="rigid, slip or free")
    parser.add_argument("-o", "--output", help="recording to write, STEM.csv")
    parser.add_argument("--set", type=int, metavar="N", help="write N recordings of each of the nine models")
    parser.add_argument("--dir", help="folder for --set (created if missing)")
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    parser.add_argument("--envelope", action="store_true",
                        help="draw from the hard operating envelope (short, slow, noisy, subtle)")
    parser.add_argument("--duration", type=float, metavar="S", help="length, s")
    parser.add_argument("--rate", type=float, metavar="HZ", help="sample rate, Hz")
    parser.add_argument("--glitches", type=int, metavar="N", help="single-frame pose glitches")
    parser.add_argument("--dropouts", type=float, metavar="F", help="fraction of rows missing per group")
    parser.add_argument("--columns", help="pads (default), net_wrench, pose_only or position_only")
    parser.add_argument("--slip-deg", type=float, metavar="D", help="handle rotation in the grasp, deg")
    parser.add_argument("--drift-deg", type=float, metavar="D", help="rigid grasp drift, deg")
    parser.add_argument("--mu-k", type=float, metavar="MU", help="kinetic friction of the pads")
    parser.add_argument("--noise-position", type=float, metavar="M", help="tong position noise, m")
    parser.add_argument("--noise-orientation", type=float, metavar="DEG", help="orientation noise, deg")
    parser.add_argument("--noise-force", type=float, metavar="N", help="pad force noise, N")
    parser.add_argument("--noise-moment", type=float, metavar="NM", help="pad moment noise, N·m")
    parser.add_argument("--realistic", action="store_true",
                        help="what real recordings have: approach and release of 3-8 cm, 1-3 mm of slow wobble")
    parser.add_argument("--approach", type=float, metavar="M", help="approach onto the handle along the tongs, m")
    parser.add_argument("--release", type=float, metavar="M", help="release from the handle along the tongs, m")
    parser.add_argument("--wobble", type=float, metavar="M", help="RMS slow wobble off the constraint, m")
    parser.add_argument("--orientation-lag", type=float, metavar="S",
                        help="a tracker's orientation reported this late, s")
    parser.add_argument("--orientation-scale", type=float, metavar="S",
                        help="a tracker's rotation from the start scaled by this (e.g. 0.9)")
    parser.add_argument("--marker", action="store_true",
                        help="the tracked point is a marker on the handle (grasp point at the tong origin)")
    parser.add_argument("--swing-deg", type=float, metavar="D", help="axial: how far the door opens, deg")
    parser.add_argument("--travel", type=float, metavar="M", help="prismatic: how far the drawer moves, m")
    parser.add_argument("--rail-bend-deg", type=float, metavar="D",
                        help="prismatic: the rail bends sideways by this much over the travel, deg")
    parser.set_defaults(func=run)


def run(args) -> int:
    if args.seed < 0:
        raise RecognizeError(f"--seed must be zero or positive, not {args.seed}")
    if args.set is not None:
        return _run_set(args)
    if args.dir is not None:
        raise RecognizeError("--dir goes with --set N")
    if args.output is None:
        raise RecognizeError("name the recording to write with -o OUT.csv")
    demo = _simulate_one(args, args.base, args.interaction, args.seed)
    written = _write(demo, args.output)
    print(f"wrote {written[0]} ({demo.truth['base']}/{demo.truth['interaction']}, "
          f"{demo.truth['samples']} samples) with {written[1].name} and {written[2].name}")
    return 0


def _run_set(args) -> int:
    import numpy as np

    from slipkit.core.vocabulary import BASES, INTERACTIONS

    if args.base is not None or args.output is not None:
        raise RecognizeError("--set writes all nine models into --dir: give no BASE, INTERACTION or -o")
    if args.set < 1:
        raise RecognizeError(f"--set must be at least 1, not {args.set}")
    if args.dir is None:
        raise RecognizeError("--set N needs --dir DIR")
    folder = Path(args.dir)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise RecognizeError(f"{folder}: cannot create folder: {error.strerror or error}") from None
    failures, truth = 0, {}
    for model, (base, interaction) in enumerate((b, i) for b in BASES for i in INTERACTIONS):
        for k in range(args.set):
            seed = int(np.random.SeedSequence([args.seed, model, k]).generate_state(1)[0])
            demo = _simulate_one(args, base, interaction, seed)
            stem = f"{base}-{interaction}-{k:03d}"
            try:
                _write(demo, folder / f"{stem}.csv")
            except RecognizeError as error:  # go on with the others; report at the end
                print(f"slipkit simulate: error: {error}", file=sys.stderr)
                failures += 1
                continue
            truth[stem] = {key: demo.truth[key] for key in ("base", "interaction", "parameters")}
    # The labels by stem, as `slipkit evaluate DIR` reads them (recognize.corpus.evaluation).
    write_json_atomically(folder / "truth.json", truth, RecognizeError)
    print(f"wrote {len(truth)} recordings of the nine models and their labels (truth.json) into {folder}")
    return 1 if failures else 0


def _simulate_one(args, base, interaction, seed):
    import numpy as np

    from recognize.simulation.scenario import random_scenario, toaster_door_slip
    from recognize.simulation.simulate import simulate

    if base == "toaster":
        if interaction is not None:
            raise RecognizeError("toaster takes no INTERACTION (it is axial/slip)")
        scenario = toaster_door_slip()
    else:
        if base is None or interaction is None:
            raise RecognizeError("give BASE and INTERACTION (e.g. 'axial slip'), 'toaster', or --set N")
        scenario = random_scenario(base, interaction, np.random.default_rng(seed), envelope=args.envelope,
                                   realistic=args.realistic)
    return simulate(_overridden(scenario, args), seed)


def _overridden(scenario, args):
    changes = {field: kind(getattr(args, flag)) for flag, (field, kind) in _OVERRIDES.items()
               if getattr(args, flag) is not None}
    noise = {field: getattr(args, flag) for flag, field in _NOISE_OVERRIDES.items()
             if getattr(args, flag) is not None}
    if noise:
        changes["noise"] = dataclasses.replace(scenario.noise, **noise)
    if args.marker:
        changes["grasp_point_m"] = (0.0, 0.0, 0.0)
    if not changes:
        return scenario
    return dataclasses.replace(scenario, **changes)


def _write(demo, path):
    from recognize.simulation.simulate import write_demonstration

    return write_demonstration(demo, path)
