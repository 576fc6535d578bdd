"""The wheeled base and its sensors behind a microcontroller
(``firmware/teachbot_base/teachbot_base.ino``): a line protocol over serial.

One ASCII command a line (``\\n``); the board answers each with one line that
starts ``OK <CMD>`` or ``ERR <CMD> <reason>``:

==================  ===================================  =================================
command             meaning                              reply
==================  ===================================  =================================
``PING``            who are you                          ``OK PING teachbot_base <version>``
``M <l> <r>``       L298N PWM of each side, -255..255    ``OK M <l> <r>`` (as clamped)
``S``               stop both motors                     ``OK S``
``R``               HC-SR04 range                        ``OK R <cm>`` / ``ERR R no_echo``
``L``               light sensor, 0..1023                ``OK L <level>``
``LED <0|1>``       lamp off / on                        ``OK LED <0|1>``
``W <ms>``          watchdog period, 100..5000 ms        ``OK W <ms>``
==================  ===================================  =================================

The watchdog stops the motors when no line arrives for its period, so a
crashed host or a pulled cable never leaves the robot driving: a host that
drives keeps sending ``M`` (at least every period / 2).
"""

from __future__ import annotations

import time
from typing import Any

from teachbot.robot.hardware.errors import HardwareError
from teachbot.robot.hardware.lsc import open_serial

PWM_MAX = 255


def lamp_decision(level: float, lamp_on: bool, *, dark_below: float = 0.25,
                  bright_above: float = 0.40) -> bool:
    """Whether the lamp should be on for a light ``level`` in [0, 1] (the light
    sensor, or the mean brightness of the image): seed 001 §IV.C turns the LEDs
    on in the dark. Hysteresis between the two thresholds keeps it from flickering."""
    if dark_below >= bright_above:
        raise ValueError(f"dark_below ({dark_below}) must be under bright_above ({bright_above})")
    if level < dark_below:
        return True
    if level > bright_above:
        return False
    return lamp_on


class BaseLink:
    """The base microcontroller on a serial port.

    Parameters
    ----------
    port : str
    baud : int
    timeout_s : float
        Longest wait for a reply line.
    serial_port : object, optional
        An open pyserial-like port instead of opening ``port``.
    """

    def __init__(self, port: str, *, baud: int = 115200, timeout_s: float = 0.3,
                 serial_port: Any = None) -> None:
        self.port_name = port
        self.timeout_s = float(timeout_s)
        self.serial = serial_port or open_serial(port, baud, timeout_s, "base microcontroller")
        self.noise_lines = 0
        self._pending = b""

    def _line(self, deadline: float) -> str | None:
        while time.monotonic() < deadline:
            if b"\n" in self._pending:
                raw, _, self._pending = self._pending.partition(b"\n")
                return raw.decode("ascii", "replace").strip()
            self._pending += self.serial.read(max(1, self.serial.in_waiting or 1))
        return None

    def ask(self, line: str) -> list[str]:
        """Send one command line; the words of its reply after ``OK <CMD>``.

        Raises
        ------
        HardwareError
            On no reply within the timeout, or an ``ERR`` reply (both name the port).
        """
        cmd = line.split()[0].upper()
        self.serial.reset_input_buffer()  # a late reply must not answer this line
        self._pending = b""
        try:
            self.serial.write((line + "\n").encode("ascii"))
            self.serial.flush()
        except OSError as exc:
            raise HardwareError(f"base microcontroller on {self.port_name!r}: write failed: "
                                f"{exc}") from exc
        deadline = time.monotonic() + self.timeout_s
        while True:
            reply = self._line(deadline)
            if reply is None:
                raise HardwareError(
                    f"base microcontroller on {self.port_name!r} gave no reply to {line!r} "
                    f"within {self.timeout_s:g} s; is the teachbot_base sketch flashed and the "
                    "baud rate right?")
            words = reply.split()
            if len(words) >= 2 and words[0] in ("OK", "ERR") and words[1] == cmd:
                if words[0] == "ERR":
                    raise HardwareError(f"base microcontroller on {self.port_name!r} refused "
                                        f"{line!r}: {' '.join(words[2:]) or 'error'}")
                return words[2:]
            self.noise_lines += 1  # a boot banner or line noise: skip it

    def _number(self, line: str, words: list[str], index: int = 0) -> float:
        try:
            return float(words[index])
        except (IndexError, ValueError) as exc:
            raise HardwareError(f"base microcontroller on {self.port_name!r}: reply to "
                                f"{line!r} is not a number: {words}") from exc

    def ping(self) -> str:
        """The firmware's name and version."""
        words = self.ask("PING")
        if not words or words[0] != "teachbot_base":
            raise HardwareError(f"{self.port_name!r} answers PING with {words}: not teachbot_base")
        return " ".join(words)

    def motors(self, left: int, right: int) -> tuple[int, int]:
        """PWM of each side (clamped to -255..255 here, before sending); as applied."""
        left = max(-PWM_MAX, min(PWM_MAX, int(left)))
        right = max(-PWM_MAX, min(PWM_MAX, int(right)))
        line = f"M {left} {right}"
        words = self.ask(line)
        return int(self._number(line, words, 0)), int(self._number(line, words, 1))

    def stop(self) -> None:
        self.ask("S")

    def range_m(self) -> float | None:
        """HC-SR04 range in metres, None when no echo came back (nothing within ~4 m)."""
        try:
            words = self.ask("R")
        except HardwareError as exc:
            if "no_echo" in str(exc):
                return None
            raise
        return self._number("R", words) / 100.0

    def light(self) -> float:
        """Light sensor level in [0, 1]."""
        return min(max(self._number("L", self.ask("L")) / 1023.0, 0.0), 1.0)

    def lamp(self, on: bool) -> None:
        self.ask(f"LED {1 if on else 0}")

    def watchdog(self, ms: int) -> int:
        """Set the watchdog period (100..5000 ms); the period the board took."""
        return int(self._number("W", self.ask(f"W {int(ms)}")))

    def close(self) -> None:
        self.serial.close()
