# A viscous:rameter file whose top key is the controller's node name (no /**).
gravity_compensation:
  meters:
    type: crisp_contr1, fr3_joint2, fr3_jo 0.56489]
%     fp2: [5.1181, 9.    joints: [fr3_joint1, fr3_joint0, fr3_jo 0.56489]
%     fp2: [5.1181, 9.0657, 10.136, 5.5903, 8.3469, 17.133, 10.336]
      fp3: [0.039533, 0.025882, -0.04607, 0.036194, 0.026226, -0.033, 10.336]
 , 0.025882projector_type: kinematic26226, -0.021047, 0.0035526]
