"""Access control for the browser interface beyond loopback: a token, as Jupyter asks for.

    guard = Guard("0.0.0.0", 8080, upstream_port=viser_port, token=resolve_token()).start()
    print(guard.url_to_open())            # http://HOST:8080/?token=...

The viser server itself listens on loopback only; the Guard listens on the address asked
for and relays a request (the page over HTTP, the live session over a websocket) only when
it carries the token: in the query string, or in the cookie that the first page load with
the token sets (viser's page opens its websocket without the query string). Anything else
is refused with HTTP 403 before it reaches viser. Plain HTTP: the token crosses the network
in clear (docs/security.md).
"""

from __future__ import annotations

import asyncio
import contextlib
import enum
import hmac
import http
import ipaddress
import logging
import os
import secrets
import socket
import threading
import urllib.error
import urllib.request
from dataclasses import dataclass
from http.cookies import CookieError, SimpleCookie
from urllib.parse import parse_qs, urlsplit

from websockets.asyncio.client import connect
from websockets.asyncio.connection import Connection
from websockets.asyncio.server import ServerConnection, serve
from websockets.datastructures import Headers
from websockets.exceptions import ConnectionClosed, InvalidHandshake
from websockets.http11 import Request, Response
from websockets.typing import Subprotocol

log = logging.getLogger("marcer.ui")

TOKEN_ENV = "MARCER_UI_TOKEN"
MAX_MESSAGE_BYTES = 50 * 1024 * 1024
"""viser's own websocket message limit (renders and meshes are large)."""
LOOPBACK = "127.0.0.1"
_FORWARDED_HEADERS = ("Content-Type", "Content-Length", "Content-Encoding")
_UNSENDABLE_CLOSE_CODES = {1005, 1006, 1015}
"""Close codes that only describe a closing and may not be sent in a close frame."""


class Refusal(enum.Enum):
    """Why the Guard turned a request away."""

    NO_TOKEN = "no token in the query string or the cookie"
    WRONG_TOKEN = "a token that is not this server's"
    FOREIGN_ORIGIN = "a websocket opened by a page from another origin"


@dataclass(frozen=True)
class Refused:
    """One request the Guard turned away."""

    kind: Refusal
    path: str
    """The request's path without its query string (which may hold a wrong token)."""
    websocket: bool


def is_loopback(host: str) -> bool:
    """Whether an address to listen on is reachable from this machine only."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:  # a host name: it may resolve to anything
        return False


def resolve_token(configured: str | None = None) -> str:
    """The token: given, else MARCER_UI_TOKEN from the environment, else a fresh random one."""
    return configured or os.environ.get(TOKEN_ENV) or secrets.token_urlsafe(32)


def _presented(request: Request, cookie_name: str) -> tuple[str | None, bool]:
    """The token a request carries, and whether it came in the query string."""
    query = parse_qs(urlsplit(request.path).query).get("token")
    if query:
        return query[0], True
    try:
        cookie = SimpleCookie(request.headers.get("Cookie", ""))
    except CookieError:
        return None, False
    morsel = cookie.get(cookie_name)
    return (morsel.value if morsel is not None else None), False


def _foreign_origin(request: Request) -> bool:
    """A browser's websocket from a page that this server did not serve."""
    origin = request.headers.get("Origin")
    return origin is not None and urlsplit(origin).netloc != request.headers.get("Host")


def check(request: Request, token: str, cookie_name: str) -> Refusal | None:
    """Why a request may not pass, or None when it carries the token."""
    presented, _ = _presented(request, cookie_name)
    if presented is None:
        return Refusal.NO_TOKEN
    if not hmac.compare_digest(presented.encode(), token.encode()):
        return Refusal.WRONG_TOKEN
    if request.headers.get("Upgrade", "").lower() == "websocket" and _foreign_origin(request):
        return Refusal.FOREIGN_ORIGIN
    return None


def _fetch(url: str, accept_encoding: str) -> tuple[int, str, Headers, bytes]:
    """One GET from the loopback viser server (blocking: run in a worker thread)."""
    request = urllib.request.Request(url, headers={"Accept-Encoding": accept_encoding})
    try:
        with urllib.request.urlopen(request, timeout=30) as reply:
            status, reason, headers, body = reply.status, reply.reason, reply.headers, reply.read()
    except urllib.error.HTTPError as exc:  # viser's 404s pass through as they are
        status, reason, headers, body = exc.code, exc.reason, exc.headers, exc.read()
    kept = Headers({k: headers[k] for k in _FORWARDED_HEADERS if headers.get(k) is not None})
    return status, reason, kept, body


