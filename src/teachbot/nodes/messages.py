"""Every message on the bus: typed, versioned schemas (msgspec), encoded as msgpack.

Key expressions, all under ``teachbot/<robot>/``:

* ``<node>/call/<method>`` -- a queryable per node for requests (a :class:`Call`
  answered by an :class:`Answer`), e.g. ``learning/call/learn``,
  ``motion/call/fetch``, ``knowledge/call/where_is``, ``speech/call/say``,
  ``dialogue/call/respond``.
* ``camera/frame`` -- the frame stream (:class:`Frame`, images as PNG bytes).
* ``events/turn`` -- each dialogue turn as it happens (:class:`TurnEvent`).
* ``speech/say`` -- what to speak, fire and forget (:class:`Say`).
* ``alive/<node>`` -- a liveliness token per running node (health).

Values inside calls and answers are plain msgpack data; the dataclasses the
ports exchange (:class:`~teachbot.dialogue.ports.SeenObject`,
:class:`~teachbot.types.ActionResult`, the store's snapshots...) travel as
tagged maps and are rebuilt on the other side from an allow-list
(:func:`to_wire`, :func:`from_wire`): nothing else is ever instantiated.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import msgspec

#: Version of these schemas; a message of another major version is refused.
SCHEMA_VERSION = 1


class Call(msgspec.Struct, frozen=True):
    """A request to a node's method."""

    method: str
    args: list[Any] = []
    kwargs: dict[str, Any] = {}
    txn: int = 0
    v: int = SCHEMA_VERSION


class Answer(msgspec.Struct, frozen=True):
    """The reply to a :class:`Call`: a value, or an error with its kind.

    ``error_kind`` is ``"unavailable"`` (``part`` names the silent node),
    ``"bad_request"``, ``"transaction_lost"`` or ``"failed"``.
    """

    ok: bool
    value: Any = None
    error: str | None = None
    error_kind: str | None = None
    part: str | None = None
    v: int = SCHEMA_VERSION


class Frame(msgspec.Struct, frozen=True):
    """One camera frame: a PNG image, or for a scripted scene the objects it shows.

    A simulator frame also carries what the robot's depth perception needs:
    ``depth`` (float32 metres, row-major, the PNG's height x width, ``inf``
    where nothing was hit; raw bytes because PNG holds no floats and a
    quantised depth would change the regions), ``intrinsics`` (fx, fy, cx, cy,
    width, height) and ``pose`` (world_from_camera, 16 floats). ``stamp`` is
    then the simulator's clock, ``camera`` the simulated camera.
    """

    seq: int
    stamp: float
    source: str
    png: bytes | None = None
    objects: list[Any] | None = None
    camera: str = "scene"
    depth: bytes | None = None
    intrinsics: list[float] | None = None
    pose: list[float] | None = None
    v: int = SCHEMA_VERSION


def image_of(frame: Frame) -> Any:
    """The RGB pixels of a frame message (its PNG decoded).

    Raises
    ------
    ValueError
        If the frame carries no readable PNG.
    """
    import cv2
    import numpy as np

    image = cv2.imdecode(np.frombuffer(frame.png or b"", np.uint8), cv2.IMREAD_COLOR)
    if image is None:
        raise ValueError(f"frame {frame.seq} is not a readable PNG")
    return image[:, :, ::-1].copy()


class Say(msgspec.Struct, frozen=True):
    text: str
    language: str = "en"
    v: int = SCHEMA_VERSION


class TurnEvent(msgspec.Struct, frozen=True):
    turn: dict[str, Any]
    v: int = SCHEMA_VERSION


class Health(msgspec.Struct, frozen=True):
    """A node's own report: who it is and how it is doing."""

    node: str
    pid: int
    started: float
    served: int
    errors: int
    detail: str = ""
    v: int = SCHEMA_VERSION


_ENCODER = msgspec.msgpack.Encoder()
_DECODERS: dict[type, msgspec.msgpack.Decoder] = {}


def encode(message: msgspec.Struct) -> bytes:
    """msgpack bytes of one message."""
    return _ENCODER.encode(message)


def decode(data: bytes, kind: type) -> Any:
    """One message of type ``kind`` from msgpack bytes.

    Raises
    ------
    ValueError
        If the bytes are not a valid ``kind`` or carry another schema version.
    """
    decoder = _DECODERS.get(kind)
    if decoder is None:
        decoder = _DECODERS[kind] = msgspec.msgpack.Decoder(kind)
    try:
        message = decoder.decode(data)
    except msgspec.DecodeError as exc:
        raise ValueError(f"not a valid {kind.__name__} message: {exc}") from exc
    if message.v != SCHEMA_VERSION:
        raise ValueError(f"{kind.__name__} schema version {message.v}; this node speaks "
                         f"{SCHEMA_VERSION}")
    return message


