# Tests of libcrisp/control: each term's properties, the controller, and its tick's
# freedom from the heap.
set(CRISP_CONTROL_PRIVATE ${CMAKE_SOURCE_DIR}/libcrisp/src/control)

crisp_add_test(test_control_terms test_control_terms.cpp)
target_link_libraries(test_control_terms PRIVATE crisp::control)
target_include_directories(test_control_terms PRIVATE ${CRISP_CONTROL_PRIVATE} ${CMAKE_SOURCE_DIR}/tests)

crisp_add_test(test_controller test_controller.cpp)
target_link_libraries(test_controller PRIVATE crisp::control)
target_include_directories(test_controller PRIVATE ${CMAKE_SOURCE_DIR}/tests)

crisp_add_test(test_controller_no_allocation test_controller_no_allocation.cpp)
target_link_libraries(test_controller_no_allocation PRIVATE crisp_allocation_counter crisp::control)
target_include_directories(test_controller_no_allocation PRIVATE ${CMAKE_SOURCE_DIR}/tests)

# The singular-configuration hold (kFlagSingular).
crisp_add_test(test_singular_hold test_singular_hold.cpp)
target_link_libraries(test_singular_hold PRIVATE crisp::control)
target_include_directories(test_singular_hold PRIVATE ${CMAKE_SOURCE_DIR}/tests)

# The torque-rate limit at and just beyond its boundary.
crisp_add_test(test_rate_limit test_rate_limit.cpp)
target_link_libraries(test_rate_limit PRIVATE crisp::control)
target_include_directories(test_rate_limit PRIVATE ${CRISP_CONTROL_PRIVATE})

# The golden vectors of the original's law (../shared/reference): every term and torque of
# every configuration, through the preset loader and the controller.
crisp_add_test(test_original_law_vectors test_original_law_vectors.cpp)
target_link_libraries(test_original_law_vectors PRIVATE crisp::control crisp::presets
                                                        nlohmann_json::nlohmann_json)
target_compile_definitions(test_original_law_vectors
                           PRIVATE CRISP_SHARED_REFERENCE="${CMAKE_SOURCE_DIR}/../shared/reference")

# The gripper's position loop with a force limit, against an analytic finger plant.
crisp_add_test(test_gripper test_gripper.cpp)
target_link_libraries(test_gripper PRIVATE crisp::control)
target_include_directories(test_gripper PRIVATE ${CMAKE_SOURCE_DIR}/tests)

# crisp.feedforward: the reference motion of a trajectory in the law.
crisp_add_test(test_feedforward test_feedforward.cpp)
target_link_libraries(test_feedforward PRIVATE crisp::control)
target_include_directories(test_feedforward PRIVATE ${CMAKE_SOURCE_DIR}/tests)
