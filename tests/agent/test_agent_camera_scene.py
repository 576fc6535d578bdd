"""The camera scene on video files it never saw before: coloured objects the
dialogue describes and learns, honest "no arm" replies, a stream that stops."""

from __future__ import annotations

import time
from pathlib import Path

import cv2
import numpy as np
import pytest

from teachbot.agent.camera_scene import (
    CameraPerception,
    camera_settings_for,
    open_camera_scene,
)
from teachbot.agent.controller import Controller
from teachbot.knowledge.store import KnowledgeStore
from teachbot.robot.hardware.camera import Camera, CameraError
from teachbot.robot.hardware.settings import CameraSettings


def write_video(path: Path, frames: int = 12, fps: float = 10.0, codec: str = "mp4v") -> Path:
    """A video of a grey table with a red disc and a blue square drifting right (BGR)."""
    out = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*codec), fps, (320, 240))
    assert out.isOpened(), "OpenCV cannot write test videos here"
    for i in range(frames):
        img = np.full((240, 320, 3), 170, np.uint8)
        cv2.circle(img, (80 + i, 120), 30, (0, 0, 220), -1)
        cv2.rectangle(img, (190 + i, 90), (250 + i, 150), (220, 0, 0), -1)
        out.write(img)
    out.release()
    return path


@pytest.fixture
def video(tmp_path: Path) -> Path:
    return write_video(tmp_path / "table.mp4")


def test_spec_forms():
    assert camera_settings_for("camera").device == "0"
    assert camera_settings_for("camera:2").device == "2"
    assert camera_settings_for("camera:http://h/s.mjpg").device == "http://h/s.mjpg"
    for bad in ("cam", "camera:", "video:0"):
        with pytest.raises(ValueError, match="camera scene is"):
            camera_settings_for(bad)


def test_absent_device_is_named(tmp_path: Path):
    with pytest.raises(ValueError, match="no such video file"):
        open_camera_scene(f"camera:{tmp_path / 'none.mp4'}")
    with pytest.raises(ValueError, match="'97' cannot be opened"):
        open_camera_scene("camera:97")


def test_video_objects_and_dialogue(video: Path):
    perception, motion, closers = open_camera_scene(f"camera:{video}")
    try:
        seen = perception.visible_objects()
        colours = sorted(o.colour for o in seen)
        assert colours == ["blue", "red"], colours
        red = next(o for o in seen if o.colour == "red")
        assert red.position[0] < 0.5
        assert perception.problem is None
        frame = perception.frame()
        assert frame.rgb.shape == (240, 320, 3) and frame.intrinsics.fx > 0
        assert perception.current_rgb() is not None
        assert 0.6 < perception.light_level() < 0.75  # grey 170 table, bright discs
        store = KnowledgeStore("sqlite://")
        with Controller(store, perception, motion=motion) as controller:
            said = controller.respond("describe what you see").reply.lower()
            assert "red" in said and "blue" in said, said
            assert controller.respond("this is a red ball").state == "teach_confirm"
            assert controller.respond("yes").learned
            asked = controller.respond("what is this red object?").reply.lower()
            assert "ball" in asked, asked
            result = motion.fetch(red)
            assert not result.ok and result.cause == "no_arm"
            reply = controller.respond("fetch the red ball").reply.lower()
            assert "arm" in reply, reply
    finally:
        for close in closers:
            close()


def test_grabber_hands_out_latest_and_ends(tmp_path: Path):
    path = write_video(tmp_path / "short.avi", frames=6, fps=30.0, codec="MJPG")
    with Camera(CameraSettings(device=str(path))) as cam:
        first = cam.latest(timeout=2.0)
        deadline = time.monotonic() + 3.0
        while cam.status != "ended" and time.monotonic() < deadline:
            time.sleep(0.02)
        assert cam.status == "ended"
        last = cam.latest()
        assert first.seq >= 1 and last.seq == 6  # every frame of the file, the last kept


class _DroppingCapture:
    """A capture that gives ``n`` frames and then fails, like a pulled USB cable."""

    def __init__(self, n: int) -> None:
        self.n = n

    def isOpened(self) -> bool:  # OpenCV's name
        return True

    def get(self, prop: int) -> float:
        return 50.0

    def read(self):
        if self.n <= 0:
            return False, None
        self.n -= 1
        time.sleep(0.01)
        img = np.full((96, 128, 3), 170, np.uint8)
        cv2.circle(img, (64, 48), 20, (0, 0, 220), -1)
        return True, img

    def release(self) -> None:
        pass


