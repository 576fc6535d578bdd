"""Settings: defaults embedded here, overridable by a TOML file and by
environment variables ``TEACHBOT_<SECTION>_<KEY>``.

Build one :class:`Settings` at the edge (the CLI) and pass it down; nothing
deep inside reads the environment.
"""

from __future__ import annotations

import math
import os
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any


@dataclass(frozen=True)
class VisionSettings:
    min_area_fraction: float = 0.0005
    median_ksize: int = 3
    morph_ksize: int = 5


def default_db_path(environ: Mapping[str, str] | None = None) -> Path:
    """The default memory file: ``$XDG_DATA_HOME/teachbot/teachbot.db``.

    Falls back to ``~/.local/share/teachbot/teachbot.db`` (the XDG base
    directory rule: a relative or empty ``XDG_DATA_HOME`` is ignored), so the
    memory does not depend on the folder the robot was started from.
    """
    env = os.environ if environ is None else environ
    xdg = env.get("XDG_DATA_HOME", "")
    base = Path(xdg) if xdg and Path(xdg).is_absolute() else None
    if base is None:
        home = env.get("HOME") or str(Path.home())
        base = Path(home) / ".local" / "share"
    return base / "teachbot" / "teachbot.db"


def default_db_url(environ: Mapping[str, str] | None = None) -> str:
    """:func:`default_db_path` as an SQLAlchemy URL."""
    return f"sqlite:///{default_db_path(environ)}"


@dataclass(frozen=True)
class KnowledgeSettings:
    """The memory: an SQLAlchemy URL (default: the user's data folder, see
    :func:`default_db_path`)."""

    db_url: str = field(default_factory=default_db_url)


@dataclass(frozen=True)
class SimSettings:
    """The simulator: renderer, head-camera size, the scene seed of ``chat --scene sim``."""

    gl_backend: str = "osmesa"
    width: int = 320
    height: int = 240
    seed: int = 0
    # arm drive: "pid" (seed 001's servo loop at 1 kHz), "pd" (MuJoCo's native PD), "plant"
    servo: str = "pid"
    # form of the PID servo loop: "positional" (seed 001 eq. 8) or "incremental" (eq. 10)
    pid_form: str = "positional"


@dataclass(frozen=True)
class GripSettings:
    """The find-approach-grip skill (metres, seconds, normalised image units);
    names as in :class:`teachbot.agent.skills.grip.GripParams`."""

    stand_off: float = 0.20
    hover_clearance: float = 0.10
    centre_threshold: float = 0.1
    centre_step: float = 0.008
    max_centre_steps: int = 40
    open_margin: float = 0.03
    lift: float = 0.12
    max_search_turns: int = 9
    drive_speed: float = 0.25
    turn_speed: float = 1.2
    verify_kind: bool = True
    clearance: float = 0.03  # least gap between the base and another object (metres)
    slow_radius: float = 0.35  # a sphere this near the way slows the base ...
    slow_speed: float = 0.10  # ... to this (m/s)


@dataclass(frozen=True)
class ViewsSettings:
    """Taking views of an object with the arm camera without pushing its
    neighbours (metres, degrees); names as in
    :class:`teachbot.agent.skills.views.ClearanceParams`."""

    clearance: float = 0.04
    min_radius: float = 0.025
    headings_deg: tuple[float, ...] = (0.0, 15.0, -15.0, 30.0, -30.0, 45.0, -45.0, 60.0, -60.0,
                                       75.0, -75.0, 90.0, -90.0)
    stand_off_steps: tuple[float, ...] = (0.0, -0.03, 0.03)
    base_half_length: float = 0.15
    base_half_width: float = 0.11
    turn_half_length: float = 0.18
    link_radius: float = 0.02
    hand_radius: float = 0.06
    slow_radius: float = 0.35
    slow_speed: float = 0.08

    def __post_init__(self) -> None:
        # a TOML file gives lists; keep the settings hashable and immutable
        for name in ("headings_deg", "stand_off_steps"):
            object.__setattr__(self, name, tuple(getattr(self, name)))


@dataclass(frozen=True)
class PointSettings:
    """The pointing skill; names as in :class:`teachbot.agent.skills.point.PointParams`
    (angles in degrees here)."""

    clearance: float = 0.12
    success_angle_deg: float = 10.0
    hold_seconds: float = 1.0


