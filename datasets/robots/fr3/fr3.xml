<!--
FR3 (Franka Research 3), MJCF (MuJoCo 2.2), with the Franka Hand,
same numbers and frames as the URDF beside it.
Inertials as fullinertia="Ixx Iyy Izz Ixy Ixz Iyz" (about the CoM, link-frame axes);
MuJoCo 2.2's own diagonalisation of a full tensor leaves ~3e-8 in M(q) (gravity exact).
The arm has no actuators, damping, armature or friction: apply torques through qfrc_applied.
Kinematics: Franka modified (Craig) Denavit-Hartenberg parameters, Franka's public
  documentation; TCP of the Franka Hand 0.1034 m along flange z, -pi/4 about z.
  Joint i origin = (a_i, -sin(alpha_i) d_i, cos(alpha_i) d_i), rpy = (alpha_i, 0, 0).
Inertials: Gaz, Cognetti, Oliva, Robuffo Giordano, De Luca, "Dynamic Identification of the
  Franka Emika Panda Robot With Retrieval of Feasible Parameters Using Penalty-Based
  Optimization", IEEE RA-L 2019, supplementary tables VIII/IX (link i in DH frame i = this
  link frame, inertia about the CoM). Link 7 = bare flange; the hand is a body of its own.
  FREE VALUE: link 1 CoM z (c1z) does not enter the dynamics of the fixed-base arm and is not
  identified; chosen here as -0.07 m (about mid-height of the link-1 housing).
Hand: the Franka Hand as in the URDF (figures from Franka Robotics' franka_description:
  hand 0.73 kg, fingers 0.015 kg each; see the URDF's comment). crisp's model holds the fingers
  closed and counts them in link 7; here they move, on two slide joints (0 closed, 0.04 m open):
- Coupling: an equality constraint fr3_finger_joint2 = fr3_finger_joint1. The Franka Hand drives
  both fingers from one motor, so they move together: a cube off the centre is pushed to the
  middle by the first finger to touch it, and a grasp cannot drift sideways as a pair of
  independent fingers (equal forces, any common position) would. A tendon alone transmits a
  force but does not keep the fingers together; the equality does, softly (solref 5 ms).
- Drive: one motor on the fixed tendon fr3_hand_opening = joint1 + joint2 (the opening, m), gear
  1: its force acts on each finger, so a force -F closes the fingers and squeezes an object with
  F (N). ctrl and force limited to +-140 N, the hand's peak grasp force (70 N continuous).
- Armature (reflected inertia) 0.2 kg per finger: a geared finger drive's motor and spindle, not
  the 0.015 kg finger alone. It sets how stiff a position loop on the opening may be: the
  opening moves as a mass (0.015 + 0.2) / 2 = 0.1075 kg under the per-finger force, so a loop at
  dt = 1 ms with explicit forces, kp 2000 N/m and kd 50 N s/m, has dt kd / m = 0.47 and
  dt^2 kp / m = 0.019: stable (semi-implicit Euler: dt kd / m < 2 - dt^2 kp / (2 m)) and without
  sign flips (< 1); up to kd ~ 200 N s/m fits. The bare fingers would give 6.7: unstable.
- Finger pads (the rubber tips, geoms fr3_leftfinger_pad, fr3_rightfinger_pad), priority 1: their
  parameters, not a mix with the held object's, make the grasp:
  condim 4: sliding and torsional friction, so an object pinched between two small pads cannot
  twist about the pads' normal (torsional coefficient 0.005 m, about a 5 mm contact patch);
  friction 1.0 (rubber on plastic or wood).
  Soft contact, solref 0.005 1: a 5 ms time constant (5 physics steps at 1 kHz), critically
  damped: no bounce, no jitter; solimp 0.95 0.99 0.001: the impedance rises to 0.99 over 1 mm.
  Each pad sinks 0.16 mm into the object at 20 N, 0.5 mm at 70 N, 0.8 mm at 140 N (a rubber tip's
  give): the opening reads the object's width less that.
  cone="elliptic" with impratio="10" (<option>): friction ten times stiffer than the normal
  direction. MuJoCo's soft friction lets a held object creep: a 5 cm, 0.1 kg cube lifted 10 cm in
  1 s and held 2 s slips 0.15 mm in the fingers this way, 0.5 mm with impratio 1.
  A scene's table or wall has priority 2 (crisp's plant): the pads meet it with its parameters.
- Finger range with a stiff limit (solreflimit 0.004 1, solimplimit 0.995 0.999 0.001): 140 N
  against the open stop takes each finger 0.05 mm past it.
