"""The MuJoCo-backed robot: :class:`SimWorld` implements :class:`~teachbot.robot.base.Robot`.

Physics
-------
* Arm joints (yaw, shoulder, elbow, wrist, roll) are servos matched to seed 001's
  plant ``G(s) = b / (s^2 + a s)`` with ``b = 400``, ``a = 50``: each joint has
  armature (reflected rotor inertia) ``A``, viscous damping ``a A`` and a motor
  (torque) actuator of gear ``b A`` whose control is the plant input ``u`` (a
  command voltage), so ``A q'' + a A q' = b A u`` is ``q/u = G(s)`` as long as
  the links' own inertia is small beside ``A`` (it is 1-3 % here) and gravity
  is compensated (the links are ``gravcomp`` bodies, like a servo holding its
  load).
* Modes of the arm: ``"pid"`` (default) runs the seed's servo loop,
  :class:`~teachbot.control.servo_loop.JointServoLoop` (one
  :mod:`teachbot.control.pid` controller per joint, positional or incremental
  form, the tuner's gains), at every 1 ms physics step against the joint
  targets; ``"pd"`` lets MuJoCo close the loop natively with a PD law on the
  plant input, ``u = Kp (target - q) - Kd q'`` (the earlier default, kept as a
  fallback; ``"servo"`` is its old name); ``"plant"`` leaves ``u`` to the
  caller (:meth:`SimWorld.set_plant_inputs`), to check the plant match.
* The gripper's two fingers are position servos with a force limit, so closing
  on an object squeezes it with at most that force.
* The base is an ideal differential drive: the commanded wheel speeds give a
  forward speed and turn rate, which velocity actuators on the base's planar
  joints follow in the heading's direction (no wheel slip). Odometry is the
  planar joints' state.

Ground truth (object poses, segmentation masks, boxes) is on
:attr:`SimWorld.truth`, for evaluation only.
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from teachbot.config import SimSettings
from teachbot.control.kinematics import ARM_JOINTS, ArmGeometry
from teachbot.control.servo_loop import JointServoLoop, ServoLoopConfig
from teachbot.robot.base import CameraIntrinsics, Frame, JointStates, Robot
from teachbot.robot.sim.gl import import_mujoco
from teachbot.robot.sim.scenes import PLACES, Scene, scene_mjcf
from teachbot.vision.geometry import Intrinsics

#: Rest pose: arm turned back over the base, out of the head camera's view.
STOW_POSE: dict[str, float] = {
    "yaw": math.pi,
    "shoulder": 0.5,
    "elbow": -0.8,
    "wrist": -1.27,
    "roll": 0.0,
}

#: Arm drive modes (see the module notes).
MODES = ("pid", "pd", "plant")

#: OpenGL camera axes (x right, y up, z backwards) to OpenCV axes (y down, z forwards).
_GL_TO_CV = np.diag([1.0, -1.0, -1.0])


@dataclass(frozen=True)
class ServoParams:
    """Servo plant and position loop of the arm joints.

    Attributes
    ----------
    plant_gain, plant_pole : float
        ``b`` and ``a`` of ``G(s) = b / (s^2 + a s)`` (seed 001: 400 and 50).
    armature : float
        Reflected inertia that makes each joint's own dynamics dominate.
    kp, kd : float
        Gains of the native PD loop of ``mode="pd"`` on the plant input
        (``u = kp e - kd q'``): both closed-loop poles at -40 rad/s (critically
        damped, 2 % settling about 0.15 s, no overshoot).
    loop : ServoLoopConfig
        The PID servo loop of ``mode="pid"`` (gains, form, ``|u|`` limit).
    """

    plant_gain: float = 400.0
    plant_pole: float = 50.0
    armature: float = 0.5
    kp: float = 4.0
    kd: float = 0.075
    loop: ServoLoopConfig = field(default_factory=ServoLoopConfig)


@dataclass
class Camera:
    name: str
    width: int
    height: int


class SimWorld(Robot):
    """The simulated robot in a scene.

    Parameters
    ----------
    scene : Scene, optional
        Objects to place (default: an empty floor).
    scene_size : (width, height)
        Resolution of the head ("scene") camera.
    arm_size : (width, height)
        Resolution of the wrist ("arm") camera.
    servo : ServoParams
    mode : {"pid", "pd", "plant"}
        Arm joints driven by the seed's PID servo loop at 1 kHz (default), by
        MuJoCo's native PD servo (``"servo"`` is accepted as its old name), or
        by raw plant inputs.
    control_dt : float
        Period at which wheel commands are turned into base velocities and
        listeners are called, seconds.
    gl_backend : str, optional
        MuJoCo offscreen backend ("osmesa", "egl"); see :mod:`teachbot.robot.sim.gl`.
    arm_camera_roll : float
        Degrees the arm camera is turned about its optical axis from its
        mounting in the MJCF (0 by default): a differently mounted camera, for
        checking that a learned policy is not a fixed rule.
    room_light : float
        Brightness of the room, 1 the usual, 0 dark (scales the head light and
        the sun; :meth:`set_room_light` changes it later). The robot's own lamp
        (:meth:`set_lamp`) is off at the start.
    """

    cameras = ("scene", "arm", "overview")
    joint_names = ARM_JOINTS

    def __init__(
        self,
        scene: Scene | None = None,
        *,
        scene_size: tuple[int, int] = (320, 240),
        arm_size: tuple[int, int] = (160, 120),
        servo: ServoParams | None = None,
        mode: str = "pid",
        control_dt: float = 0.01,
        gl_backend: str | None = None,
        arm_camera_roll: float = 0.0,
        room_light: float = 1.0,
    ) -> None:
        mode = "pd" if mode == "servo" else mode
        if mode not in MODES:
            raise ValueError(f"mode must be one of {', '.join(MODES)} ('servo' = 'pd'), "
                             f"got {mode!r}")
        for label, (w, h) in (("scene_size", scene_size), ("arm_size", arm_size)):
            if not (16 <= w <= 640 and 16 <= h <= 480):
                raise ValueError(f"{label} must be within 16x16..640x480, got {w}x{h}")
        self._mj = import_mujoco(gl_backend)
        mj = self._mj
        self.scene = scene or Scene()
        self.model = mj.MjModel.from_xml_string(scene_mjcf(self.scene))
        self.data = mj.MjData(self.model)
        self.servo = servo or ServoParams()
        self.mode = mode
        self._geometry = ArmGeometry()
        self._n_sub = max(1, round(control_dt / self.model.opt.timestep))
        self.control_dt = self._n_sub * self.model.opt.timestep
        self._cams = {
            "scene": Camera("scene", *scene_size),
            "arm": Camera("arm", *arm_size),
            "overview": Camera("overview", *scene_size),
        }
        self._renderers: dict[tuple[int, int], object] = {}
        # Close GL contexts before interpreter teardown (MuJoCo's own __del__
        # fails once PyOpenGL is half unloaded).
        weakref.finalize(self, _close_renderers, self._renderers)
        self._wheels = (0.0, 0.0)
        self.listeners: list[Callable[[SimWorld], None]] = []
        self._ids()
        self._configure_servos()
        self._roll_camera("arm", float(arm_camera_roll))
        m = self.model
        self._lamp = mj.mj_name2id(m, mj.mjtObj.mjOBJ_LIGHT, "lamp")
        self._sun = mj.mj_name2id(m, mj.mjtObj.mjOBJ_LIGHT, "sun")
        self._room = (m.vis.headlight.ambient.copy(), m.vis.headlight.diffuse.copy(),
                      m.light_diffuse[self._sun].copy())
        # cameras see the room, not MuJoCo's drawing of the range finder's ray
        self.scene_option = mj.MjvOption()
        self.scene_option.flags[mj.mjtVisFlag.mjVIS_RANGEFINDER] = False
        self._range_adr = int(m.sensor_adr[mj.mj_name2id(m, mj.mjtObj.mjOBJ_SENSOR, "range")])
        self.set_room_light(room_light)
        self.servo_loop: JointServoLoop | None = None
        if mode == "pid":
            if abs(self.servo.loop.dt - self.model.opt.timestep) > 1e-12:
                raise ValueError(f"the servo loop's dt ({self.servo.loop.dt} s) must equal the "
                                 f"physics timestep ({self.model.opt.timestep} s)")
            self.servo_loop = JointServoLoop(ARM_JOINTS, self.servo.loop)
            self._arm_qadr = np.array([self._qadr[j] for j in ARM_JOINTS])
            self._arm_act = np.array([self._act[j] for j in ARM_JOINTS])
        x0, y0, yaw0 = self.scene.robot_pose
        self.data.qpos[self._qadr["base_x"]] = x0
        self.data.qpos[self._qadr["base_y"]] = y0
        self.data.qpos[self._qadr["base_yaw"]] = yaw0
        for j, v in STOW_POSE.items():
            self.data.qpos[self._qadr[j]] = v
        if mode != "plant":
            self.set_joint_targets(STOW_POSE)
        self.set_gripper(self._geometry.max_opening)
        for f in ("finger_l", "finger_r"):
            self.data.qpos[self._qadr[f]] = self._geometry.max_opening / 2
        mj.mj_forward(self.model, self.data)
        self.truth = GroundTruth(self)

    # -- setup -------------------------------------------------------------

    def _ids(self) -> None:
        mj, m = self._mj, self.model
        names = ["base_x", "base_y", "base_yaw", *ARM_JOINTS, "finger_l", "finger_r"]
        self._jid = {n: mj.mj_name2id(m, mj.mjtObj.mjOBJ_JOINT, n) for n in names}
        self._qadr = {n: int(m.jnt_qposadr[i]) for n, i in self._jid.items()}
        self._dadr = {n: int(m.jnt_dofadr[i]) for n, i in self._jid.items()}
        self._act = {n: mj.mj_name2id(m, mj.mjtObj.mjOBJ_ACTUATOR, n) for n in names}
        self._cam_id = {n: mj.mj_name2id(m, mj.mjtObj.mjOBJ_CAMERA, n) for n in self._cams}
        self._base_body = mj.mj_name2id(m, mj.mjtObj.mjOBJ_BODY, "base")
        self._grasp_site = mj.mj_name2id(m, mj.mjtObj.mjOBJ_SITE, "grasp")

    def _roll_camera(self, camera: str, degrees: float) -> None:
        if not math.isfinite(degrees):
            raise ValueError(f"camera roll must be finite degrees, got {degrees}")
        if degrees == 0.0:
            return
        half = math.radians(degrees) / 2
        turn = np.array([math.cos(half), 0.0, 0.0, math.sin(half)])  # about the camera's z
        i = self._cam_id[camera]
        out = np.zeros(4)
        self._mj.mju_mulQuat(out, self.model.cam_quat[i].copy(), turn)
        self.model.cam_quat[i] = out

    def _configure_servos(self) -> None:
        """Write the plant-matched joint dynamics and actuator gains into the model."""
        s, m, mj = self.servo, self.model, self._mj
        for j in ARM_JOINTS:
            dof, act = self._dadr[j], self._act[j]
            m.dof_armature[dof] = s.armature
            m.dof_damping[dof] = s.plant_pole * s.armature
            k = s.plant_gain * s.armature  # torque per unit of plant input
            m.actuator_gainprm[act, :3] = 0.0
            m.actuator_biasprm[act, :3] = 0.0
            if self.mode == "pd":
                # torque = k (kp (ctrl - q) - kd q'): ctrl is the target, not limited. Gear 1,
                # since an affine bias acts on the actuator length gear * q.
                m.actuator_gear[act, 0] = 1.0
                m.actuator_biastype[act] = mj.mjtBias.mjBIAS_AFFINE
                m.actuator_gainprm[act, 0] = k * s.kp
                m.actuator_biasprm[act, 1] = -k * s.kp
                m.actuator_biasprm[act, 2] = -k * s.kd
                m.actuator_ctrllimited[act] = 0
            else:
                # The MJCF motor: torque = gear * u with gear = k, |u| <= the loop's limit.
                m.actuator_gear[act, 0] = k
                m.actuator_gainprm[act, 0] = 1.0
                m.actuator_ctrlrange[act] = (-s.loop.u_limit, s.loop.u_limit)

    # -- Robot interface ---------------------------------------------------

    @property
    def geometry(self) -> ArmGeometry:
        return self._geometry

    @property
    def rest_pose(self) -> dict[str, float]:
        return dict(STOW_POSE)

    @property
    def time(self) -> float:
        return float(self.data.time)

    @property
    def wheel_radius(self) -> float:
        return 0.04

    @property
    def wheel_track(self) -> float:
        return 0.25

    def _renderer(self, width: int, height: int):
        key = (width, height)
        if key not in self._renderers:
            self._renderers[key] = self._mj.Renderer(self.model, height, width)
        return self._renderers[key]

    def intrinsics(self, camera: str) -> CameraIntrinsics:
        """Pinhole intrinsics of a camera at its configured resolution."""
        cam = self._camera(camera)
        k = Intrinsics.from_fovy(float(self.model.cam_fovy[self._cam_id[camera]]),
                                 cam.width, cam.height)
        return CameraIntrinsics(k.fx, k.fy, k.cx, k.cy, cam.width, cam.height)

    def _camera(self, camera: str) -> Camera:
        try:
            return self._cams[camera]
        except KeyError:
            raise ValueError(
                f"unknown camera {camera!r}; this robot has: {', '.join(self._cams)}"
            ) from None

    def camera_pose(self, camera: str) -> np.ndarray:
        """4x4 world_from_camera (OpenCV axes) of a camera now."""
        self._camera(camera)
        i = self._cam_id[camera]
        pose = np.eye(4)
        pose[:3, :3] = self.data.cam_xmat[i].reshape(3, 3) @ _GL_TO_CV
        pose[:3, 3] = self.data.cam_xpos[i]
        return pose

    def frame(self, camera: str, *, depth: bool = True) -> Frame:
        cam = self._camera(camera)
        r = self._renderer(cam.width, cam.height)
        r.update_scene(self.data, camera=camera, scene_option=self.scene_option)
        rgb = r.render().copy()
        dep = None
        if depth:
            r.enable_depth_rendering()
            r.update_scene(self.data, camera=camera, scene_option=self.scene_option)
            dep = r.render().astype(np.float32)
            r.disable_depth_rendering()
            # MuJoCo's depth is clipped at the far plane where nothing was hit.
            far = float(self.model.vis.map.zfar * self.model.stat.extent)
            dep[dep >= far * 0.999] = np.inf
        return Frame(camera, rgb, dep, self.intrinsics(camera), self.camera_pose(camera), self.time)

    def joint_states(self) -> JointStates:
        names = (*ARM_JOINTS, "finger_l", "finger_r")
        return JointStates(
            positions={n: float(self.data.qpos[self._qadr[n]]) for n in names},
            velocities={n: float(self.data.qvel[self._dadr[n]]) for n in names},
        )

    def set_joint_targets(self, targets: Mapping[str, float]) -> None:
        for name, value in targets.items():
            if name not in self._act or name not in ARM_JOINTS:
                raise ValueError(f"unknown arm joint {name!r}; known: {', '.join(ARM_JOINTS)}")
            value = float(value)
            if not math.isfinite(value):
                raise ValueError(f"joint target for {name} must be finite, got {value}")
            if self.mode == "plant":
                raise ValueError("joint targets need a servo (mode 'pid' or 'pd'); "
                                 "in mode 'plant' use set_plant_inputs")
            low, high = self._geometry.limit(name)
            value = min(max(value, low), high)
            if self.servo_loop is not None:
                self.servo_loop.setpoints[self.servo_loop.index(name)] = value
            else:
                self.data.ctrl[self._act[name]] = value

    def joint_targets(self) -> dict[str, float]:
        if self.servo_loop is not None:
            return dict(zip(ARM_JOINTS, map(float, self.servo_loop.setpoints), strict=True))
        return {n: float(self.data.ctrl[self._act[n]]) for n in ARM_JOINTS}

    def set_plant_inputs(self, inputs: Mapping[str, float]) -> None:
        """Raw plant inputs ``u`` (``mode="plant"`` only)."""
        if self.mode != "plant":
            raise ValueError("set_plant_inputs needs SimWorld(mode='plant')")
        for name, value in inputs.items():
            if name not in ARM_JOINTS:
                raise ValueError(f"unknown arm joint {name!r}; known: {', '.join(ARM_JOINTS)}")
            self.data.ctrl[self._act[name]] = float(value)

    def set_gripper(self, opening: float) -> None:
        opening = float(opening)
        if not math.isfinite(opening):
            raise ValueError(f"gripper opening must be finite, got {opening}")
        half = min(max(opening, 0.0), self._geometry.max_opening) / 2
        self.data.ctrl[self._act["finger_l"]] = half
        self.data.ctrl[self._act["finger_r"]] = half

    def gripper_opening(self) -> float:
        q = self.data.qpos
        return float(q[self._qadr["finger_l"]] + q[self._qadr["finger_r"]])

    def set_wheel_velocities(self, left: float, right: float) -> None:
        left, right = float(left), float(right)
        if not (math.isfinite(left) and math.isfinite(right)):
            raise ValueError(f"wheel velocities must be finite, got {left}, {right}")
        self._wheels = (left, right)

    def base_pose(self) -> tuple[float, float, float]:
        q = self.data.qpos
        return (
            float(q[self._qadr["base_x"]]),
            float(q[self._qadr["base_y"]]),
            float(q[self._qadr["base_yaw"]]),
        )

    def base_from_world(self) -> np.ndarray:
        x, y, yaw = self.base_pose()
        c, s = math.cos(yaw), math.sin(yaw)
        t = np.eye(4)
        t[:2, :2] = [[c, s], [-s, c]]
        t[:2, 3] = -t[:2, :2] @ np.array([x, y])
        return t

    def _apply_wheels(self) -> None:
        left, right = self._wheels
        v = self.wheel_radius * (left + right) / 2
        w = self.wheel_radius * (right - left) / self.wheel_track
        yaw = self.base_pose()[2]
        self.data.ctrl[self._act["base_x"]] = v * math.cos(yaw)
        self.data.ctrl[self._act["base_y"]] = v * math.sin(yaw)
        self.data.ctrl[self._act["base_yaw"]] = w

    def wait(self, seconds: float) -> None:
        seconds = float(seconds)
        if not seconds >= 0 or not math.isfinite(seconds):
            raise ValueError(f"wait needs a finite duration >= 0 seconds, got {seconds}")
        ticks = round(seconds / self.control_dt)
        for _ in range(ticks):
            self._apply_wheels()
            self._physics(self._n_sub)
            for listener in self.listeners:
                listener(self)
        if not np.all(np.isfinite(self.data.qpos)):
            raise RuntimeError(f"simulation diverged at t={self.time:.3f} s")

    def _physics(self, n: int) -> None:
        """``n`` physics steps; in mode "pid" the servo loop samples before each one."""
        mj, m, d = self._mj, self.model, self.data
        loop = self.servo_loop
        if loop is None:
            mj.mj_step(m, d, nstep=n)
            return
        qadr, act = self._arm_qadr, self._arm_act
        for _ in range(n):
            d.ctrl[act] = loop.update(d.qpos[qadr])
            mj.mj_step(m, d)

    # -- the base's sensors and lamp ----------------------------------------

    def range_m(self) -> float | None:
        """Range finder on the base's front (HC-SR04 stand-in): metres to the
        nearest thing straight ahead, None when nothing is within 4 m."""
        value = float(self.data.sensordata[self._range_adr])
        return None if value < 0 else value

    def light(self) -> float:
        """The room's brightness as a light sensor reads it, in [0, 1] (the lamp
        on the robot does not shine on its sensor)."""
        return self.room_light

    def set_lamp(self, on: bool) -> bool:
        """Switch the robot's lamp; True (the simulated robot has one)."""
        self.model.light_active[self._lamp] = bool(on)
        return True

    @property
    def lamp_on(self) -> bool:
        return bool(self.model.light_active[self._lamp])

    def set_room_light(self, level: float) -> None:
        """Brightness of the room in [0, 1] (0: dark): scales the head light and the sun."""
        level = float(level)
        if not 0.0 <= level <= 1.0:
            raise ValueError(f"room light must be in [0, 1], got {level}")
        ambient, diffuse, sun = self._room
        self.model.vis.headlight.ambient[:] = ambient * level
        self.model.vis.headlight.diffuse[:] = diffuse * level
        self.model.light_diffuse[self._sun] = sun * level
        self.room_light = level

    def stop(self) -> None:
        self._wheels = (0.0, 0.0)
        self._apply_wheels()
        if self.mode != "plant":
            q = self.joint_states().positions
            self.set_joint_targets({j: q[j] for j in ARM_JOINTS})

    # -- simulator extras --------------------------------------------------

    def set_arm_pose(self, pose: Mapping[str, float]) -> None:
        """Teleport arm joints to ``pose`` (radians) at rest, without physics.

        The named joints take these positions with zero velocity, and their
        targets become the pose (so the servo holds it); the others keep theirs.
        For starting an episode or a check in a known pose without a swing.
        """
        values = self._arm_values(pose, what="arm pose")
        for name, value in values.items():
            low, high = self._geometry.limit(name)
            if not low <= value <= high:
                raise ValueError(
                    f"arm pose {name}={value:.3f} rad is outside its range [{low}, {high}]"
                )
            self.data.qpos[self._qadr[name]] = value
            self.data.qvel[self._dadr[name]] = 0.0
        if self.mode == "plant":
            for name in values:
                self.data.ctrl[self._act[name]] = 0.0
        else:
            self.set_joint_targets(values)
        if self.servo_loop is not None:
            for name in values:  # a fresh loop: no past errors from before the jump
                self.servo_loop.reset(name)
        self._mj.mj_forward(self.model, self.data)

    def set_base_pose(self, x: float, y: float, yaw: float) -> None:
        """Teleport the base to ``(x, y, yaw)`` (world frame, metres and radians) at rest."""
        values = {"base_x": x, "base_y": y, "base_yaw": yaw}
        for name, value in values.items():
            value = float(value)
            if not math.isfinite(value):
                raise ValueError(f"base pose {name} must be finite, got {value}")
            self.data.qpos[self._qadr[name]] = value
            self.data.qvel[self._dadr[name]] = 0.0
        self._mj.mj_forward(self.model, self.data)

    def step(self, n: int = 1) -> None:
        """Advance ``n`` physics steps of ``timestep`` seconds (no listeners are called).

        :meth:`wait` is the usual way to let time pass; this is for loops that
        need the physics rate itself (a servo step response, say).
        """
        if isinstance(n, bool) or not isinstance(n, int) or n < 0:
            raise ValueError(f"step needs a whole number of physics steps >= 0, got {n!r}")
        self._apply_wheels()
        if n:
            self._physics(n)
        if not np.all(np.isfinite(self.data.qpos)):
            raise RuntimeError(f"simulation diverged at t={self.time:.3f} s")

    @property
    def timestep(self) -> float:
        """Physics step, seconds."""
        return float(self.model.opt.timestep)

    def _arm_values(self, values: Mapping[str, float], *, what: str) -> dict[str, float]:
        out = {}
        for name, value in values.items():
            if name not in ARM_JOINTS:
                raise ValueError(f"unknown arm joint {name!r}; known: {', '.join(ARM_JOINTS)}")
            value = float(value)
            if not math.isfinite(value):
                raise ValueError(f"{what} for {name} must be finite, got {value}")
            out[name] = value
        return out

    def body_position(self, name: str) -> np.ndarray:
        """World position of a body (ground truth: for tests and evaluation)."""
        i = self._mj.mj_name2id(self.model, self._mj.mjtObj.mjOBJ_BODY, name)
        if i < 0:
            raise ValueError(f"no body {name!r} in the model")
        return self.data.xpos[i].copy()

    def grasp_site_position(self) -> np.ndarray:
        """World position of the grasp point between the finger pads."""
        return self.data.site_xpos[self._grasp_site].copy()

    def close(self) -> None:
        """Free the offscreen renderers (also done at garbage collection and exit)."""
        _close_renderers(self._renderers)

    def __enter__(self) -> SimWorld:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def sim_options(sim: SimSettings) -> dict[str, Any]:
    """Keyword arguments of :class:`SimWorld` from the ``[sim]`` settings section:
    head camera size, GL backend, arm drive mode and PID form."""
    # getattr: the two drive fields are the newest of the section
    mode, form = getattr(sim, "servo", "pid"), getattr(sim, "pid_form", "positional")
    return {"scene_size": (sim.width, sim.height), "gl_backend": sim.gl_backend or None,
            "mode": mode, "servo": ServoParams(loop=ServoLoopConfig.tuned(form))}