@dataclass(frozen=True)
class TrackSettings:
    """The tracking skill; names as in :class:`teachbot.agent.skills.track.TrackParams`."""

    threshold: float = 0.05
    step: float = 0.008
    seconds: float = 3.0
    max_lost_frames: int = 6


@dataclass(frozen=True)
class DriveSettings:
    """Base motion by command: default step of "move forward" (m) and "turn left" (deg)."""

    default_distance: float = 0.20
    default_turn_deg: float = 90.0


@dataclass(frozen=True)
class LearningSettings:
    """Learning: the recognition's "unknown" threshold (a calibrated confidence)."""

    unknown_threshold: float = 0.5


@dataclass(frozen=True)
class QLearningSettings:
    """Q-learning of the centring policy (seed 000 §2D): rates and seed."""

    alpha: float = 0.1
    gamma: float = 0.8
    seed: int = 0


# -- hardware (issue 16): defaults fit the seed 001 robot (USB camera 0, an LSC-32
# board, an Arduino UNO); `teachbot hardware check` says what is connected.

@dataclass(frozen=True)
class CameraSettings:
    """A camera opened with ``cv2.VideoCapture``.

    Attributes
    ----------
    device : str
        Device index (``"0"``), a video file path or a stream URL.
    width, height : int
        Resolution asked of the device (0: the device's own).
    fps : float
        Frame rate asked of the device (0: the device's own).
    calibration : str
        Path of a calibration JSON written by ``calibrate_chessboard`` ("" for
        none: the focal length is then estimated from ``fov_deg``).
    fov_deg : float
        Horizontal field of view assumed without a calibration.
    reconnect_s : float
        Pause between attempts to reopen a device that dropped.
    stale_s : float
        How long the last frame stands for the view after the camera stops
        giving frames (then nothing is in view, and the scene says why).
    """

    device: str = "0"
    width: int = 640
    height: int = 480
    fps: float = 30.0
    calibration: str = ""
    fov_deg: float = 60.0
    reconnect_s: float = 1.0
    stale_s: float = 2.0


@dataclass(frozen=True)
class ArmSettings:
    """An arm of serial servos on an LSC-series controller.

    Attributes
    ----------
    port : str
        Serial port of the LSC board ("" for no arm).
    baud : int
        The LSC boards talk at 9600 baud.
    joints : tuple of str
        Joint names in the order of ``servo_ids``.
    servo_ids : tuple of int
        Servo channel of each joint on the board.
    centre_pulse : tuple of int
        Pulse (500..2500 us) of each joint at angle 0.
    pulse_per_rad : tuple of float
        Pulse change per radian of each joint (negative for a reversed servo);
        a 180-degree LD-1501MG sweeps 2000 us over pi rad.
    limits : tuple of (str, float, float)
        ``joint -> (low, high)`` radians, checked before anything is sent.
    max_speed : float
        Largest joint speed asked of any servo, rad/s: a move's time is
        stretched until every joint keeps under it.
    gripper_id : int
        Servo channel of the gripper (-1 for none).
    gripper_pulse_closed, gripper_pulse_open : int
        Gripper pulses at gap 0 and at ``max_opening``.
    max_opening : float
        Widest gap between the fingers, metres.
    upper_arm, forearm, tool : float
        Link lengths, metres (shoulder-elbow, elbow-wrist, wrist-grasp point).
    shoulder_height : float
        Shoulder axis above the base top, metres.
    timeout_s : float
        Longest wait for a reply from the board.
    """

    port: str = ""
    baud: int = 9600
    joints: tuple[str, ...] = ("yaw", "shoulder", "elbow", "wrist", "roll")
    servo_ids: tuple[int, ...] = (1, 2, 3, 4, 5)
    centre_pulse: tuple[int, ...] = (1500, 1500, 1500, 1500, 1500)
    pulse_per_rad: tuple[float, ...] = (636.62, 636.62, 636.62, 636.62, 636.62)
    limits: tuple[tuple[str, float, float], ...] = (
        ("yaw", -1.5, 1.5),
        ("shoulder", -0.6, 1.5),
        ("elbow", -1.5, 1.5),
        ("wrist", -1.5, 1.5),
        ("roll", -1.5, 1.5),
    )
    max_speed: float = 1.0
    gripper_id: int = 6
    gripper_pulse_closed: int = 1500
    gripper_pulse_open: int = 2300
    max_opening: float = 0.06
    upper_arm: float = 0.105
    forearm: float = 0.09
    tool: float = 0.11
    shoulder_height: float = 0.07
    timeout_s: float = 0.3

    def __post_init__(self) -> None:
        # a TOML file gives lists; keep the settings hashable and immutable
        for name in ("joints", "servo_ids", "centre_pulse", "pulse_per_rad"):
            object.__setattr__(self, name, tuple(getattr(self, name)))
        object.__setattr__(self, "limits", tuple(tuple(x) for x in self.limits))


