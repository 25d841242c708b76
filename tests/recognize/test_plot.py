"""The evidence figure (recognize.plot): its curves are the recognizer's, its file whole or absent."""

from __future__ import annotations

import os

import numpy as np
import pytest

from recognize import plot
from recognize.exceptions import RecognizeError
from recognize.readers.recording import recording_from_columns
from recognize.recognizer import recognize
from recognize.simulation.scenario import toaster_door_slip
from recognize.simulation.simulate import simulate


@pytest.fixture(scope="module")
def toaster():
    demo = simulate(toaster_door_slip(), seed=0)
    return recognize(recording_from_columns(demo.columns, demo.geometry))


def test_curves_summed_over_the_samples_give_the_friction_probabilities(toaster):
    mu = toaster.mu_k[np.isfinite(toaster.mu_k)]
    weights = {m: w.sum() for m, w in plot.friction_weight_curves(mu, toaster.settings).items()}
    total = sum(weights.values())
    for model, probability in toaster.result.extras["probabilities_friction"].items():
        assert weights[model] / total == pytest.approx(probability, rel=1e-9)
    # The slip curve peaks at the expected kinetic friction, the free one at zero.
    grid = np.linspace(0.0, 1.0, 1001)
    curves = plot.friction_weight_curves(grid, toaster.settings)
    assert grid[np.argmax(curves["slip"])] == pytest.approx(toaster.settings.mu_k, abs=1e-3)
    assert grid[np.argmax(curves["free"])] == 0.0


def test_plot_writes_a_png_figure(toaster, tmp_path):
    from PIL import Image

    path = tmp_path / "evidence.png"
    plot.plot_evidence(toaster, str(path))
    with Image.open(path) as image:
        assert image.format == "PNG"
        width, height = image.size
    assert width > 1.8 * height > 800          # two panels side by side
    assert os.listdir(tmp_path) == ["evidence.png"]


def test_plot_without_pads_still_draws_the_residuals(tmp_path):
    from PIL import Image

    demo = simulate(toaster_door_slip(), seed=1)
    columns = {k: v for k, v in demo.columns.items() if not k.startswith(("left_", "right_"))}
    recognition = recognize(recording_from_columns(columns, demo.geometry))
    assert recognition.mu_k is None
    path = tmp_path / "pose_only.png"
    plot.plot_evidence(recognition, str(path))
    with Image.open(path) as image:
        pixels = np.asarray(image.convert("L"))
    assert pixels.std() > 10                   # not a blank page


def test_failed_write_keeps_the_old_file_and_leaves_no_temporary(toaster, tmp_path, monkeypatch):
    path = tmp_path / "evidence.png"
    path.write_bytes(b"old")

    def fail(*_):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(RecognizeError, match="evidence.png: cannot write"):
        plot.plot_evidence(toaster, str(path))
    assert path.read_bytes() == b"old"
    assert os.listdir(tmp_path) == ["evidence.png"]
