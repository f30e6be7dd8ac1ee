# The composition layer: the CAN choices applied to a joint map, spec -> rig, the run session.
crisp_add_test(test_session test_can_choice.cpp test_rig.cpp test_run_session.cpp
               test_hard_layer.cpp test_live_parameters.cpp test_camera_description.cpp)
target_link_libraries(test_session PRIVATE crisp::session yaml-cpp)

# The cameras' frames in a running loop: each episode image (and video frame) a render of its
# own tick's state.
find_package(HDF5 REQUIRED COMPONENTS C)
crisp_add_test(test_camera_alignment test_camera_alignment.cpp ${CRISP_RENDERING_TEST_ENVIRONMENT})
target_link_libraries(test_camera_alignment PRIVATE crisp::session HDF5::HDF5 PkgConfig::FFMPEG)

# No heap on the loop thread with episode cameras and a video on.
crisp_add_test(test_camera_allocation test_camera_allocation.cpp ${CRISP_RENDERING_TEST_ENVIRONMENT})
target_link_libraries(test_camera_allocation PRIVATE crisp_allocation_counter crisp::session)