@dataclass(frozen=True)
class BaseSettings:
    """A wheeled base and its sensors behind a microcontroller (``firmware/teachbot_base``).

    Attributes
    ----------
    port : str
        Serial port of the microcontroller ("" for no base).
    baud : int
        Must match ``BAUD`` in the sketch.
    timeout_s : float
        Longest wait for a reply line.
    wheel_radius, wheel_track : float
        Metres, for odometry from commanded speeds.
    max_wheel_speed : float
        Wheel speed (rad/s) at full PWM (255).
    """

    port: str = ""
    baud: int = 115200
    timeout_s: float = 0.3
    wheel_radius: float = 0.033
    wheel_track: float = 0.16
    max_wheel_speed: float = 20.0


@dataclass(frozen=True)
class WebSettings:
    """``teachbot serve``: where it listens, its token and its limits
    (its command options win over these).

    Attributes
    ----------
    host, port : str, int
        Address and port to bind (127.0.0.1: this machine only; port 0 picks one).
    token : str
        The access token ("" makes a new one at every start; else 16-200
        URL-safe characters: letters, digits, ``-`` and ``_``).
    watchdog_s : float
        A base motion stops when the client that started it is silent this long.
    max_body_bytes, max_ws_message_bytes : int
        Largest request body (413 past it) and WebSocket message (close 1009).
    rate_per_s, rate_burst : float
        Requests per second per client and the burst allowed (429 past them).
    max_pending : int
        Requests waiting for the robot at most (503 past it).
    max_text_chars : int
        Longest utterance ``say`` accepts.
    """

    host: str = "127.0.0.1"
    port: int = 8765
    token: str = ""
    watchdog_s: float = 1.0
    max_body_bytes: int = 2_000_000
    max_ws_message_bytes: int = 16_384
    rate_per_s: float = 20.0
    rate_burst: float = 40.0
    max_pending: int = 64
    max_text_chars: int = 500


@dataclass(frozen=True)
class Settings:
    data_dir: str = "../shared/data"
    vision: VisionSettings = field(default_factory=VisionSettings)
    knowledge: KnowledgeSettings = field(default_factory=KnowledgeSettings)
    sim: SimSettings = field(default_factory=SimSettings)
    grip: GripSettings = field(default_factory=GripSettings)
    views: ViewsSettings = field(default_factory=ViewsSettings)
    point: PointSettings = field(default_factory=PointSettings)
    track: TrackSettings = field(default_factory=TrackSettings)
    drive: DriveSettings = field(default_factory=DriveSettings)
    learning: LearningSettings = field(default_factory=LearningSettings)
    qlearning: QLearningSettings = field(default_factory=QLearningSettings)
    camera: CameraSettings = field(default_factory=CameraSettings)
    arm: ArmSettings = field(default_factory=ArmSettings)
    base: BaseSettings = field(default_factory=BaseSettings)
    web: WebSettings = field(default_factory=WebSettings)


