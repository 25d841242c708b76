"""Make the pictures the README shows: ``docs/demo.png``, the page of ``slipkit demo --html``.

    .venv/bin/python docs/make_pictures.py [--size 1280x720]

Runs the main job (``slipkit demo --html``: the simulated toaster-oven door, recognized
and planned both ways on a Panda) and photographs its page in headless Chromium
(Debian's ``chromium``: ``apt-get install chromium``). WebGL renders in software
(SwiftShader), so no GPU or display is needed. Takes about a minute.
"""

from __future__ import annotations

import argparse
import os
import shutil
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

DOCS = Path(__file__).resolve().parent
CHROMIUM_BINARIES = ("/usr/lib/chromium/chromium", "chromium")  # /usr/bin/chromium is a wrapper script
FLAGS = ["--headless", "--no-sandbox", "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--no-first-run", "--disable-quic", "--hide-scrollbars",
         # The page decodes its inlined meshes after load: virtual time lets that finish first.
         "--virtual-time-budget=20000"]


def chromium() -> str:
    """The real Chromium binary, or exit with how to install it."""
    for name in CHROMIUM_BINARIES:
        found = shutil.which(name)
        if found:
            return found
    sys.exit("make_pictures: Chromium is missing: apt-get install chromium")


def screenshot(page: Path, png: Path, size: tuple[int, int]) -> None:
    """Photograph ``page`` (a file) at ``size`` pixels into ``png``."""
    with tempfile.TemporaryDirectory(prefix="slipkit-chromium-") as profile:
        process = subprocess.Popen([chromium(), *FLAGS, f"--window-size={size[0]},{size[1]}",
                                    f"--user-data-dir={profile}", f"--screenshot={png}", page.as_uri()],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        try:
            process.wait(timeout=300)
        finally:  # Chromium's helpers share its session: stop them all, never leave one running
            if process.poll() is None:
                os.killpg(process.pid, signal.SIGKILL)
                process.wait()
    if not png.is_file():
        sys.exit(f"make_pictures: Chromium wrote no screenshot of {page}")


def make_demo_picture(out: Path, size: tuple[int, int]) -> None:
    """``slipkit demo --html`` photographed into ``out`` (PNG)."""
    from PIL import Image

    from slipkit.core.files import write_atomically

    with tempfile.TemporaryDirectory(prefix="slipkit-pictures-") as work:
        page, shot = Path(work, "demo.html"), Path(work, "demo.png")
        subprocess.run([sys.executable, "-m", "slipkit.cli", "demo", "--html", str(page)], check=True,
                       stdout=subprocess.DEVNULL)
        screenshot(page, shot, size)
        picture = Image.open(shot).convert("RGB")
        write_atomically(out, lambda stream: picture.save(stream, format="PNG", optimize=True))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="1280x720", help="picture size in pixels, WIDTHxHEIGHT (default 1280x720)")
    parser.add_argument("-o", "--output", type=Path, default=DOCS / "demo.png", help="PNG to write")
    args = parser.parse_args()
    width, height = (int(n) for n in args.size.split("x"))
    make_demo_picture(args.output, (width, height))
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
