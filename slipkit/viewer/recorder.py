"""A meshcat visualizer with no server: it records the scene, for the static page.

``meshcat.Visualizer.static_html()`` asks the server for the scene, and the
server builds the page from the tree of commands it was sent. For ``--html``
nothing needs serving, so :class:`RecordingWindow` takes the place of
meshcat's ``ViewerWindow``: it hands each command to meshcat's own scene-tree
code (``ZMQWebSocketBridge.handle_zmq``, run on a stand-in with no sockets)
and answers ``get_scene`` with the page that code builds. The page is
meshcat's own, byte for byte; no port is opened, no process started.
"""

from __future__ import annotations

import umsgpack
from meshcat.servers import zmqserver
from meshcat.servers.tree import SceneTree


class _Reply:
    """Where the scene-tree code sends its answer (a ZeroMQ socket in the server)."""

    def __init__(self):
        self.data = b""

    def send(self, data: bytes) -> None:
        self.data = data


class _SceneTreeOnly:
    """What ``ZMQWebSocketBridge.handle_zmq`` uses of the bridge, with no sockets:
    the tree, the reply, and no browsers to forward to."""

    web_url = ""

    def __init__(self):
        self.tree = SceneTree()
        self.zmq_socket = _Reply()

    def forward_to_websockets(self, frames) -> None:
        pass

    def handle(self, frames: list[bytes]) -> bytes:
        zmqserver.ZMQWebSocketBridge.handle_zmq(self, frames)
        return self.zmq_socket.data


class RecordingWindow:
    """Stands in for ``meshcat.visualizer.ViewerWindow``: ``send`` records a
    command in the scene tree, ``get_scene`` returns the static page."""

    server_proc = None
    zmq_url = None
    web_url = None

    def __init__(self):
        self._scene = _SceneTreeOnly()

    def send(self, command) -> None:
        data = command.lower()
        self._scene.handle([data["type"].encode("utf-8"), data["path"].encode("utf-8"), umsgpack.packb(data)])

    def get_scene(self) -> str:
        return self._scene.handle([b"get_scene"]).decode("utf-8")

    def scene_commands(self) -> list[bytes]:
        """The scene's drawing commands (msgpack), in the order meshcat's own page replays them."""
        from meshcat.servers.tree import walk

        commands = []
        for node in walk(self._scene.tree):
            commands += [node.object] if node.object is not None else []
            commands += node.properties
            commands += [part for part in (node.transform, node.animation) if part is not None]
        return commands

    def close(self) -> None:
        pass


def recording_visualizer():
    """A ``meshcat.Visualizer`` that records into a :class:`RecordingWindow`."""
    import meshcat

    return meshcat.Visualizer(window=RecordingWindow())
