"""The LSC-series (LewanSoul / Hiwonder LSC-6, LSC-16, LSC-32) servo controller
serial protocol over pyserial.

Every frame is ``0x55 0x55 LENGTH CMD PARAMS...`` where LENGTH counts itself,
CMD and the parameters (``len(params) + 2``); 16-bit values are little-endian.
Commands used here (after the LSC communication protocol; a public summary of
the command table is in github.com/ccourson/LewanSoul-xArm,
``CommandExplorer_TestBench/README.md``):

=====================  ====  =====================================  ======================
command                CMD   parameters                             reply
=====================  ====  =====================================  ======================
SERVO_MOVE             3     n, time_ms (u16), n x (id, pulse u16)  none
GET_BATTERY_VOLTAGE    15    none                                   millivolts (u16)
MULT_SERVO_UNLOAD      20    n, n x id                              none
MULT_SERVO_POS_READ    21    n, n x id                              n, n x (id, pulse u16)
=====================  ====  =====================================  ======================

Pulses are 500..2500 (microseconds of the PWM servo signal; 1500 is centre).
The board answers at 9600 baud.
"""

from __future__ import annotations

import struct
import time
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from teachbot.robot.hardware.errors import HardwareError

HEADER = b"\x55\x55"
SERVO_MOVE = 3
GET_BATTERY_VOLTAGE = 15
MULT_SERVO_UNLOAD = 20
MULT_SERVO_POS_READ = 21
PULSE_MIN, PULSE_MAX = 500, 2500
TIME_MAX_MS = 30000


def frame(cmd: int, params: bytes = b"") -> bytes:
    """One protocol frame: header, length, command, parameters."""
    if not 0 <= cmd <= 255 or len(params) > 253:
        raise ValueError(f"command must be a byte and params at most 253 bytes; got {cmd}, "
                         f"{len(params)} bytes")
    return HEADER + bytes([len(params) + 2, cmd]) + bytes(params)


def move_frame(pulses: Mapping[int, int], time_ms: int) -> bytes:
    """SERVO_MOVE: every servo ``id -> pulse`` reaches its pulse in ``time_ms``.

    Raises
    ------
    ValueError
        For no servos, an id outside 0..31 (LSC-32 has 32 channels), a pulse
        outside 500..2500 or a time outside 0..30000 ms.
    """
    if not pulses:
        raise ValueError("a move needs at least one servo")
    if not 0 <= int(time_ms) <= TIME_MAX_MS:
        raise ValueError(f"move time must be 0..{TIME_MAX_MS} ms, got {time_ms}")
    params = bytearray([len(pulses)]) + struct.pack("<H", int(time_ms))
    for sid, pulse in pulses.items():
        if not 0 <= int(sid) <= 31:
            raise ValueError(f"servo id must be 0..31, got {sid}")
        if not PULSE_MIN <= int(pulse) <= PULSE_MAX:
            raise ValueError(f"servo {sid}: pulse must be {PULSE_MIN}..{PULSE_MAX}, got {pulse}")
        params += bytes([int(sid)]) + struct.pack("<H", int(pulse))
    return frame(SERVO_MOVE, bytes(params))


def ids_frame(cmd: int, ids: Sequence[int]) -> bytes:
    """A frame of ``n, ids...`` (position read, unload)."""
    if not ids or any(not 0 <= int(i) <= 31 for i in ids):
        raise ValueError(f"servo ids must be a non-empty list of 0..31, got {list(ids)}")
    return frame(cmd, bytes([len(ids), *[int(i) for i in ids]]))


class FrameReader:
    """Pulls whole frames out of a byte stream, skipping garbage before a header.

    Parameters
    ----------
    read : callable
        ``read(n) -> bytes``, returning fewer (or none) on a timeout (pyserial's ``read``).
    """

    def __init__(self, read: Callable[[int], bytes]) -> None:
        self._read = read
        self.skipped = 0

    def next(self, deadline: float) -> tuple[int, bytes] | None:
        """The next ``(cmd, params)`` before ``deadline`` (``time.monotonic``), or None."""
        window = b""
        while time.monotonic() < deadline:
            byte = self._read(1)
            if not byte:
                continue
            window = (window + byte)[-2:]
            if window != HEADER:
                self.skipped += 1
                continue
            head = self._exactly(2, deadline)
            if head is None:
                return None
            length, cmd = head[0], head[1]
            if length < 2:  # not a frame after all: look for the next header
                self.skipped += 2
                window = b""
                continue
            params = self._exactly(length - 2, deadline)
            return None if params is None else (cmd, params)
        return None

    def _exactly(self, n: int, deadline: float) -> bytes | None:
        out = b""
        while len(out) < n and time.monotonic() < deadline:
            out += self._read(n - len(out))
        return out if len(out) == n else None