# Accepted values beyond the type (what is wrong is said with what is accepted).
_CHOICES: dict[tuple[str, str], tuple[str, ...]] = {
    ("sim", "gl_backend"): ("osmesa", "egl", "glfw", ""),
    ("sim", "servo"): ("pid", "pd", "plant"),
    ("sim", "pid_form"): ("positional", "incremental"),
}
_RANGES: dict[tuple[str, str], tuple[float, float, str]] = {
    ("vision", "min_area_fraction"): (0.0, 1.0, "a fraction 0 <= x < 1"),
    ("vision", "morph_ksize"): (1, 99, "an integer 1..99"),
    ("sim", "width"): (16, 4096, "pixels 16..4096"),
    ("sim", "height"): (16, 4096, "pixels 16..4096"),
    ("learning", "unknown_threshold"): (0.0, 1.0, "a confidence 0..1"),
    ("qlearning", "alpha"): (0.0, 1.0, "a rate 0 < x <= 1"),
    ("qlearning", "gamma"): (0.0, 1.0, "a discount 0 <= x <= 1"),
    ("web", "port"): (0, 65535, "a port 0..65535 (0 picks a free one)"),
    ("web", "watchdog_s"): (0.0, 60.0, "seconds 0 < x <= 60"),
    ("web", "max_body_bytes"): (1, 1_000_000_000, "bytes 1..1000000000"),
    ("web", "max_ws_message_bytes"): (1, 16_777_216, "bytes 1..16777216"),
    ("web", "rate_per_s"): (0.0, 10_000.0, "requests per second 0 < x <= 10000"),
    ("web", "rate_burst"): (1.0, 100_000.0, "requests 1..100000"),
    ("web", "max_pending"): (1, 100_000, "requests 1..100000"),
    ("web", "max_text_chars"): (1, 100_000, "characters 1..100000"),
    ("views", "clearance"): (0.0, 0.3, "metres 0..0.3"),
    ("views", "min_radius"): (0.0, 0.5, "metres 0..0.5"),
    ("views", "base_half_length"): (0.0, 1.0, "metres 0 < x <= 1"),
    ("views", "base_half_width"): (0.0, 1.0, "metres 0 < x <= 1"),
    ("views", "turn_half_length"): (0.0, 1.0, "metres 0 < x <= 1"),
    ("views", "link_radius"): (0.0, 0.3, "metres 0..0.3"),
    ("views", "hand_radius"): (0.0, 0.3, "metres 0..0.3"),
    ("views", "slow_radius"): (0.0, 5.0, "metres 0..5"),
    ("views", "slow_speed"): (0.0, 1.0, "m/s 0 < x <= 1"),
}
#: Arrays of numbers: (least length, largest magnitude of an element, what is accepted).
_ARRAYS: dict[tuple[str, str], tuple[int, float, str]] = {
    ("views", "headings_deg"): (1, 120.0, "a non-empty array of degrees, each within +-120"),
    ("views", "stand_off_steps"): (1, 0.2, "a non-empty array of metres, each within +-0.2"),
}
# Ranges whose low end is itself refused (a rate of 0 would never act).
_STRICT_LOW = {("qlearning", "alpha"), ("web", "watchdog_s"), ("web", "rate_per_s"),
               ("views", "base_half_length"), ("views", "base_half_width"),
               ("views", "turn_half_length"), ("views", "slow_speed")}
_TOKEN_CHARS = frozenset("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_")
# Other parts read these TEACHBOT_* variables and TOML sections themselves.
OTHER_ENV = ("TEACHBOT_DEBUG",)
OTHER_ENV_PREFIXES = ("TEACHBOT_NODES_",)
OTHER_SECTIONS = ("nodes",)


def _type_name(like: Any) -> str:
    if isinstance(like, bool):
        return "true or false"
    if isinstance(like, int):
        return "an integer"
    if isinstance(like, float):
        return "a number"
    if isinstance(like, tuple):
        return "an array"
    return "a string"


def _check_type(value: Any, like: Any, where: str) -> Any:
    """``value`` as the type of the default ``like``, or a ValueError saying what is accepted."""
    if isinstance(like, bool):
        ok = isinstance(value, bool)
    elif isinstance(like, int):
        ok = isinstance(value, int) and not isinstance(value, bool)
    elif isinstance(like, float):
        ok = isinstance(value, int | float) and not isinstance(value, bool)
        if ok:
            value = float(value)
            if not math.isfinite(value):
                raise ValueError(f"{where} = {value!r} is not finite; a finite number is accepted")
    elif isinstance(like, str):
        ok = isinstance(value, str)
    elif isinstance(like, tuple):  # a TOML array for a tuple field
        ok = isinstance(value, list | tuple)
        value = tuple(value) if ok else value
    else:  # optional and other fields (sections composed later) check themselves
        ok = True
    if not ok:
        raise ValueError(f"{where} = {value!r} has the wrong type; {_type_name(like)} is accepted")
    return value


