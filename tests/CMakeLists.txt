include(GoogleTest)

function(crisp_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main crisp::core crisp::sim)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE CRISP_DATA_DIR="${CRISP_SOURCE_DATA_DIR}"
                                             CRISP_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

# The heap-allocation counter of the no-allocation tests (replaces malloc: not with the
# sanitizers, whose own allocators forbid it).
if(NOT CRISP_SANITIZE)
  add_library(crisp_allocation_counter OBJECT allocation_counter.cpp)
  target_include_directories(crisp_allocation_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
endif()

crisp_add_test(test_analytic test_analytic.cpp)
crisp_add_test(test_dynamics_properties test_dynamics_properties.cpp)
crisp_add_test(test_lie test_lie.cpp)
crisp_add_test(test_joint_sincos test_joint_sincos.cpp)
# Replaces malloc, which the sanitizers' own allocators forbid.
if(NOT CRISP_SANITIZE)
  crisp_add_test(test_no_allocation test_no_allocation.cpp)
  target_link_libraries(test_no_allocation PRIVATE crisp_allocation_counter)
endif()
target_include_directories(test_joint_sincos PRIVATE ${CMAKE_SOURCE_DIR}/libcrisp/src)
crisp_add_test(test_urdf_errors test_urdf_errors.cpp)
crisp_add_test(test_reference_values test_reference_values.cpp)
crisp_add_test(test_bullet_reference test_bullet_reference.cpp)
crisp_add_test(test_mujoco_reference test_mujoco_reference.cpp)

crisp_add_test(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE CRISP_BINARY="$<TARGET_FILE:crisp>")
add_dependencies(test_cli crisp)

add_test(NAME man_pages COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_man_pages.sh
                                ${CMAKE_SOURCE_DIR}/man $<TARGET_FILE:crisp>)
set_tests_properties(man_pages PROPERTIES LABELS unit)

add_subdirectory(control)
add_subdirectory(presets)
add_subdirectory(loop)
add_subdirectory(sim)
add_subdirectory(can)
add_subdirectory(identify)
add_subdirectory(teleop)
add_subdirectory(dds)
add_subdirectory(fuzz)
if(TARGET crisp_python)
  add_subdirectory(python)
endif()
add_subdirectory(faults)
add_subdirectory(install)
add_subdirectory(record)