def _close_renderers(renderers: dict) -> None:
    for r in renderers.values():
        r.close()
    renderers.clear()


class GroundTruth:
    """What the simulator knows and the robot must not use: object poses,
    segmentation masks and boxes. For evaluation and tests only."""

    def __init__(self, world: SimWorld) -> None:
        self._w = world
        mj, m = world._mj, world.model
        self._body = {
            o.name: mj.mj_name2id(m, mj.mjtObj.mjOBJ_BODY, o.name) for o in world.scene.objects
        }
        self._free = {}
        for name in self._body:
            j = mj.mj_name2id(m, mj.mjtObj.mjOBJ_JOINT, f"{name}_free")
            if j >= 0:
                self._free[name] = (int(m.jnt_qposadr[j]), int(m.jnt_dofadr[j]))
        self._geoms = {
            name: {g for g in range(m.ngeom) if m.geom_bodyid[g] == b}
            for name, b in self._body.items()
        }

    def object_position(self, name: str) -> np.ndarray:
        """World position of an object's centre."""
        if name not in self._body:
            raise ValueError(f"no object {name!r}; known: {', '.join(self._body)}")
        return self._w.data.xpos[self._body[name]].copy()

    def object_positions(self) -> dict[str, np.ndarray]:
        return {n: self.object_position(n) for n in self._body}

    def place(self, name: str) -> tuple[float, float, float]:
        """A placement point's (x, y, surface z)."""
        if name not in PLACES:
            raise ValueError(f"unknown place {name!r}; known: {', '.join(PLACES)}")
        return PLACES[name]

    def judge(self, name: str, *, place: str | None = None, place_tolerance: float = 0.05
              ) -> tuple[bool, str | None]:
        """Did the task on object ``name`` succeed, by ground truth?

        Without ``place`` the object must be held up: at least 5 cm above its
        resting height and within 6 cm of the grasp point. With ``place`` it
        must rest on that placement point: within ``place_tolerance`` of it
        horizontally, on its surface (1.5 cm) and out of the gripper.

        Returns ``(success, cause)``; ``cause`` names what is wrong, else None.
        """
        obj = self._w.scene.get(name)
        p = self.object_position(name)
        grasp = self._w.grasp_site_position()
        if place is None:
            if p[2] < obj.height / 2 + 0.05:
                return False, "not_lifted"
            if np.linalg.norm(p - grasp) > 0.06:
                return False, "not_in_gripper"
            return True, None
        px, py, pz = self.place(place)
        if math.hypot(p[0] - px, p[1] - py) > place_tolerance:
            return False, "off_target"
        if abs(p[2] - (pz + obj.height / 2)) > 0.015:
            return False, "not_resting"
        return True, None

    def move_object(self, name: str, position: ArrayLike | None = None, *,
                    shift: ArrayLike | None = None) -> None:
        """Teleport object ``name`` to ``position`` (x, y, z) or by ``shift`` (dx, dy[, dz]),
        at rest (its velocity is zeroed). Its orientation is kept.

        For evaluations that push or hide an object (ground truth, not a robot action).
        """
        if (position is None) == (shift is None):
            raise ValueError("move_object needs exactly one of position or shift")
        if name not in self._body:
            raise ValueError(f"no object {name!r}; known: {', '.join(self._body)}")
        qadr, dadr = self._free[name]
        d = self._w.data
        value = np.asarray(position if position is not None else shift, dtype=float).ravel()
        if value.size not in (2, 3) or not np.all(np.isfinite(value)):
            raise ValueError(f"position / shift must be 2 or 3 finite numbers, got {value!r}")
        if position is not None:
            d.qpos[qadr:qadr + value.size] = value
        else:
            d.qpos[qadr:qadr + value.size] += value
        d.qvel[dadr:dadr + 6] = 0.0
        self._w._mj.mj_forward(self._w.model, d)

    def segmentation(self, camera: str) -> dict[str, np.ndarray]:
        """Boolean visible-pixel mask of each object in a camera's current view."""
        ids = self.geom_ids(camera)
        return {name: np.isin(ids, list(geoms)) for name, geoms in self._geoms.items()}

    def geom_ids(self, camera: str) -> np.ndarray:
        """Per pixel, the id of the MuJoCo geom seen in a camera's current view (-1: none)."""
        w = self._w
        cam = w._camera(camera)
        r = w._renderer(cam.width, cam.height)
        r.enable_segmentation_rendering()
        r.update_scene(w.data, camera=camera, scene_option=w.scene_option)
        seg = r.render()
        r.disable_segmentation_rendering()
        geom_type = int(w._mj.mjtObj.mjOBJ_GEOM)
        return np.where(seg[..., 1] == geom_type, seg[..., 0], -1)

    def boxes(self, camera: str, *, min_pixels: int = 1) -> dict[str, tuple[int, int, int, int]]:
        """``(x, y, w, h)`` of every object visible with at least ``min_pixels``."""
        out = {}
        for name, mask in self.segmentation(camera).items():
            if mask.sum() < min_pixels:
                continue
            ys, xs = np.nonzero(mask)
            out[name] = (
                int(xs.min()),
                int(ys.min()),
                int(xs.max() - xs.min() + 1),
                int(ys.max() - ys.min() + 1),
            )
        return out
