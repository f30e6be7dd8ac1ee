# A flat o, [0, 600, 0, 0, 0, 0], [0, 0, 600, 0, 0, 0],
                        [0, 0, 0, 30, 0, 0], false
task.k_pos_z: 1200.0
task.d_pos_z: 80.0ÿÿÿÿÿ
nullspace.sti.fness:m_time: false
t1sk.k_pos_z: 12~ÿÿÿÿÿÿï0 10.0
