<!-- panda_pick_place: a Franka Panda arm on a table with a 4 cm cube and a target, written for
     lfgen from the Panda's published kinematic parameters (Craig's modified DH, DOMAINS.md);
     no model or mesh file from elsewhere. Capsules and boxes only.

     Frames. The world origin is the centre of the workspace's floor on the table top; x points
     away from the robot, z up. The arm's base stands on the table at (-0.5, 0, 0). Link i's
     body frame is the DH frame i: relative to frame i-1 it is TransX(a) RotX(alpha) TransZ(d),
     so pos = (a, -d sin(alpha), d cos(alpha)) and quat = (cos(alpha/2), sin(alpha/2), 0, 0),
     and joint i turns about its body's z axis:
       i      1      2        3       4        5        6       7
       a      0      0        0       0.0825  -0.0825   0       0.088   (m)
       d      0.333  0        0.316   0        0.384    0       0       (m)
       alpha  0     -pi/2     pi/2    pi/2    -pi/2     pi/2    pi/2
     The flange is 0.107 m along link 7's z; the hand is turned -pi/4 about it (as Franka's hand
     is) and its site `tcp`, between the fingertip pads, is 0.1034 m further along z.

     Collisions. The arm's links are drawn and weigh but do not collide (contype = conaffinity
     = 0): the effector is kept inside a box above the table, and the links never reach it. The
     hand, the fingers, the table and the cubes collide (group 1). The target is a mocap body
     carrying a site, so that each env's mjData places it and nothing touches it.

     Contacts of the cubes, pads and hand are stiff (solref 0.004, solimp 0.99-0.999): with
     MuJoCo's soft defaults a squeezed cube creeps out of the fingers during a lift, and a
     pressed one sinks into the table. A floor 0.75 m below the table top catches a cube
     knocked off it.

     The block between the two `distractor` comments is cut out of the one-object model. -->
