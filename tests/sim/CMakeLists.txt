# Tests of sim/: the MuJoCo plant (sim/src/mujoco_plant.cpp), and the algorithms against the
# Bullet and MuJoCo references.
crisp_add_test(test_mujoco_plant test_mujoco_plant.cpp)
target_include_directories(test_mujoco_plant PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(test_mujoco_plant PRIVATE yaml-cpp)

crisp_add_test(test_plant_no_allocation test_plant_no_allocation.cpp)
target_include_directories(test_plant_no_allocation PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(test_plant_no_allocation PRIVATE crisp_allocation_counter yaml-cpp)

crisp_add_test(test_bullet_reference test_bullet_reference.cpp)
crisp_add_test(test_mujoco_reference test_mujoco_reference.cpp)

crisp_add_test(test_plant_gripper test_plant_gripper.cpp)
target_include_directories(test_plant_gripper PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(test_plant_gripper PRIVATE yaml-cpp)

# The simulator's cameras, rendered offscreen (PNG files of them on request).
find_package(ZLIB REQUIRED)
crisp_add_test(test_camera_renderer test_camera_renderer.cpp ${CRISP_RENDERING_TEST_ENVIRONMENT})
target_include_directories(test_camera_renderer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(test_camera_renderer PRIVATE yaml-cpp ZLIB::ZLIB mujoco::mujoco)
