"""The server's gate: access token, body size limit and per-client rate limit (pure ASGI).

Every HTTP request and WebSocket handshake passes here first. The token is
accepted from ``Authorization: Bearer``, from the ``teachbot_token`` cookie
(HttpOnly, SameSite=Strict, set on the first page load) or, for a page load
only (``GET /``), from ``?token=``; it is compared in constant time.
"""

from __future__ import annotations

import hmac
import json
import time
from collections.abc import Awaitable, Callable, MutableMapping
from http.cookies import SimpleCookie
from typing import Any
from urllib.parse import parse_qs

COOKIE = "teachbot_token"
CLIENT_HEADER = "x-teachbot-client"

Scope = MutableMapping[str, Any]
Receive = Callable[[], Awaitable[MutableMapping[str, Any]]]
Send = Callable[[MutableMapping[str, Any]], Awaitable[None]]


def token_ok(given: str | None, token: str) -> bool:
    """Constant-time comparison of a presented token with the server's."""
    if not given:
        return False
    return hmac.compare_digest(given.encode("utf-8", "replace"), token.encode("utf-8"))


def presented_token(scope: Scope, *, prefer_query: bool = False) -> tuple[str | None, str]:
    """The token a request presents and where it came from ("header", "cookie", "query").

    ``prefer_query`` (the first page load): a ``?token=`` wins over a cookie, so
    the link a restarted server printed works although the browser still holds
    the cookie of the previous server's token."""
    headers = {k.decode("latin-1").lower(): v.decode("latin-1") for k, v in scope["headers"]}
    auth = headers.get("authorization", "")
    if auth.lower().startswith("bearer "):
        return auth[7:].strip(), "header"
    query = parse_qs(scope.get("query_string", b"").decode("latin-1"))
    if prefer_query and "token" in query:
        return query["token"][0], "query"
    if "cookie" in headers:
        cookie: SimpleCookie = SimpleCookie()
        try:
            cookie.load(headers["cookie"])
        except Exception:  # a malformed cookie header is no token
            cookie = SimpleCookie()
        if COOKIE in cookie:
            return cookie[COOKIE].value, "cookie"
    if "token" in query:
        return query["token"][0], "query"
    return None, ""


def client_key(scope: Scope) -> str:
    """Who is asking: the peer address plus the client's own id header (or ``?client=``)."""
    headers = {k.decode("latin-1").lower(): v.decode("latin-1") for k, v in scope["headers"]}
    peer = (scope.get("client") or ("?", 0))[0]
    own = headers.get(CLIENT_HEADER)
    if own is None:
        own = parse_qs(scope.get("query_string", b"").decode("latin-1")).get("client", [""])[0]
    return f"{peer}/{own[:64]}"


class TokenBuckets:
    """Per-key token buckets (``rate`` per second, ``burst`` at most); old keys expire."""

    def __init__(self, rate: float, burst: float, *, max_keys: int = 10_000) -> None:
        self.rate, self.burst, self.max_keys = float(rate), float(burst), max_keys
        self._buckets: dict[str, tuple[float, float]] = {}

    def take(self, key: str, now: float | None = None) -> float:
        """0 if the request may go now, else the seconds to wait."""
        now = time.monotonic() if now is None else now
        level, last = self._buckets.get(key, (self.burst, now))
        level = min(self.burst, level + (now - last) * self.rate)
        if len(self._buckets) >= self.max_keys and key not in self._buckets:
            self._buckets = {k: v for k, v in self._buckets.items() if now - v[1] < 60}
        if level < 1.0:
            self._buckets[key] = (level, now)
            return (1.0 - level) / self.rate
        self._buckets[key] = (level - 1.0, now)
        return 0.0


async def _json(send: Send, status: int, body: dict[str, Any],
                headers: list[tuple[bytes, bytes]] = ()) -> None:
    data = json.dumps(body).encode()
    await send({"type": "http.response.start", "status": status,
                "headers": [(b"content-type", b"application/json"),
                            (b"content-length", str(len(data)).encode()), *headers]})
    await send({"type": "http.response.body", "body": data})


async def _deny_ws(scope: Scope, send: Send, status: int, message: str) -> None:
    if "websocket.http.response" in scope.get("extensions", {}):
        data = json.dumps({"error": message}).encode()
        await send({"type": "websocket.http.response.start", "status": status,
                    "headers": [(b"content-type", b"application/json")]})
        await send({"type": "websocket.http.response.body", "body": data})
    else:
        await send({"type": "websocket.close", "code": 4000 + status, "reason": message})


class Guard:
    """ASGI middleware: 401 without the token, 413 past the body limit, 429 past the rate.

    Parameters
    ----------
    app : ASGI app
    token : str
    max_body : int
        Bytes.
    buckets : TokenBuckets
    heard : callable
        ``heard(client_key)`` after every admitted request (feeds the watchdog).
    """

    def __init__(self, app: Any, *, token: str, max_body: int, buckets: TokenBuckets,
                 heard: Callable[[str], None]) -> None:
        self.app, self.token, self.max_body = app, token, int(max_body)
        self.buckets, self.heard = buckets, heard
        self.fastapi: Any = None  # the wrapped FastAPI app
        self.startup_error: Exception | None = None  # set when the robot could not start

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        kind = scope["type"]
        if kind not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        key = client_key(scope)
        wait = self.buckets.take(key)
        if wait > 0:
            message = f"too many requests from this client: retry in {wait:.2f} s"
            if kind == "websocket":
                await _deny_ws(scope, send, 429, message)
            else:
                await _json(send, 429, {"error": message},
                            [(b"retry-after", str(max(1, round(wait))).encode())])
            return
        page_load = kind == "http" and scope["method"] == "GET" and scope["path"] == "/"
        given, where = presented_token(scope, prefer_query=page_load)
        if where == "query" and not token_ok(given, self.token):
            given, where = presented_token(scope)  # an old link: the cookie may still be right
        if not token_ok(given, self.token) or (where == "query" and not page_load):
            message = ("missing or wrong access token: send 'Authorization: Bearer TOKEN' "
                       "(or open the URL with ?token=TOKEN that 'teachbot serve' printed)")
            if kind == "websocket":
                await _deny_ws(scope, send, 401, message)
            else:
                await _json(send, 401, {"error": message},
                            [(b"www-authenticate", b'Bearer realm="teachbot"')])
            return
        scope.setdefault("state", {})["client_key"] = key
        scope["state"]["token_from"] = where
        self.heard(key)
        if kind == "websocket":
            await self.app(scope, receive, send)
            return
        headers = dict(scope["headers"])
        length = headers.get(b"content-length")
        if length is not None and (not length.isdigit() or int(length) > self.max_body):
            await _json(send, 413, {"error": f"request body over {self.max_body} bytes"})
            return
        await self.app(scope, self._limited(receive), send)

    def _limited(self, receive: Receive) -> Receive:
        seen = 0
        limit = self.max_body

        async def wrapped() -> MutableMapping[str, Any]:
            nonlocal seen
            message = await receive()
            if message["type"] == "http.request":
                seen += len(message.get("body", b""))
                if seen > limit:
                    raise BodyTooLarge(limit)
            return message

        return wrapped


class BodyTooLarge(Exception):
    """A streamed body (no Content-Length) went past the limit."""

    def __init__(self, limit: int) -> None:
        super().__init__(f"request body over {limit} bytes")
        self.limit = limit