<mujoco model="panda_pick_place">
  <compiler angle="radian"/>
  <option timestep="0.002" integrator="Euler" gravity="0 0 -9.81"/>
  <size nstack="60000"/>
  <visual>
    <global offwidth="1600" offheight="1200"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5"/>
  </visual>

  <default>
    <joint limited="true" armature="0.1" damping="1" solreflimit="0.004 1"
           solimplimit="0.99 0.999 0.001"/>
    <geom contype="0" conaffinity="0" rgba="0.92 0.92 0.95 1"/>
    <position ctrllimited="true"/>
    <motor ctrllimited="true"/>
    <default class="grip">
      <geom contype="1" conaffinity="1" condim="4" friction="1.5 0.02 0.0001"
            solref="0.004 1" solimp="0.99 0.999 0.001" rgba="0.25 0.25 0.28 1"/>
    </default>
    <default class="finger">
      <joint type="slide" range="0 0.04" armature="0.01" damping="150" solreflimit="0.005 1"/>
    </default>
  </default>

  <worldbody>
    <light pos="0 0 2" dir="0 0 -1"/>
    <geom name="floor" type="plane" pos="0 0 -0.75" size="3 3 0.1" contype="1" conaffinity="1"
          rgba="0.8 0.8 0.8 1"/>
    <geom name="table" type="box" pos="0 0 -0.02" size="0.7 0.7 0.02" contype="1" conaffinity="1"
          rgba="0.55 0.42 0.3 1"/>

    <body name="link0" pos="-0.5 0 0">
      <geom type="capsule" fromto="0 0 0.05 0 0 0.2" size="0.07" mass="2.9"/>
      <body name="link1" pos="0 0 0.333">
        <joint name="joint1" range="-2.8973 2.8973"/>
        <geom type="capsule" fromto="0 0 -0.19 0 0 -0.03" size="0.06" mass="4.97"/>
        <body name="link2" quat="0.70710678 -0.70710678 0 0">
          <joint name="joint2" range="-1.7628 1.7628"/>
          <geom type="capsule" fromto="0 0 -0.06 0 0 0.06" size="0.06" mass="0.3"/>
          <geom type="capsule" fromto="0 0 0 0 -0.2 0" size="0.06" mass="0.35"/>
          <body name="link3" pos="0 -0.316 0" quat="0.70710678 0.70710678 0 0">
            <joint name="joint3" range="-2.8973 2.8973"/>
            <geom type="capsule" fromto="0 0 -0.12 0 0 -0.02" size="0.06" mass="2.4"/>
            <geom type="capsule" fromto="0 0 0 0.0825 0 0" size="0.055" mass="0.8"/>
            <body name="link4" pos="0.0825 0 0" quat="0.70710678 0.70710678 0 0">
              <joint name="joint4" range="-3.0718 -0.0698"/>
              <geom type="capsule" fromto="0 0 -0.05 0 0 0.05" size="0.055" mass="1.6"/>
              <geom type="capsule" fromto="0 0 0 -0.0825 0.12 0" size="0.055" mass="2.0"/>
              <body name="link5" pos="-0.0825 0.384 0" quat="0.70710678 -0.70710678 0 0">
                <joint name="joint5" range="-2.8973 2.8973"/>
                <geom type="capsule" fromto="0 0 -0.264 0 0 -0.03" size="0.05" mass="1.225"/>
                <body name="link6" quat="0.70710678 0.70710678 0 0">
                  <joint name="joint6" range="-0.0175 3.7525"/>
                  <geom type="capsule" fromto="0 0 -0.04 0 0 0.04" size="0.05" mass="1.0"/>
                  <geom type="capsule" fromto="0 0 0 0.088 0 0" size="0.045" mass="0.666"/>
                  <body name="link7" pos="0.088 0 0" quat="0.70710678 0.70710678 0 0">
                    <joint name="joint7" range="-2.8973 2.8973"/>
                    <geom type="capsule" fromto="0 0 -0.03 0 0 0.09" size="0.045" mass="0.735"/>
                    <body name="hand" pos="0 0 0.107" quat="0.92387953 0 0 -0.38268343">
                      <geom class="grip" type="box" pos="0 0 0.03" size="0.025 0.095 0.028"
                            mass="0.73"/>
                      <site name="tcp" pos="0 0 0.1034" size="0.005" rgba="1 0.2 0.2 1"/>
                      <body name="left_finger" pos="0 0 0.0584">
                        <joint name="finger_left" class="finger" axis="0 1 0"/>
                        <geom name="left_base" class="grip" type="box" pos="0 0.01 0.015"
                              size="0.01 0.006 0.015" mass="0.02"/>
                        <geom name="left_pad" class="grip" type="box" pos="0 0.006 0.045"
                              size="0.01 0.006 0.015" mass="0.02"/>
                      </body>
                      <body name="right_finger" pos="0 0 0.0584">
                        <joint name="finger_right" class="finger" axis="0 -1 0"/>
                        <geom name="right_base" class="grip" type="box" pos="0 -0.01 0.015"
                              size="0.01 0.006 0.015" mass="0.02"/>
                        <geom name="right_pad" class="grip" type="box" pos="0 -0.006 0.045"
                              size="0.01 0.006 0.015" mass="0.02"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>

    <body name="object" pos="0 0 0.02">
      <freejoint name="object"/>
      <geom name="object" type="box" size="0.02 0.02 0.02" mass="0.1" contype="1" conaffinity="1"
            condim="4" friction="1 0.02 0.0001" solref="0.004 1"
            solimp="0.99 0.999 0.001" rgba="0.2 0.6 0.9 1"/>
    </body>
    <!-- distractor begin -->
    <body name="distractor" pos="0.1 0.1 0.02">
      <freejoint name="distractor"/>
      <geom name="distractor" type="box" size="0.02 0.02 0.02" mass="0.1" contype="1"
            conaffinity="1" condim="4" friction="1 0.02 0.0001" solref="0.004 1"
            solimp="0.99 0.999 0.001" rgba="0.85 0.55 0.2 1"/>
    </body>
    <!-- distractor end -->
    <body name="target" mocap="true" pos="0 0 0.1">
      <site name="target" type="sphere" size="0.02" rgba="0.2 0.9 0.3 0.4"/>
    </body>
  </worldbody>

  <contact>
    <exclude body1="left_finger" body2="right_finger"/>
  </contact>

  <actuator>
    <!-- The arm's joints take torques (panda_env.cc computes them) within twice Franka's limits
         (87 / 12 N m): this model's stretched arm needs more at the shoulder. -->
    <motor name="joint1" joint="joint1" ctrlrange="-174 174"/>
    <motor name="joint2" joint="joint2" ctrlrange="-174 174"/>
    <motor name="joint3" joint="joint3" ctrlrange="-174 174"/>
    <motor name="joint4" joint="joint4" ctrlrange="-174 174"/>
    <motor name="joint5" joint="joint5" ctrlrange="-24 24"/>
    <motor name="joint6" joint="joint6" ctrlrange="-24 24"/>
    <motor name="joint7" joint="joint7" ctrlrange="-24 24"/>
    <position name="finger_left" joint="finger_left" kp="4000" ctrlrange="0 0.04"
              forcelimited="true" forcerange="-70 70"/>
    <position name="finger_right" joint="finger_right" kp="4000" ctrlrange="0 0.04"
              forcelimited="true" forcerange="-70 70"/>
  </actuator>
</mujoco>
