"""Figures for docs/evaluation/hardware.md, on emulated boards and synthetic views:
``python -m teachbot.robot.hardware.measure`` (about 20 s).

* calibration: focal length recovered from synthetic chessboard views; the
  camera of the tests (f = 520 px) is the tuned case, three other cameras are
  held out;
* the arm's PID on read-back positions against sagging servos (sag 25 pulses
  tuned, 10 and 45 held out);
* the base watchdog: time from the last line to the motors stopping (emulator);
* the camera scene over an MJPEG stream: how long a dead stream shows objects,
  and how long reconnection takes.
"""

from __future__ import annotations

import json
import time

import numpy as np

from teachbot.robot.hardware import lsc
from teachbot.robot.hardware.arm import ServoArm
from teachbot.robot.hardware.base_link import BaseLink
from teachbot.robot.hardware.calibration import calibrate_chessboard
from teachbot.robot.hardware.emulator import BaseEmulator, LscEmulator
from teachbot.robot.hardware.settings import ArmSettings


def synthetic_views(k: np.ndarray, poses, size=(640, 480), pattern=(9, 6), square=0.025):
    """Chessboard views through a pinhole camera ``k`` at ``poses`` (rx, ry, tz)."""
    import cv2

    cols, rows = pattern[0] + 1, pattern[1] + 1
    px = 40
    tex = np.kron((np.indices((rows, cols)).sum(0) % 2) * 255, np.ones((px, px))).astype(np.uint8)
    tex = cv2.copyMakeBorder(tex, px, px, px, px, cv2.BORDER_CONSTANT, value=255)
    metres = np.array([[square / px, 0, -square], [0, square / px, -square], [0, 0, 1]])
    out = []
    for rx, ry, tz in poses:
        r, _ = cv2.Rodrigues(np.array([rx, ry, 0.1]))
        h = k @ np.column_stack([r[:, 0], r[:, 1], [-0.1, -0.07, tz]]) @ metres
        out.append(cv2.cvtColor(cv2.warpPerspective(tex, h, size, borderValue=128),
                                cv2.COLOR_GRAY2RGB))
    return out


POSES = [(0.0, 0.0, 0.5), (0.4, 0.0, 0.55), (0.0, 0.45, 0.5), (-0.35, 0.3, 0.6),
         (0.3, -0.4, 0.55), (-0.2, -0.2, 0.45)]


def calibration_figures() -> dict:
    out = {}
    for name, f, cx, cy, dist in [("tuned f=520", 520.0, 320.0, 240.0, 0.5),
                                  ("held-out f=400", 400.0, 316.0, 244.0, 0.45),
                                  ("held-out f=700", 700.0, 330.0, 236.0, 0.7),
                                  ("held-out f=900", 900.0, 320.0, 240.0, 0.9)]:
        k = np.array([[f, 0, cx], [0, f, cy], [0, 0, 1]])
        poses = [(rx, ry, tz * dist / 0.5) for rx, ry, tz in POSES]
        cal = calibrate_chessboard(synthetic_views(k, poses))
        out[name] = {"fx_error_pct": round(100 * abs(cal.fx - f) / f, 2),
                     "fy_error_pct": round(100 * abs(cal.fy - f) / f, 2),
                     "rms_px": round(cal.rms, 3), "views": cal.views}
    return out


def pid_figures() -> dict:
    out = {}
    for name, sag in [("tuned sag=25", 25), ("held-out sag=10", 10), ("held-out sag=45", 45)]:
        with LscEmulator(sag=sag) as emu:
            board = lsc.LscBoard(emu.port, timeout_s=0.5)
            arm = ServoArm(board, ArmSettings(max_speed=5.0))
            target = {"shoulder": 0.5, "elbow": -0.3, "wrist": 0.2}
            arm.move(target, current=dict.fromkeys(target, 0.0))
            time.sleep(0.2)
            before = max(abs(target[n] - a) for n, a in arm.read().items() if n in target)
            t0 = time.monotonic()
            errors = arm.settle(target, cycles=30, dt=0.05, tolerance=0.005)
            after = max(abs(e) for e in errors.values())
            out[name] = {"open_loop_error_rad": round(before, 4),
                         "closed_loop_error_rad": round(after, 4),
                         "settle_s": round(time.monotonic() - t0, 2)}
            t0 = time.monotonic()
            for _ in range(20):
                board.positions([1, 2, 3, 4, 5])
            out[name]["position_read_ms_pty"] = round((time.monotonic() - t0) / 20 * 1000, 2)
            board.close()
    return out


