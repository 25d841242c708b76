"""The ``slipkit demo --html`` page, opened in headless Chromium, draws the arms and the task.

The check is on pixels: a screenshot of the demo page against one of an
empty meshcat scene exported the same way. The Panda's meshes are white and
grey, the recognized constraint orange; the empty scene (a blue gradient and
a grey grid) has neither. Skipped only where Chromium is missing, never in CI
(``.ci/run`` installs Debian's ``chromium``; set ``CI`` and a missing browser
fails the test instead).
"""

from __future__ import annotations

import os
import signal
import subprocess

import numpy as np
from browser import chromium

from slipkit.cli import main
from slipkit.viewer import export
from slipkit.viewer.server import LoopbackServer

FLAGS = ["--headless", "--no-sandbox", "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--no-first-run", "--disable-quic", "--hide-scrollbars", "--window-size=640,360"]
# The demo page decodes its inlined meshes after load: virtual time lets that
# finish before the screenshot, which would otherwise race the meshes.
WAIT_FOR_MESHES = ["--virtual-time-budget=20000"]


def screenshot(page: str, png: str, profile: str, extra=()) -> np.ndarray:
    """An RGB array of ``page`` as headless Chromium renders it."""
    from PIL import Image

    process = subprocess.Popen([chromium(), *FLAGS, *extra, f"--user-data-dir={profile}", f"--screenshot={png}",
                                "file://" + os.path.abspath(page)],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        process.wait(timeout=180)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
    assert os.path.exists(png), f"Chromium wrote no screenshot of {page}"
    return np.asarray(Image.open(png).convert("RGB"), dtype=int)


def arm_pixels(image: np.ndarray) -> np.ndarray:
    """Light, unsaturated pixels: the Panda's white shells (the background is saturated blue)."""
    return (image.min(axis=2) > 170) & (image.max(axis=2) - image.min(axis=2) < 30)


def constraint_pixels(image: np.ndarray) -> np.ndarray:
    """Orange pixels: the recognized constraint (scene.CONSTRAINT_RGB)."""
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    return (r > 180) & (g > 70) & (g < 190) & (b < 90)


def test_demo_page_draws_arms_and_task_over_the_empty_scene(tmp_path):
    chromium()
    page = tmp_path / "demo.html"
    assert main(["demo", "--html", str(page)]) == 0
    empty = tmp_path / "empty.html"
    with LoopbackServer() as server:
        export.write_page(str(empty), export.static_page(server.visualizer, "empty"))

    demo_image = screenshot(str(page), str(tmp_path / "demo.png"), str(tmp_path / "profile-demo"),
                            WAIT_FOR_MESHES)
    empty_image = screenshot(str(empty), str(tmp_path / "empty.png"), str(tmp_path / "profile-empty"))

    assert demo_image.shape == empty_image.shape
    assert arm_pixels(empty_image).mean() < 0.005
    assert constraint_pixels(empty_image).sum() == 0
    # The two arms take a good part of the view (the camera frames them: about 4 % of the
    # pixels in the toaster demo, against under 0.5 % in the empty scene) ...
    arms = arm_pixels(demo_image)
    assert arms.mean() > 0.03
    # ... in both halves of the picture: side by side, not one on top of the other.
    half = arms.shape[1] // 2
    assert arms[:, :half].mean() > 0.02 and arms[:, half:].mean() > 0.02
    # The constraint is drawn too.
    assert constraint_pixels(demo_image).sum() > 100
