# The network bridge of `crisp run --dds` (firmware_loop/src/dds): ROS 2 naming, target
# validation, and two processes on loopback (the crisp binary and a client).
if(TARGET crisp_dds)
  crisp_add_test(test_dds_naming test_dds_naming.cpp)
  target_link_libraries(test_dds_naming PRIVATE crisp::dds)

  crisp_add_test(test_dds_validation test_dds_validation.cpp)
  target_link_libraries(test_dds_validation PRIVATE crisp::dds)

  crisp_add_test(test_dds_run test_dds_run.cpp ${CMAKE_SOURCE_DIR}/cli/src/child_process.cpp)
  target_link_libraries(test_dds_run PRIVATE crisp::dds nlohmann_json::nlohmann_json)
  target_include_directories(test_dds_run PRIVATE ${CMAKE_SOURCE_DIR}/cli/src)
  target_compile_definitions(test_dds_run PRIVATE CRISP_BINARY="$<TARGET_FILE:crisp>")
  add_dependencies(test_dds_run crisp)
endif()