def _close_code(upstream: Connection) -> tuple[int, str]:
    """The close code and reason viser gave, to pass on to the browser."""
    code = upstream.close_code
    if code is None or code in _UNSENDABLE_CLOSE_CODES:
        return 1011, "the interface closed the connection"
    return code, upstream.close_reason or ""


async def _pipe(source: Connection, sink: Connection) -> None:
    """Copy websocket messages one way until either side closes."""
    with contextlib.suppress(ConnectionClosed):
        async for message in source:
            await sink.send(message)


class Guard:
    """A token check in front of the loopback viser server, on the address asked for."""

    def __init__(self, host: str, port: int, upstream_port: int, token: str):
        self.host, self.token, self.upstream_port = host, token, upstream_port
        self._port = port
        self.cookie_name = f"marcer-token-{port}"
        self.refused: list[Refused] = []
        """Every request turned away, oldest first (tests and the log read it)."""
        self._loop: asyncio.AbstractEventLoop | None = None
        self._stop: asyncio.Event | None = None
        self._ready = threading.Event()
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._main, name="marcer-ui-guard", daemon=True)

    @property
    def port(self) -> int:
        """The port the guard listens on (the one given, or the OS's pick for 0)."""
        return self._port

    def url_to_open(self) -> str:
        """The URL with the token, to print once for the person who started the demo."""
        wildcard = self.host in ("0.0.0.0", "::", "")
        host = socket.gethostname() if wildcard else self.host
        return f"http://{host}:{self.port}/?token={self.token}"

    def start(self, timeout_s: float = 10.0) -> Guard:
        """Listen, in a thread of its own; raises OSError when the address is taken."""
        self._thread.start()
        if not self._ready.wait(timeout_s):
            raise TimeoutError("the access guard did not start")
        if self._error is not None:
            raise self._error
        return self

    def stop(self) -> None:
        """Stop listening and close the relayed connections."""
        if self._loop is not None and self._stop is not None:
            self._loop.call_soon_threadsafe(self._stop.set)
        self._thread.join(10.0)

    def _main(self) -> None:
        try:
            asyncio.run(self._serve())
        except BaseException as exc:  # reported to start(), which raises it
            self._error = exc
            self._ready.set()

    async def _serve(self) -> None:
        self._loop, self._stop = asyncio.get_running_loop(), asyncio.Event()
        async with serve(self._relay, self.host, self._port, process_request=self._gate,
                         max_size=MAX_MESSAGE_BYTES, compression=None,
                         select_subprotocol=lambda _, offered: next(
                             (Subprotocol(p) for p in offered if p.startswith("viser-v")),
                             None)) as server:
            self._port = int(server.sockets[0].getsockname()[1])
            self._ready.set()
            await self._stop.wait()

    async def _gate(self, connection: ServerConnection, request: Request) -> Response | None:
        """Refuse a request without the token; serve the page; let a websocket through."""
        refusal = check(request, self.token, self.cookie_name)
        websocket = request.headers.get("Upgrade", "").lower() == "websocket"
        if refusal is not None:
            path = urlsplit(request.path).path
            self.refused.append(Refused(refusal, path, websocket))
            log.warning("refused %s %s: %s", "websocket" if websocket else "GET", path,
                        refusal.value)
            return connection.respond(http.HTTPStatus.FORBIDDEN,
                                      "Forbidden: open the URL with the token that "
                                      "marcer demo printed.\n")
        if websocket:
            return None
        status, reason, headers, body = await asyncio.to_thread(
            _fetch, f"http://{LOOPBACK}:{self.upstream_port}{request.path}",
            request.headers.get("Accept-Encoding", "identity"))
        if _presented(request, self.cookie_name)[1]:
            # The page's websocket and later loads carry the token in this cookie instead.
            headers["Set-Cookie"] = (f"{self.cookie_name}={self.token}; Path=/; HttpOnly; "
                                     "SameSite=Strict")
        return Response(status, reason, headers, body)

    async def _relay(self, client: ServerConnection) -> None:
        """Pass a websocket's messages both ways between the browser and viser."""
        offered = [client.subprotocol] if client.subprotocol else None
        try:
            upstream = await connect(f"ws://{LOOPBACK}:{self.upstream_port}",
                                     subprotocols=offered, max_size=MAX_MESSAGE_BYTES,
                                     compression=None)
        except (OSError, InvalidHandshake) as exc:
            log.error("the interface's websocket is unreachable: %s", exc)
            await client.close(1011, "the interface is not running")
            return
        async with upstream:
            pipes = [asyncio.create_task(_pipe(client, upstream)),
                     asyncio.create_task(_pipe(upstream, client))]
            _, pending = await asyncio.wait(pipes, return_when=asyncio.FIRST_COMPLETED)
            for task in pending:
                task.cancel()
            if upstream.close_code is not None:
                await client.close(*_close_code(upstream))
