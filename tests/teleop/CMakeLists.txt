# crisp teleop: the coupling's parts in process (pose mapping, virtual operator, lockstep),
# and the whole pipeline through the crisp binary in simulation (--fast).
crisp_add_test(test_teleop test_teleop_parts.cpp test_teleop_cli.cpp)
target_link_libraries(test_teleop PRIVATE crisp::teleop nlohmann_json::nlohmann_json)
target_compile_definitions(test_teleop PRIVATE CRISP_BINARY="$<TARGET_FILE:crisp>")
add_dependencies(test_teleop crisp)

crisp_add_test(test_teleop_allocation test_teleop_allocation.cpp)
target_link_libraries(test_teleop_allocation PRIVATE crisp_allocation_counter crisp::teleop
                                                     crisp::presets)
target_include_directories(test_teleop_allocation PRIVATE ${CMAKE_SOURCE_DIR}/tests
                                                          ${CMAKE_SOURCE_DIR}/tests/loop)
