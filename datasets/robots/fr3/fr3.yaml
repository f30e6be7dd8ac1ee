# crisp robot preset: Franka Research 3, 7-DoF, with the Franka Hand (Gaz 2019 inertials;
# the hand's from franka_description, see fr3.urdf). fr3_flange: the same arm without the hand.
# Sources: Franka docs (modified DH, FR3 control parameters: limits, rectangular limits,
# home q = [0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4]); Gaz et al., IEEE RA-L 2019
# (inertials, supplementary table I friction, also the FR3 friction defaults of the
# original CRISP controllers). Numbers from crisp shared/reference/robots.md.
name: fr3
description: Franka Research 3, 7-DoF, Franka Hand (Gaz 2019 inertials)
urdf: fr3.urdf          # relative to this file
mjcf: fr3.xml
base_frame: base
end_effector_frame: fr3_hand_tcp
flange_frame: fr3_link8
joints: [fr3_joint1, fr3_joint2, fr3_joint3, fr3_joint4, fr3_joint5, fr3_joint6, fr3_joint7]
home: [0, -0.7853981633974483, 0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
firmware_gravity_compensation: true   # Franka compensates gravity in its own firmware
safe_state: joint_damping             # joint_damping | zero_torque
safe_damping: [10, 10, 10, 10, 1, 1, 0.5]   # Nm s/rad, per joint
torque_rate_limit: 1000             # Nm/s per joint, hard (FCI's dtau_max: 1 Nm per 1 ms tick)
# (chosen so that D*qd_max <= 0.45*tau_max and, for a 1 kHz loop without rotor inertia,
#  D*dt <= 0.4*min_q M_ii; i.e. stable when applied explicitly in the MJCF model)
rectangular_limits: {lower: [-2.3476, -1.5454, -2.4937, -2.7714, -2.5100, 0.7773, -2.7045], upper: [2.3476, 1.5454, 2.4937, -0.4226, 2.5100, 4.2841, 2.7045]}   # position-independent limits (Franka docs)
# Simulator only: reflected rotor inertia per joint (kg m^2, MuJoCo armature), not in the
# controller's model. Franka publishes none; these are assumed, of the order of a 100:1
# harmonic drive's motor (larger motors on joints 1-4). Without it link 7 with the hand
# (0.0067 kg m^2; 0.0049 bare) barely takes the original presets' 10 Nm s/rad rotational
# damping in a 1 kHz loop (dt d / I = 1.5, 2.04 > 2 bare: joint 7 chatters), which the real
# arm does with ease.
rotor_inertia: [0.05, 0.05, 0.05, 0.05, 0.02, 0.02, 0.02]
# Gaz 2019 sigmoid friction: tau_f = fp1/(1+exp(-fp2 (qd+fp3))) - fp1/(1+exp(-fp2 fp3))
friction:
  fp1: [0.54615, 0.87224, 0.64068, 1.2794, 0.83904, 0.30301, 0.56489]
  fp2: [5.1181, 9.0657, 10.136, 5.5903, 8.3469, 17.133, 10.336]
  fp3: [0.039533, 0.025882, -0.04607, 0.036194, 0.026226, -0.021047, 0.0035526]
# The Franka Hand: two parallel fingers, 0 to 0.04 m each (0.08 m opening), 70 N continuous
# and 140 N peak grasp force (Franka Emika, Panda / FR3 datasheet and product manual,
# "Franka Hand"); the opening's speed limit of 0.1 m/s is libfranka's for Gripper::move.
gripper:
  kind: parallel
  joints: [fr3_finger_joint1, fr3_finger_joint2]
  opening: [0.0, 0.08]      # m between the fingers
  max_speed: 0.1            # m/s of the opening
  default_speed: 0.05
  force_continuous: 70      # N
  force_peak: 140           # N, for peak_time s at a time
  peak_time: 1.0
  gains: {kp: 2000, kd: 50} # the loop's position control of the opening (N/m, N s/m)
  safe_state: hold          # the safe state opens nothing: a held object stays held
  source: Franka Emika Panda and FR3 datasheets (Franka Hand); libfranka Gripper
# Cameras of the MJCF (<camera> by name) that --camera NAME[:WIDTHxHEIGHT] renders: size in
# pixels and frame rate (default 640x480 at 30 fps, a RealSense colour stream). 224x224: the
# input of the usual visuomotor policies (ResNet-18 encoders).
cameras:
  - {name: wrist, width: 224, height: 224, fps: 30}   # on the hand, looking along the fingers
  - {name: front, width: 224, height: 224, fps: 30}   # fixed, facing the arm across the table
  - {name: side, width: 224, height: 224, fps: 30}    # fixed, from the arm's right