def _check_value(section: str, key: str, value: Any, where: str) -> None:
    choices = _CHOICES.get((section, key))
    if choices is not None and value not in choices:
        shown = ", ".join(repr(c) for c in choices if c)
        raise ValueError(f"{where} = {value!r} is not known; accepted: {shown}")
    array = _ARRAYS.get((section, key))
    if array is not None:
        least, largest, what = array
        if len(value) < least or not all(
            isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)
            and abs(v) <= largest for v in value
        ):
            raise ValueError(f"{where} = {list(value)!r} is not accepted; {what} is accepted")
    limits = _RANGES.get((section, key))
    if limits is not None:
        low, high, what = limits
        strict_low = (section, key) in _STRICT_LOW
        strict_high = key in {"min_area_fraction"}
        bad = (value <= low if strict_low else value < low) or (
            value >= high if strict_high else value > high
        )
        if bad:
            raise ValueError(f"{where} = {value!r} is out of range; {what} is accepted")
    if (section, key) == ("web", "token") and value and not (
        16 <= len(value) <= 200 and set(value) <= _TOKEN_CHARS
    ):
        raise ValueError(
            f"{where} is not accepted (the token is not shown); \"\" (a new token at every "
            "start) or 16-200 URL-safe characters (letters, digits, '-', '_') are accepted"
        )
    if (section, key) == ("web", "host") and (not value or any(c.isspace() for c in value)):
        raise ValueError(f"{where} = {value!r} is not an address; a host name or IP such as "
                         "'127.0.0.1' or '0.0.0.0' is accepted")
    if (section, key) == ("vision", "median_ksize") and not (
        isinstance(value, int) and value >= 1 and value % 2 == 1 and value <= 99
    ):
        raise ValueError(
            f"{where} = {value!r} is not accepted; an odd integer 1..99 (a median filter "
            "needs a centre pixel) is accepted"
        )


def _numbers(like: Any) -> bool:
    """Whether ``like`` is a non-empty tuple of numbers (not truth values)."""
    return isinstance(like, tuple) and bool(like) and all(
        isinstance(v, int | float) and not isinstance(v, bool) for v in like)


def _coerce(value: str, like: Any, where: str) -> Any:
    """A text value of an environment variable as the type of ``like``."""
    text = value.strip()
    if isinstance(like, bool):
        if text.lower() in {"1", "true", "yes", "on"}:
            return True
        if text.lower() in {"0", "false", "no", "off", ""}:
            return False
        raise ValueError(f"{where}={value!r} is not a truth value; 1/0, true/false, yes/no, "
                         "on/off are accepted")
    try:
        if isinstance(like, int):
            return int(text)
        if isinstance(like, float):
            return float(text)
        if _numbers(like):  # an array of numbers: comma-separated ("0, 15, -15")
            kind = int if all(isinstance(v, int) for v in like) else float
            return tuple(kind(part) for part in text.split(",")) if text else ()
    except ValueError:
        if _numbers(like):
            raise ValueError(f"{where}={value!r} is not accepted; numbers separated by "
                             "commas are accepted") from None
        raise ValueError(
            f"{where}={value!r} is not {_type_name(like)}; {_type_name(like)} is accepted"
        ) from None
    return value


def _merge(section: Any, values: Mapping[str, Any], where: str, name: str = "") -> Any:
    defaults = {f.name: getattr(section, f.name) for f in fields(section)}
    unknown = set(values) - set(defaults)
    if unknown:
        raise ValueError(
            f"unknown setting(s) {sorted(unknown)} in {where}{f' [{name}]' if name else ''}; "
            f"known: {sorted(defaults)}"
        )
    checked = {}
    for key, value in values.items():
        like = defaults[key]
        if hasattr(like, "__dataclass_fields__"):
            raise ValueError(
                f"{key} in {where} must be a table [{key}], got {value!r}; "
                f"its keys: {sorted(f.name for f in fields(like))}"
            )
        label = f"{name}.{key}" if name else key
        value = _check_type(value, like, f"{where}: {label}")
        _check_value(name, key, value, f"{where}: {label}")
        checked[key] = value
    return replace(section, **checked)


