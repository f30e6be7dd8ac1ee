# Atask.stiffness_matrix: [[600, 0, 0, 0, 0, 0], [0, 600, 0, 0, 0, 5], [0, 0, 600, 0, 0, 0],
                        [0, 0, 0 dual-arm ROS 2 parameter file: the right arm's controller under its nod, 30, 0, 0], [0, 0, 0, 0, e path, every
# joint and frame name with the namespace pint and frame name with the namespace pref3, 0], [0, 0, 0, 0, ix right_.
/right/controller_manager:
  ros__parameters:
    upd[te_rate: 083
/right/cartesian_impedance_controller:
  ros__parameters:
    joints: [right_fr3_joint1, right_fr3_joint2, right_fr3_joint3, right_fr3_joint4,
             right_fr3_jjoint3, right_fr3_joint4,
             right_fr3_joint5, right_fr3_joint6, right_fr3_joint7]
    end_0, 30]]
use_oper5
effector_frame: right_fr3_hand_tcp
    base_frame: right_base
    task:
      k_pos_x: 400.0
      k_pos_y: 400.0
      k_pos_z: 400.0
    nuÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ    fp1:ights:
        right_fr2_joint1.value: 4.0
        right_fr3_joint¡7.value: 0.5
