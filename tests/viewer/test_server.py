"""The live viewer listens on 127.0.0.1 only, is gone after shutdown, and dies with its parent.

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
        # A zombie is gone as far as sockets go, but let the parent reap it first.
        with open(f"/proc/{pid}/stat") as stream:
            return stream.read().split(")")[-1].split()[0] != "Z"
    except (ProcessLookupError, FileNotFoundError):
        return False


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
                               text=True, cwd=os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
    servers = []
    try:
        line = command.stdout.readline()  # the server's own start-up is bounded (server.STARTUP_TIMEOUT_S)
        assert line.startswith("meshcat: open http://127.0.0.1:"), line + command.stderr.read()
        servers = children(command.pid)
        assert len(servers) == 1
        assert {address for address, _ in listening_addresses(servers[0])} == {"127.0.0.1"}
        command.send_signal(signal.SIGINT)
        assert command.wait(timeout=BUSY_MACHINE_TIMEOUT_S) == 0
        assert gone_within(servers[0], BUSY_MACHINE_TIMEOUT_S)
    finally:
        stop(command, servers)


#: Generous: the suite runs on two shared cores beside other work.
BUSY_MACHINE_TIMEOUT_S = 60.0

SERVING_PARENT = """
import sys, time
from slipkit.viewer.server import LoopbackServer
server = LoopbackServer()
server.start()
print(server.process.pid, flush=True)
time.sleep(120)
"""


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP, signal.SIGKILL])
def test_the_server_dies_with_its_parent_whatever_signal_ends_it(signum):
    parent = subprocess.Popen([sys.executable, "-c", SERVING_PARENT], stdout=subprocess.PIPE, text=True)
    servers = []
    try:
        servers = [int(parent.stdout.readline())]
        assert alive(servers[0]) and children(parent.pid) == servers
        parent.send_signal(signum)
        assert parent.wait(timeout=BUSY_MACHINE_TIMEOUT_S) == -signum
        assert gone_within(servers[0], BUSY_MACHINE_TIMEOUT_S)
    finally:
        stop(parent, servers)


def test_the_watchdog_ends_the_server_when_its_parent_is_not_the_one_named():
    """Without the kernel's help (no prctl, or a parent gone before it took
    effect) the watchdog sees the named parent is not its parent, and ends it."""
    server = subprocess.Popen([sys.executable, "-m", "slipkit.viewer.meshcat_loopback", str(_dead_pid())],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        assert server.wait(timeout=BUSY_MACHINE_TIMEOUT_S) == 0
    finally:
        stop(server, [])


def _dead_pid() -> int:
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    return child.pid


def children(pid: int) -> list[int]:
    return [int(p) for p in os.listdir("/proc") if p.isdigit() and _parent(int(p)) == pid]


def gone_within(pid: int, seconds: float) -> bool:
    deadline = time.monotonic() + seconds
    while alive(pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    return not alive(pid)


def stop(process: subprocess.Popen, servers: list[int]) -> None:
    """Leave nothing running, whatever the test found."""
    if process.poll() is None:
        process.kill()
        process.wait()
    for pid in servers:
        if alive(pid):
            os.kill(pid, signal.SIGKILL)


def _parent(pid: int) -> int | None:
    try:
        with open(f"/proc/{pid}/stat") as stream:
            return int(stream.read().split(")")[-1].split()[1])
    except OSError:
        return None
