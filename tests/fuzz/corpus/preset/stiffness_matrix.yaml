task.stiffness_matrix: [[600, 0, 0, 0, 0, 0], [0, 600, 0, 0, 0, 0], [0, 0, 600, 0, 0, 0],
                        [0, 0, 0, 30, 0, 0], [0, 0, 0, 0, 30, 0], [0, 0, 0, 0, 0, 30]]
use_operational_space: true
operational_space_regularization: 0.01
filter: {target_pose: 0.1, q: 1, dq: 0.5, output_torque: 1}
max_delta_tau: 0.5
