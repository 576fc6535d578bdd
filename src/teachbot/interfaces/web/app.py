"""The robot's window and remote: one FastAPI app over one Controller.

Every call that touches the robot goes through :class:`Worker`, one thread
that owns the Controller (opened on it), so turns and motions are serialised
and MuJoCo's context stays on its thread. Events (heard, understood, saw,
learned, moved, said) go to every WebSocket subscriber. A watchdog stops the
base when the client that started it has been silent longer than
``WebParams.watchdog_s``. The OpenAPI description is at ``/docs``.
"""

from __future__ import annotations

import asyncio
import contextlib
import itertools
import json
import secrets
import threading
import time
from collections import OrderedDict
from collections.abc import Callable
from contextlib import asynccontextmanager
from importlib import resources
from queue import PriorityQueue
from typing import Any, Literal

import cv2
import numpy as np
from fastapi import FastAPI, Request, WebSocket, WebSocketDisconnect
from fastapi.exceptions import RequestValidationError
from fastapi.responses import HTMLResponse, JSONResponse, RedirectResponse, Response
from pydantic import BaseModel, ConfigDict, Field

from teachbot.interfaces.web.config import WebParams
from teachbot.interfaces.web.guard import COOKIE, BodyTooLarge, Guard, TokenBuckets
from teachbot.interfaces.web.robot_access import CAMERAS, RobotAccess

EVENT_KINDS = ("heard", "understood", "saw", "learned", "moved", "said")
_STATIC = {"app.js": "text/javascript", "style.css": "text/css"}
_PNG, _JPEG = b"\x89PNG\r\n\x1a\n", b"\xff\xd8\xff"


class Busy(Exception):
    """More requests wait for the robot than ``max_pending``."""


class Worker:
    """One thread for everything that touches the robot, with a bounded queue.

    Urgent calls (stop, the watchdog, motion ticks) jump the queue: a stop
    waits only for the call running now, never for the turns queued behind it.
    """

    def __init__(self, max_pending: int) -> None:
        self.max_pending = max_pending
        self.pending = 0
        self._queue: PriorityQueue = PriorityQueue()
        self._order = itertools.count()
        self._thread = threading.Thread(target=self._serve, name="teachbot-robot", daemon=True)
        self._thread.start()

    def _serve(self) -> None:
        while True:
            _, _, job = self._queue.get()
            if job is None:
                return
            fn, args, loop, future = job
            try:
                result = fn(*args)
            except BaseException as exc:  # handed to the awaiting request
                loop.call_soon_threadsafe(_settle, future, None, exc)
            else:
                loop.call_soon_threadsafe(_settle, future, result, None)

    async def run(self, fn: Callable[..., Any], *args: Any, urgent: bool = False) -> Any:
        # urgent calls are never refused: they must get through a full queue
        if not urgent and self.pending >= self.max_pending:
            raise Busy(f"the robot has {self.pending} requests waiting; try again shortly")
        loop = asyncio.get_running_loop()
        future = loop.create_future()
        self.pending += 1
        try:
            self._queue.put((0 if urgent else 1, next(self._order), (fn, args, loop, future)))
            return await future
        finally:
            self.pending -= 1

    def close(self) -> None:
        self._queue.put((2, next(self._order), None))
        self._thread.join(timeout=30)


def _settle(future: asyncio.Future, result: Any, exc: BaseException | None) -> None:
    if future.done():  # the request went away
        return
    if exc is not None:
        future.set_exception(exc)
    else:
        future.set_result(result)


class EventBus:
    """Fan-out of events to subscribers; a slow subscriber loses its oldest events."""

    def __init__(self) -> None:
        self.queues: set[asyncio.Queue] = set()
        self.sequence = 0

    def publish(self, kind: str, data: dict[str, Any]) -> None:
        self.sequence += 1
        event = {"type": "event", "event": kind, "seq": self.sequence, "time": time.time(),
                 "data": data}
        for queue in list(self.queues):
            if queue.full():
                with contextlib.suppress(asyncio.QueueEmpty):
                    queue.get_nowait()
            queue.put_nowait(event)

    def subscribe(self) -> asyncio.Queue:
        queue: asyncio.Queue = asyncio.Queue(maxsize=256)
        self.queues.add(queue)
        return queue

    def unsubscribe(self, queue: asyncio.Queue) -> None:
        self.queues.discard(queue)


