"""What every teaching demo shares: its command line and the pipeline call.

Each demo is ``python demos/NAME.py [--html FILE] [--seconds S]``: without
``--html`` the scene is served live on 127.0.0.1 until Ctrl-C.
"""

from __future__ import annotations

import argparse
import os
import sys

# Run from a checkout without installing: the repository root on the path.
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from execute.cli_demo import run_pipeline  # noqa: E402
from recognize.exceptions import SlipkitError  # noqa: E402

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")


def main(explanation: str, title: str, **pipeline) -> dict:
    """Print ``explanation``, run the pipeline, and return what it found."""
    parser = argparse.ArgumentParser(description=explanation.strip().splitlines()[0])
    parser.add_argument("--html", metavar="FILE", help="write the page here instead of serving it live")
    parser.add_argument("--seconds", type=float, metavar="S", help="serve for S seconds only")
    args = parser.parse_args()
    print(explanation.strip() + "\n", flush=True)
    try:
        return run_pipeline(html_path=args.html, seconds=args.seconds, title=title, **pipeline)
    except SlipkitError as error:
        print(f"error: {error}", file=sys.stderr)
        raise SystemExit(2)
