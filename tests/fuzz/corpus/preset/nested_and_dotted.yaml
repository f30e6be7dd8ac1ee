description: nested and dotted keys mixed
task:
  k_pos_x: 600
  k_rot_z: 30
  error_clip: {x: 0.1, y: 0.1, z: 0.1, rx: 0.3, ry: 0.3, rz: 0.3}
task.d_pos_x: -1
nullspace.projector_type: dynamic
nullspace.weights.fr3_joint3.value: 2.0
torque_limit: [80, 80, 80, 80, 10, 10, 10]
friction:
  fp1: [0.5, 0.5, 0.5, 0.5, 0.2, 0.2, 0.2]
  fp2: [50, 50, 50, 50, 50, 50, 50]
  fp3: [0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01]
feedback: {mode: joint, k_fb: 0.5, kd: 0.1}
log: {enabled: true}
