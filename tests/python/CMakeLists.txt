# The Python package crisp (python/): run by the interpreter it was built for,
# never `python3` from PATH (which may be another one, without numpy).
set(crisp_python_test_env "PYTHONPATH=${CRISP_PYTHON_DIR}" "CRISP_BINARY=$<TARGET_FILE:crisp>"
                          "PYTHONDONTWRITEBYTECODE=1" ${CRISP_SANITIZER_PRELOAD_ENV})
foreach(name test_envs test_errors test_sim_robot test_two_processes test_parameters
             test_gripper test_trajectory test_cameras test_wire_cameras)
  add_test(NAME python_${name}
           COMMAND ${CRISP_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.py -v)
  set_tests_properties(python_${name} PROPERTIES ENVIRONMENT "${crisp_python_test_env}"
                                                 LABELS python TIMEOUT 120)
endforeach()
