"""The simulator's sockets: ``serve`` listens (``privnav sim-server``), ``connect`` dials a
client that listens (``privnav-donkey-sim``, for gym-donkeycar 1.0)."""

from __future__ import annotations

import json
import logging
import selectors
import socket
import time
from collections.abc import Sequence
from typing import Any

from privnav.simserver.protocol import (
    DEFAULT_PORT,
    DEFAULT_SCENES,
    MessageReader,
    check_scene,
    error_message,
)
from privnav.simserver.session import DonkeySession, check_condition

log = logging.getLogger(__name__)

KEEPALIVE_S = 0.005
"""While the client is silent the server sends it a newline this often: gym-donkeycar 1.0's
socket loop only sends a queued message once something arrives (or after 30 s), and Unity
streams frames all the time. JSON readers skip the whitespace."""


class Connection:
    """One client's socket and session: reads its messages, sends the replies."""

    def __init__(self, sock: socket.socket, session: DonkeySession, peer: str) -> None:
        self.sock, self.session, self.peer = sock, session, peer
        self.reader = MessageReader()
        self.open = self._send(session.greeting())

    def on_readable(self) -> bool:
        """Handle what arrived; False once the client has gone."""
        try:
            data = self.sock.recv(1 << 16)
        except OSError as error:
            log.warning("%s: connection lost (%s)", self.peer, error)
            self.open = False
            return False
        if not data:
            self.open = False
            return False
        for message in self.reader.feed(data):
            replies = self.session.handle(message)
            for reply in replies:
                if reply["msg_type"] == "error":
                    log.warning("%s: %s", self.peer, reply["error"])
            if not self._send(replies):
                return False
        errors, self.reader.errors = self.reader.errors, []
        for text in errors:
            log.warning("%s: %s", self.peer, text)
        self.open = self._send([error_message(e) for e in errors])
        return self.open

    def keepalive(self) -> None:
        self.open = self.open and self._send_bytes(b"\n")

    def _send(self, messages: list[dict[str, Any]]) -> bool:
        return not messages or self._send_bytes(
            "".join(json.dumps(m) + "\n" for m in messages).encode()
        )

    def _send_bytes(self, data: bytes) -> bool:
        try:
            self.sock.sendall(data)
        except OSError as error:
            log.warning("%s: connection lost (%s)", self.peer, error)
            self.open = False
            return False
        return True

    def close(self) -> None:
        self.sock.close()


def serve(
    scenes: Sequence[str] = DEFAULT_SCENES,
    host: str = "127.0.0.1",
    port: int = DEFAULT_PORT,
    seed: int = 0,
    camera_px: tuple[int, int] = (120, 160),
    max_clients: int | None = None,
    ready: Any = None,
    condition: str | None = None,
) -> None:
    """Listen on ``host:port`` and serve one car at a time (``privnav sim-server``).

    A second client while one drives gets ``busy`` and is closed; when the driving client
    leaves (or its connection breaks) the next one starts a fresh episode. ``max_clients``:
    return after that many clients have been served (default: serve until interrupted);
    ``ready``: called with the bound port once listening (port 0 picks a free one);
    ``condition``: road-network rooms served under one of :data:`privnav.routes.CONDITIONS`."""
    scenes = [check_scene(s) for s in scenes]
    check_condition(condition, scenes)
    session = DonkeySession(scenes, seed=seed, camera_px=camera_px, condition=condition)
    with socket.create_server((host, port)) as server, selectors.DefaultSelector() as selector:
        bound = server.getsockname()[1]
        log.info("serving %s on %s:%d", ", ".join(scenes), host, bound)
        if ready is not None:
            ready(bound)
        selector.register(server, selectors.EVENT_READ)
        active: Connection | None = None
        served = 0
        try:
            while max_clients is None or served < max_clients:
                events = selector.select(KEEPALIVE_S if active is not None else None)
                if not events and active is not None:
                    active.keepalive()
                for key, _ in events:
                    if key.fileobj is server:
                        active = _accept(server, active, session, selector)
                    elif active is not None and not active.on_readable():
                        log.info("%s: left after %d steps", active.peer, session.steps)
                        selector.unregister(active.sock)
                        active.close()
                        active = None
                        session.leave()  # the next client starts afresh
                        served += 1
        finally:
            if active is not None:
                active.close()
            session.close()


def _accept(
    server: socket.socket,
    active: Connection | None,
    session: DonkeySession,
    selector: selectors.BaseSelector,
) -> Connection | None:
    """Take a new client, or refuse it with ``busy`` while another drives."""
    client, address = server.accept()
    peer = f"{address[0]}:{address[1]}"
    if active is not None:
        log.warning("%s: refused, a car is already connected (%s)", peer, active.peer)
        try:
            client.sendall(b'{"msg_type": "busy", "error": "one car at a time"}\n')
        except OSError:
            pass
        client.close()
        return active
    log.info("%s: connected", peer)
    selector.register(client, selectors.EVENT_READ)
    return Connection(client, session, peer)


def connect(
    scenes: Sequence[str] = DEFAULT_SCENES,
    host: str = "127.0.0.1",
    port: int = DEFAULT_PORT,
    seed: int = 0,
    wait_s: float = 60.0,
) -> None:
    """Connect to a client that listens (gym-donkeycar 1.0's ``DonkeyUnitySimContoller``, on
    ``host:port``) and serve it until it closes the connection: the Donkey Simulator binary's
    role. Retries for ``wait_s`` while the client is not yet listening."""
    scenes = [check_scene(s) for s in scenes]
    deadline = time.monotonic() + wait_s
    while True:
        try:
            sock = socket.create_connection((host, port), timeout=5.0)
            break
        except OSError as error:
            if time.monotonic() > deadline:
                raise ConnectionError(f"no client listening on {host}:{port} ({error})") from None
            time.sleep(0.2)
    sock.settimeout(None)
    session = DonkeySession(scenes, seed=seed)
    log.info("connected to %s:%d, serving %s", host, port, ", ".join(scenes))
    connection = Connection(sock, session, f"{host}:{port}")
    try:
        with selectors.DefaultSelector() as selector:
            selector.register(sock, selectors.EVENT_READ)
            while connection.open:
                if not selector.select(KEEPALIVE_S):
                    connection.keepalive()
                elif not connection.on_readable():
                    break
    finally:
        connection.close()
        session.close()