def test_stream_stops_mid_conversation_and_reconnects():
    opens = []

    def opener(device, settings):
        opens.append(device)
        # the stream is gone for the second attempt, back for the third
        return None if len(opens) == 2 else _DroppingCapture(5)

    settings = CameraSettings(device="http://robot.local/stream.mjpg", reconnect_s=0.05)
    cam = Camera(settings, opener=opener).start()
    try:
        perception = CameraPerception(cam, stale_s=0.3)
        assert cam.latest(timeout=1.0).seq >= 1
        assert [o.colour for o in perception.visible_objects()] == ["red"]
        deadline = time.monotonic() + 3.0
        while cam.reconnects < 1 and time.monotonic() < deadline:
            time.sleep(0.02)
        assert cam.reconnects >= 1 and len(opens) >= 3
        # after the stream stops for good, the view empties and says why
        cam._open = lambda d, s: None
        deadline = time.monotonic() + 3.0
        while perception.visible_objects() or perception.problem is None:
            assert time.monotonic() < deadline, "the stale camera was never reported"
            time.sleep(0.05)
        assert "robot.local" in perception.problem and "no picture" in perception.problem
        store = KnowledgeStore("sqlite://")
        with Controller(store, perception) as controller:
            reply = controller.respond("what do you see?").reply
            assert "red" not in reply.lower()
    finally:
        cam.close()
    assert cam.status == "closed"


def test_no_first_frame_is_clear():
    cam = Camera(CameraSettings(device="rtsp://x/y"), opener=lambda d, s: None)
    with pytest.raises(CameraError, match="'rtsp://x/y' cannot be opened"):
        cam.start()


class _MjpegServer:
    """An MJPEG stream over HTTP (what an ESP32-CAM or a phone app serves), that
    can be stopped and started again on the same port."""

    def __init__(self) -> None:
        self.port = 0
        self._srv = None

    def start(self) -> str:
        import threading
        from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

        stop = threading.Event()
        img = np.full((120, 160, 3), 170, np.uint8)
        cv2.circle(img, (80, 60), 25, (0, 0, 220), -1)
        jpg = cv2.imencode(".jpg", img)[1].tobytes()

        class Stream(BaseHTTPRequestHandler):
            def log_message(self, *args):
                pass

            def do_GET(self):
                self.send_response(200)
                self.send_header("Content-Type", "multipart/x-mixed-replace; boundary=frame")
                self.end_headers()
                part = b"--frame\r\nContent-Type: image/jpeg\r\nContent-Length: %d\r\n\r\n"
                try:
                    while not stop.is_set():
                        self.wfile.write(part % len(jpg) + jpg + b"\r\n")
                        time.sleep(0.04)
                except OSError:
                    pass

        self._stop = stop
        self._srv = ThreadingHTTPServer(("127.0.0.1", self.port), Stream)
        self.port = self._srv.server_address[1]
        threading.Thread(target=self._srv.serve_forever, daemon=True).start()
        return f"http://127.0.0.1:{self.port}/stream.mjpg"

    def stop(self) -> None:
        self._stop.set()
        self._srv.shutdown()
        self._srv.server_close()


def test_real_stream_stops_mid_conversation_and_comes_back():
    from types import SimpleNamespace

    server = _MjpegServer()
    url = server.start()
    cfg = SimpleNamespace(camera=CameraSettings(reconnect_s=0.2, stale_s=0.5))
    perception, motion, closers = open_camera_scene(f"camera:{url}", cfg)
    try:
        with Controller(KnowledgeStore("sqlite://"), perception, motion=motion) as controller:
            assert "red" in controller.respond("describe what you see").reply.lower()
            server.stop()
            deadline = time.monotonic() + 5.0
            while perception.visible_objects():
                assert time.monotonic() < deadline, "a dead stream still shows objects"
                time.sleep(0.1)
            assert url in perception.problem
            assert "red" not in controller.respond("describe what you see").reply.lower()
            server.start()  # the stream comes back on the same address
            deadline = time.monotonic() + 5.0
            while not perception.visible_objects():
                assert time.monotonic() < deadline, "the camera never reconnected"
                time.sleep(0.1)
            assert perception.camera.reconnects >= 1 and perception.problem is None
            assert "red" in controller.respond("describe what you see").reply.lower()
    finally:
        for close in closers:
            close()
        server.stop()