def known_environment(settings: Settings | None = None) -> list[str]:
    """Every ``TEACHBOT_*`` variable the settings read."""
    settings = settings or Settings()
    names = []
    for f in fields(settings):
        value = getattr(settings, f.name)
        if hasattr(value, "__dataclass_fields__"):
            names += [f"TEACHBOT_{f.name}_{g.name}".upper() for g in fields(value)]
        else:
            names.append(f"TEACHBOT_{f.name}".upper())
    return sorted(names)


def _apply_environment(settings: Settings, environ: Mapping[str, str]) -> Settings:
    known = known_environment(settings)
    for key, raw in sorted(environ.items()):
        if not key.startswith("TEACHBOT_") or key in OTHER_ENV:
            continue
        if key.startswith(OTHER_ENV_PREFIXES):
            continue
        if key not in known:
            raise ValueError(
                f"unknown environment variable {key}; known: {', '.join(known)} "
                f"(and {', '.join(OTHER_ENV)}, {', '.join(p + '*' for p in OTHER_ENV_PREFIXES)})"
            )
        name = key[len("TEACHBOT_") :].lower()
        top = getattr(settings, name, None)
        if name in {f.name for f in fields(settings)} and not hasattr(top, "__dataclass_fields__"):
            value = _coerce(raw, top, key)
            _check_value("", name, value, key)
            settings = replace(settings, **{name: value})
            continue
        for f in fields(settings):
            section = getattr(settings, f.name)
            prefix = f.name + "_"
            if hasattr(section, "__dataclass_fields__") and name.startswith(prefix):
                option = name[len(prefix) :]
                if hasattr(section, option):
                    value = _check_type(_coerce(raw, getattr(section, option), key),
                                        getattr(section, option), key)
                    _check_value(f.name, option, value, key)
                    settings = replace(settings, **{f.name: replace(section, **{option: value})})
                    break
    return settings


def load_settings(
    path: str | os.PathLike[str] | None = None,
    *,
    environ: Mapping[str, str] | None = None,
) -> Settings:
    """Build settings from defaults, an optional TOML file, then the environment.

    Parameters
    ----------
    path : path-like, optional
        A TOML file with sections ``[vision]``, ``[knowledge]``, ``[sim]``,
        ``[grip]``, ``[views]``, ``[point]``, ``[track]``, ``[drive]``, ``[learning]``,
        ``[qlearning]`` and top-level keys such as ``data_dir``.
    environ : mapping, optional
        Environment to read ``TEACHBOT_*`` overrides from (default: none, so
        tests are hermetic; the CLI passes ``os.environ``). Its
        ``XDG_DATA_HOME`` / ``HOME`` also place the default memory.

    Raises
    ------
    ValueError
        An unreadable or invalid file, an unknown key or ``TEACHBOT_*``
        variable, a value of the wrong type or out of range: the message says
        what was wrong and what is accepted.
    """
    env = environ or {}
    settings = Settings()
    if environ is not None:
        settings = replace(
            settings, knowledge=replace(settings.knowledge, db_url=default_db_url(environ))
        )
    if path is not None:
        try:
            text = Path(path).read_text(encoding="utf-8")
        except OSError as exc:
            raise ValueError(f"cannot read settings file {path}: {exc.strerror or exc}") from exc
        except UnicodeDecodeError:
            raise ValueError(f"settings file {path} is not UTF-8 text") from None
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise ValueError(f"settings file {path} is not valid TOML: {exc}") from exc
        data = {k: v for k, v in data.items() if k not in OTHER_SECTIONS}
        top = {k: v for k, v in data.items() if not isinstance(v, dict)}
        settings = _merge(settings, top, str(path))
        for name, values in data.items():
            if isinstance(values, dict):
                section = getattr(settings, name, None)
                if not hasattr(section, "__dataclass_fields__"):
                    sections = [f.name for f in fields(settings)
                                if hasattr(getattr(settings, f.name), "__dataclass_fields__")]
                    raise ValueError(
                        f"unknown settings section [{name}] in {path}; known: {sorted(sections)}"
                    )
                settings = replace(
                    settings, **{name: _merge(section, values, f"{path}", name)}
                )
    return _apply_environment(settings, env)
