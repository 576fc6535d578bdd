"""teachbot.robot.hardware: real parts behind the ``Robot`` interface.

* :mod:`.camera` -- a ``cv2.VideoCapture`` grabber (latest frame, reconnection);
  :mod:`.calibration` -- chessboard calibration for the geometry step;
* :mod:`.lsc` -- the LSC-series servo board protocol; :mod:`.arm` -- joint
  angles <-> pulses, limits, speed limit, PID on read-back positions;
* :mod:`.base_link` -- the line protocol of ``firmware/teachbot_base``
  (L298N motors, HC-SR04 range, light sensor and lamp, watchdog);
* :mod:`.robot` -- ``HardwareRobot``; :mod:`.settings` -- one dataclass per part;
* :mod:`.emulator` -- the boards emulated on a pseudo-terminal (for tests);
* :mod:`.measure` -- the figures of docs/evaluation/hardware.md.

See docs/HARDWARE.md for wiring and configuration.
"""