def watchdog_figures(trials: int = 5) -> dict:
    stops = []
    with BaseEmulator(watchdog_ms=500) as emu:
        link = BaseLink(emu.port, timeout_s=0.5)
        for _ in range(trials):
            link.motors(120, 120)
            t0 = time.monotonic()
            while emu.pwm != (0, 0):
                time.sleep(0.005)
            stops.append((time.monotonic() - t0) * 1000)
        link.close()
    return {"period_ms": 500, "stop_after_ms_min": round(min(stops)),
            "stop_after_ms_max": round(max(stops)), "trials": trials}


def stream_figures(stale_s: float = 0.5) -> dict:
    """The grabber over a real MJPEG stream: frame age, how long a dead stream
    still counts as live (the camera scene empties the view once the newest frame
    is older than ``stale_s``) and how long reconnection takes once it is back."""
    from teachbot.robot.hardware.camera import Camera
    from teachbot.robot.hardware.settings import CameraSettings

    server = _server()
    url = server.start()
    camera = Camera(CameraSettings(device=url, reconnect_s=0.2)).start()
    first = camera.latest(timeout=5.0).seq
    ages = []
    for _ in range(20):
        ages.append(camera.age() * 1000)
        time.sleep(0.013)
    server.stop()
    t0 = time.monotonic()
    while camera.age() <= stale_s:
        time.sleep(0.02)
    dead = time.monotonic() - t0
    server.start()
    t0 = time.monotonic()
    while camera.age() > stale_s:
        time.sleep(0.02)
    back = time.monotonic() - t0
    camera.close()
    server.stop()
    return {"stream_fps": 25, "latest_frame_age_ms_mean": round(float(np.mean(ages)), 1),
            "first_seq": first, "dead_stream_shows_objects_s": round(dead, 2),
            "stale_s": stale_s, "reconnect_s_after_restart": round(back, 2),
            "reconnect_pause_s": 0.2}


def _server():
    import threading
    from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

    import cv2

    img = np.full((120, 160, 3), 170, np.uint8)
    cv2.circle(img, (80, 60), 25, (0, 0, 220), -1)
    jpg = cv2.imencode(".jpg", img)[1].tobytes()

    class Server:
        port = 0

        def start(self) -> str:
            stop = self.stopped = threading.Event()

            class Stream(BaseHTTPRequestHandler):
                def log_message(self, *args):
                    pass

                def do_GET(self):
                    self.send_response(200)
                    self.send_header("Content-Type", "multipart/x-mixed-replace; boundary=f")
                    self.end_headers()
                    try:
                        while not stop.is_set():
                            self.wfile.write(b"--f\r\nContent-Type: image/jpeg\r\n"
                                             b"Content-Length: %d\r\n\r\n" % len(jpg)
                                             + jpg + b"\r\n")
                            time.sleep(0.04)
                    except OSError:
                        pass

            self.srv = ThreadingHTTPServer(("127.0.0.1", self.port), Stream)
            self.port = self.srv.server_address[1]
            threading.Thread(target=self.srv.serve_forever, daemon=True).start()
            return f"http://127.0.0.1:{self.port}/s.mjpg"

        def stop(self) -> None:
            self.stopped.set()
            self.srv.shutdown()
            self.srv.server_close()

    return Server()


def main() -> None:
    figures = {"calibration": calibration_figures(), "pid": pid_figures(),
               "watchdog": watchdog_figures(), "stream": stream_figures()}
    print(json.dumps(figures, indent=2))


if __name__ == "__main__":
    main()
