"""The static page needs no server: the recording visualizer builds meshcat's own page."""

import itertools
import json
import subprocess
import uuid

import meshcat.geometry
import meshcat.geometry as g
import numpy as np
import view_cases

from slipkit.cli import main
from slipkit.viewer import server as server_module
from slipkit.viewer.recorder import RecordingWindow, recording_visualizer
from slipkit.viewer.server import LoopbackServer


def test_the_recorded_page_is_the_page_the_server_builds(monkeypatch):
    """The same commands to the recorder and to a live server give the same page
    (meshcat's random uuids made the same for both)."""
    def draw(vis):
        numbers = itertools.count()
        monkeypatch.setattr(meshcat.geometry.uuid, "uuid1", lambda: uuid.UUID(int=next(numbers)))
        box = g.Box([0.1, 0.2, 0.3])
        vis["a/box"].set_object(box, g.MeshLambertMaterial(color=0xFF8800))
        vis["a/box"].set_transform(np.eye(4))
        vis["b"].set_object(g.Sphere(0.05))
        vis["b"].set_property("visible", False)
        vis["c"].set_object(box)
        vis["c"].delete()
        return vis.static_html()

    with LoopbackServer() as live:
        served = draw(live.visualizer)
    page = draw(recording_visualizer())
    assert page == served
    assert "visible" in page and page.count("viewer.handle_command") >= 4


def test_the_recording_window_keeps_no_process_and_no_port():
    window = RecordingWindow()
    assert window.server_proc is None and window.zmq_url is None and window.web_url is None


def test_view_html_starts_no_server(tmp_path, monkeypatch):
    """Even with every port taken (no server can start), the page is written."""
    def no_server(*args, **kwargs):
        raise AssertionError("a server was started for --html")

    monkeypatch.setattr(server_module.LoopbackServer, "start", no_server)
    monkeypatch.setattr(subprocess, "Popen", no_server)
    result, trajectory = tmp_path / "result.json", tmp_path / "slip.json"
    result.write_text(json.dumps(view_cases.toaster_result()))
    trajectory.write_text(json.dumps(view_cases.cached_trajectory("toaster", "slip")))
    page = tmp_path / "page.html"
    assert main(["view", str(result), str(trajectory), "--html", str(page)]) == 0
    text = page.read_text()
    assert text.lstrip().startswith("<!DOCTYPE html>") and "<title>slipkit view:" in text
    assert text.count("viewer.handle_command") > 10