- The other geoms (hand housing, finger mounts and blades) keep MuJoCo's default contact.
Cameras (crisp's --camera; sizes and rates in the robot preset's cameras:): "wrist" on the hand,
  6 cm off its housing along hand x, looking along the fingers tilted 30 degrees towards them
  (image up = hand +x: the finger pads in the lower half), fovy 60 (a wrist-mounted RealSense
  D405 sees about 58);
  "front" and "side", fixed in the world at 1.1 m and 0.95 m from the table of the table and
  table-cube scenes (its centre about 0.35 m ahead of the base, 0.4 m up; they aim there).
Limits: Franka docs, control parameters for FR3 (full q_min/q_max, qd_max, tau_max).
Numbers as gathered in crisp's shared/reference/robots.md. Written for crisp; no meshes.
-->
<mujoco model="fr3">
  <compiler angle="radian" autolimits="true" inertiafromgeom="false"/>
  <option timestep="0.001" gravity="0 0 -9.81" integrator="Euler" cone="elliptic" impratio="10"/>
  <default>
    <geom contype="1" conaffinity="0" rgba="0.75 0.75 0.78 1"/>
    <site size="0.01" rgba="1 0.3 0.3 1"/>
  </default>
  <worldbody>
    <light name="top" pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="2 2 0.05" contype="0" conaffinity="1" rgba="0.4 0.45 0.5 1"/>
    <camera name="front" pos="1.1 0 0.9" xyaxes="0 1 0 -0.5145 0 0.8575" fovy="45"/>
    <camera name="side" pos="0.35 -0.95 0.8" xyaxes="1 0 0 0 0.388 0.9216" fovy="45"/>
    <body name="base">
      <body name="fr3_link0">
        <geom name="fr3_link0_geom" type="capsule" size="0.06" fromto="0 0 0 0 0 0.333"/>
        <body name="fr3_link1" pos="0 0 0.333" quat="1 0 0 0">
          <inertial pos="0.003875 0.002081 -0.07" mass="4.970684" fullinertia="0.70337 0.70661 0.009117 -0.000139 0.006772 0.019169"/>
          <joint name="fr3_joint1" type="hinge" axis="0 0 1" range="-2.9007 2.9007"/>
          <geom name="fr3_link1_geom" type="sphere" size="0.06"/>
          <body name="fr3_link2" pos="0 0 0" quat="0.7071067811865476 -0.7071067811865475 0 0">
            <inertial pos="-0.003141 -0.02872 0.003495" mass="0.646926" fullinertia="0.007962 0.02811 0.025995 -0.003925 0.010254 0.000704"/>
            <joint name="fr3_joint2" type="hinge" axis="0 0 1" range="-1.8361 1.8361"/>
            <geom name="fr3_link2_geom" type="capsule" size="0.06" fromto="0 0 0 0 -0.316 0"/>
            <body name="fr3_link3" pos="0 -0.316 0" quat="0.7071067811865476 0.7071067811865475 0 0">
              <inertial pos="0.027518 0.039252 -0.066502" mass="3.228604" fullinertia="0.037242 0.036155 0.01083 -0.004761 -0.011396 -0.012805"/>
              <joint name="fr3_joint3" type="hinge" axis="0 0 1" range="-2.9007 2.9007"/>
              <geom name="fr3_link3_geom" type="capsule" size="0.055" fromto="0 0 0 0.0825 0 0"/>
              <body name="fr3_link4" pos="0.0825 0 0" quat="0.7071067811865476 0.7071067811865475 0 0">
                <inertial pos="-0.05317 0.104419 0.027454" mass="3.587895" fullinertia="0.025853 0.019552 0.028323 0.007796 -0.001332 0.008641"/>
                <joint name="fr3_joint4" type="hinge" axis="0 0 1" range="-3.0770 -0.1169"/>
                <geom name="fr3_link4_geom" type="capsule" size="0.055" fromto="0 0 0 -0.0825 0.384 0"/>
                <body name="fr3_link5" pos="-0.0825 0.384 0" quat="0.7071067811865476 -0.7071067811865475 0 0">
                  <inertial pos="-0.011953 0.041065 -0.038437" mass="1.225946" fullinertia="0.035549 0.029474 0.008627 -0.002117 -0.004037 0.000229"/>
                  <joint name="fr3_joint5" type="hinge" axis="0 0 1" range="-2.8763 2.8763"/>
                  <geom name="fr3_link5_geom" type="sphere" size="0.05"/>
                  <body name="fr3_link6" pos="0 0 0" quat="0.7071067811865476 0.7071067811865475 0 0">
                    <inertial pos="0.060149 -0.014117 -0.010517" mass="1.666555" fullinertia="0.001964 0.004354 0.005433 0.000109 -0.001158 0.000341"/>
                    <joint name="fr3_joint6" type="hinge" axis="0 0 1" range="0.4398 4.6216"/>
                    <geom name="fr3_link6_geom" type="capsule" size="0.045" fromto="0 0 0 0.088 0 0"/>
                    <body name="fr3_link7" pos="0.088 0 0" quat="0.7071067811865476 0.7071067811865475 0 0">
                      <inertial pos="0.010517 -0.004252 0.061597" mass="0.735522" fullinertia="0.012516 0.010027 0.004815 -0.000428 -0.001196 -0.000741"/>
                      <joint name="fr3_joint7" type="hinge" axis="0 0 1" range="-3.0508 3.0508"/>
                      <geom name="fr3_link7_geom" type="capsule" size="0.04" fromto="0 0 0 0 0 0.107"/>
                      <site name="fr3_link8" pos="0 0 0.107" quat="1 0 0 0"/>
                      <body name="fr3_hand" pos="0 0 0.107" quat="0.9238795325112867 0 0 -0.3826834323650898">
                        <inertial pos="-0.01 0 0.03" mass="0.73" diaginertia="0.001 0.0025 0.0017"/>
                        <geom name="fr3_hand_geom" type="box" pos="0 0 0.0292" size="0.03 0.09 0.0292"/>
                        <site name="fr3_hand_tcp" pos="0 0 0.1034" quat="1 0 0 0"/>
                        <camera name="wrist" pos="0.06 0 0.05" xyaxes="0 1 0 0.866 0 0.5" fovy="60"/>
                        <body name="fr3_leftfinger" pos="0 0 0.0584">
                          <inertial pos="0 0 0" mass="0.015" diaginertia="2.375e-06 2.375e-06 7.5e-07"/>
                          <joint name="fr3_finger_joint1" type="slide" axis="0 1 0" range="0 0.04" armature="0.2" solreflimit="0.004 1" solimplimit="0.995 0.999 0.001"/>
                          <geom name="fr3_leftfinger_mount" type="box" pos="0 0.0185 0.011" size="0.011 0.0075 0.01"/>
                          <geom name="fr3_leftfinger_blade" type="box" pos="0 0.0159 0.02835" euler="0.5235987755982988 0 0" size="0.00875 0.0035 0.01175"/>
                          <geom name="fr3_leftfinger_pad" type="box" pos="0 0.0076 0.04525" size="0.00875 0.0076 0.00925" priority="1" condim="4" friction="1 0.005 0.0001" solref="0.005 1" solimp="0.95 0.99 0.001" rgba="0.2 0.2 0.2 1"/>
                        </body>
                        <body name="fr3_rightfinger" pos="0 0 0.0584" quat="0 0 0 1">
                          <inertial pos="0 0 0" mass="0.015" diaginertia="2.375e-06 2.375e-06 7.5e-07"/>
                          <joint name="fr3_finger_joint2" type="slide" axis="0 1 0" range="0 0.04" armature="0.2" solreflimit="0.004 1" solimplimit="0.995 0.999 0.001"/>
                          <geom name="fr3_rightfinger_mount" type="box" pos="0 0.0185 0.011" size="0.011 0.0075 0.01"/>
                          <geom name="fr3_rightfinger_blade" type="box" pos="0 0.0159 0.02835" euler="0.5235987755982988 0 0" size="0.00875 0.0035 0.01175"/>
                          <geom name="fr3_rightfinger_pad" type="box" pos="0 0.0076 0.04525" size="0.00875 0.0076 0.00925" priority="1" condim="4" friction="1 0.005 0.0001" solref="0.005 1" solimp="0.95 0.99 0.001" rgba="0.2 0.2 0.2 1"/>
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
    </body>
  </worldbody>
  <tendon>
    <fixed name="fr3_hand_opening">
      <joint joint="fr3_finger_joint1" coef="1"/>
      <joint joint="fr3_finger_joint2" coef="1"/>
    </fixed>
  </tendon>
  <equality>
    <joint name="fr3_finger_coupling" joint1="fr3_finger_joint2" joint2="fr3_finger_joint1" polycoef="0 1 0 0 0" solref="0.005 1" solimp="0.95 0.99 0.001"/>
  </equality>
  <actuator>
    <motor name="fr3_hand_actuator" tendon="fr3_hand_opening" gear="1" ctrlrange="-140 140" forcerange="-140 140"/>
  </actuator>
</mujoco>
