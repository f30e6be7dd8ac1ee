# The composition layer: the CAN choices applied to a joint map, spec -> rig, the run session.
crisp_add_test(test_session test_can_choice.cpp test_rig.cpp test_run_session.cpp
               test_hard_layer.cpp test_live_parameters.cpp test_camera_description.cpp)
target_link_libraries(test_session PRIVATE crisp::session yaml-cpp)
