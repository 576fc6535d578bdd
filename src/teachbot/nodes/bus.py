"""The Zenoh session of a node or client, and request / reply over it.

Every node listens on its own endpoint (``tcp/127.0.0.1:<base_port + i>`` by
default) and connects to the others' and to ``settings.connect``; Zenoh
retries connections in the background, so nodes may start in any order.
Multicast scouting is off unless the settings turn it on.
"""

from __future__ import annotations

import json
import logging
import os
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from teachbot.nodes import NODE_NAMES
from teachbot.nodes.config import NodesSettings
from teachbot.nodes.messages import Answer, Call, Health, decode, encode, from_wire, to_wire

log = logging.getLogger(__name__)


class NodeUnavailable(RuntimeError):
    """A node did not answer in time (or told us another node did not)."""

    def __init__(self, part: str, detail: str = "") -> None:
        super().__init__(f"the {part} node is not answering" + (f" ({detail})" if detail else ""))
        self.part = part


class RemoteError(RuntimeError):
    """A node answered with an error (``kind`` as in :class:`~teachbot.nodes.messages.Answer`)."""

    def __init__(self, node: str, method: str, kind: str, message: str) -> None:
        super().__init__(f"{node}.{method}: {kind}: {message}")
        self.kind = kind


class TransactionLost(RuntimeError):
    """A call named a memory transaction the knowledge node does not hold (it restarted)."""


def zenoh_config(settings: NodesSettings, *, listen: list[str], connect: list[str]) -> Any:
    """A :class:`zenoh.Config` for peer mode on explicit endpoints.

    Raises
    ------
    ValueError
        If eclipse-zenoh is not installed or a configured file is missing.
    """
    try:
        import zenoh
    except ImportError as exc:
        raise ValueError("the nodes need eclipse-zenoh: pip install 'teachbot[dist]'") from exc
    config = zenoh.Config()
    if settings.zenoh_config:
        path = Path(settings.zenoh_config)
        if not path.is_file():
            raise ValueError(f"nodes.zenoh_config: no such file {settings.zenoh_config!r}")
        config = zenoh.Config.from_file(str(path))
    config.insert_json5("mode", json.dumps("peer"))
    config.insert_json5("listen/endpoints", json.dumps(listen))
    config.insert_json5("connect/endpoints", json.dumps(connect))
    config.insert_json5("scouting/multicast/enabled", json.dumps(settings.multicast_scouting))
    if settings.user:
        # Each node checks its peers against a dictionary of user:password lines;
        # without a file of our own, the robot's one credential is the dictionary.
        dictionary = settings.password_file or _private_dictionary(settings)
        if not Path(dictionary).is_file():
            raise ValueError(f"nodes.password_file: no such file {dictionary!r}")
        config.insert_json5("transport/auth/usrpwd", json.dumps(
            {"user": settings.user, "password": settings.password,
             "dictionary_file": str(dictionary)}))
    if settings.tls:
        for name in ("tls_root_ca", "tls_cert", "tls_key"):
            value = getattr(settings, name)
            if not value or not Path(value).is_file():
                raise ValueError(f"nodes.{name}: TLS needs an existing file, got {value!r}")
        config.insert_json5("transport/link/tls", json.dumps({
            "root_ca_certificate": settings.tls_root_ca,
            "listen_certificate": settings.tls_cert,
            "listen_private_key": settings.tls_key,
            "connect_certificate": settings.tls_cert,
            "connect_private_key": settings.tls_key,
            "enable_mtls": True,
        }))
    return config


def _private_dictionary(settings: NodesSettings) -> str:
    """A file readable by this user only with the one ``user:password`` line."""
    import atexit
    import tempfile

    handle, name = tempfile.mkstemp(prefix="teachbot-users-", suffix=".txt")
    with os.fdopen(handle, "w", encoding="utf-8") as out:
        out.write(f"{settings.user}:{settings.password}\n")
    atexit.register(lambda: Path(name).unlink(missing_ok=True))
    return name


