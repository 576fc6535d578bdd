"""A small client of ``teachbot serve`` for programs (the seed 001 app, as a Python class).

>>> robot = RemoteRobot("http://127.0.0.1:8765", token)       # doctest: +SKIP
>>> robot.say("bring the red ball")["reply"]                  # doctest: +SKIP
>>> robot.move_base(linear=0.1, seconds=2); robot.stop()      # doctest: +SKIP
>>> for event in robot.events(["said", "moved"]): ...         # doctest: +SKIP

While the base moves the server's watchdog stops it when this client is silent
longer than its ``watchdog_s`` (1 s by default): call :meth:`heartbeat` (or
anything else) more often than that, or let it stop.
"""

from __future__ import annotations

import json
import secrets
from collections.abc import Iterator, Sequence
from typing import Any


class RemoteError(RuntimeError):
    """The server refused or failed a request: ``status`` and its ``error`` message."""

    def __init__(self, status: int, message: str) -> None:
        super().__init__(f"{status}: {message}")
        self.status = status
        self.message = message


class RemoteRobot:
    """The robot behind a ``teachbot serve`` URL.

    Parameters
    ----------
    url : str
        ``http://host:port`` of the server.
    token : str
        The access token the server printed (or ``TEACHBOT_WEB_TOKEN``).
    timeout : float
        Seconds to wait for one reply (a fetch in the simulator takes a while).
    client_id : str, optional
        Identifies this client to the rate limit and the watchdog (random by default).
    """

    def __init__(self, url: str, token: str, *, timeout: float = 120.0,
                 client_id: str | None = None) -> None:
        import httpx

        if not url.startswith(("http://", "https://")):
            raise ValueError(f"url must start with http:// or https://, got {url!r}")
        self.url = url.rstrip("/")
        self.token = token
        self.client_id = client_id or secrets.token_hex(6)
        self._http = httpx.Client(base_url=self.url, timeout=timeout, headers=self._headers())

    def _headers(self) -> dict[str, str]:
        return {"Authorization": f"Bearer {self.token}", "X-Teachbot-Client": self.client_id}

    def _call(self, method: str, path: str, body: dict[str, Any] | None = None) -> Any:
        import httpx

        try:
            response = self._http.request(method, path, json=body)
        except httpx.TransportError as exc:  # say where and what to check, not only errno
            raise type(exc)(f"cannot reach the robot at {self.url} ({exc}); is 'teachbot "
                            "serve' running there, and are the address and port right?",
                            request=exc.request) from exc
        if response.status_code >= 400:
            try:
                message = response.json().get("error", response.text)
            except ValueError:
                message = response.text
            raise RemoteError(response.status_code, message)
        if response.headers.get("content-type", "").startswith("application/json"):
            return response.json()
        return response.content

    # --- conversation ---
    def say(self, text: str, *, speak: bool = False) -> dict[str, Any]:
        """One turn: the turn's data (``reply``, ``intent``, ``action`` ...)."""
        return self._call("POST", "/api/say", {"text": text, "speak": speak})["turn"]

    # --- state, cameras ---
    def state(self) -> dict[str, Any]:
        return self._call("GET", "/api/state")

    def snapshot(self, camera: str = "head", *, overlay: bool = False) -> bytes:
        """PNG bytes of the ``head`` or ``arm`` camera (with boxes when ``overlay``)."""
        return self._call("GET", f"/api/camera/{camera}.png?overlay={str(overlay).lower()}")

    def view(self, camera: str = "head") -> dict[str, Any]:
        return self._call("GET", f"/api/view/{camera}")

    # --- motion ---
    def move_base(self, linear: float = 0.0, angular: float = 0.0, seconds: float = 2.0
                  ) -> dict[str, Any]:
        return self._call("POST", "/api/base",
                          {"linear": linear, "angular": angular, "seconds": seconds})

    def set_arm(self, joints: dict[str, float]) -> dict[str, Any]:
        return self._call("POST", "/api/arm", {"joints": joints})

    def grip(self) -> dict[str, Any]:
        return self._call("POST", "/api/grip")

    def release(self) -> dict[str, Any]:
        return self._call("POST", "/api/release")

    def stop(self) -> dict[str, Any]:
        return self._call("POST", "/api/stop")

    def heartbeat(self) -> dict[str, Any]:
        return self._call("POST", "/api/heartbeat")

    # --- memory and teaching ---
    def memory(self) -> dict[str, Any]:
        return self._call("GET", "/api/memory")

    def forget(self, object_id: int) -> dict[str, Any]:
        return self._call("DELETE", f"/api/memory/objects/{int(object_id)}")

    def rename(self, object_id: int, name: str) -> dict[str, Any]:
        return self._call("POST", f"/api/memory/objects/{int(object_id)}/rename", {"name": name})

    def forget_word(self, word: str, language: str = "en") -> dict[str, Any]:
        """Forget a learned word ("en" or "ar"); the memory after."""
        from urllib.parse import quote

        return self._call("DELETE", f"/api/memory/words/{language}/{quote(word, safe='')}")

    def rename_word(self, word: str, new: str, language: str = "en") -> dict[str, Any]:
        """Spell a learned word ``new`` instead; the memory after."""
        from urllib.parse import quote

        return self._call("POST", f"/api/memory/words/{language}/{quote(word, safe='')}/rename",
                          {"name": new})

    def teach(self, word: str) -> dict[str, Any]:
        """A teacher's-panel word: left right up down catch step good bad reset."""
        return self._call("POST", "/api/teach", {"word": word})

    # --- events ---
    def events(self, kinds: Sequence[str] = ()) -> Iterator[dict[str, Any]]:
        """Events as they happen (blocking iterator over the WebSocket)."""
        from websockets.sync.client import connect

        query = f"?events={','.join(kinds)}" if kinds else ""
        ws_url = "ws" + self.url[4:] + "/api/events" + query
        with connect(ws_url, additional_headers=self._headers()) as ws:
            for raw in ws:
                message = json.loads(raw)
                if message.get("type") == "event":
                    yield message

    def close(self) -> None:
        self._http.close()

    def __enter__(self) -> RemoteRobot:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