def _allowed() -> dict[str, type]:
    from teachbot.dialogue.ports import SeenObject
    from teachbot.knowledge.store.records import ConceptInfo, ObjectInfo, PlaceAnswer, WordInfo
    from teachbot.types import ActionResult, BaseMotion, RoiPic

    kinds: list[type] = [SeenObject, ActionResult, BaseMotion, ConceptInfo, ObjectInfo,
                         PlaceAnswer, WordInfo, RoiPic]
    try:  # a view with depth carries the object's 3-D points (the learning layer's type)
        from teachbot.learning.shape3d import DepthRoi

        kinds.append(DepthRoi)
    except ImportError:
        pass
    return {c.__name__: c for c in kinds}


_TYPES: dict[str, type] | None = None
_TAG = "__dc__"
_TUPLE = "__tuple__"
_ARRAY = "__nd__"
_MESSAGE = "__msg__"
#: The only array element types that travel (an image, a mask, depth, a pose).
_DTYPES = frozenset({"uint8", "bool", "int32", "int64", "float32", "float64"})


def to_wire(value: Any) -> Any:
    """A value as plain msgpack data (dataclasses tagged, tuples marked)."""
    if isinstance(value, Frame):  # a frame answered by a call (the simulator's camera)
        return {_MESSAGE: "Frame", **msgspec.structs.asdict(value)}
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        data = {f.name: to_wire(getattr(value, f.name)) for f in dataclasses.fields(value)}
        data[_TAG] = type(value).__name__
        return data
    if isinstance(value, tuple):
        return {_TUPLE: [to_wire(v) for v in value]}
    if isinstance(value, list):
        return [to_wire(v) for v in value]
    if isinstance(value, dict):
        return {str(k): to_wire(v) for k, v in value.items()}
    if hasattr(value, "dtype") and hasattr(value, "shape") and value.shape != ():
        import numpy as np

        array = np.ascontiguousarray(value)
        if array.dtype.name not in _DTYPES:
            raise ValueError(f"arrays of {array.dtype.name} may not travel on the bus; "
                             f"allowed: {sorted(_DTYPES)}")
        # raw little-endian bytes: exact (a view's pixels and masks must not change)
        return {_ARRAY: [array.dtype.name, list(array.shape),
                         array.astype(array.dtype.newbyteorder("<"), copy=False).tobytes()]}
    if hasattr(value, "item") and hasattr(value, "dtype"):  # numpy scalar
        return value.item()
    return value


def _array(spec: Any) -> Any:
    import numpy as np

    try:
        name, shape, data = spec
        if name not in _DTYPES:
            raise ValueError(f"arrays of {name!r} may not travel on the bus; "
                             f"allowed: {sorted(_DTYPES)}")
        shape = tuple(int(n) for n in shape)
        dtype = np.dtype(name).newbyteorder("<")
        return np.frombuffer(bytes(data), dtype=dtype).reshape(shape).astype(name)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"not a valid array on the wire: {exc}") from exc


def from_wire(value: Any) -> Any:
    """The inverse of :func:`to_wire`, instantiating only allow-listed dataclasses.

    Raises
    ------
    ValueError
        For a tagged type that is not on the allow-list.
    """
    global _TYPES
    if isinstance(value, list):
        return [from_wire(v) for v in value]
    if isinstance(value, dict):
        if _TUPLE in value and len(value) == 1:
            return tuple(from_wire(v) for v in value[_TUPLE])
        if _ARRAY in value and len(value) == 1:
            return _array(value[_ARRAY])
        if _MESSAGE in value:
            if value[_MESSAGE] != "Frame":
                raise ValueError(f"message {value[_MESSAGE]!r} may not travel inside a call; "
                                 "allowed: ['Frame']")
            try:
                frame = msgspec.convert({k: v for k, v in value.items() if k != _MESSAGE},
                                        Frame)
            except msgspec.ValidationError as exc:
                raise ValueError(f"not a valid Frame: {exc}") from exc
            if frame.v != SCHEMA_VERSION:
                raise ValueError(f"Frame schema version {frame.v}; this node speaks "
                                 f"{SCHEMA_VERSION}")
            return frame
        if _TAG in value:
            if _TYPES is None:
                _TYPES = _allowed()
            name = value[_TAG]
            cls = _TYPES.get(name)
            if cls is None:
                raise ValueError(f"type {name!r} may not travel on the bus; allowed: "
                                 f"{sorted(_TYPES)}")
            return cls(**{k: from_wire(v) for k, v in value.items() if k != _TAG})
        return {k: from_wire(v) for k, v in value.items()}
    return value