class AudioCache:
    """Reply WAVs by random id, the newest ``size`` kept."""

    def __init__(self, size: int) -> None:
        self.size = size
        self.items: OrderedDict[str, bytes] = OrderedDict()

    def add(self, wav: bytes) -> str:
        key = secrets.token_hex(8)
        self.items[key] = wav
        while len(self.items) > self.size:
            self.items.popitem(last=False)
        return key


def speak_wav(text: str, language: str) -> bytes | None:
    """The reply as WAV bytes (espeak-ng), or None where speech is not installed."""
    from teachbot.agent.audio import reply_wav

    return reply_wav(text, language)


# ---------------------------------------------------------------------------- request bodies


class _Body(BaseModel):
    model_config = ConfigDict(extra="forbid")


class SayIn(_Body):
    text: str = Field(min_length=1, description="What the person says (English or Arabic).")
    speak: bool = Field(True, description="Also synthesise the reply as a WAV (audio_url).")
    id: str | None = Field(None, max_length=64, description="Echoed back, to match replies.")


class BaseIn(_Body):
    linear: float = Field(0.0, description="Forward speed, m/s (|v| <= 0.5).")
    angular: float = Field(0.0, description="Turn rate, rad/s, + is left (|w| <= 1.5).")
    seconds: float = Field(2.0, description="Stop after this long at most (0 < s <= 30).")


class ArmIn(_Body):
    joints: dict[str, float] = Field(description="Joint name -> target angle in radians.")


class TeachIn(_Body):
    word: str = Field(min_length=1, max_length=40,
                      description="left, right, up, down, catch, good, bad, step, reset "
                                  "(or the Arabic guidance words).")


class RenameIn(_Body):
    name: str = Field(min_length=1, max_length=40)


# ---------------------------------------------------------------------------- the app


