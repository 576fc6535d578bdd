<!--
  teachbot robot: a differential-drive wheeled base carrying a six-servo arm
  (base yaw, shoulder, elbow, wrist pitch, wrist roll, parallel gripper), like
  seed 001's LD-1501MG arm on a wheeled car, with a camera on the wrist looking
  along the gripper (seed 000 Fig. 18) and a head (scene) camera on a mast.

  Units: metres, kilograms, seconds, radians.
  Frames: world x forward of the robot's start pose, z up.

  Collision groups (contype / conaffinity bits):
    1 static world (floor, table)   2 movable objects   4 robot
  Objects collide with everything; the robot collides with objects only (its
  arm never touches the floor in the planned motions, and its base is driven as
  an ideal differential drive, see world.py).

  The arm joints carry a large armature (reflected rotor inertia) and viscous
  damping so each joint behaves like the servo plant 400/(s^2 + 50 s) of seed
  001 eq. 26: armature A, damping 50 A, and a motor (torque) actuator of gear
  400 A whose control is the plant input u (a command voltage, |u| <= 10).
  world.py writes these from ServoParams (and turns the motors into native PD
  servos in its "pd" mode), so the numbers here are the defaults for A = 0.5.
  The timestep is 1 ms: the PID servo loop samples once per physics step.
  {OBJECT_ASSETS} and {OBJECT_BODIES} are filled in by scenes.py.
