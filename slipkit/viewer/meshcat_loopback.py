"""A meshcat server that listens on 127.0.0.1 only.

meshcat 0.3.2's own server (``meshcat.servers.zmqserver``) binds its ZeroMQ
socket to ``127.0.0.1`` but its web server to every interface
(``Application.listen(port)`` with no address), so anyone on the network could
watch, or drive, the scene. This module runs the same bridge with the web
server bound to the loopback interface. It is started as a subprocess by
:class:`slipkit.viewer.server.LoopbackServer` and, like meshcat's, prints
``zmq_url=...`` and ``web_url=...`` on its first two lines.
"""

from __future__ import annotations

import signal
import sys

import tornado.web
from meshcat.servers import zmqserver

LOOPBACK_HOST = "127.0.0.1"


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


def main() -> int:
    bridge = LoopbackBridge()
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    # SIGTERM from the parent ends the loop like Ctrl-C would; the sockets
    # close as the process exits.
    signal.signal(signal.SIGTERM, _raise_keyboard_interrupt)
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass
    return 0


def _raise_keyboard_interrupt(signum, frame):
    raise KeyboardInterrupt


if __name__ == "__main__":
    sys.exit(main())