class Bus:
    """One Zenoh session: a node's (listening on its endpoint) or a client's.

    Parameters
    ----------
    settings : NodesSettings
    node : str, optional
        The node this session belongs to; None for a client (it only connects).
    """

    def __init__(self, settings: NodesSettings, node: str | None = None) -> None:
        self.settings = settings
        self.node = node
        listen = [settings.endpoint_of(node)] if node is not None else []
        connect = [settings.endpoint_of(n) for n in NODE_NAMES if n != node]
        connect += list(settings.connect)
        config = zenoh_config(settings, listen=listen, connect=connect)  # ValueError first
        import zenoh

        try:
            self.session = zenoh.open(config)
        except zenoh.ZError as exc:  # e.g. the port is taken by another robot
            raise ValueError(f"cannot open the Zenoh session on {listen or connect}: "
                             f"{exc}") from exc
        self._token = None
        self._closed = False
        self.served = 0
        self.errors = 0
        self.started = time.time()
        self.detail = ""

    # -- keys ---------------------------------------------------------------
    def key(self, *parts: str) -> str:
        return "/".join(("teachbot", self.settings.robot, *parts))

    # -- requests -----------------------------------------------------------
    def call(self, node: str, method: str, *args: Any, timeout: float | None = None,
             txn: int = 0, urgent: bool = False, **kwargs: Any) -> Any:
        """Ask ``node`` to run ``method``; its value, rebuilt from the wire.

        ``urgent`` calls go to the node's urgent queryable (:meth:`serve_urgent`),
        answered at once even while the node works on another request (a stop).

        Raises
        ------
        NodeUnavailable
            If no answer came within ``timeout`` (default ``settings.timeout_s``), or
            the node says a part it needs did not answer.
        TransactionLost
            If the knowledge node no longer holds the transaction ``txn``.
        RemoteError
            For any other error the node answered with.
        """
        wait = self.settings.timeout_s if timeout is None else timeout
        payload = encode(Call(method=method, args=to_wire(list(args)), kwargs=to_wire(kwargs),
                              txn=txn))
        replies = self.session.get(self.key(node, "urgent" if urgent else "call", method),
                                   payload=payload, timeout=wait)
        for reply in replies:
            if reply.ok is None:
                continue
            answer = decode(reply.ok.payload.to_bytes(), Answer)
            if answer.ok:
                return from_wire(answer.value)
            if answer.error_kind == "unavailable":
                raise NodeUnavailable(answer.part or node, answer.error or "")
            if answer.error_kind == "transaction_lost":
                raise TransactionLost(answer.error or "transaction lost")
            raise RemoteError(node, method, answer.error_kind or "failed", answer.error or "")
        raise NodeUnavailable(node, f"no answer to {method} within {wait:g} s")

    def serve(self, handlers: dict[str, Callable[..., Any]],
              stop: threading.Event | None = None) -> None:
        """Answer calls to this node until ``stop`` is set or the session closes.

        One thread answers in order (a part is used by one caller at a time);
        the queue is a ring of ``settings.queue_size``: when a caller floods
        it, the oldest requests are dropped and time out at their callers.
        """
        import zenoh

        assert self.node is not None, "only a node serves"
        handlers = {"health": self.health, **handlers}
        queryable = self.session.declare_queryable(
            self.key(self.node, "call", "*"), zenoh.handlers.RingChannel(self.settings.queue_size))
        self._token = self.session.liveliness().declare_token(self.key("alive", self.node))
        while stop is None or not stop.is_set():
            try:
                query = queryable.recv()
            except zenoh.ZError:  # the session closed
                return
            with query:
                answer = self._answer(handlers, str(query.key_expr).rsplit("/", 1)[-1],
                                      query.payload.to_bytes() if query.payload else b"")
                query.reply(query.key_expr, encode(answer))

    def serve_urgent(self, handlers: dict[str, Callable[..., Any]]) -> Any:
        """Answer ``<node>/urgent/<method>`` on Zenoh's own thread, beside :meth:`serve`'s
        one-at-a-time queue: for the few calls that must not wait for a running
        request (a stop while a skill runs). The handlers must be quick and
        thread-safe. Returns the queryable (undeclared when the session closes)."""
        assert self.node is not None, "only a node serves"

        def answer(query: Any) -> None:
            method = str(query.key_expr).rsplit("/", 1)[-1]
            reply = self._answer(handlers, method,
                                 query.payload.to_bytes() if query.payload else b"")
            query.reply(query.key_expr, encode(reply))

        return self.session.declare_queryable(self.key(self.node, "urgent", "*"), answer)

    def _answer(self, handlers: dict[str, Callable[..., Any]], method: str,
                payload: bytes) -> Answer:
        self.served += 1
        try:
            call = decode(payload, Call)
            handler = handlers.get(method)
            if handler is None:
                return Answer(ok=False, error_kind="bad_request",
                              error=f"{self.node} has no method {method!r}; "
                                    f"it has {sorted(handlers)}")
            kwargs = from_wire(call.kwargs)
            if call.txn:
                kwargs["_txn"] = call.txn
            return Answer(ok=True, value=to_wire(handler(*from_wire(call.args), **kwargs)))
        except NodeUnavailable as exc:
            self.errors += 1
            return Answer(ok=False, error_kind="unavailable", part=exc.part, error=str(exc))
        except TransactionLost as exc:
            self.errors += 1
            return Answer(ok=False, error_kind="transaction_lost", error=str(exc))
        except (ValueError, TypeError) as exc:
            self.errors += 1
            return Answer(ok=False, error_kind="bad_request", error=f"{type(exc).__name__}: {exc}")
        except Exception as exc:  # a node must answer, whatever its part raised
            self.errors += 1
            log.exception("%s.%s failed", self.node, method)
            return Answer(ok=False, error_kind="failed", error=f"{type(exc).__name__}: {exc}")

    def health(self) -> Health:
        return Health(node=self.node or "client", pid=os.getpid(), started=self.started,
                      served=self.served, errors=self.errors, detail=self.detail)

    # -- streams ------------------------------------------------------------
    def publisher(self, *parts: str) -> Any:
        return self.session.declare_publisher(self.key(*parts))

    def subscribe(self, callback: Callable[[bytes], None], *parts: str) -> Any:
        return self.session.declare_subscriber(
            self.key(*parts), lambda sample: callback(sample.payload.to_bytes()))

    def put(self, message_bytes: bytes, *parts: str) -> None:
        self.session.put(self.key(*parts), message_bytes)

    # -- health -------------------------------------------------------------
    def alive(self, timeout: float = 1.0) -> set[str]:
        """The nodes whose liveliness token is up now."""
        prefix = self.key("alive") + "/"
        names = set()
        for reply in self.session.liveliness().get(prefix + "*", timeout=timeout):
            if reply.ok is not None:
                names.add(str(reply.ok.key_expr)[len(prefix):])
        return names

    def wait_for(self, nodes: list[str] | tuple[str, ...], timeout: float = 30.0) -> set[str]:
        """Wait until ``nodes`` are alive; the ones still missing (empty when all came)."""
        deadline = time.monotonic() + timeout
        missing = set(nodes)
        while missing and time.monotonic() < deadline:
            missing -= self.alive(timeout=0.5)
            if missing:
                time.sleep(0.1)
        return missing

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            self.session.close()

    def __enter__(self) -> Bus:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