def create_app(
    open_controller: Callable[[], Any],
    *,
    token: str,
    params: WebParams | None = None,
    teacher_seed: int = 0,
    open_access: Callable[[], Any] | None = None,
) -> Any:
    """The ASGI app (FastAPI wrapped in :class:`Guard`).

    Parameters
    ----------
    open_controller : callable
        Returns a new :class:`~teachbot.agent.controller.Controller`; called on
        the robot's worker thread at start-up.
    token : str
        The access token every request must present.
    params : WebParams, optional
    open_access : callable, optional
        Returns the robot access itself instead (``serve --nodes``: a
        :class:`~teachbot.interfaces.web.node_access.NodeAccess` on a running robot).
    """
    params = params or WebParams()
    if not isinstance(token, str) or len(token) < 16:
        raise ValueError("the access token must be a string of at least 16 characters")
    worker = Worker(params.max_pending)
    bus = EventBus()
    audio = AudioCache(params.audio_cache)
    heard: dict[str, float] = {}
    box: dict[str, RobotAccess] = {}
    tasks: list[asyncio.Task] = []

    def access() -> RobotAccess:
        return box["robot"]

    async def motion_loop() -> None:
        while True:
            await asyncio.sleep(params.tick_s)
            robot = box.get("robot")
            if robot is None or robot.motion is None:
                continue
            client = robot.motion.client
            silent = time.monotonic() - heard.get(client, 0.0)
            if silent > params.watchdog_s:
                state = await worker.run(robot.stop, "watchdog", urgent=True)
                bus.publish("moved", {"action": state["last_action"], "cause": "watchdog",
                                      "silent_s": round(silent, 2)})
                continue
            running = await worker.run(robot.tick, params.tick_s, urgent=True)
            if not running:
                bus.publish("moved", {"action": robot.last_action, "cause": "time up"})

    @asynccontextmanager
    async def lifespan(_: FastAPI):
        def open_robot() -> RobotAccess:
            if open_access is not None:
                return open_access()
            return RobotAccess(open_controller(), teacher_seed=teacher_seed)

        try:
            box["robot"] = await worker.run(open_robot)
        except Exception as exc:  # the scene or memory could not be opened: say why, stop
            guarded.startup_error = exc
            worker.close()
            raise
        tasks.append(asyncio.create_task(motion_loop()))
        try:
            yield
        finally:
            for task in tasks:
                task.cancel()
            with contextlib.suppress(Exception):
                await worker.run(box["robot"].close, urgent=True)
            worker.close()

    app = FastAPI(title="teachbot", version="1", lifespan=lifespan,
                  description="See and teach the robot; drive it from a program. Every route "
                              "needs the access token (Authorization: Bearer TOKEN).")

    @app.exception_handler(RequestValidationError)
    async def _invalid(_: Request, exc: RequestValidationError) -> JSONResponse:
        problems = [f"{'.'.join(str(p) for p in e.get('loc', ()))}: {e.get('msg')}"
                    for e in exc.errors()]
        return JSONResponse({"error": "invalid request: " + "; ".join(problems)}, 422)

    @app.exception_handler(ValueError)
    async def _bad(_: Request, exc: ValueError) -> JSONResponse:
        return JSONResponse({"error": str(exc)}, 400)

    @app.exception_handler(LookupError)
    async def _missing(_: Request, exc: LookupError) -> JSONResponse:
        return JSONResponse({"error": str(exc).strip("'\"")}, 404)

    @app.exception_handler(Busy)
    async def _busy(_: Request, exc: Busy) -> JSONResponse:
        return JSONResponse({"error": str(exc)}, 503, headers={"retry-after": "1"})

    @app.exception_handler(BodyTooLarge)
    async def _large(_: Request, exc: BodyTooLarge) -> JSONResponse:
        return JSONResponse({"error": str(exc)}, 413)

    def client_of(request: Request) -> str:
        return request.scope.get("state", {}).get("client_key", "?")

    # ------------------------------------------------------------------ page

    @app.get("/", response_class=HTMLResponse, include_in_schema=False)
    async def page(request: Request) -> Response:
        if request.scope["state"].get("token_from") == "query":
            # the token leaves the address bar; the browser keeps it as an HttpOnly cookie
            response: Response = RedirectResponse("/", status_code=303)
            response.set_cookie(COOKIE, token, httponly=True, samesite="strict",
                                secure=request.url.scheme == "https")
            return response
        html = resources.files("teachbot.interfaces.web").joinpath("static/index.html")
        return HTMLResponse(html.read_text(encoding="utf-8"),
                            headers={"cache-control": "no-store"})

    @app.get("/static/{name}", include_in_schema=False)
    async def static(name: str) -> Response:
        if name not in _STATIC:  # a fixed list: no path from the client reaches the disk
            raise LookupError(f"no static file {name!r}")
        data = resources.files("teachbot.interfaces.web").joinpath(f"static/{name}").read_bytes()
        return Response(data, media_type=_STATIC[name], headers={"cache-control": "no-store"})

    # ------------------------------------------------------------------ conversation

    async def turn_of(text: str, speak: bool) -> dict[str, Any]:
        if len(text) > params.max_text_chars:
            raise ValueError(f"text is over {params.max_text_chars} characters")
        robot = access()
        asked_at = time.monotonic()  # a stop from now on stops this turn, queued or running
        bus.publish("heard", {"text": text})
        turn = await worker.run(robot.say, text, asked_at)
        bus.publish("understood", {k: turn.get(k) for k in
                                   ("intent", "object", "language", "unknown_words", "state")})
        if turn.get("referent"):
            bus.publish("saw", {"referent": turn["referent"]})
        if turn.get("learned"):
            bus.publish("learned", {"learned": turn["learned"]})
        if turn.get("action"):
            bus.publish("moved", {"action": turn["action"], "cause": "dialogue"})
        audio_url = None
        if speak and params.speak and turn.get("reply"):
            wav = await asyncio.to_thread(speak_wav, turn["reply"], turn.get("language") or "en")
            if wav is not None:
                audio_url = f"/api/audio/{audio.add(wav)}"
        bus.publish("said", {"reply": turn.get("reply"), "audio_url": audio_url})
        return {**turn, "audio_url": audio_url}

    @app.post("/api/say", summary="Say a text; get the robot's reply (one dialogue turn)")
    async def say(body: SayIn) -> dict[str, Any]:
        turn = await turn_of(body.text, body.speak)
        return {"id": body.id, "turn": turn}

    @app.post("/api/listen", summary="Say it with your voice: a 16-bit PCM WAV body (English)")
    async def listen(request: Request) -> dict[str, Any]:
        data = await request.body()
        if not (data[:4] == b"RIFF" and data[8:12] == b"WAVE"):
            raise ValueError("the body must be a WAV file (RIFF/WAVE, 16-bit PCM mono)")
        from teachbot.agent.audio import read_wav, voice_channel_for

        sound = read_wav(data)
        robot = access()
        if not hasattr(robot, "voice"):
            robot.voice = voice_channel_for(robot.controller)
        heard_ = await worker.run(robot.voice.hear, sound)
        if heard_.text is None:
            return {"heard": None, "turn": None, "reply": heard_.reply}
        return {"heard": heard_.text, "turn": await turn_of(heard_.text, True)}

    @app.get("/api/audio/{key}", summary="A reply's speech as WAV",
             response_class=Response)
    async def get_audio(key: str) -> Response:
        wav = audio.items.get(key)
        if wav is None:
            raise LookupError("no such audio (only the latest replies are kept)")
        return Response(wav, media_type="audio/wav")

    # ------------------------------------------------------------------ state and cameras

    @app.get("/api/state", summary="Phase, held object, last action and cause, motion, joints")
    async def state() -> dict[str, Any]:
        return await worker.run(access().state)

    @app.get("/api/camera/{camera}.png", summary="Camera snapshot (PNG); head or arm",
             response_class=Response)
    async def snapshot(camera: Literal["head", "arm"], overlay: bool = False) -> Response:
        robot = access()

        def shot() -> bytes:
            frame = robot.frame(camera, overlay=overlay)
            ok, png = cv2.imencode(".png", cv2.cvtColor(frame, cv2.COLOR_RGB2BGR))
            if not ok:
                raise ValueError("could not encode the frame")
            return png.tobytes()

        return Response(await worker.run(shot), media_type="image/png",
                        headers={"cache-control": "no-store"})

    @app.get("/api/view/{camera}", summary="What a camera sees: objects with boxes and labels")
    async def view(camera: Literal["head", "arm"]) -> dict[str, Any]:
        return await worker.run(access().view, camera)

    @app.post("/api/look", summary="Objects in an uploaded PNG or JPEG image (not kept)")
    async def look(request: Request) -> dict[str, Any]:
        data = await request.body()
        if not (data.startswith(_PNG) or data.startswith(_JPEG)):
            raise ValueError("the body must be a PNG or JPEG image (checked by its content)")
        image = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_COLOR)
        if image is None or image.shape[0] * image.shape[1] > 4_000_000:
            raise ValueError("the image could not be decoded or is over 4 megapixels")
        rgb = cv2.cvtColor(image, cv2.COLOR_BGR2RGB)

        def find() -> list[dict[str, Any]]:
            from teachbot.agent.controller import RegionPerception

            seen = RegionPerception(lambda: rgb, static=True).visible_objects()
            return [{"id": o.id, "colour": o.colour, "shape": o.shape,
                     "position": list(o.position), "area": round(o.area, 4)} for o in seen]

        return {"width": rgb.shape[1], "height": rgb.shape[0], "objects": await worker.run(find)}

    # ------------------------------------------------------------------ motion

    async def moved(state_: dict[str, Any]) -> dict[str, Any]:
        bus.publish("moved", {"action": state_["last_action"], "cause": "remote"})
        return state_

    @app.post("/api/base", summary="Move the base (stops by itself, on stop, or by the watchdog)")
    async def base(body: BaseIn, request: Request) -> dict[str, Any]:
        return await moved(await worker.run(access().drive, body.linear, body.angular,
                                            body.seconds, client_of(request)))

    @app.post("/api/arm", summary="Set arm joint targets (radians)")
    async def arm(body: ArmIn) -> dict[str, Any]:
        return await moved(await worker.run(access().set_arm, body.joints))

    @app.post("/api/grip", summary="Close the gripper")
    async def grip() -> dict[str, Any]:
        return await moved(await worker.run(access().grip))

    @app.post("/api/release", summary="Open the gripper")
    async def release() -> dict[str, Any]:
        return await moved(await worker.run(access().release))

    @app.post("/api/stop", summary="Stop all motion now")
    async def stop() -> dict[str, Any]:
        robot = access()
        robot.cancel()  # no further tick moves the base; a running skill stops at its next tick
        return await moved(await worker.run(robot.stop, "stop", urgent=True))

    @app.post("/api/heartbeat", summary="Keep a motion alive (the watchdog hears the client)")
    async def heartbeat() -> dict[str, Any]:
        robot = access()
        return {"moving": robot.motion is not None, "watchdog_s": params.watchdog_s}

    # ------------------------------------------------------------------ memory

    @app.get("/api/memory", summary="Remembered objects, learned words, places")
    async def memory() -> dict[str, Any]:
        return await worker.run(access().memory)

    @app.delete("/api/memory/objects/{object_id}", summary="Forget a remembered object")
    async def forget(object_id: int) -> dict[str, Any]:
        result = await worker.run(access().forget_object, object_id)
        bus.publish("learned", {"forgot": object_id})
        return result

    @app.post("/api/memory/objects/{object_id}/rename", summary="Call an object something else")
    async def rename(object_id: int, body: RenameIn) -> dict[str, Any]:
        result = await worker.run(access().rename_object, object_id, body.name)
        bus.publish("learned", {"renamed": object_id, "name": body.name})
        return result

    @app.delete("/api/memory/words/{language}/{word}", summary="Forget a learned word")
    async def forget_word(language: Literal["en", "ar"], word: str) -> dict[str, Any]:
        result = await worker.run(access().forget_word, word, language)
        bus.publish("learned", {"forgot_word": word, "language": language})
        return result

    @app.post("/api/memory/words/{language}/{word}/rename", summary="Spell a learned word anew")
    async def rename_word(language: Literal["en", "ar"], word: str, body: RenameIn
                          ) -> dict[str, Any]:
        result = await worker.run(access().rename_word, word, language, body.name)
        bus.publish("learned", {"renamed_word": word, "language": language, "name": body.name})
        return result

    # ------------------------------------------------------------------ teacher's panel

    @app.get("/api/teach", summary="The tracking Q-table and the practice session's state")
    async def teach_state() -> dict[str, Any]:
        return await worker.run(access().snapshot_teacher)

    @app.post("/api/teach", summary="Guide (left/right/up/down/catch), reward (good/bad), step")
    async def teach(body: TeachIn) -> dict[str, Any]:
        result = await worker.run(access().teacher.apply, body.word)
        if result["kind"] == "reward":
            bus.publish("learned", {"reward": result["reward"], "q": result["q"]})
        return result

    # ------------------------------------------------------------------ events

    @app.websocket("/api/events")
    async def events(ws: WebSocket) -> None:
        origin = ws.headers.get("origin")
        host = ws.headers.get("host", "")
        if origin is not None and origin.split("://", 1)[-1] != host:
            await ws.close(code=1008, reason="cross-origin WebSocket refused")
            return
        wanted = set(ws.query_params.get("events", ",".join(EVENT_KINDS)).split(","))
        unknown = wanted - set(EVENT_KINDS)
        await ws.accept()
        if unknown:
            await ws.close(code=1008, reason=f"unknown events {sorted(unknown)}; "
                                             f"known: {', '.join(EVENT_KINDS)}")
            return
        key = ws.scope.get("state", {}).get("client_key", "?")
        queue = bus.subscribe()
        await ws.send_json({"type": "hello", "events": sorted(wanted),
                            "max_message_bytes": params.max_ws_message_bytes})

        async def pump() -> None:
            while True:
                event = await queue.get()
                if event["event"] in wanted:
                    await ws.send_json(event)

        sender = asyncio.create_task(pump())
        try:
            while True:
                message = await ws.receive()
                if message["type"] == "websocket.disconnect":
                    break
                raw = message.get("text") or message.get("bytes") or b""
                if len(raw) > params.max_ws_message_bytes:
                    await ws.close(code=1009, reason=f"message over "
                                                     f"{params.max_ws_message_bytes} bytes")
                    break
                heard[key] = time.monotonic()
                await ws.send_json(await ws_message(raw))
        except (WebSocketDisconnect, RuntimeError):
            pass
        finally:
            sender.cancel()
            bus.unsubscribe(queue)

    async def ws_message(raw: str | bytes) -> dict[str, Any]:
        try:
            message = json.loads(raw)
            if not isinstance(message, dict) or not isinstance(message.get("type"), str):
                raise ValueError("a message is a JSON object with a 'type'")
            kind = message["type"]
            if kind == "ping":
                return {"type": "pong"}
            if kind == "say":
                text = message.get("text")
                if not isinstance(text, str) or not text.strip():
                    raise ValueError("'say' needs a non-empty 'text'")
                turn = await turn_of(text, bool(message.get("speak", False)))
                return {"type": "reply", "id": message.get("id"), "turn": turn}
            if kind == "stop":
                access().cancel()
                state_ = await worker.run(access().stop, "stop", urgent=True)
                return {"type": "state", "state": state_}
            raise ValueError(f"unknown message type {kind!r}; known: ping, say, stop")
        except (ValueError, LookupError, Busy) as exc:  # json errors are ValueErrors
            return {"type": "error", "error": str(exc)}

    def mark(key: str) -> None:
        heard[key] = time.monotonic()

    guarded = Guard(app, token=token, max_body=params.max_body_bytes,
                    buckets=TokenBuckets(params.rate_per_s, params.rate_burst), heard=mark)
    guarded.fastapi = app
    guarded.startup_error = None
    return guarded


__all__ = ["CAMERAS", "EVENT_KINDS", "create_app"]