def open_serial(port: str, baud: int, timeout: float, what: str) -> Any:
    """Open ``port`` with pyserial; HardwareError names the port and the part."""
    if not port:
        raise HardwareError(f"no serial port set for the {what}")
    try:
        import serial
    except ImportError as exc:
        raise HardwareError(
            f"the {what} needs pyserial: pip install 'teachbot[hardware]'") from exc
    try:
        return serial.Serial(port, baudrate=baud, timeout=min(timeout, 0.05))
    except (serial.SerialException, OSError, ValueError) as exc:
        raise HardwareError(f"the {what} on {port!r} cannot be opened: {exc}; is it plugged "
                            "in, is the port right, and may this user open it (dialout)?") from exc


class LscBoard:
    """An LSC-series servo controller on a serial port.

    Parameters
    ----------
    port : str
        ``/dev/ttyUSB0``, ``COM3``...
    baud : int
    timeout_s : float
        Longest wait for a reply.
    serial_port : object, optional
        An open pyserial-like port (``write``, ``read``, ``reset_input_buffer``,
        ``close``) instead of opening ``port``.
    """

    def __init__(self, port: str, *, baud: int = 9600, timeout_s: float = 0.3,
                 serial_port: Any = None) -> None:
        self.port_name = port
        self.timeout_s = float(timeout_s)
        self.serial = serial_port or open_serial(port, baud, timeout_s, "LSC servo board")
        self.reader = FrameReader(self.serial.read)

    def _send(self, data: bytes) -> None:
        try:
            self.serial.write(data)
            self.serial.flush()
        except OSError as exc:
            raise HardwareError(f"LSC servo board on {self.port_name!r}: write failed: "
                                f"{exc}") from exc

    def _ask(self, data: bytes, cmd: int) -> bytes:
        self.serial.reset_input_buffer()  # an old late reply must not answer this question
        self._send(data)
        deadline = time.monotonic() + self.timeout_s
        while True:
            got = self.reader.next(deadline)
            if got is None:
                raise HardwareError(
                    f"LSC servo board on {self.port_name!r} gave no (whole) reply to command "
                    f"{cmd} within {self.timeout_s:g} s; is it powered and at 9600 baud?")
            if got[0] == cmd:
                return got[1]

    def move(self, pulses: Mapping[int, int], time_ms: int) -> None:
        """Send SERVO_MOVE (checked by :func:`move_frame`)."""
        self._send(move_frame(pulses, time_ms))

    def unload(self, ids: Sequence[int]) -> None:
        """Switch the servos' torque off (MULT_SERVO_UNLOAD)."""
        self._send(ids_frame(MULT_SERVO_UNLOAD, ids))

    def battery_voltage(self) -> float:
        """Battery voltage in volts."""
        params = self._ask(frame(GET_BATTERY_VOLTAGE), GET_BATTERY_VOLTAGE)
        if len(params) != 2:
            raise HardwareError(f"LSC servo board on {self.port_name!r}: battery reply has "
                                f"{len(params)} bytes, expected 2")
        return struct.unpack("<H", params)[0] / 1000.0

    def positions(self, ids: Sequence[int]) -> dict[int, int]:
        """Pulses the servos ``ids`` report (MULT_SERVO_POS_READ).

        Raises
        ------
        HardwareError
            On no reply, a reply of the wrong size or one missing a servo asked for.
        """
        params = self._ask(ids_frame(MULT_SERVO_POS_READ, ids), MULT_SERVO_POS_READ)
        if not params or len(params) != 1 + 3 * params[0]:
            raise HardwareError(f"LSC servo board on {self.port_name!r}: position reply of "
                                f"{len(params)} bytes does not match its count")
        out = {}
        for i in range(params[0]):
            sid, pulse = params[1 + 3 * i], struct.unpack("<H", params[2 + 3 * i:4 + 3 * i])[0]
            out[sid] = pulse
        missing = sorted(set(int(i) for i in ids) - set(out))
        if missing:
            raise HardwareError(f"LSC servo board on {self.port_name!r} did not report "
                                f"servo(s) {missing}")
        return out

    def close(self) -> None:
        self.serial.close()
