"""Device emulators on a pseudo-terminal, for testing the drivers through the
real pyserial path without a board: an LSC servo controller and the base
microcontroller of ``firmware/teachbot_base`` (same line protocol, same
watchdog).

Each emulator owns the master side of a pty; the driver opens ``emulator.port``
(the slave, e.g. ``/dev/pts/5``) with pyserial. ``mode`` makes replies
misbehave: ``"garbled"`` (noise before the reply, which a driver must skip),
``"corrupt"`` (a byte of the reply changed: the length of an LSC frame, a
digit of a line), ``"short"`` (the reply cut off), ``"delayed"`` (late by
``delay_s``) or ``"silent"``.
"""

from __future__ import annotations

import os
import select
import struct
import threading
import time

from teachbot.robot.hardware import lsc

MODES = ("ok", "garbled", "corrupt", "short", "delayed", "silent")


class PtyDevice:
    """A thread answering bytes written to a pseudo-terminal."""

    def __init__(self, *, mode: str = "ok", delay_s: float = 0.5) -> None:
        if mode not in MODES:
            raise ValueError(f"mode must be one of {MODES}, got {mode!r}")
        self.mode = mode
        self.delay_s = float(delay_s)
        self.master, self._slave = os.openpty()
        self.port = os.ttyname(self._slave)
        self.received = bytearray()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True, name="pty-device")

    def start(self) -> PtyDevice:
        self._thread.start()
        return self

    def _run(self) -> None:
        while not self._stop.is_set():
            ready, _, _ = select.select([self.master], [], [], 0.02)
            if ready:
                try:
                    data = os.read(self.master, 1024)
                except OSError:
                    return
                self.received += data
                self.feed(data)
            self.tick()

    def feed(self, data: bytes) -> None:
        """Bytes from the driver (subclasses parse them)."""

    def tick(self) -> None:
        """Called about every 20 ms (timers)."""

    def reply(self, data: bytes) -> None:
        """Send ``data`` back, misbehaving as ``mode`` says."""
        if self.mode == "silent":
            return
        if self.mode == "short":
            data = data[: max(1, len(data) // 2)]
        elif self.mode == "garbled":
            data = b"\x00\xff\x55\x13#?\r\n" + data
        elif self.mode == "corrupt" and len(data) > 3:
            at = 2 if data.startswith(lsc.HEADER) else len(data) - 2
            wrong = (data[at] + 1) % 256 if at == 2 else ord("x")
            data = data[:at] + bytes([wrong]) + data[at + 1:]
        elif self.mode == "delayed":
            time.sleep(self.delay_s)
        os.write(self.master, data)

    def close(self) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout=2.0)
        for fd in (self.master, self._slave):
            try:
                os.close(fd)
            except OSError:
                pass

    def __enter__(self) -> PtyDevice:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.close()


class LscEmulator(PtyDevice):
    """An LSC board: servos move linearly to their targets in the commanded time,
    battery at ``millivolts``; ``sag`` pulses are lost under load on every servo
    (what the PID loop corrects)."""

    def __init__(self, *, servos: int = 8, millivolts: int = 7400, sag: int = 0,
                 mode: str = "ok", delay_s: float = 0.5) -> None:
        super().__init__(mode=mode, delay_s=delay_s)
        self.millivolts = millivolts
        self.sag = sag
        self._moves = {i: (1500.0, 1500.0, 0.0, 0.0) for i in range(servos)}  # from, to, t0, T
        self.frames: list[tuple[int, bytes]] = []
        self._buf = bytearray()

    def position(self, sid: int) -> int:
        start, end, t0, dur = self._moves[sid]
        share = 1.0 if dur <= 0 else min(1.0, (time.monotonic() - t0) / dur)
        return round(start + (end - start) * share - self.sag)

    def feed(self, data: bytes) -> None:
        self._buf += data
        while True:
            at = self._buf.find(lsc.HEADER)
            if at < 0 or len(self._buf) < at + 4:
                return
            length = self._buf[at + 2]
            if len(self._buf) < at + 2 + length:
                return
            cmd, params = self._buf[at + 3], bytes(self._buf[at + 4: at + 2 + length])
            del self._buf[: at + 2 + length]
            self.frames.append((cmd, params))
            self._handle(cmd, params)

    def _handle(self, cmd: int, params: bytes) -> None:
        if cmd == lsc.SERVO_MOVE:
            n, ms = params[0], struct.unpack("<H", params[1:3])[0]
            for i in range(n):
                sid = params[3 + 3 * i]
                pulse = struct.unpack("<H", params[4 + 3 * i: 6 + 3 * i])[0]
                if sid in self._moves:
                    now = self.position(sid) + self.sag
                    self._moves[sid] = (float(now), float(pulse), time.monotonic(), ms / 1000.0)
        elif cmd == lsc.GET_BATTERY_VOLTAGE:
            self.reply(lsc.frame(cmd, struct.pack("<H", self.millivolts)))
        elif cmd == lsc.MULT_SERVO_POS_READ:
            ids = [i for i in params[1: 1 + params[0]] if i in self._moves]
            body = bytes([len(ids)]) + b"".join(
                bytes([i]) + struct.pack("<H", self.position(i)) for i in ids)
            self.reply(lsc.frame(cmd, body))


class BaseEmulator(PtyDevice):
    """The base microcontroller of ``firmware/teachbot_base`` (its line protocol
    and its watchdog), with a range in cm and a light level 0..1023."""

    def __init__(self, *, range_cm: float = 42.0, light: int = 600, watchdog_ms: int = 500,
                 mode: str = "ok", delay_s: float = 0.5) -> None:
        super().__init__(mode=mode, delay_s=delay_s)
        self.range_cm = range_cm
        self.light = light
        self.watchdog_ms = watchdog_ms
        self.pwm = (0, 0)
        self.lamp = False
        self.watchdog_trips = 0
        self._last = time.monotonic()
        self._line = bytearray()
        self.lines: list[str] = []

    def feed(self, data: bytes) -> None:
        self._line += data
        while b"\n" in self._line:
            raw, _, rest = bytes(self._line).partition(b"\n")
            self._line = bytearray(rest)
            line = raw.decode("ascii", "replace").strip()
            if line:
                self.lines.append(line)
                self._last = time.monotonic()
                self.reply((self._answer(line) + "\n").encode("ascii"))

    def _answer(self, line: str) -> str:
        words = line.split()
        cmd, args = words[0].upper(), words[1:]
        try:
            if cmd == "PING" and not args:
                return "OK PING teachbot_base 1"
            if cmd == "M" and len(args) == 2:
                left, right = (max(-255, min(255, int(a))) for a in args)
                self.pwm = (left, right)
                return f"OK M {left} {right}"
            if cmd == "S" and not args:
                self.pwm = (0, 0)
                return "OK S"
            if cmd == "R" and not args:
                return f"OK R {self.range_cm:.1f}" if self.range_cm >= 0 else "ERR R no_echo"
            if cmd == "L" and not args:
                return f"OK L {self.light}"
            if cmd == "LED" and len(args) == 1 and args[0] in ("0", "1"):
                self.lamp = args[0] == "1"
                return f"OK LED {args[0]}"
            if cmd == "W" and len(args) == 1:
                self.watchdog_ms = max(100, min(5000, int(args[0])))
                return f"OK W {self.watchdog_ms}"
        except ValueError:
            pass
        return f"ERR {cmd} bad_command"

    def tick(self) -> None:
        if self.pwm != (0, 0) and (time.monotonic() - self._last) * 1000 > self.watchdog_ms:
            self.pwm = (0, 0)
            self.watchdog_trips += 1
