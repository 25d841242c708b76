"""A meshcat server that listens on 127.0.0.1 only.

meshcat 0.3.2's own server (``meshcat.servers.zmqserver``) binds its ZeroMQ
socket to ``127.0.0.1`` but its web server to every interface
(``Application.listen(port)`` with no address), so anyone on the network could
watch, or drive, the scene. This module runs the same bridge with the web
server bound to the loopback interface. It is started as a subprocess by
:class:`slipkit.viewer.server.LoopbackServer` and, like meshcat's, prints
``zmq_url=...`` and ``web_url=...`` on its first two lines. Given its
parent's PID, it ends when the parent does (:func:`die_with_parent`).
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import signal
import sys
import threading
import time

import tornado.web
from meshcat.servers import zmqserver

LOOPBACK_HOST = "127.0.0.1"

#: prctl option: the signal this process gets when its parent dies (linux/prctl.h).
PR_SET_PDEATHSIG = 1

#: How often the watchdog looks for the parent (s).
PARENT_POLL_S = 0.5


class LoopbackApplication(tornado.web.Application):
    """A tornado application whose ``listen`` binds to 127.0.0.1 only."""

    def listen(self, port, address=None, **kwargs):  # noqa: ARG002 - address is forced
        return super().listen(port, address=LOOPBACK_HOST, **kwargs)


class LoopbackBridge(zmqserver.ZMQWebSocketBridge):
    """meshcat's ZMQ-to-websocket bridge with its web server on 127.0.0.1."""

    def __init__(self):
        super().__init__(host=LOOPBACK_HOST)

    def make_app(self):
        # The same routes as meshcat's make_app(), on the loopback application.
        return LoopbackApplication([
            (r"/static/(.*)", zmqserver.StaticFileHandlerNoCache,
             {"path": zmqserver.VIEWER_ROOT, "default_filename": zmqserver.VIEWER_HTML}),
            (r"/", zmqserver.WebSocketHandler, {"bridge": self}),
        ])


def main(argv: list[str] | None = None) -> int:
    """Serve until SIGTERM, Ctrl-C, or the death of the parent (``argv[0]``: its PID)."""
    argv = sys.argv[1:] if argv is None else argv
    # SIGTERM from the parent ends the loop like Ctrl-C would; the sockets
    # close as the process exits.
    signal.signal(signal.SIGTERM, _raise_keyboard_interrupt)
    try:
        if argv:
            die_with_parent(int(argv[0]))
        bridge = LoopbackBridge()
        print(f"zmq_url={bridge.zmq_url}", flush=True)
        print(f"web_url={bridge.web_url}", flush=True)
        bridge.run()
    except KeyboardInterrupt:
        pass
    return 0


def die_with_parent(parent_pid: int) -> None:
    """End this process when ``parent_pid`` ends, whatever ends it (SIGKILL too).

    The server runs in a session of its own (a Ctrl-C in the terminal reaches
    only the parent, which then stops it), so no signal to the parent's group
    reaches it. On Linux the kernel sends SIGTERM when the parent dies
    (``prctl(PR_SET_PDEATHSIG)``); everywhere, a watchdog thread sees the
    parent gone when this process is handed to another parent (or the parent
    died before the prctl took effect).
    """
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0)

    def watch():
        while os.getppid() == parent_pid:
            time.sleep(PARENT_POLL_S)
        os.kill(os.getpid(), signal.SIGTERM)

    threading.Thread(target=watch, name="parent-watchdog", daemon=True).start()


def _raise_keyboard_interrupt(signum, frame):
    raise KeyboardInterrupt


if __name__ == "__main__":
    sys.exit(main())
