"""Dask: what is not a Dask scheduler is refused within the timeout in one line (an HTTP server,
a silent TCP server, another protocol, other address schemes), and a scheduler lost
mid-batch leaves every file with its line. Every server here is started on 127.0.0.1."""

import contextlib
import http.server
import socket
import threading
import time

import numpy as np
import pytest

from recognize.corpus import dask_cluster
from recognize.corpus.batch import RecognitionJob, ordered_map
from recognize.simulation.scenario import random_scenario
from recognize.simulation.simulate import simulate, write_demonstration
from slipkit.cli import main


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    folder = tmp_path_factory.mktemp("dask")
    demo = simulate(random_scenario("prismatic", "rigid", np.random.default_rng(5)), seed=5)
    return str(write_demonstration(demo, folder / "drawer.csv")[0])


@contextlib.contextmanager
def _http_server():
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), http.server.SimpleHTTPRequestHandler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"tcp://127.0.0.1:{server.server_address[1]}"
    finally:
        server.shutdown()
        server.server_close()


@contextlib.contextmanager
def _tcp_server(greeting: bytes | None):
    """Accepts connections; says ``greeting`` on each, or nothing at all (None)."""
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    listener.listen(8)
    stop = threading.Event()

    def serve():
        listener.settimeout(0.1)
        held = []
        while not stop.is_set():
            with contextlib.suppress(socket.timeout, OSError):
                connection, _ = listener.accept()
                held.append(connection)
                if greeting is not None:
                    connection.sendall(greeting)
        for connection in held:
            connection.close()

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    try:
        yield f"tcp://127.0.0.1:{listener.getsockname()[1]}"
    finally:
        stop.set()
        thread.join(5)
        listener.close()


def _one_line(argv, capsys):
    started = time.monotonic()
    status = main(argv)
    captured = capsys.readouterr()
    return status, captured.out, captured.err, time.monotonic() - started


@pytest.mark.parametrize("server, expected", [
    (lambda: _http_server(), "no Dask handshake within 1 s: not a Dask scheduler?"),
    (lambda: _tcp_server(None), "no Dask handshake within 1 s: not a Dask scheduler?"),
    (lambda: _tcp_server(b"SSH-2.0-OpenSSH_9.6\r\n"), "what answers there does not speak Dask's protocol"),
], ids=["http", "silent", "ssh"])
def test_what_is_not_a_scheduler_is_refused_within_the_timeout(server, expected, recording, capsys, monkeypatch):
    """Issue 19 (5): these hung until killed (Dask's handshake has no timeout)."""
    monkeypatch.setattr(dask_cluster, "DASK_CONNECT_TIMEOUT_S", 1)
    with server() as address:
        status, out, err, seconds = _one_line(["recognize", "--json", recording, "--dask", address], capsys)
    assert (status, out) == (2, "")
    assert err == f"slipkit recognize: error: --dask {address}: {expected}\n"
    assert seconds < 5


@pytest.mark.parametrize("address, expected", [
    ("ws://127.0.0.1:8786", "only tcp:// scheduler addresses are supported, not ws://"),
    ("ucx://127.0.0.1:8786", "only tcp:// scheduler addresses are supported, not ucx://"),
    ("tls://127.0.0.1:8786", "only tcp:// scheduler addresses are supported, not tls://"),
    ("tcp://127.0.0.1", "expected tcp://HOST:PORT"),
    ("127.0.0.1:x", "expected tcp://HOST:PORT"),
])
def test_other_addresses_are_one_line(address, expected, recording, capsys):
    status, out, err, _ = _one_line(["recognize", recording, "--dask", address], capsys)
    assert (status, out) == (2, "")
    assert err == f"slipkit recognize: error: --dask {address}: {expected}\n"


def test_a_scheduler_lost_mid_batch_leaves_every_file_its_line(recording):
    import dask
    import distributed

    paths = [recording] * 12
    with dask.config.set({"distributed.comm.timeouts.connect": "5s"}):
        cluster = distributed.LocalCluster(host="127.0.0.1", n_workers=1, threads_per_worker=1, processes=True,
                                           dashboard_address="127.0.0.1:0", worker_dashboard_address=None)
        try:
            answers = ordered_map(RecognitionJob(), paths, dask_address=cluster.scheduler_address)
            first = next(answers)
        finally:
            cluster.close()
        rest = list(answers)
    assert first["base"] == "prismatic"
    assert len(rest) == len(paths) - 1 and all(answer["file"] == recording for answer in rest)
    lost = [answer["error"] for answer in rest if "error" in answer]
    assert lost and all(error == f"{recording}: not recognized: the Dask cluster at {cluster.scheduler_address} "
                        f"was lost (FutureCancelledError)" for error in lost)
