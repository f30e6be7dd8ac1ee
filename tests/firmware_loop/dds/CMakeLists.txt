# The network bridge of `crisp run --dds` (firmware_loop/src/dds): ROS 2 naming and target
# validation (the bridge with the crisp binary: tests/cli/test_dds_run.cpp).
if(TARGET crisp_dds)
  crisp_add_test(test_dds_naming test_dds_naming.cpp)
  target_link_libraries(test_dds_naming PRIVATE crisp::dds)

  crisp_add_test(test_dds_validation test_dds_validation.cpp)
  target_link_libraries(test_dds_validation PRIVATE crisp::dds)

  # One robot per domain and namespace: the look for another robot's joint_states writer.
  crisp_add_test(test_robot_instance test_robot_instance.cpp)
  target_link_libraries(test_robot_instance PRIVATE crisp::dds)
endif()

# The gripper's topics: a loop with the analytic finger plant, its bridge and a client made
# from the message definitions, on loopback.
if(TARGET crisp_dds)
  crisp_add_test(test_dds_gripper test_dds_gripper.cpp)
  target_link_libraries(test_dds_gripper PRIVATE crisp::dds)
endif()

# Action chunks (JointTrajectory, Path): the loop on the MuJoCo plant paced at 1 kHz, its
# bridge and a policy made from the message definitions, on loopback.
if(TARGET crisp_dds)
  crisp_add_test(test_dds_trajectory test_dds_trajectory.cpp)
  target_link_libraries(test_dds_trajectory PRIVATE crisp::dds crisp::presets)
endif()

# Cameras on the wire without a network: images decoded (each encoding, JPEG and PNG made by
# libjpeg and libpng here), resized, pinhole intrinsics, the loop's grid across skipped ticks.
if(TARGET crisp_dds)
  find_package(JPEG REQUIRED)
  find_package(PNG REQUIRED)
  crisp_add_test(test_camera_wire test_camera_wire.cpp)
  target_link_libraries(test_camera_wire PRIVATE crisp::dds JPEG::JPEG PNG::PNG)
endif()
