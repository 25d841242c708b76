"""The live viewer: a meshcat server on 127.0.0.1, started and stopped here.

:class:`LoopbackServer` starts :mod:`slipkit.viewer.meshcat_loopback` as a
subprocess (in its own session, so a Ctrl-C in the terminal reaches only the
parent, which then stops it) and connects a ``meshcat.Visualizer`` to it. The
server watches its parent and ends with it, whatever signal ends the parent
(SIGTERM, SIGHUP, SIGKILL), so no server outlives the command that started it.
Use it as a context manager: the server is gone when the block ends, whether
it ends normally, by an error or by Ctrl-C.
"""

from __future__ import annotations

import contextlib
import io
import os
import select
import subprocess
import sys
import tempfile

from slipkit.viewer.exceptions import ViewerError

STARTUP_TIMEOUT_S = 60.0
SHUTDOWN_TIMEOUT_S = 5.0


class LoopbackServer:
    """A meshcat server bound to 127.0.0.1 and a visualizer connected to it.

    Attributes once started: ``zmq_url``, ``web_url`` (the page to open),
    ``process`` (the server's ``subprocess.Popen``), ``visualizer``.
    """

    def __init__(self):
        self.process: subprocess.Popen | None = None
        self.zmq_url = ""
        self.web_url = ""
        self.visualizer = None
        self._stderr = None

    def __enter__(self) -> "LoopbackServer":
        self.start()
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()

    def start(self) -> None:
        import meshcat

        # stderr goes to a file, not a pipe: tornado logs there for as long
        # as the server runs, and a full pipe would block it.
        self._stderr = tempfile.TemporaryFile()
        self.process = subprocess.Popen(
            [sys.executable, "-u", "-m", "slipkit.viewer.meshcat_loopback", str(os.getpid())],
            stdout=subprocess.PIPE, stderr=self._stderr, env=_child_env(),
            start_new_session=True, bufsize=0)  # unbuffered: select() sees every line
        try:
            self.zmq_url = self._read_value("zmq_url")
            self.web_url = self._read_value("web_url")
            # meshcat prints its URL on connecting; the command line prints
            # its own line instead.
            with contextlib.redirect_stdout(io.StringIO()):
                self.visualizer = meshcat.Visualizer(zmq_url=self.zmq_url)
        except BaseException:
            self.close()
            raise

    def _read_value(self, key: str) -> str:
        # Lines arrive within a second or two (more on a busy machine); a dead
        # child gives EOF at once, a hung one the timeout.
        ready, _, _ = select.select([self.process.stdout], [], [], STARTUP_TIMEOUT_S)
        if not ready:
            raise ViewerError(f"meshcat server: did not start within {STARTUP_TIMEOUT_S:g} s")
        line = self.process.stdout.readline().decode("utf-8", "replace").strip()
        if not line.startswith(key + "="):
            self._stderr.seek(0)
            error = self._stderr.read().decode("utf-8", "replace").strip()
            last = error.splitlines()[-1] if error else f"unexpected output {line!r}"
            raise ViewerError(f"meshcat server: failed to start: {last}")
        return line.split("=", 1)[1]

    def close(self) -> None:
        """Stop the server process and wait until it is gone."""
        if self.visualizer is not None:
            self.visualizer.window.zmq_socket.close(linger=0)
            self.visualizer = None
        if self.process is None:
            return
        process, self.process = self.process, None
        if process.poll() is None:
            process.terminate()
            try:
                process.wait(SHUTDOWN_TIMEOUT_S)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
        process.stdout.close()
        self._stderr.close()


def _child_env() -> dict[str, str]:
    # The child imports slipkit.viewer.meshcat_loopback: make sure it finds the
    # same slipkit (and meshcat) as this process, installed or not.
    env = dict(os.environ)
    here = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    env["PYTHONPATH"] = os.pathsep.join(p for p in (here, env.get("PYTHONPATH", "")) if p)
    return env
