"""The live viewer listens on 127.0.0.1 only, and is gone after shutdown.

Listening sockets are read from ``/proc/net/tcp*`` and matched to the server
process through the socket inodes of its open file descriptors, so the test
needs no ``ss`` or ``psutil``.
"""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time

import pytest
import view_cases

from slipkit.viewer.server import LoopbackServer

LISTEN = "0A"


def listening_addresses(pid: int) -> list[tuple[str, int]]:
    """(address, port) of every TCP socket ``pid`` listens on."""
    inodes = set()
    for fd in os.listdir(f"/proc/{pid}/fd"):
        try:
            target = os.readlink(f"/proc/{pid}/fd/{fd}")
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    found = []
    for table, width in (("/proc/net/tcp", 8), ("/proc/net/tcp6", 32)):
        with open(table) as stream:
            for line in stream.readlines()[1:]:
                fields = line.split()
                local, state, inode = fields[1], fields[3], fields[9]
                if state == LISTEN and inode in inodes:
                    address_hex, port_hex = local.split(":")
                    found.append((_address(address_hex, width), int(port_hex, 16)))
    return found


def _address(hex_text: str, width: int) -> str:
    raw = bytes.fromhex(hex_text)
    if width == 8:
        return socket.inet_ntop(socket.AF_INET, raw[::-1])
    words = b"".join(raw[i:i + 4][::-1] for i in range(0, 16, 4))
    return socket.inet_ntop(socket.AF_INET6, words)


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # A zombie is gone as far as sockets go, but let the parent reap it first.
    with open(f"/proc/{pid}/stat") as stream:
        return stream.read().split(")")[-1].split()[0] != "Z"


def test_server_listens_on_loopback_only_and_is_gone_after_close():
    with LoopbackServer() as server:
        pid = server.process.pid
        addresses = listening_addresses(pid)
        assert len(addresses) == 2, addresses          # zmq and web
        assert {address for address, _ in addresses} == {"127.0.0.1"}
        web_port = int(server.web_url.split(":")[2].split("/")[0])
        assert ("127.0.0.1", web_port) in addresses
        with socket.create_connection(("127.0.0.1", web_port), timeout=5):
            pass
    assert not alive(pid)
    with pytest.raises(OSError):
        socket.create_connection(("127.0.0.1", web_port), timeout=2).close()


def test_slipkit_view_serves_loopback_and_stops_on_ctrl_c(tmp_path):
    result = view_cases.toaster_result()
    paths = {"result": tmp_path / "result.json", "slip": tmp_path / "slip.json"}
    paths["result"].write_text(json.dumps(result))
    paths["slip"].write_text(json.dumps(view_cases.cached_trajectory("toaster", "slip")))
    command = subprocess.Popen([sys.executable, "-m", "slipkit.cli", "view", str(paths["result"]),
                                str(paths["slip"])], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True, cwd=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    try:
        line = command.stdout.readline()
        assert line.startswith("meshcat: open http://127.0.0.1:"), line + command.stderr.read()
        servers = [int(p) for p in os.listdir("/proc") if p.isdigit() and _parent(int(p)) == command.pid]
        assert len(servers) == 1
        assert {address for address, _ in listening_addresses(servers[0])} == {"127.0.0.1"}
        command.send_signal(signal.SIGINT)
        assert command.wait(timeout=20) == 0
    finally:
        if command.poll() is None:
            command.kill()
            command.wait()
    deadline = time.monotonic() + 5
    while alive(servers[0]) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not alive(servers[0])


def _parent(pid: int) -> int | None:
    try:
        with open(f"/proc/{pid}/stat") as stream:
            return int(stream.read().split(")")[-1].split()[1])
    except OSError:
        return None
