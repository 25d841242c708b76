"""A batch on a Dask cluster: the scheduler checked before use, and a cluster lost mid-batch
answered file by file.

Decisions:

- Only ``tcp://`` addresses (or a bare ``host:port``, which Dask reads as TCP):
  the other protocols need set-up that the command line cannot give (TLS
  certificates, UCX), so they are refused in one line rather than half-tried.
- Before the client is made, the address is probed with a plain socket: a Dask
  scheduler speaks first (its handshake, one frame), so something that accepts the
  connection and stays silent (an HTTP server, any other service) or speaks
  something else is refused within :data:`DASK_CONNECT_TIMEOUT_S`; Dask's own
  connect timeout does not bound its handshake, which waits for ever.
- With Dask, every worker reads the files itself: the paths must name the same
  files on every machine of the cluster (a shared file system), and slipkit must
  be installed there.
- A scheduler lost mid-batch: the files not yet answered get
  ``job.lost(file, reason)``, so that each still has its line. Dask's own log
  (its reconnection attempts, worker warnings) is kept quiet meanwhile: those
  lines say what went wrong.
"""

from __future__ import annotations

import contextlib
import logging
import socket
import struct
from urllib.parse import urlsplit

from recognize.exceptions import RecognizeError

#: Seconds to wait for a Dask scheduler (connection and handshake) before giving up.
DASK_CONNECT_TIMEOUT_S = 10

#: Largest first message (bytes) a scheduler's handshake has: a few hundred bytes in practice.
_MAX_HANDSHAKE_BYTES = 1 << 20


def scheduler_host_port(address: str) -> tuple[str, int]:
    """``(host, port)`` of a ``tcp://host:port`` (or ``host:port``) address; one line otherwise."""
    flag = f"--dask {address}"
    text = address.strip()
    if "://" not in text:
        text = f"tcp://{text}"
    parts = urlsplit(text)
    if parts.scheme != "tcp":
        raise RecognizeError(f"{flag}: only tcp:// scheduler addresses are supported, not {parts.scheme}://",
                             key="--dask")
    try:
        port = parts.port
    except ValueError:
        port = None
    if not parts.hostname or port is None or parts.path not in ("", "/"):
        raise RecognizeError(f"{flag}: expected tcp://HOST:PORT", key="--dask")
    return parts.hostname, port


def probe_scheduler(address: str, timeout_s: float) -> None:
    """A one-line error unless a Dask scheduler answers at ``address`` within ``timeout_s``."""
    host, port = scheduler_host_port(address)
    flag = f"--dask {address}"
    try:
        with socket.create_connection((host, port), timeout=timeout_s) as connection:
            connection.settimeout(timeout_s)
            header = _read_exactly(connection, 8)
    except socket.timeout:
        raise RecognizeError(f"{flag}: no Dask handshake within {timeout_s:g} s: not a Dask scheduler?",
                             key="--dask") from None
    except OSError as error:
        raise RecognizeError(f"{flag}: cannot reach the Dask scheduler: {error.strerror or error}",
                             key="--dask") from None
    (size,) = struct.unpack("<Q", header)
    if not 0 < size <= _MAX_HANDSHAKE_BYTES:
        raise RecognizeError(f"{flag}: what answers there does not speak Dask's protocol", key="--dask")


def _read_exactly(connection, count: int) -> bytes:
    data = b""
    while len(data) < count:
        chunk = connection.recv(count - len(data))
        if not chunk:
            return data.ljust(count, b"\0")  # closed early: a zero size, refused by the caller
        data += chunk
    return data


def dask_answers(job, items: list, address: str):
    """``job(item)`` for each item on the cluster at ``address``, in input order."""
    timeout_s = DASK_CONNECT_TIMEOUT_S
    try:
        from distributed import Client
    except ImportError:
        raise RecognizeError("--dask needs the optional extra: pip install 'slipkit[dask]'", key="--dask") from None
    probe_scheduler(address, timeout_s)
    log = logging.getLogger("distributed")
    level = log.level
    log.setLevel(logging.CRITICAL)
    try:
        yield from _answers(Client, job, items, address, timeout_s)
    finally:
        log.setLevel(level)


def _answers(Client, job, items: list, address: str, timeout_s: float):
    try:
        client = Client(address, timeout=timeout_s)
    except Exception as error:  # noqa: BLE001  (whatever Dask raises, the answer is one line)
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise RecognizeError(f"--dask {address}: cannot use the Dask scheduler: {reason}", key="--dask") from None
    done = 0
    try:
        # pure=False: two equal paths are still two files to answer.
        futures = client.map(job, items, pure=False)
        for future in futures:
            answer = future.result()
            yield answer
            done += 1
    except Exception as error:  # noqa: BLE001  (the cluster failed, not the file)
        lost = getattr(job, "lost", None)
        reason = f"the Dask cluster at {address} was lost ({type(error).__name__})"
        if lost is None:
            raise RecognizeError(f"--dask {address}: {reason}", key="--dask") from None
        for item in items[done:]:
            yield lost(item, reason)
    finally:
        with contextlib.suppress(Exception):
            client.close(timeout=timeout_s)