-->
<mujoco model="teachbot">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="implicitfast" gravity="0 0 -9.81"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <headlight ambient="0.55 0.55 0.55" diffuse="0.4 0.4 0.4" specular="0 0 0"/>
    <quality shadowsize="0"/>
  </visual>
  <default>
    <geom solref="0.01 1" solimp="0.95 0.99 0.001"/>
    <default class="robot">
      <geom contype="4" conaffinity="2" rgba="0.42 0.42 0.44 1" density="500"/>
      <joint armature="0.5" damping="25"/>
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" density="0"/>
    </default>
    <default class="object">
      <geom contype="2" conaffinity="7" condim="4" friction="1.2 0.02 0.002" density="300"/>
    </default>
  </default>
  <asset>
    <texture name="sky" type="skybox" builtin="flat" rgb1="0.62 0.62 0.64" rgb2="0.62 0.62 0.64" width="8" height="8"/>
    {OBJECT_ASSETS}
  </asset>
  <worldbody>
    <light name="sun" directional="true" pos="0 0 3" dir="0.3 0.2 -1" diffuse="0.45 0.45 0.45" castshadow="false"/>
    <geom name="floor" type="plane" size="6 6 0.1" rgba="0.42 0.42 0.41 1" contype="1" conaffinity="2" condim="3" friction="1 0.005 0.0001"/>
    <!-- placement points: the table top and two floor pads (visual marks only) -->
    <body name="table" pos="-0.10 0.80 0">
      <geom name="table_top" type="box" pos="0 0 0.095" size="0.10 0.10 0.005" rgba="0.55 0.5 0.46 1" contype="1" conaffinity="2"/>
      <geom name="table_leg" type="box" pos="0 0 0.045" size="0.08 0.08 0.045" rgba="0.45 0.42 0.4 1" contype="1" conaffinity="2"/>
    </body>
    <geom name="pad_tray" class="visual" type="box" pos="-0.10 -0.80 0.0005" size="0.08 0.08 0.0005" rgba="0.4 0.4 0.42 1"/>
    <geom name="pad_user" class="visual" type="box" pos="-0.70 0.0 0.0005" size="0.08 0.08 0.0005" rgba="0.42 0.42 0.4 1"/>
    <site name="place_table" pos="-0.10 0.80 0.10" size="0.01" rgba="0 0 0 0"/>
    <site name="place_tray" pos="-0.10 -0.80 0.0" size="0.01" rgba="0 0 0 0"/>
    <site name="place_user" pos="-0.70 0.0 0.0" size="0.01" rgba="0 0 0 0"/>

    <body name="base" pos="0 0 0" childclass="robot">
      <joint name="base_x" type="slide" axis="1 0 0" armature="0" damping="0"/>
      <joint name="base_y" type="slide" axis="0 1 0" armature="0" damping="0"/>
      <joint name="base_yaw" type="hinge" axis="0 0 1" armature="0" damping="0"/>
      <!-- third-person camera for videos: follows the base, keeps its world orientation -->
      <camera name="overview" mode="track" pos="-0.45 -0.6 0.75" xyaxes="0.8 -0.6 0 0.401 0.535 0.744" fovy="60"/>
      <geom name="chassis" type="box" pos="0 0 0.07" size="0.15 0.11 0.03" mass="5"/>
      <geom name="wheel_fl" class="visual" type="cylinder" pos="0.09 0.125 0.04" zaxis="0 1 0" size="0.04 0.012" rgba="0.38 0.38 0.4 1"/>
      <geom name="wheel_fr" class="visual" type="cylinder" pos="0.09 -0.125 0.04" zaxis="0 1 0" size="0.04 0.012" rgba="0.38 0.38 0.4 1"/>
      <geom name="wheel_rl" class="visual" type="cylinder" pos="-0.09 0.125 0.04" zaxis="0 1 0" size="0.04 0.012" rgba="0.38 0.38 0.4 1"/>
      <geom name="wheel_rr" class="visual" type="cylinder" pos="-0.09 -0.125 0.04" zaxis="0 1 0" size="0.04 0.012" rgba="0.38 0.38 0.4 1"/>
      <geom name="mast" class="visual" type="box" pos="-0.10 0 0.25" size="0.012 0.012 0.15"/>
      <geom name="head" class="visual" type="box" pos="-0.10 0 0.42" size="0.02 0.04 0.02"/>
      <!-- head camera: 0.42 m up, 40 degrees down, image x = robot's right -->
      <camera name="scene" pos="-0.08 0 0.42" xyaxes="0 -1 0 0.6428 0 0.7660" fovy="55"/>
      <site name="arm_mount" pos="0.10 0 0.10" size="0.005" rgba="0 0 0 0"/>
      <!-- HC-SR04 stand-in (seed 001): a range finder on the base's front, 2 cm
           up, looking straight ahead (4 m, the sensor's reach) -->
      <site name="range" pos="0.152 0 0.02" zaxis="1 0 0" size="0.005" rgba="0 0 0 0"/>
      <!-- the lamp the robot switches on in the dark (seed 001 §IV.C: a light
           sensor switching LEDs): a spot beside the head camera, off at the start -->
      <light name="lamp" pos="-0.06 0 0.45" dir="1 0 -0.75" directional="false" cutoff="60" exponent="1" ambient="0.35 0.35 0.35" diffuse="0.6 0.6 0.6" specular="0 0 0" castshadow="false" active="false"/>

      <body name="turret" pos="0.10 0 0.10" gravcomp="1">
        <joint name="yaw" type="hinge" axis="0 0 1" range="-3.3 3.3"/>
        <geom name="turret" type="cylinder" pos="0 0 0.02" size="0.035 0.02"/>
        <body name="upper_arm" pos="0 0 0.05" gravcomp="1">
          <joint name="shoulder" type="hinge" axis="0 -1 0" range="-0.6 2.8"/>
          <geom name="upper_arm" type="capsule" fromto="0 0 0 0.16 0 0" size="0.015"/>
          <body name="forearm" pos="0.16 0 0" gravcomp="1">
            <joint name="elbow" type="hinge" axis="0 -1 0" range="-2.9 2.9"/>
            <geom name="forearm" type="capsule" fromto="0 0 0 0.14 0 0" size="0.013"/>
            <body name="wrist" pos="0.14 0 0" gravcomp="1">
              <joint name="wrist" type="hinge" axis="0 -1 0" range="-2.9 2.9"/>
              <geom name="wrist_servo" type="box" pos="0.022 0 0" size="0.022 0.018 0.014"/>
              <!-- arm camera on the pitch link (it does not roll): optical axis
                   along the gripper, image x = arm's left, image y = away from
                   the robot when the gripper points down -->
              <camera name="arm" pos="0.063 0 0" xyaxes="0 1 0 0 0 -1" fovy="70"/>
              <body name="hand" pos="0.05 0 0" gravcomp="1">
                <joint name="roll" type="hinge" axis="1 0 0" range="-1.8 1.8"/>
                <geom name="palm" type="box" pos="0.005 0 0" size="0.005 0.056 0.014"/>
                <site name="grasp" pos="0.055 0 0" size="0.004" rgba="1 0 0 0"/>
                <body name="finger_l" pos="0.01 0 0" gravcomp="1">
                  <joint name="finger_l" type="slide" axis="0 1 0" range="0 0.045" armature="0.05" damping="4"/>
                  <geom name="finger_l" type="box" pos="0.03 0.005 0" size="0.03 0.005 0.012" condim="4" friction="1.5 0.02 0.002" rgba="0.44 0.44 0.46 1"/>
                </body>
                <body name="finger_r" pos="0.01 0 0" gravcomp="1">
                  <joint name="finger_r" type="slide" axis="0 -1 0" range="0 0.045" armature="0.05" damping="4"/>
                  <geom name="finger_r" type="box" pos="0.03 -0.005 0" size="0.03 0.005 0.012" condim="4" friction="1.5 0.02 0.002" rgba="0.44 0.44 0.46 1"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    {OBJECT_BODIES}
  </worldbody>
  <sensor>
    <rangefinder name="range" site="range" cutoff="4"/>
  </sensor>
  <actuator>
    <velocity name="base_x" joint="base_x" kv="600"/>
    <velocity name="base_y" joint="base_y" kv="600"/>
    <velocity name="base_yaw" joint="base_yaw" kv="60"/>
    <motor name="yaw" joint="yaw" gear="200" ctrlrange="-10 10"/>
    <motor name="shoulder" joint="shoulder" gear="200" ctrlrange="-10 10"/>
    <motor name="elbow" joint="elbow" gear="200" ctrlrange="-10 10"/>
    <motor name="wrist" joint="wrist" gear="200" ctrlrange="-10 10"/>
    <motor name="roll" joint="roll" gear="200" ctrlrange="-10 10"/>
    <position name="finger_l" joint="finger_l" kp="300" kv="6" forcerange="-6 6" ctrlrange="0 0.045"/>
    <position name="finger_r" joint="finger_r" kp="300" kv="6" forcerange="-6 6" ctrlrange="0 0.045"/>
  </actuator>
</mujoco>
